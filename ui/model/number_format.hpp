// Number formatting for tables and labels: the display locale, 'g' style, lower-case exponent.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QLocale>
#include <QString>

namespace allanite::ui {

inline QString formatValue(double value, int digits = 4) {
  return QLocale().toString(value, 'g', digits).replace(QLatin1Char('E'), QLatin1Char('e'));
}

}  // namespace allanite::ui

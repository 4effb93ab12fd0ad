// Number formatting for tables and labels: the display locale, 'g' style, lower-case exponent.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QLocale>
#include <QString>

namespace allanite::ui {

inline QString formatValue(double value, int digits = 4) {
  const QLocale loc;
  // Some locales (uk) use their own exponent symbol; tables read better with a plain "e".
  return loc.toString(value, 'g', digits).replace(loc.exponential(), QStringLiteral("e"), Qt::CaseInsensitive);
}

}  // namespace allanite::ui

// Number formatting for tables and labels: the display locale, 'g' style, lower-case exponent.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QLocale>
#include <QString>

namespace allanite::ui {

inline QString formatValue(double value, int digits = 4) {
  const QLocale loc;
  // Some locales (uk) use their own exponent symbol; tables read better with a plain "e".
  QString text = loc.toString(value, 'g', digits);
  text.replace(loc.exponential(), QStringLiteral("e"));
  text.replace(QLatin1Char('E'), QLatin1Char('e'));
  return text;
}

}  // namespace allanite::ui

// Number formatting for tables, labels and the status bar: one format throughout the display locale
// (its decimal separator, no digit grouping so "2933.1" and "51.175" read alike, a plain "e"
// exponent).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QLocale>
#include <QString>
#include <cmath>

namespace allanite::ui {

// The display locale without digit grouping.
inline QLocale displayLocale() {
  QLocale loc;
  loc.setNumberOptions(loc.numberOptions() | QLocale::OmitGroupSeparator);
  return loc;
}

// `digits` significant digits ('g').
inline QString formatValue(double value, int digits = 4) {
  const QLocale loc = displayLocale();
  // Some locales (uk) use their own exponent symbol; tables read better with a plain "e".
  QString text = loc.toString(value, 'g', digits);
  text.replace(loc.exponential(), QStringLiteral("e"));
  text.replace(QLatin1Char('E'), QLatin1Char('e'));
  return text;
}

// A power of ten as "10⁻³" (superscript digits, any locale); another value as formatValue(v, 3).
inline QString formatDecade(double value) {
  if (!(value > 0.0) || !std::isfinite(value)) return formatValue(value, 3);
  const double e = std::round(std::log10(value));
  if (std::abs(std::log10(value) - e) > 1e-9) return formatValue(value, 3);
  static const char16_t kSuperscript[] = u"⁰¹²³⁴⁵⁶⁷⁸⁹";
  const int n = static_cast<int>(e);
  QString text = QStringLiteral("10");
  if (n < 0) text += QChar(u'⁻');
  for (const QChar d : QString::number(std::abs(n))) text += QChar(kSuperscript[d.digitValue()]);
  return text;
}

// `decimals` digits after the separator ('f').
inline QString formatFixed(double value, int decimals) { return displayLocale().toString(value, 'f', decimals); }

// A count (samples, rows), ungrouped like every other number: "20000", never "20 000".
inline QString formatCount(qint64 count) { return displayLocale().toString(count); }

// Reads what formatValue / formatFixed wrote (or a C-locale number a user pasted); sets *ok.
inline double parseNumber(const QString& text, bool* ok) {
  const QLocale loc = displayLocale();
  QString t = text.trimmed();
  double v = loc.toDouble(t, ok);
  if (*ok) return v;
  t.replace(QLatin1Char('e'), loc.exponential());
  v = loc.toDouble(t, ok);
  if (*ok) return v;
  return QLocale::c().toDouble(text.trimmed(), ok);
}

}  // namespace allanite::ui

// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/model_summary.hpp"

#include <QCoreApplication>
#include <algorithm>
#include <utility>
#include <vector>

#include "model/analysis_settings.hpp"

namespace allanite::ui {

QString requestedTermsText(const AnalysisSettings& settings) {
  QStringList terms;
  for (const std::string& t : enabledTermNames(settings.fit)) terms << QString::fromStdString(t);
  return terms.join(QStringLiteral(", "));
}

QString modelSelectionText(const AnalysisSettings& s) {
  // Selection extends the requested terms only in weighted fits of curves without a region
  // (AnalysisSettings::select_terms).
  if (!s.select_terms) return QCoreApplication::translate("ModelSummary", "off: the requested terms are fitted as given");
  if (s.fit.method != FitMethod::Weighted)
    return QCoreApplication::translate(
        "ModelSummary", "on, not applied: it needs the weighted fit method; the requested terms are fitted as given");
  if (hasRegions(s))
    return QCoreApplication::translate("ModelSummary",
                                       "on: the requested terms are the starting set, extended by Q, R, a Gauss–Markov "
                                       "term or a sinusoid where the data ask; curves with a region fit the requested "
                                       "terms as given");
  return QCoreApplication::translate("ModelSummary",
                                     "on: the requested terms are the starting set, extended by Q, R, a Gauss–Markov "
                                     "term or a sinusoid where the data ask");
}

QString chosenSetsText(const AnalysisRecord& record) {
  std::vector<std::pair<std::string, int>> sets;  // in order of first appearance
  for (const AxisRecord& a : record.axes) {
    if (!a.has_fit || a.model_terms.empty()) continue;
    auto it = std::find_if(sets.begin(), sets.end(), [&](const auto& s) { return s.first == a.model_terms; });
    if (it == sets.end()) sets.emplace_back(a.model_terms, 1);
    else ++it->second;
  }
  std::stable_sort(sets.begin(), sets.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
  QStringList out;
  for (const auto& [terms, n] : sets) out << QStringLiteral("%1 (%2)").arg(QString::fromStdString(terms)).arg(n);
  return out.join(QStringLiteral(", "));
}

QStringList chosenSetLines(const AnalysisRecord& record) {
  QStringList lines;
  for (const AxisRecord& a : record.axes) {
    if (!a.has_fit) continue;
    QString line = QStringLiteral("%1 · %2: %3").arg(QString::fromStdString(a.run), QString::fromStdString(a.axis),
                                                   QString::fromStdString(a.model_terms));
    if (!a.model_selection.empty()) line += QStringLiteral(" — ") + QString::fromStdString(a.model_selection);
    lines << line;
  }
  return lines;
}

}  // namespace allanite::ui

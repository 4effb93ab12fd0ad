// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/analysis_settings.hpp"

#include <algorithm>

namespace allanite::ui {

allanite::AnalysisSettings coreSettings(const AnalysisSettings& w) {
  allanite::AnalysisSettings s = w.base;
  s.curves.stat = w.stat;
  if (s.curves.grid.kind != w.grid) s.curves.grid = TauGrid{w.grid, TauGrid{}.per_decade, {}};
  s.curves.ci_level = w.ci_level > 0.0 ? w.ci_level : 0.0;
  s.robust = w.robust && (w.stat == Statistic::Adev || w.stat == Statistic::Oadev);
  s.fit.terms = w.terms;
  s.fit.method = w.weighted_fit ? FitMethod::Weighted : FitMethod::Paper;
  for (auto& r : s.fit.regions) r.reset();
  for (auto it = w.regions.cbegin(); it != w.regions.cend(); ++it)
    if (const auto term = parseTerm(it.key().toStdString()))
      s.fit.regions[static_cast<std::size_t>(termIndex(*term))] = TauRange{it.value().first, it.value().second};
  s.scoped_regions.clear();
  for (auto scope = w.scoped_regions.cbegin(); scope != w.scoped_regions.cend(); ++scope) {
    RegionSet set{};
    for (auto it = scope.value().cbegin(); it != scope.value().cend(); ++it)
      if (const auto term = parseTerm(it.key().toStdString()))
        set[static_cast<std::size_t>(termIndex(*term))] = TauRange{it.value().first, it.value().second};
    if (std::any_of(set.begin(), set.end(), [](const auto& r) { return r.has_value(); }))
      s.scoped_regions[scope.key().toStdString()] = set;
  }
  return s;
}

AnalysisSettings workbenchSettings(const allanite::AnalysisSettings& s) {
  AnalysisSettings w;
  w.base = s;
  w.stat = s.curves.stat;
  w.grid = s.curves.grid.kind;
  w.ci_level = s.curves.ci_level;
  w.robust = s.robust;
  w.terms = s.fit.terms;
  w.weighted_fit = s.fit.method == FitMethod::Weighted;
  for (Term t : kAllTerms)
    if (const auto& r = s.fit.regions[static_cast<std::size_t>(termIndex(t))])
      w.regions.insert(QString::fromStdString(std::string(termName(t))), qMakePair(r->tau_min, r->tau_max));
  for (const auto& [key, set] : s.scoped_regions)
    for (Term t : kAllTerms)
      if (const auto& r = set[static_cast<std::size_t>(termIndex(t))])
        w.scoped_regions[QString::fromStdString(key)].insert(QString::fromStdString(std::string(termName(t))),
                                                             qMakePair(r->tau_min, r->tau_max));
  return w;
}

}  // namespace allanite::ui

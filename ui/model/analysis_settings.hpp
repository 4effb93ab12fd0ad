// The analysis choices of a session as the workbench's controls show them: statistic, τ grid,
// confidence level, fitted terms, fit method, robust curves, regions.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QMap>
#include <QPair>
#include <QString>
#include <array>

#include "allanite/analysis_settings.hpp"
#include "allanite/statistics.hpp"

namespace allanite::ui {

using RegionMap = QMap<QString, QPair<double, double>>;  // term ("Q".."R") -> [τ_min, τ_max], s
// Bands of some curves only: scope key (core quantityKey "gyro", "accel", "unit:V", or core
// axisRegionKey "axis:gx") -> its bands. Per term, an axis's own scope beats its quantity's, which
// beats `regions` (every curve).
using ScopedRegions = QMap<QString, RegionMap>;

struct AnalysisSettings {
  Statistic stat = Statistic::Oadev;
  TauGridKind grid = TauGridKind::Many;
  double ci_level = 0.683;                                   // <= 0: no intervals
  std::array<bool, 5> terms{false, true, true, true, false};  // Q, N, B, K, R fitted
  bool weighted_fit = true;                                  // false: the paper's IWLS (the CLI default is weighted too)
  bool robust = false;                                       // adev/oadev: the robust M-estimator (robust_allan.hpp)
  RegionMap regions;              // every curve's (the CLI's --region, older projects)
  ScopedRegions scoped_regions;   // the bands drawn on a pane: its quantity's, or one axis's
  // Every core setting the workbench has no control for (Gauss-Markov, run-to-run alpha, fit
  // iteration options, display units, an explicit or many:N τ grid while the grid stays this
  // kind): kept as loaded from a project so that saving it again loses nothing.
  allanite::AnalysisSettings base;

  bool operator==(const AnalysisSettings&) const = default;
};

// The one bridge to the core settings (pipeline.hpp): the workbench's controls over `base`.
// workbenchSettings(coreSettings(w)) == w, and coreSettings(workbenchSettings(s)) == s for every
// valid s.
allanite::AnalysisSettings coreSettings(const AnalysisSettings& workbench);
AnalysisSettings workbenchSettings(const allanite::AnalysisSettings& settings);

}  // namespace allanite::ui

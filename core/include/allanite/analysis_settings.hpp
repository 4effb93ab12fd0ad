// The one settings type of an analysis: everything the CLI options, the workbench and a project
// file can express (statistic, tau grid, CI level, fitted terms and model options, fit method,
// regions, run-to-run alpha, display units). Validated in one place (validate()), like Ceres'
// Solver::Options::IsValid, before any step runs.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/fit.hpp"
#include "allanite/noise_model.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

// Fit regions by term (Q, N, B, K, R), as FitOptions::regions.
using RegionSet = std::array<std::optional<TauRange>, kNumTerms>;

struct AnalysisSettings {
  // The curves: statistic, tau grid, CI level (<= 0: no intervals; the fit still gets each point's edf).
  StatOptions curves{Statistic::Oadev, TauGrid{TauGridKind::Many, 20, {}}, 0.683, 0};
  // The noise-model fit: terms, Gauss-Markov, method, regions (tau_min 0 = start, tau_max inf = end)
  // and the identification / iteration options.
  FitOptions fit{};
  // Regions for some axes only (the workbench draws them per quantity pane), keyed by a quantity
  // (quantityKey(): "gyro", "accel", "unit:V") or by one axis of every run ("axis:" + name). Per
  // term, an axis takes its own axis key's region, else its quantity's, else fit.regions.
  std::map<std::string, RegionSet> scoped_regions;
  // The tau range the noise model is fitted over: nullopt (default) detects it per curve, leaving
  // out the band-limited short-tau end (detectFitRange, fit_range.hpp); a range is the user's
  // (TauRange{} = every point).
  std::optional<TauRange> fit_range;
  // Model selection: fit.terms (and fit.gauss_markov) are always fitted, and the pipeline adds Q,
  // R, Gauss-Markov terms (up to kMaxMarkov, physical correlation times) and a sinusoid where the
  // data ask for them, stepwise: every
  // candidate set is a GLS fit under its own covariance, a candidate counts only when each term
  // it adds is identified, and the lowest BIC among the adequate candidates wins (the lowest of
  // all when none is adequate). Off: exactly fit.terms (the CLI's --terms / --gauss-markov).
  // Only the weighted (GLS) method without regions selects: the paper's method and hand-placed
  // regions fit what they are given.
  bool select_terms = true;
  // ADEV / OADEV by the robust M-estimator (robust_allan.hpp), with its own intervals.
  bool robust = false;
  bool do_fit = true;       // false: curves only (no fit, bias accuracy or run-to-run table)
  double alpha = 0.05;      // run-to-run Student-t CI level 1 - alpha
  // Display units by quantity ("accel" -> "mg", "gyro" -> "deg/h"); empty: SI.
  std::map<std::string, std::string> display_units;

  // Ok, or Usage naming the first bad setting (unknown statistic for a fit, bad grid, CI level
  // outside [0, 1), no term to fit, a region for a term that is not fitted or with
  // tau_min >= tau_max, robust with a statistic other than ADEV / OADEV, alpha outside (0, 1), non-positive fit tolerances).
  [[nodiscard]] Status validate() const;
  // The fit options of one axis (SI unit `unit`): fit with the regions resolved as above.
  [[nodiscard]] FitOptions fitOptionsFor(const std::string& axis, const std::string& unit) const;
  // Where that axis's region of `term` comes from: its axis key, its quantity key, "" (fit.regions),
  // or nullopt when it has none. fitOptionsFor resolves every term this way.
  [[nodiscard]] std::optional<std::string> regionScopeFor(const std::string& axis, const std::string& unit, Term term) const;
  // Whether the noise model is fitted: do_fit and an Allan-type statistic (statisticIsFittable).
  [[nodiscard]] bool fits() const;
  // The statistic options the pipeline computes with: with a fit, intervals (and so each point's
  // edf) are always computed; pipeline blanks them again when ci_level asked for none.
  [[nodiscard]] StatOptions statOptionsForFit() const;
  [[nodiscard]] bool showsIntervals() const { return curves.ci_level > 0.0 && curves.ci_level < 1.0; }

  // Every field but curves.threads (how, not what, is computed).
  bool operator==(const AnalysisSettings& other) const;
};

// The quantity an SI unit measures, as a key: "gyro" (rad/s), "accel" (m/s^2), else "unit:" + unit.
std::string quantityKey(const std::string& si_unit);
// The key of one axis (every run's axis of that name) in AnalysisSettings::scoped_regions.
std::string axisRegionKey(const std::string& axis);

// The noise model is an Allan-variance model: it is fitted to ADEV, OADEV and TOTDEV curves only.
bool statisticIsFittable(Statistic stat);

// The text parseTauGrid reads back to the same grid: "octave", "decade", "many", "many:N", "all"
// or the explicit list in s (exact round-trip numbers, comma separated).
std::string formatTauGrid(const TauGrid& grid);

// "K=200:end", "N=0.01:1", "B=start:100" (a missing bound is start / end); nullopt on anything
// else (unknown term, bad number, tau_min < 0, tau_min >= tau_max).
std::optional<std::pair<Term, TauRange>> parseRegionSpec(std::string_view text);
// The text parseRegionSpec reads back: "K=200:end".
std::string formatRegionSpec(Term term, const TauRange& range);

// The enabled terms as names in Q, N, B, K, R order, then "GM" with the Gauss-Markov term.
std::vector<std::string> enabledTermNames(const FitOptions& fit);

}  // namespace allanite

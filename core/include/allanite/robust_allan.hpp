// A robust Allan variance (M-estimator of scale on the Allan differences) with intervals from
// the estimator's own spread, and the per-tau Gaussianity check of the classic intervals.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

struct RobustOptions {
  double huber_c = 2.5;      // Huber clip of the standardised differences (Gaussian efficiency 0.963)
  double reject_k = 5.0;     // samples beyond this many robust SD of the running median are replaced
                             // by it before the differences (0: no sample-level step)
  int half_window = 7;       // running median half-width for that step
};

// One robust curve. points[i].dev is the robust deviation, dev_lo/dev_hi its interval from its
// own EDF (points[i].edf; NaN without intervals), alpha the noise identified on the cleaned
// series. stat is Adev or Oadev.
struct RobustCurve {
  Statistic stat = Statistic::Oadev;
  std::vector<DevPoint> points;
  std::int64_t rejected_samples = 0;   // samples the sample-level step replaced
  std::vector<std::string> warnings;
};

// The robust Allan deviation of a series on options.grid (options.stat must be Adev or Oadev,
// else Usage). Two steps (see robust_allan.cpp): isolated outliers of the sample increments are
// replaced by their running median, then at each tau the scale s of the Allan differences
// d = x[k+2m] - 2 x[k+m] + x[k] solves mean(min((d/s)^2, c^2)) = E[min(Z^2, c^2)] (Huber's
// proposal 2; Guerrier, Molinari & Victoria-Feser 2014 use it on Haar wavelet coefficients,
// Mondal & Percival 2012 set the scale-based contamination model), and avar = s^2 / (2 tau^2).
// Fails like computeStatistic.
Result<RobustCurve> computeRobustAllan(std::span<const double> samples, DataKind kind, double tau0,
                                       const StatOptions& options, const RobustOptions& robust = {},
                                       const ProgressFn& progress = {});

// Sets DevPoint::non_gaussian on the points of an Adev or Oadev curve of these samples where
// the excess kurtosis of the Allan differences feeding the point exceeds
// kurtosisThreshold(edf) (spikes.hpp): its chi-square interval is then not to be trusted.
// Other statistics are left unflagged. Returns how many points were flagged. `threads` as
// StatOptions::threads (1: this thread only); the flags are the same for any count.
std::int64_t flagNonGaussianPoints(std::span<const double> samples, DataKind kind, double tau0, Statistic stat,
                                   std::vector<DevPoint>& points, int threads = 1);
// The same from the samples' phase x as buildPhase gives it (StatWorkspace::phase() after
// computeStatistic): the same flags, without building the phase again.
std::int64_t flagNonGaussianPointsOfPhase(std::span<const double> phase, Statistic stat, std::vector<DevPoint>& points,
                                          int threads = 1);

// The asymptotic efficiency of the Huber scale estimator at the Gaussian relative to the mean
// of squares: (E[2 Z^2 1{|Z| < c}])^2 / (2 Var(min(Z^2, c^2))).
double huberGaussianEfficiency(double c);

}  // namespace allanite

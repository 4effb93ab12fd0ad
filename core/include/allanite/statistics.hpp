// Allan-family statistics with confidence intervals (NIST SP 1065 definitions).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"

namespace allanite {

enum class Statistic { Adev, Oadev, Mdev, Tdev, Hdev, Ohdev, Totdev };

std::string_view statisticName(Statistic stat);                 // "adev", "oadev", ...
std::optional<Statistic> parseStatistic(std::string_view name);
inline constexpr Statistic kAllStatistics[] = {Statistic::Adev,  Statistic::Oadev, Statistic::Mdev,
                                               Statistic::Tdev,  Statistic::Hdev,  Statistic::Ohdev,
                                               Statistic::Totdev};

enum class TauGridKind { Octave, Decade, Many, All, Explicit };

// Which averaging factors m (tau = m * tau0) to evaluate.
struct TauGrid {
  TauGridKind kind = TauGridKind::Octave;
  int per_decade = 20;              // density of the "many" grid
  std::vector<double> taus;         // Explicit: averaging times in seconds
};

// "octave", "decade", "many", "all" or a comma list of taus in seconds.
std::optional<TauGrid> parseTauGrid(std::string_view text);

// One point of a stability curve. dev_lo/dev_hi are NaN when no interval was asked for or
// none exists; alpha is the identified power-law exponent of the *rate* data (0 white,
// -1 flicker, -2 random walk, 2 white phase, 1 flicker phase), NaN when unknown.
struct DevPoint {
  double tau = 0.0;       // s
  std::int64_t m = 0;     // averaging factor
  std::int64_t n = 0;     // number of terms in the estimator
  double dev = 0.0;       // deviation, in the unit of the rate data (tdev: unit * s)
  double dev_lo = 0.0;
  double dev_hi = 0.0;
  double alpha = 0.0;
  double edf = 0.0;       // equivalent degrees of freedom (NaN when not computed)
};

struct StatOptions {
  Statistic stat = Statistic::Oadev;
  TauGrid grid{};
  double ci_level = 0.683;  // two-sided chi-square confidence; <= 0 or NaN: no intervals
};

// Computes one statistic of a series with sample period tau0 (s). Rate, increment and
// phase input of the same signal give identical results. Fails on too-short input,
// tau0 <= 0, non-finite samples, or cancel.
Result<std::vector<DevPoint>> computeStatistic(std::span<const double> samples, DataKind kind,
                                               double tau0, const StatOptions& options,
                                               const ProgressFn& progress = {});

inline Result<std::vector<DevPoint>> computeStatistic(const Axis& axis, const StatOptions& options,
                                                      const ProgressFn& progress = {}) {
  return computeStatistic(axis.data, axis.kind, axis.tau0, options, progress);
}

}  // namespace allanite

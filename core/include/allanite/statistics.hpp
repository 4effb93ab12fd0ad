// Allan-family statistics with confidence intervals (NIST SP 1065 definitions).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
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

// Decade: 1, 2, 4 per decade (1, 2, 4, 10, 20, 40, ...), the Stable32 and allantools grid;
// Decade125: 1, 2, 5 per decade (1, 2, 5, 10, 20, 50, ...).
enum class TauGridKind { Octave, Decade, Many, All, Explicit, Decade125 };
// "octave", "decade", "many", "all", "explicit", "decade125" (string literals: data() is
// NUL-terminated).
std::string_view tauGridKindName(TauGridKind kind);

// Which averaging factors m (tau = m * tau0) to evaluate.
struct TauGrid {
  TauGridKind kind = TauGridKind::Octave;
  int per_decade = 20;              // density of the "many" grid
  std::vector<double> taus;         // Explicit: averaging times in seconds
};

// "octave", "decade", "decade125", "many", "many:N" (N per decade), "all" or a comma list of taus in
// seconds (positive, finite); nullopt on anything else.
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
  bool non_gaussian = false;  // the differences feeding it are far from Gaussian: the interval is
                              // unreliable (set by flagNonGaussianPoints, robust_allan.hpp)
};

struct StatOptions {
  Statistic stat = Statistic::Oadev;
  TauGrid grid{};
  double ci_level = 0.683;  // two-sided chi-square confidence; <= 0 or NaN: no intervals
                            // (and no alpha / edf either: they are NaN then)
  int threads = 0;          // worker threads; 0: all hardware threads (at most 8)
};

// Number of phase points the samples of `kind` give (rate and increment: n + 1).
inline std::int64_t phasePointCount(DataKind kind, std::int64_t n_samples) {
  return kind == DataKind::Phase ? n_samples : n_samples + 1;
}
// Number of terms of the estimator at averaging factor m over n_phase phase points
// (SP 1065: oadev N-2m, mdev N-3m+1, ohdev N-3m, totdev N-2, ...); <= 0 when m is too large.
std::int64_t termCount(Statistic stat, std::int64_t n_phase, std::int64_t m);
// The largest m with at least one term (0 when the series is too short).
std::int64_t maxAveragingFactor(Statistic stat, std::int64_t n_phase);

// The averaging factors a grid gives for one statistic, ascending and unique; explicit taus
// are rounded to the nearest m, and those outside [1, maxAveragingFactor] are listed in
// `rejected_taus`.
struct TauFactors {
  std::vector<std::int64_t> m;
  std::vector<double> rejected_taus;
};
TauFactors tauFactors(const TauGrid& grid, Statistic stat, std::int64_t n_phase, double tau0);

// One curve of computeStatistics, with the warnings (e.g. rejected explicit taus).
struct StatCurve {
  Statistic stat = Statistic::Oadev;
  std::vector<DevPoint> points;
  std::vector<std::string> warnings;
};

// Work memory computeStatistics can keep from one series to the next (the axes of a session):
// the phase buffer and the noise identification's buffer grow to the longest series and are
// reused, so that a further axis faults in no fresh pages. After a call that got as far as the
// phase, phase() is that series' phase (as buildPhase gives it) until the next call; else empty.
// One workspace serves one call at a time.
class StatWorkspace {
 public:
  StatWorkspace();
  ~StatWorkspace();
  StatWorkspace(const StatWorkspace&) = delete;
  StatWorkspace& operator=(const StatWorkspace&) = delete;
  [[nodiscard]] std::span<const double> phase() const;

  struct Impl;  // stat_compute.cpp
  [[nodiscard]] Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Several statistics of one series in one go: the phase is built once and shared.
// options.stat is ignored. Fails like computeStatistic; a statistic for which the series is
// too short fails the whole call (TooShort). `workspace` (optional) keeps the buffers and the
// phase for the caller; the curves are the same with or without it.
Result<std::vector<StatCurve>> computeStatistics(std::span<const double> samples, DataKind kind,
                                                 double tau0, std::span<const Statistic> stats,
                                                 const StatOptions& options,
                                                 const ProgressFn& progress = {},
                                                 StatWorkspace* workspace = nullptr);

// Computes one statistic of a series with sample period tau0 (s). Rate, increment and
// phase input of the same signal give identical deviations; the noise identification (alpha,
// edf, interval) treats phase input as phase and rate or increment input as frequency, as
// Stable32 does (see identifyNoise). Fails on too-short input (TooShort), tau0 <= 0 or no
// explicit tau in range (Usage), non-finite samples (Number), or cancel (Cancelled). Uses up
// to options.threads threads; progress is called from the calling thread only. `all` OADEV,
// MDEV, TDEV, OHDEV and TOTDEV on long series go through FFT paths that match the direct sums
// to better than 1e-9 (see stat_fft.cpp, stat_fft_all.cpp).
// `workspace` as computeStatistics'.
Result<std::vector<DevPoint>> computeStatistic(std::span<const double> samples, DataKind kind,
                                               double tau0, const StatOptions& options,
                                               const ProgressFn& progress = {},
                                               StatWorkspace* workspace = nullptr);

inline Result<std::vector<DevPoint>> computeStatistic(const Axis& axis, const StatOptions& options,
                                                      const ProgressFn& progress = {},
                                                      StatWorkspace* workspace = nullptr) {
  return computeStatistic(axis.data, axis.kind, axis.tau0, options, progress, workspace);
}

}  // namespace allanite

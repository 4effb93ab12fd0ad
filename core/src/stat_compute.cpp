// computeStatistic(s): phase once, numerators per m, then noise identification and CIs.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "allanite/confidence.hpp"
#include "allanite/statistics.hpp"
#include "stat_engine.hpp"

namespace allanite {
namespace {

using detail::ProgressScope;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Above this many term evaluations an all-tau OADEV goes through the FFT path.
constexpr double kFftWorkThreshold = 2.0e8;
// Relative rounding-error bound of a variance above which the FFT path recomputes it directly:
// the deviation is then within 2.5e-10 of the direct sum by the bound (observed errors are a
// further ~40x smaller than the bound).
constexpr double kFftRelTol = 5.0e-10;

std::string formatTau(double tau) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, tau, std::chars_format::general, 10);
  return std::string(buf, res.ptr);
}

}  // namespace

struct StatWorkspace::Impl {
  std::unique_ptr<detail::HugeBuffer> buffer;  // uninitialised: grown, never shrunk
  std::span<const double> phase;               // the last series' phase, inside buffer
  NoiseIdWorkspace noise;
};

StatWorkspace::StatWorkspace() : impl_(std::make_unique<Impl>()) {}
StatWorkspace::~StatWorkspace() = default;
std::span<const double> StatWorkspace::phase() const { return impl_->phase; }

namespace {

Result<std::vector<StatCurve>> computeAll(std::span<const double> samples, DataKind kind, double tau0,
                                          std::span<const Statistic> stats, const StatOptions& options,
                                          const ProgressFn& progress, StatWorkspace::Impl& work) {
  work.phase = {};
  if (!(tau0 > 0.0) || !std::isfinite(tau0))
    return Error::usage("the sample period must be positive and finite");
  if (stats.empty()) return Error::usage("no statistic requested");
  const auto n_samples = static_cast<std::int64_t>(samples.size());
  // Whole-series scans on long series split over the workers (a first index and maxima: the
  // same answer for any count).
  const int scan_workers = n_samples >= (std::int64_t{1} << 22) ? detail::workerCount(options.threads, static_cast<double>(n_samples)) : 1;
  {
    std::vector<std::int64_t> bad(static_cast<std::size_t>(scan_workers), n_samples);
    detail::forEachRange(scan_workers, n_samples, [&](int w, std::int64_t lo, std::int64_t hi) {
      for (std::int64_t i = lo; i < hi; ++i)
        if (!std::isfinite(samples[static_cast<std::size_t>(i)])) {
          bad[static_cast<std::size_t>(w)] = i;
          return;
        }
    });
    const std::int64_t first_bad = *std::min_element(bad.begin(), bad.end());
    if (first_bad < n_samples) return Error::number("sample " + std::to_string(first_bad + 1) + " is not finite");
  }
  const std::int64_t np = phasePointCount(kind, n_samples);
  ProgressScope root(progress);
  if (!root.report(0.0, true)) return Error::cancelled();

  // Factors per statistic first, so that a too-short series fails before any work.
  std::vector<TauFactors> factors;
  double total_work = 0.0;
  for (Statistic s : stats) {
    factors.push_back(tauFactors(options.grid, s, np, tau0));
    if (factors.back().m.empty()) {
      if (!factors.back().rejected_taus.empty())
        return Error::usage("no requested tau is within the range of " + std::string(statisticName(s)));
      return Error::tooShort(std::to_string(n_samples) + " samples are too few for " + std::string(statisticName(s)));
    }
    for (auto m : factors.back().m) total_work += static_cast<double>(termCount(s, np, m));
  }

  // A buffer the workspace already holds is reused: a fresh one costs a page fault per 2 MB
  // (or 4 kB) of phase, about 1 s of zeroing on a 10-hour 6-axis log.
  if (!work.buffer || work.buffer->span().size() < static_cast<std::size_t>(np)) {
    work.buffer.reset();
    work.buffer = std::make_unique<detail::HugeBuffer>(static_cast<std::size_t>(np));
    if (!work.buffer->ok()) {
      work.buffer.reset();
      return Error::computation("out of memory for the phase buffer");
    }
  }
  const std::span<double> phase = work.buffer->span().first(static_cast<std::size_t>(np));
  {
    ProgressScope phase_scope = root.sub(0.0, 0.02);
    if (!detail::buildPhaseInto(samples, kind, tau0, phase, &phase_scope, options.threads))
      return Error::cancelled();
  }
  const std::span<const double> x = phase;
  work.phase = x;

  // A constant rate (linear phase) makes every statistic zero; its second differences are
  // then pure rounding, which no estimator (and no error bound) can resolve, so say so and
  // return zeros rather than rounding noise (and rather than direct sums over every tau).
  std::vector<double> part_x(static_cast<std::size_t>(scan_workers), 0.0), part_d2(part_x);
  detail::forEachRange(scan_workers, static_cast<std::int64_t>(x.size()), [&](int w, std::int64_t lo, std::int64_t hi) {
    double mx = 0.0, md = 0.0;
    for (std::int64_t i = lo; i < hi; ++i) mx = std::max(mx, std::abs(x[static_cast<std::size_t>(i)]));
    for (std::int64_t i = lo; i < hi && i + 2 < static_cast<std::int64_t>(x.size()); ++i) {
      const auto j = static_cast<std::size_t>(i);
      md = std::max(md, std::abs(x[j + 2] - 2.0 * x[j + 1] + x[j]));
    }
    part_x[static_cast<std::size_t>(w)] = mx;
    part_d2[static_cast<std::size_t>(w)] = md;
  });
  const double max_x = *std::max_element(part_x.begin(), part_x.end());
  const double max_d2 = *std::max_element(part_d2.begin(), part_d2.end());
  if (max_d2 <= 16.0 * std::numeric_limits<double>::epsilon() * max_x) {
    std::vector<StatCurve> curves;
    for (std::size_t k = 0; k < stats.size(); ++k) {
      StatCurve curve;
      curve.stat = stats[k];
      curve.warnings.push_back("the signal is constant (linear phase) within rounding: every deviation is 0");
      for (auto m : factors[k].m) {
        DevPoint p;
        p.m = m;
        p.tau = static_cast<double>(m) * tau0;
        p.n = termCount(stats[k], np, m);
        p.dev = 0.0;
        p.dev_lo = p.dev_hi = p.alpha = p.edf = kNaN;
        curve.points.push_back(p);
      }
      curves.push_back(std::move(curve));
    }
    if (!root.report(1.0, true)) return Error::cancelled();
    return curves;
  }
  const bool want_ci = options.ci_level > 0.0 && options.ci_level < 1.0;

  // Numerators, shared between statistics with the same estimator (mdev and tdev).
  std::map<detail::SumKind, std::map<std::int64_t, long double>> sums;
  double work_done = 0.0;
  const double sum_share = want_ci ? 0.85 : 0.98;
  for (std::size_t k = 0; k < stats.size(); ++k) {
    const detail::SumKind sk = detail::sumKindOf(stats[k]);
    auto& have = sums[sk];
    std::vector<std::int64_t> todo;
    double work = 0.0;
    for (auto m : factors[k].m) {
      if (!have.count(m)) {
        todo.push_back(m);
        work += static_cast<double>(termCount(stats[k], np, m));
      }
    }
    if (todo.empty()) continue;
    ProgressScope scope = root.sub(0.02 + sum_share * work_done / total_work, sum_share * work / total_work);
    // Every m of the overlapping estimators: FFT correlations instead of O(N) sums per m
    // (ADEV and HDEV already cost O(N log N) over all m).
    const bool overlapping = sk == detail::SumKind::Oadev || sk == detail::SumKind::Mdev ||
                             sk == detail::SumKind::Ohdev || sk == detail::SumKind::Totdev;
    const bool fft = overlapping && options.grid.kind == TauGridKind::All && work > kFftWorkThreshold;
    std::vector<long double> out;
    Status st = Ok{};
    if (fft) {
      st = sk == detail::SumKind::Oadev
               ? detail::oadevAllSums(x, todo.back(), out, options.threads, kFftRelTol, scope)
               : detail::overlappingAllSums(sk, x, todo.back(), out, options.threads, kFftRelTol, scope);
      if (st.ok()) {
        for (auto m : todo) have[m] = out[static_cast<std::size_t>(m)];
      }
    } else {
      st = detail::sumsForFactors(sk, x, todo, out, options.threads, scope);
      if (st.ok()) {
        for (std::size_t i = 0; i < todo.size(); ++i) have[todo[i]] = out[i];
      }
    }
    if (!st.ok()) return st.error();
    work_done += work;
  }

  std::vector<StatCurve> curves;
  NoiseIdWorkspace& ws = work.noise;
  ws.threads = options.threads;
  // Stable32 identifies the noise of the data as given: phase input as phase, rate and
  // increment input (frequency) as frequency.
  const NoiseIdInput id_input = kind == DataKind::Phase ? NoiseIdInput::Phase : NoiseIdInput::Frequency;
  std::map<std::pair<std::int64_t, int>, std::optional<NoiseId>> ids;
  ProgressScope ci_scope = root.sub(0.02 + sum_share, 0.98 - sum_share);
  std::size_t ci_done = 0, ci_total = 0;
  for (const auto& f : factors) ci_total += f.m.size();
  for (std::size_t k = 0; k < stats.size(); ++k) {
    const Statistic s = stats[k];
    StatCurve curve;
    curve.stat = s;
    for (double t : factors[k].rejected_taus)
      curve.warnings.push_back("tau " + formatTau(t) + " s is outside the range of " + std::string(statisticName(s)) +
                               " for this series (tau0 " + formatTau(tau0) + " s, " + std::to_string(n_samples) +
                               " samples); left out");
    const auto& have = sums[detail::sumKindOf(s)];
    std::optional<int> last_alpha;  // carried to long taus the noise identification cannot resolve
    for (auto m : factors[k].m) {
      DevPoint p;
      p.m = m;
      p.tau = static_cast<double>(m) * tau0;
      p.n = termCount(s, np, m);
      const double var = detail::varianceFromSum(s, have.at(m), p.n, m, tau0);
      p.dev = std::sqrt(std::max(var, 0.0));
      p.dev_lo = p.dev_hi = p.alpha = p.edf = kNaN;
      if (want_ci) {
        const int dmax = noiseIdMaxDifferences(s);
        auto key = std::make_pair(m, dmax);
        auto it = ids.find(key);
        if (it == ids.end()) it = ids.emplace(key, identifyNoise(x, m, dmax, &ws, id_input)).first;
        std::optional<int> alpha = it->second ? std::optional<int>(it->second->alpha) : last_alpha;
        // B1 from a handful of clusters is noisy; noise gets redder with tau in sensor data, so
        // a B1 answer may not go back above the alpha of a shorter tau (a spurious "PM" at
        // the longest taus would give the EDF of nearly independent terms).
        if (it->second && it->second->by_b1 && last_alpha && *alpha > *last_alpha) alpha = last_alpha;
        if (alpha) {
          last_alpha = alpha;
          p.alpha = *alpha;
          p.edf = edfFor(s, *alpha, m, np);
          const DevInterval iv = chiSquareInterval(p.dev, p.edf, options.ci_level);
          p.dev_lo = iv.lo;
          p.dev_hi = iv.hi;
        }
      }
      curve.points.push_back(p);
      if (!ci_scope.report(static_cast<double>(++ci_done) / static_cast<double>(std::max<std::size_t>(ci_total, 1))))
        return Error::cancelled();
    }
    curves.push_back(std::move(curve));
  }
  if (!root.report(1.0, true)) return Error::cancelled();
  return curves;
}

}  // namespace

Result<std::vector<StatCurve>> computeStatistics(std::span<const double> samples, DataKind kind,
                                                 double tau0, std::span<const Statistic> stats,
                                                 const StatOptions& options, const ProgressFn& progress,
                                                 StatWorkspace* workspace) {
  StatWorkspace local;
  StatWorkspace::Impl& work = (workspace ? *workspace : local).impl();
  try {
    return computeAll(samples, kind, tau0, stats, options, progress, work);
  } catch (const std::bad_alloc&) {
    work.phase = {};
    return Error::computation("out of memory for " + std::to_string(samples.size()) + " samples");
  }
}

Result<std::vector<DevPoint>> computeStatistic(std::span<const double> samples, DataKind kind, double tau0,
                                               const StatOptions& options, const ProgressFn& progress,
                                               StatWorkspace* workspace) {
  const Statistic one[] = {options.stat};
  auto r = computeStatistics(samples, kind, tau0, one, options, progress, workspace);
  if (!r.ok()) return r.error();
  return std::move(r.value().front().points);
}

}  // namespace allanite

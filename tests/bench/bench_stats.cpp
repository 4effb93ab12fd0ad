// Benchmarks of the statistics engine; prints ratios measured in this run (not part of ctest).
//   bench_stats            all benchmarks
//   bench_stats memory     peak extra memory of the 3-axis run only (fresh process for maxrss)
// SPDX-License-Identifier: GPL-3.0-or-later
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "direct_sums.hpp"
#include "allanite/confidence.hpp"
#include "allanite/statistics.hpp"
#include "stat_engine.hpp"

using namespace allanite;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::vector<double> gaussian(std::int64_t n, std::uint64_t seed, double offset = 0.0) {
  std::vector<double> v(static_cast<std::size_t>(n));
  std::uint64_t s = seed;
  auto uni = [&s] {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  for (std::int64_t i = 0; i < n; i += 2) {
    double u, w, q;
    do {
      u = 2 * uni() - 1;
      w = 2 * uni() - 1;
      q = u * u + w * w;
    } while (q >= 1 || q == 0);
    const double f = std::sqrt(-2 * std::log(q) / q);
    v[i] = offset + u * f;
    if (i + 1 < n) v[i + 1] = offset + w * f;
  }
  return v;
}

// Process CPU time (all threads), s: steadier than wall time on a shared, loaded machine.
double cpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

long maxRssKb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

// The bandwidth bound: the same three streams x[i], x[i+m], x[i+2m] per tau, the same
// split of the term range over the same number of threads, the cheapest arithmetic.
double bandwidthBound(const std::vector<double>& x, const std::vector<std::int64_t>& ms, int threads) {
  const auto n = static_cast<std::int64_t>(x.size());
  std::vector<double> sink(static_cast<std::size_t>(threads), 0.0);
  auto work = [&](int w) {
    double acc = 0.0;
    for (auto m : ms) {
      const std::int64_t terms = n - 2 * m;
      const std::int64_t b = terms * w / threads, e = terms * (w + 1) / threads;
      const double* p = x.data();
      double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
      std::int64_t i = b;
      for (; i + 4 <= e; i += 4) {
        a0 += p[i] + p[i + m] + p[i + 2 * m];
        a1 += p[i + 1] + p[i + 1 + m] + p[i + 1 + 2 * m];
        a2 += p[i + 2] + p[i + 2 + m] + p[i + 2 + 2 * m];
        a3 += p[i + 3] + p[i + 3 + m] + p[i + 3 + 2 * m];
      }
      for (; i < e; ++i) a0 += p[i] + p[i + m] + p[i + 2 * m];
      acc += a0 + a1 + a2 + a3;
    }
    sink[static_cast<std::size_t>(w)] = acc;
  };
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  const auto t1 = Clock::now();
  if (sink[0] == 12345.678) std::printf(" ");  // keep the loop alive
  return seconds(t0, t1);
}

using allanite::test::directOadevSum;

int memoryMode() {
  const std::int64_t n = 1080000;
  std::vector<std::vector<double>> axes;
  for (int a = 0; a < 3; ++a) axes.push_back(gaussian(n, 10 + a, 9.80665));
  const long before = maxRssKb();
  StatOptions o;
  o.grid.kind = TauGridKind::Octave;
  for (auto& y : axes) {
    auto r = computeStatistics(y, DataKind::Rate, 0.01, kAllStatistics, o);
    if (!r.ok()) return 1;
  }
  const long after = maxRssKb();
  const double extra = (after - before) * 1024.0 / (8.0 * static_cast<double>(n));
  std::printf("peak extra memory, 7 stats with CIs per axis: %.2f doubles per sample (limit 2)\n", extra);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "memory") == 0) return memoryMode();
  const int threads = detail::workerCount(0, 1e9);
  std::printf("bench_stats: %d worker threads (hardware %u)\n", threads, std::thread::hardware_concurrency());

  // 1. OADEV of 1e7 samples on the `many` grid vs the bandwidth bound.
  {
    const std::int64_t n = 10000000;
    const auto y = gaussian(n, 1, 9.80665);
    StatOptions o;
    o.stat = Statistic::Oadev;
    o.grid.kind = TauGridKind::Many;
    o.ci_level = 0.0;
    double max_gap = 0.0;
    auto last = Clock::now();
    ProgressFn progress = [&](double) {
      const auto now = Clock::now();
      max_gap = std::max(max_gap, seconds(last, now));
      last = now;
      return true;
    };
    // Warm-up run (page faults of the first allocation), then the timed one.
    auto warm = computeStatistic(y, DataKind::Rate, 0.01, o);
    const auto t0 = Clock::now();
    const double c0 = cpuSeconds();
    last = t0;
    auto r = computeStatistic(y, DataKind::Rate, 0.01, o, progress);
    const auto t1 = Clock::now();
    const double ours_cpu = cpuSeconds() - c0;
    if (!r.ok() || !warm.ok()) return 1;
    std::vector<double> x;
    detail::buildPhase(y, DataKind::Rate, 0.01, x);
    std::vector<std::int64_t> ms;
    for (const auto& p : *r) ms.push_back(p.m);
    bandwidthBound(x, ms, threads);  // warm
    const double c1 = cpuSeconds();
    const double bound = bandwidthBound(x, ms, threads);
    const double bound_cpu = cpuSeconds() - c1;
    const double ours = seconds(t0, t1);
    const auto tp0 = Clock::now();
    detail::buildPhase(y, DataKind::Rate, 0.01, x);
    const double phase_s = seconds(tp0, Clock::now());
    std::printf("[1] OADEV 1e7 samples, many grid (%zu taus): %.3f s (phase build %.3f s), bandwidth bound %.3f s, "
                "ratio %.2f (target <= 2); CPU time %.3f s vs %.3f s, ratio %.2f; longest progress gap %.1f ms\n",
                ms.size(), ours, phase_s, bound, ours / bound, ours_cpu, bound_cpu, ours_cpu / bound_cpu, max_gap * 1e3);
    // With CIs (noise id + EDF on every tau) for information.
    o.ci_level = 0.683;
    const auto t2 = Clock::now();
    const double c2 = cpuSeconds();
    auto rc = computeStatistic(y, DataKind::Rate, 0.01, o);
    std::printf("    same with 68.3%% CIs: %.3f s (CPU %.3f s)\n", seconds(t2, Clock::now()), cpuSeconds() - c2);
    if (!rc.ok()) return 1;
  }

  // 2. all-tau OADEV of 1e6 samples vs direct (white and random-walk rate).
  for (int kind = 0; kind < 2; ++kind) {
    const std::int64_t n = 1000000;
    auto y = gaussian(n, 2 + kind);
    if (kind == 1) {
      long double acc = 0;
      for (auto& v : y) v = static_cast<double>(acc += v);
    }
    StatOptions o;
    o.stat = Statistic::Oadev;
    o.grid.kind = TauGridKind::All;
    o.ci_level = 0.0;
    const auto t0 = Clock::now();
    const double c0 = cpuSeconds();
    auto r = computeStatistic(y, DataKind::Rate, 1.0, o);
    const double t = seconds(t0, Clock::now());
    const double t_cpu = cpuSeconds() - c0;
    if (!r.ok()) return 1;
    std::vector<double> x;
    detail::buildPhase(y, DataKind::Rate, 1.0, x);
    std::vector<long double> sums;
    detail::ProgressScope ps;
    std::int64_t direct = 0;
    (void)detail::oadevAllSums(x, n / 2, sums, 0, 5e-10, ps, &direct);  // the tolerance computeStatistic uses
    double worst = 0.0;
    int checked = 0;
    const auto td0 = Clock::now();
    for (std::int64_t m = 1; m <= n / 2; m = m < 64 ? m + 1 : m + 997 + m / 50) {
      const auto& p = (*r)[static_cast<std::size_t>(m - 1)];
      const double ref = std::sqrt(static_cast<double>(directOadevSum(x, m) / (2.0L * p.n * m * m)));
      worst = std::max(worst, std::abs(p.dev / ref - 1.0));
      ++checked;
    }
    const double per_tau_direct = seconds(td0, Clock::now()) / checked;
    std::printf("[2] all-tau OADEV 1e6 %s: %zu taus in %.2f s (CPU %.2f s; target < 10 s), %lld by direct fall-back; "
                "worst rel. diff vs direct over %d taus %.2e (target 1e-9); a direct loop over all taus would take ~%.0f s\n",
                kind == 0 ? "white FM" : "random-walk FM", r->size(), t, t_cpu, static_cast<long long>(direct), checked, worst,
                per_tau_direct * static_cast<double>(r->size()) / 2.0);
  }

  // 3. All seven statistics with CIs, 3 axes x 1.08 M samples, octave taus.
  {
    const std::int64_t n = 1080000;
    std::vector<std::vector<double>> axes;
    for (int a = 0; a < 3; ++a) axes.push_back(gaussian(n, 10 + a, 9.80665));
    StatOptions o;
    o.grid.kind = TauGridKind::Octave;
    const auto t0 = Clock::now();
    const double c0 = cpuSeconds();
    std::size_t points = 0;
    for (auto& y : axes) {
      auto r = computeStatistics(y, DataKind::Rate, 0.01, kAllStatistics, o);
      if (!r.ok()) return 1;
      for (auto& c : *r) points += c.points.size();
    }
    std::printf("[3] 7 statistics with CIs, 3 axes x 1.08 M samples, octave: %.3f s, CPU %.3f s (%zu points; target well under 1 s)\n",
                seconds(t0, Clock::now()), cpuSeconds() - c0, points);
  }
  return 0;
}

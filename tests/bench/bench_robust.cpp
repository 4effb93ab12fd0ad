// Costs of issue 15's additions: the spike / kurtosis QA as a share of the import of a 3-axis
// 100 Hz CSV (default 3.6 M rows with a time column), and the robust Allan deviation of 10^6
// samples at octave tau against the classic one. Best of 3 wall-clock runs each.
// usage: bench_robust [ROWS] (default 3600000); the CSV is kept in /tmp between runs.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "allanite/import.hpp"
#include "allanite/robust_allan.hpp"
#include "allanite/simulate.hpp"
#include "allanite/spikes.hpp"
#include "allanite/statistics.hpp"
#include "bench/bench_timing.hpp"

namespace {

using allanite::bench::best;
using allanite::bench::now;

// Same shape as bench_import's log (time + 3 axes at 100 Hz), with a spike every 100003 rows.
std::string makeLog(long long rows) {
  const std::string path = "/tmp/allanite-bench-robust-" + std::to_string(rows) + ".csv";
  if (std::filesystem::exists(path)) return path;
  std::ofstream f(path, std::ios::binary);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  f << "time,ax,ay,az\n";
  char tmp[64];
  for (long long i = 0; i < rows && f; ++i) {
    auto r = std::to_chars(tmp, tmp + sizeof tmp, static_cast<double>(i) * 0.01, std::chars_format::fixed, 2);
    f.write(tmp, r.ptr - tmp);
    for (int a = 0; a < 3; ++a) {
      const double v = (a == 2 ? 9.81 : 0.0) + 0.002 * n(rng) + (i % 100003 == 17 ? 0.05 : 0.0);
      r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::fixed, 6);
      f << ',';
      f.write(tmp, r.ptr - tmp);
    }
    f << '\n';
  }
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::exit(1);
  }
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace allanite;
  const long long rows = argc > 1 ? std::atoll(argv[1]) : 3600000;
  const std::string path = makeLog(rows);

  // 1. Spike QA against the whole import (which includes it).
  ImportResult imported;
  const double t_import = best(3, [&] {
    auto r = importFile(path, {});
    if (!r) {
      std::fprintf(stderr, "%s\n", r.error().toString().c_str());
      std::exit(1);
    }
    imported = std::move(r.value());
  });
  std::int64_t spikes = 0;
  const double t_scan = best(3, [&] {
    spikes = 0;
    for (const Axis& a : imported.runs[0].axes) spikes += static_cast<std::int64_t>(scanSignal(a.data, {}).spikes.size());
  });
  std::printf("import %lld rows x 3 axes: %.3f s; spike/kurtosis QA %.3f s (%lld spikes) = %.1f %% of the import "
              "without it\n",
              rows, t_import, t_scan, static_cast<long long>(spikes), 100.0 * t_scan / (t_import - t_scan));

  // 2. Robust vs classic OADEV of 10^6 samples, octave tau.
  SimulationSpec spec;
  spec.rate_hz = 100.0;
  spec.duration_s = 1e4;
  AxisNoise noise;
  noise.N = 0.1;
  noise.B = 0.05;
  noise.K = 0.02;
  spec.noise = {noise};
  auto run = simulateRun(spec);
  if (!run) return 1;
  const Axis& axis = run->axes[0];
  StatOptions o;
  o.stat = Statistic::Oadev;
  o.grid.kind = TauGridKind::Octave;
  const double t_classic = best(3, [&] { (void)computeStatistic(axis, o); });
  std::size_t points = 0;
  const double t_robust = best(3, [&] {
    auto r = computeRobustAllan(axis.data, axis.kind, axis.tau0, o);
    points = r ? r->points.size() : 0;
  });
  const double t_flag = best(3, [&] {
    auto c = computeStatistic(axis, o);
    if (c) (void)flagNonGaussianPoints(axis.data, axis.kind, axis.tau0, o.stat, *c);
  });
  std::printf("OADEV of %lld samples, octave (%zu points): classic %.3f s, robust %.3f s, classic + Gaussianity "
              "flags %.3f s\n",
              static_cast<long long>(axis.size()), points, t_classic, t_robust, t_flag);
  return 0;
}

// Shared helpers of the simulator tests (test_simulate, test_simulate_sensor): a plain
// non-overlapping Allan variance written here, independent of the statistics engine, and one
// simulated axis.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "allanite/simulate.hpp"

namespace allanite::test {

// Non-overlapping Allan variance (Rudyk eq. 4) of rate samples at cluster size m.
inline double plainAvar(const std::vector<double>& y, std::size_t m) {
  const std::size_t k = y.size() / m;
  std::vector<double> means(k, 0.0);
  for (std::size_t c = 0; c < k; ++c) {
    for (std::size_t i = 0; i < m; ++i) means[c] += y[c * m + i];
    means[c] /= static_cast<double>(m);
  }
  double s = 0.0;
  for (std::size_t c = 0; c + 1 < k; ++c) s += (means[c + 1] - means[c]) * (means[c + 1] - means[c]);
  return s / (2.0 * static_cast<double>(k - 1));
}

// The samples of one axis with noise n (a failed simulation is a test failure: empty).
inline std::vector<double> simulate(const AxisNoise& n, double rate, double duration, std::uint64_t seed) {
  SimulationSpec s;
  s.rate_hz = rate;
  s.duration_s = duration;
  s.noise = {n};
  s.seed = seed;
  auto r = simulateRun(s);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? r->axes.front().data : std::vector<double>{};
}

}  // namespace allanite::test

// SPDX-License-Identifier: GPL-3.0-or-later
// The simulator against the Allan variance each term must produce (checked with the plain
// non-overlapping AVAR of simulate_fixtures.hpp, independent of the statistics engine).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "axis_noise.hpp"
#include "allanite/simulate.hpp"
#include "core/simulate_fixtures.hpp"

using namespace allanite;

using test::plainAvar;
using test::simulate;

TEST(Simulate, WhiteNoiseGivesNSquaredOverTau) {
  AxisNoise n;
  n.N = 2e-3;
  n.offset = 9.80665;
  const auto y = simulate(n, 100.0, 2000.0, 7);
  ASSERT_EQ(y.size(), 200000u);
  for (std::size_t m : {1u, 10u, 100u}) {
    const double tau = m * 0.01;
    const double k = 200000.0 / m;
    EXPECT_NEAR(plainAvar(y, m) / (n.N * n.N / tau), 1.0, 4.0 * std::sqrt(2.0 / k)) << m;
  }
}

TEST(Simulate, RandomWalkGivesKSquaredTauOverThree) {
  AxisNoise n;
  n.K = 1e-4;
  // Average over seeds: the AVAR of one walk at long tau has few degrees of freedom.
  for (std::size_t m : {100u, 1000u}) {
    double sum = 0.0;
    const int seeds = 30;
    for (int s = 0; s < seeds; ++s) sum += plainAvar(simulate(n, 10.0, 20000.0, 100 + s), m);
    const double tau = m * 0.1;
    const double k = 200000.0 / m;
    EXPECT_NEAR(sum / seeds / (n.K * n.K * tau / 3.0), 1.0, 4.0 * std::sqrt(1.0 / (k * seeds)) + 0.02) << m;
  }
}

TEST(Simulate, FlickerGivesTheFloor) {
  AxisNoise n;
  n.B = 5e-4;
  const double floor = 2.0 * std::numbers::ln2 / std::numbers::pi * n.B * n.B;
  for (std::size_t m : {16u, 256u}) {
    double sum = 0.0;
    const int seeds = 20;
    for (int s = 0; s < seeds; ++s) sum += plainAvar(simulate(n, 1.0, 65536.0, 300 + s), m);
    EXPECT_NEAR(sum / seeds / floor, 1.0, 0.08) << m;
  }
}

TEST(Simulate, QuantisationAndRamp) {
  AxisNoise q;
  q.Q = 1e-3;
  const auto y = simulate(q, 100.0, 1000.0, 3);
  for (std::size_t m : {4u, 64u}) {
    const double tau = m * 0.01;
    EXPECT_NEAR(plainAvar(y, m) / (3.0 * q.Q * q.Q / (tau * tau)), 1.0, 0.05) << m;
  }
  AxisNoise r;
  r.R = 2e-5;
  const auto z = simulate(r, 10.0, 1000.0, 3);  // deterministic: AVAR R^2 tau^2 / 2 exactly
  EXPECT_NEAR(plainAvar(z, 100) / (r.R * r.R * 100.0 / 2.0), 1.0, 1e-6);
}

TEST(Simulate, GaussMarkovHasItsVarianceAndCorrelation) {
  AxisNoise n;
  n.gauss_markov = GaussMarkov{0.2, 5.0};
  const auto y = simulate(n, 10.0, 20000.0, 11);
  double s2 = 0.0, c = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) s2 += y[i] * y[i];
  for (std::size_t i = 50; i < y.size(); ++i) c += y[i] * y[i - 50];  // lag 5 s = T
  s2 /= static_cast<double>(y.size());
  c /= static_cast<double>(y.size() - 50);
  EXPECT_NEAR(std::sqrt(s2), 0.2, 0.01);
  EXPECT_NEAR(c / s2, std::exp(-1.0), 0.05);
}

TEST(Simulate, DeterministicPerSeedAndIndependentStreams) {
  SimulationSpec s;
  s.rate_hz = 50.0;
  s.duration_s = 10.0;
  s.axes = {"x", "y"};
  s.noise = {allanite::test::axisNoise(0, 1e-3, 1e-4, 1e-5, 0, 1.0)};
  s.seed = 42;
  auto a = simulateRun(s), b = simulateRun(s);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->axes[0].data, b->axes[0].data);
  EXPECT_NE(a->axes[0].data, a->axes[1].data);
  EXPECT_EQ(a->axes[1].name, "y");
  EXPECT_DOUBLE_EQ(a->axes[0].tau0, 0.02);
  s.seed = 43;
  auto c = simulateRun(s);
  EXPECT_NE(a->axes[0].data, c->axes[0].data);
}

TEST(Simulate, KasdinFilterIsTheFractionalIntegral) {
  // alpha = 2 is plain integration: h_k = 1 for every k.
  std::vector<double> x{1.0, 2.0, -1.0, 0.5, 3.0};
  kasdinFilter(2.0, x);
  const double expect[] = {1.0, 3.0, 2.0, 2.5, 5.5};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(x[i], expect[i], 1e-12);
  // alpha = 1: h = 1, 1/2, 3/8, 5/16 applied to a unit impulse.
  std::vector<double> d{1.0, 0.0, 0.0, 0.0};
  kasdinFilter(1.0, d);
  EXPECT_NEAR(d[1], 0.5, 1e-12);
  EXPECT_NEAR(d[2], 0.375, 1e-12);
  EXPECT_NEAR(d[3], 0.3125, 1e-12);
}

TEST(Simulate, BadSpecsAreRefusedAndCancelWorks) {
  SimulationSpec s;
  s.rate_hz = 0.0;
  EXPECT_EQ(simulateRun(s).error().code, ErrorCode::Usage);
  s.rate_hz = 10.0;
  s.noise = {allanite::test::axisNoise(0, -1.0, 0, 0)};
  EXPECT_FALSE(simulateRun(s).ok());
  s.noise = {allanite::test::axisNoise(0, NAN, 0, 0)};
  EXPECT_FALSE(simulateRun(s).ok());
  s.noise = {AxisNoise{}, AxisNoise{}};  // two noises for one axis
  EXPECT_FALSE(simulateRun(s).ok());
  s.noise = {AxisNoise{}};
  s.duration_s = 0.1;  // one sample
  EXPECT_FALSE(simulateRun(s).ok());
  s.duration_s = 1e12;
  EXPECT_FALSE(simulateRun(s).ok());
  s.duration_s = 10.0;
  auto r = simulateRun(s, [](double) { return false; });
  EXPECT_EQ(r.error().code, ErrorCode::Cancelled);
}

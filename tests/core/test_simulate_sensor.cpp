// SPDX-License-Identifier: GPL-3.0-or-later
// The realistic simulator (sensor filter, LSB quantisation, several Gauss-Markov processes, a
// sinusoid, flicker from a sum of GM processes) against the Allan variance each effect must give,
// measured with the plain non-overlapping AVAR of simulate_fixtures.hpp (independent of the
// statistics engine).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "allanite/fit_range.hpp"
#include "allanite/simulate.hpp"
#include "core/simulate_fixtures.hpp"

using namespace allanite;

namespace {

using test::plainAvar;
using test::simulate;

// Tolerance of a non-overlapping AVAR with k clusters: 4 sigma of its chi-square(k-1) spread.
double tol(std::size_t samples, std::size_t m) { return 4.0 * std::sqrt(2.0 / (static_cast<double>(samples / m) - 1.0)); }

}  // namespace

TEST(SimulateSensor, SinusoidMatchesIeee952Avar) {
  AxisNoise n;
  n.N = 1e-5;  // a trace of white noise, far below the sinusoid
  n.sinusoid = Sinusoid{2e-3, 1.3};
  const auto y = simulate(n, 100.0, 2000.0, 3);
  for (std::size_t m : {10u, 28u, 50u, 120u}) {
    const double tau = m * 0.01;
    const double want = sinusoidAvar(2e-3, 1.3, tau) + n.N * n.N / tau;
    // A deterministic sine: the spread of its AVAR is far below the chi-square one; 3 % covers the
    // discrete cluster means (sin(pi f m tau0) / (m sin(pi f tau0)) against the continuous form).
    EXPECT_NEAR(plainAvar(y, m) / want, 1.0, 0.03) << tau;
  }
  // The peak lies near tau = 0.371 / f.
  EXPECT_GT(sinusoidAvar(1.0, 1.3, 0.371 / 1.3), sinusoidAvar(1.0, 1.3, 0.2 / 1.3));
  EXPECT_GT(sinusoidAvar(1.0, 1.3, 0.371 / 1.3), sinusoidAvar(1.0, 1.3, 0.6 / 1.3));
  EXPECT_NEAR(sinusoidAvar(1.0, 1.3, 0.371 / 1.3), 0.5249, 1e-3);
}

TEST(SimulateSensor, SeveralGaussMarkovProcessesAddUp) {
  AxisNoise n;
  n.N = 1e-4;
  n.gauss_markov = GaussMarkov{2e-4, 0.5};
  n.more_markov = {GaussMarkov{1e-4, 20.0}};
  const auto y = simulate(n, 100.0, 20000.0, 5);
  const NoiseModel model = n.model();
  ASSERT_TRUE(model.gauss_markov.has_value());
  ASSERT_EQ(model.more_markov.size(), 1u);
  for (std::size_t m : {10u, 50u, 100u, 1000u, 3000u}) {
    const double tau = m * 0.01;
    EXPECT_NEAR(plainAvar(y, m) / model.avar(tau), 1.0, tol(y.size(), m)) << tau;
  }
  // Only GM2 and no GM1: model() still lists it as the first GM.
  AxisNoise only;
  only.more_markov = {GaussMarkov{1e-4, 3.0}};
  EXPECT_TRUE(only.model().gauss_markov.has_value());
  EXPECT_TRUE(only.model().more_markov.empty());
}

TEST(SimulateSensor, LowPassBendsOnlyTheShortEnd) {
  AxisNoise n;
  n.N = 1e-3;
  n.sensor.lowpass_hz = 5.0;  // time constant 32 ms, ~3 tau0 at 100 Hz
  const auto y = simulate(n, 100.0, 4000.0, 11);
  const double white0 = n.N * n.N / 0.01;
  EXPECT_LT(plainAvar(y, 1), 0.5 * white0);  // strongly reduced at tau0
  for (std::size_t m : {100u, 400u}) {      // unchanged well above the filter time
    const double tau = m * 0.01;
    EXPECT_NEAR(plainAvar(y, m) / (n.N * n.N / tau), 1.0, tol(y.size(), m) + 0.01) << tau;
  }
}

TEST(SimulateSensor, QuantisationRoundsToTheLsbAndAddsItsWhiteNoise) {
  AxisNoise n;
  n.N = 3e-3;  // 3e-2 per sample at 100 Hz: 3 LSB
  n.offset = 0.123456;
  n.sensor.lsb = 1e-2;
  const auto y = simulate(n, 100.0, 2000.0, 13);
  std::set<long long> levels;
  for (double v : y) {
    const double k = v / n.sensor.lsb;
    ASSERT_NEAR(k, std::nearbyint(k), 1e-6);
    levels.insert(std::llround(k));
  }
  EXPECT_GT(levels.size(), 8u);
  const auto lsb = estimateLsb(y);
  ASSERT_TRUE(lsb.has_value());
  EXPECT_NEAR(*lsb / n.sensor.lsb, 1.0, 1e-9);
  const double nq = quantisationWhite(n.sensor.lsb, 0.01);
  EXPECT_NEAR(nq, 1e-2 * std::sqrt(0.01 / 12.0), 1e-15);
  for (std::size_t m : {1u, 10u, 100u}) {
    const double tau = m * 0.01;
    EXPECT_NEAR(plainAvar(y, m) / ((n.N * n.N + nq * nq) / tau), 1.0, tol(y.size(), m)) << tau;
  }
  // Continuous values are not on a grid.
  AxisNoise c;
  c.N = 1e-3;
  EXPECT_FALSE(estimateLsb(simulate(c, 100.0, 100.0, 1)).has_value());
}

TEST(SimulateSensor, FlickerFromGaussMarkovSumHasTheFlickerFloor) {
  AxisNoise n;
  n.B = 1e-4;
  n.flicker = FlickerGenerator::MarkovSum;
  // The floor sqrt(2 ln2 / pi) B = 0.664 B; the AVAR of flicker has few degrees of freedom, so
  // average a few seeds at moderate tau.
  const double floor = 2.0 * std::numbers::ln2 / std::numbers::pi * n.B * n.B;
  const int seeds = 4;
  std::vector<std::vector<double>> logs;
  for (int s = 0; s < seeds; ++s) logs.push_back(simulate(n, 100.0, 4000.0, 100 + s));
  for (std::size_t m : {10u, 100u, 1000u}) {
    double sum = 0.0;
    for (const auto& y : logs) sum += plainAvar(y, m);
    EXPECT_NEAR(sum / seeds / floor, 1.0, m < 1000 ? 0.1 : 0.2) << m;
  }
}

TEST(SimulateSensor, RejectsBadSensorSettings) {
  SimulationSpec s;
  s.noise = {AxisNoise{}};
  s.noise[0].sensor.lsb = -1.0;
  EXPECT_FALSE(simulateRun(s).ok());
  s.noise[0].sensor.lsb = 0.0;
  s.noise[0].sinusoid = Sinusoid{1.0, std::nan("")};
  EXPECT_FALSE(simulateRun(s).ok());
  s.noise[0].sinusoid.reset();
  s.noise[0].more_markov = {GaussMarkov{1.0, 0.0}};
  EXPECT_FALSE(simulateRun(s).ok());
}

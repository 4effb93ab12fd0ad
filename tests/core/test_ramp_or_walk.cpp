// A rate random walk or a ramp (issue 10): the block means of the record tell the two apart where
// the Allan curve cannot. The structure functions against the IEEE 952 Allan variances, the block
// means against the samples, and the verdict on simulated ramps and walks of the same Allan rise.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "allanite/ramp_or_walk.hpp"
#include "allanite/simulate.hpp"
#include "stat_engine.hpp"

using namespace allanite;

namespace {

// AVAR from a structure function: (4 D(tau) - D(2 tau)) / (2 tau^2).
double avarOf(const NoiseModel& m, double tau) {
  return (4.0 * stationaryPhaseStructure(m, tau) - stationaryPhaseStructure(m, 2.0 * tau)) / (2.0 * tau * tau);
}

std::vector<double> simulatedRate(const AxisNoise& n, std::uint64_t seed, double duration_s, double rate_hz = 100.0) {
  SimulationSpec spec;
  spec.rate_hz = rate_hz;
  spec.duration_s = duration_s;
  spec.seed = seed;
  spec.noise = {n};
  auto run = simulateRun(spec);
  EXPECT_TRUE(run.ok());
  return run.ok() ? run->axes.front().data : std::vector<double>{};
}

BlockMeans blocksOf(const std::vector<double>& y, double tau0) {
  std::vector<double> x;
  detail::buildPhase(y, DataKind::Rate, tau0, x);
  return blockMeans(x, tau0);
}

}  // namespace

// Every stationary term's structure function gives back its Allan variance (IEEE 952 annex C for
// Gauss-Markov and the sinusoid, eq. 7 for Q, N, B): the variogram the test builds on is the
// model the Allan fit has.
TEST(RampOrWalk, TheStructureFunctionsGiveTheAllanVariances) {
  NoiseModel m;
  m.enabled = {false, false, false, false, false};
  const auto check = [&](const char* what) {
    // Relative 1e-7 (the difference of two structure functions cancels ~(T/tau)^2 of a
    // Gauss-Markov term's at tau << T), and 1e-15 of the largest value at a sinusoid's nulls.
    double peak = 0.0;
    for (double tau : {0.05, 0.7, 3.0, 40.0, 900.0}) peak = std::max(peak, m.avar(tau));
    for (double tau : {0.05, 0.7, 3.0, 40.0, 900.0}) {
      const double want = m.avar(tau);
      EXPECT_NEAR(avarOf(m, tau), want, 1e-7 * want + 1e-15 * peak) << what << " tau " << tau;
    }
  };
  m.set(Term::Q, 2e-4);
  check("Q");
  m = NoiseModel{};
  m.enabled = {false, false, false, false, false};
  m.set(Term::N, 1e-3);
  check("N");
  m.enabled[termIndex(Term::N)] = false;
  m.set(Term::B, 3e-4);
  check("B");
  m.enabled[termIndex(Term::B)] = false;
  m.gauss_markov = GaussMarkov{4e-4, 20.0};
  m.more_markov = {GaussMarkov{1e-4, 0.3}};
  check("GM");
  m.gauss_markov.reset();
  m.more_markov.clear();
  m.sinusoid = Sinusoid{3e-3, 0.5};
  check("SIN");
  // K and R are not stationary: the structure function leaves them out.
  m = makeNoiseModel(0.0, 0.0, 0.0, 5e-6, 4e-8);
  EXPECT_EQ(stationaryPhaseStructure(m, 100.0), 0.0);
}

// The block means are the rate's means over consecutive blocks, less the record's mean (the
// phase removes its mean increment), the tail past the last whole block unused.
TEST(RampOrWalk, BlockMeansAreTheSamplesMeans) {
  AxisNoise n;
  n.N = 1e-3;
  n.offset = 9.8;
  const std::vector<double> y = simulatedRate(n, 3, 100.37);  // 10037 samples: 156 per block, 53 left
  const BlockMeans b = blocksOf(y, 0.01);
  ASSERT_EQ(b.means.size(), static_cast<std::size_t>(kRampOrWalkBlocks));
  ASSERT_EQ(b.length, 10037 / kRampOrWalkBlocks);
  const double mean = std::accumulate(y.begin(), y.end(), 0.0L) / static_cast<long double>(y.size());
  for (int i = 0; i < kRampOrWalkBlocks; ++i) {
    long double s = 0.0L;
    for (std::int64_t k = 0; k < b.length; ++k) s += y[static_cast<std::size_t>(i * b.length + k)];
    const double direct = static_cast<double>(s / b.length) - mean;
    EXPECT_NEAR(b.means[static_cast<std::size_t>(i)], direct, 1e-12) << i;
  }
  EXPECT_TRUE(blockMeans(std::vector<double>(10, 0.0), 0.01).means.empty());  // fewer samples than blocks
}

// A ramp and a random walk with the same Allan rise over the last decade of a 3 h record (K
// matched to R at tau ~ T/5): the block means read each for what it is, and the coefficient at
// the winning hypothesis' maximum is near the truth.
TEST(RampOrWalk, TheBlockMeansTellARampFromARandomWalk) {
  const double N = 1e-3, R = 4.5e-8, K = 2.5e-6;
  NoiseModel walk = makeNoiseModel(0.0, N, 0.0, K, 0.0);
  walk.enabled = {false, true, false, true, false};
  NoiseModel ramp = makeNoiseModel(0.0, N, 0.0, 0.0, R);
  ramp.enabled = {false, true, false, false, true};
  int ramp_right = 0, walk_right = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    AxisNoise r;
    r.N = N;
    r.R = R;
    const auto a = rampOrWalk(blocksOf(simulatedRate(r, seed, 3 * 3600.0, 10.0), 0.1), walk, ramp);
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->blocks, kRampOrWalkBlocks);
    EXPECT_NEAR(a->ramp_r / R, 1.0, 0.3) << seed;
    ramp_right += a->deviance_difference > 6.0 ? 1 : 0;
    AxisNoise w;
    w.N = N;
    w.K = K;
    const auto b = rampOrWalk(blocksOf(simulatedRate(w, 100 + seed, 3 * 3600.0, 10.0), 0.1), walk, ramp);
    ASSERT_TRUE(b.has_value());
    walk_right += b->deviance_difference < 0.0 ? 1 : 0;
    EXPECT_LT(b->deviance_difference, 6.0) << seed;  // never reads the walk as a ramp here
    if (b->deviance_difference < -6.0) {
      EXPECT_NEAR(std::log(b->walk_k / K), 0.0, std::log(3.0)) << seed;
    }
  }
  EXPECT_GE(ramp_right, 5);
  EXPECT_GE(walk_right, 4);
  // Models without a stationary term: the walk alone still has a maximum; a ramp alone has no
  // covariance for its residuals (no verdict, no failure).
  {
    AxisNoise w;
    w.N = N;
    w.K = K;
    const BlockMeans b = blocksOf(simulatedRate(w, 200, 3 * 3600.0, 10.0), 0.1);
    NoiseModel only_k = makeNoiseModel(0.0, 0.0, 0.0, K, 0.0);
    only_k.enabled = {false, false, false, true, false};
    NoiseModel only_r = makeNoiseModel(0.0, 0.0, 0.0, 0.0, R);
    only_r.enabled = {false, false, false, false, true};
    EXPECT_FALSE(rampOrWalk(b, only_k, only_r).has_value());
    const auto v = rampOrWalk(b, only_k, ramp);
    ASSERT_TRUE(v.has_value());
    EXPECT_TRUE(std::isfinite(v->deviance_difference));
    EXPECT_GT(v->walk_k, 0.0);
  }
  // Too few blocks: no verdict.
  BlockMeans few;
  few.length = 10;
  few.tau0 = 0.1;
  few.means.assign(5, 0.0);
  EXPECT_FALSE(rampOrWalk(few, walk, ramp).has_value());
}

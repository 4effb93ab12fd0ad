// SPDX-License-Identifier: GPL-3.0-or-later
// Rudyk's Table 2: per-run values -> mean and run-to-run SD; tau_opt from the means (eq. 11).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "allanite/bias.hpp"
#include "allanite/demo.hpp"
#include "allanite/multirun.hpp"

using namespace allanite;

namespace {
// [axis][quantity K, B, N][run], units as printed (1e-6, 1e-4, 1e-4).
constexpr double kRuns[3][3][3] = {
    {{6.1142, 6.9514, 6.5474}, {4.3377, 4.8673, 4.2198}, {10.7204, 9.8734, 11.0257}},
    {{7.9181, 8.6153, 7.7456}, {4.5401, 4.3827, 4.8908}, {10.5583, 10.3597, 11.2375}},
    {{8.1712, 7.4924, 8.8347}, {4.2586, 5.0473, 4.7804}, {18.3385, 15.8756, 17.9375}},
};
constexpr double kMean[3][3] = {{6.5381, 4.4749, 10.5398}, {8.0931, 4.6045, 10.7185}, {8.1661, 4.6954, 17.3839}};
constexpr double kSd[3][3] = {{0.4204, 0.3463, 0.5994}, {0.4624, 0.2612, 0.4622}, {0.6739, 0.4028, 1.3269}};
}  // namespace

TEST(MultiRun, Table2MeansAndStandardDeviations) {
  for (int a = 0; a < 3; ++a)
    for (int q = 0; q < 3; ++q) {
      auto s = runStatistics(kRuns[a][q]);
      ASSERT_TRUE(s.ok());
      // The printed means follow from the printed runs to ~1e-5, except X K (6.5381 printed,
      // 6.53767 from the runs: 6.6e-5 relative); 1e-4 relative covers the paper's rounding.
      EXPECT_NEAR(s->mean / kMean[a][q], 1.0, 1e-4) << "axis " << a << " quantity " << q;
      EXPECT_NEAR(s->sd / kSd[a][q], 1.0, 0.01) << "axis " << a << " quantity " << q;
      EXPECT_EQ(s->n, 3);
    }
}

TEST(MultiRun, StudentTIntervalWithTwoDegreesOfFreedom) {
  const double v[] = {1.0, 2.0, 6.0};
  auto s = runStatistics(v, 0.05);
  ASSERT_TRUE(s.ok());
  // t_{0.975, 2} = 4.302652729911275 (tables).
  const double half = 4.302652729911275 * s->sd / std::sqrt(3.0);
  EXPECT_NEAR(s->ci_low, 3.0 - half, 1e-9);
  EXPECT_NEAR(s->ci_high, 3.0 + half, 1e-9);
  auto s10 = runStatistics(v, 0.10);  // t_{0.95, 2} = 2.919985580355516
  EXPECT_NEAR(s10->ci_high - 3.0, 2.919985580355516 * s->sd / std::sqrt(3.0), 1e-9);
}

TEST(MultiRun, MissingRunsAndBadInput) {
  const std::optional<double> v[] = {1.0, std::nullopt, 3.0};
  auto s = runStatistics(std::span<const std::optional<double>>(v));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->n, 2);
  EXPECT_EQ(s->runs_total, 3);
  EXPECT_DOUBLE_EQ(s->mean, 2.0);
  const double one[] = {5.0};
  auto s1 = runStatistics(one);
  ASSERT_TRUE(s1.ok());
  EXPECT_FALSE(s1->has_interval);
  EXPECT_EQ(s1->sd, 0.0);
  EXPECT_FALSE(runStatistics(std::span<const double>{}).ok());
  const double bad[] = {1.0, NAN};
  EXPECT_FALSE(runStatistics(bad).ok());
  EXPECT_FALSE(runStatistics(one, 0.0).ok());
  EXPECT_FALSE(runStatistics(one, 1.0).ok());
}

TEST(MultiRun, TauOptFromTable2MeansIsInsideTheFloor) {
  constexpr double kPaperTauOpt[3] = {279.0, 229.0, 369.0};
  for (int a = 0; a < 3; ++a) {
    NoiseModel m;
    m.set(Term::K, kMean[a][0] * 1e-6);
    m.set(Term::B, kMean[a][1] * 1e-4);
    m.set(Term::N, kMean[a][2] * 1e-4);
    auto acc = biasAccuracy(m);
    ASSERT_TRUE(acc.ok());
    EXPECT_TRUE(acc->closed_form);
    EXPECT_NEAR(acc->tau_opt, kPaperTauOpt[a], 1.0) << "axis " << a;
    EXPECT_GT(acc->tau_opt, 40.0);
    EXPECT_LT(acc->tau_opt, 400.0);
  }
}

TEST(MultiRun, DemoCoefficientsAreThePapersPerRunValues) {
  for (int r = 0; r < 3; ++r)
    for (int a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(demoNoise()[r][a].K, kRuns[a][0][r] * 1e-6);
      EXPECT_DOUBLE_EQ(demoNoise()[r][a].B, kRuns[a][1][r] * 1e-4);
      EXPECT_DOUBLE_EQ(demoNoise()[r][a].N, kRuns[a][2][r] * 1e-4);
    }
}

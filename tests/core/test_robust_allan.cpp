// Robust Allan variance (robust_allan.hpp): Gaussian efficiency, agreement on clean data,
// recovery under the contamination model, interval coverage (short; 200 seeds in the soak test),
// and the per-tau Gaussianity flag.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "allanite/spikes.hpp"
#include "allanite/statistics.hpp"
#include "robust_fixtures.hpp"

using namespace allanite;
using namespace robust_fixtures;

namespace {

StatOptions octave(double ci = 0.683) {
  StatOptions o;
  o.stat = Statistic::Oadev;
  o.grid.kind = TauGridKind::Octave;
  o.ci_level = ci;
  o.threads = 1;
  return o;
}


}  // namespace

TEST(RobustAllan, GaussianEfficiencyOfTheHuberClip) {
  // Independent check of the closed form: numerical integration of the Gaussian moments.
  const double c = 2.5;
  double beta = 0, m2 = 0, dz = 0;
  const int steps = 200000;
  const double lim = 12.0, h = 2 * lim / steps;
  for (int i = 0; i <= steps; ++i) {
    const double z = -lim + i * h, w = (i == 0 || i == steps ? 0.5 : 1.0) * h * std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
    const double chi = std::min(z * z, c * c);
    beta += w * chi;
    m2 += w * chi * chi;
    dz += std::abs(z) < c ? w * 2 * z * z : 0.0;
  }
  EXPECT_NEAR(huberGaussianEfficiency(c), dz * dz / (2 * (m2 - beta * beta)), 1e-4);  // the kink at c limits the rule
  EXPECT_NEAR(huberGaussianEfficiency(c), 0.963, 0.001);
}

// Efficient on Gaussian data: over 300 series the robust AVAR varies at most 10 % more than the
// classic one, and has the same mean.
TEST(RobustAllan, WithinTenPercentOfTheClassicVarianceOnGaussianData) {
  const std::vector<double> taus{1, 2, 4, 8, 16};
  StatOptions o = octave(0.0);
  o.grid.kind = TauGridKind::Explicit;
  o.grid.taus = taus;
  std::vector<double> sc(taus.size()), sc2(taus.size()), sr(taus.size()), sr2(taus.size());
  const int seeds = 300;
  std::int64_t rejected = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto x = whiteNoise(4096, static_cast<std::uint64_t>(seed));
    auto c = computeStatistic(x, DataKind::Rate, 1.0, o);
    auto r = computeRobustAllan(x, DataKind::Rate, 1.0, o);
    ASSERT_TRUE(c.ok() && r.ok());
    ASSERT_EQ(r->points.size(), taus.size());
    rejected += r->rejected_samples;
    for (std::size_t i = 0; i < taus.size(); ++i) {
      const double ac = (*c)[i].dev * (*c)[i].dev, ar = r->points[i].dev * r->points[i].dev;
      sc[i] += ac;
      sc2[i] += ac * ac;
      sr[i] += ar;
      sr2[i] += ar * ar;
    }
  }
  // Beyond 5 robust SD of the running median (about 4.6 SD): 4e-6 of the samples.
  EXPECT_LT(rejected, 20);
  for (std::size_t i = 0; i < taus.size(); ++i) {
    const double mc = sc[i] / seeds, mr = sr[i] / seeds;
    const double vc = sc2[i] / seeds - mc * mc, vr = sr2[i] / seeds - mr * mr;
    EXPECT_LT(vr / vc, 1.10) << "tau " << taus[i];
    EXPECT_GT(vr / vc, 0.95) << "tau " << taus[i];  // not better than the optimal estimator
    EXPECT_NEAR(mr / mc, 1.0, 0.01) << "tau " << taus[i];
  }
}

// On clean white + flicker + random walk the classic value lies inside the robust interval.
TEST(RobustAllan, AgreesWithClassicOnCleanColouredNoise) {
  const auto x = colouredNoise(2000.0, 3);
  auto c = computeStatistic(x, DataKind::Rate, 0.01, octave());
  auto r = computeRobustAllan(x, DataKind::Rate, 0.01, octave());
  ASSERT_TRUE(c.ok() && r.ok());
  ASSERT_EQ(c->size(), r->points.size());
  for (std::size_t i = 0; i < c->size(); ++i) {
    const auto& p = r->points[i];
    EXPECT_EQ(p.m, (*c)[i].m);
    EXPECT_GE((*c)[i].dev, p.dev_lo) << "m " << p.m;
    EXPECT_LE((*c)[i].dev, p.dev_hi) << "m " << p.m;
    // Its own EDF: a bit below the classic one where the sample moments are used.
    EXPECT_LE(p.edf, 1.5 * (*c)[i].edf);
    EXPECT_GT(p.edf, 0.5 * (*c)[i].edf);
  }
}

// The contamination model: Gaussian noise with 5 % of the samples replaced by large outliers.
TEST(RobustAllan, RecoversTheCleanCurveUnderFivePercentContamination) {
  const auto clean = whiteNoise(1 << 17, 5);
  std::vector<std::int64_t> where;
  const auto dirty = contaminate(clean, 0.05, 5, &where);
  EXPECT_NEAR(static_cast<double>(where.size()) / clean.size(), 0.05, 0.003);
  auto c = computeStatistic(clean, DataKind::Rate, 1.0, octave());
  auto cd = computeStatistic(dirty, DataKind::Rate, 1.0, octave());
  auto r = computeRobustAllan(dirty, DataKind::Rate, 1.0, octave());
  ASSERT_TRUE(c.ok() && cd.ok() && r.ok());
  EXPECT_GT(r->rejected_samples, static_cast<std::int64_t>(0.9 * where.size()));
  EXPECT_FALSE(r->warnings.empty());
  for (std::size_t i = 0; i < c->size(); ++i) {
    if ((*c)[i].m > (1 << 17) / 16) break;  // long tau: too few terms for a 10 % comparison
    EXPECT_NEAR(r->points[i].dev / (*c)[i].dev, 1.0, 0.10) << "m " << (*c)[i].m;
    EXPECT_GT((*cd)[i].dev / (*c)[i].dev, 2.0) << "m " << (*c)[i].m;  // the classic one is far off
  }
}

TEST(RobustAllan, IntervalsCoverInShortStudy) {
  // 30 seeds x 4 taus; the 200-seed version is test_soak_robust_allan.
  const double gauss = robustCoverage(30, 8192, 0.0);
  EXPECT_GE(gauss, 0.88);
  EXPECT_LE(gauss, 0.995);
  const double dirty = robustCoverage(30, 8192, 0.05);
  EXPECT_GE(dirty, 0.88);
  EXPECT_LE(dirty, 0.995);
}

TEST(RobustAllan, AdevAndUsage) {
  const auto x = whiteNoise(20000, 8);
  StatOptions o = octave();
  o.stat = Statistic::Adev;
  auto c = computeStatistic(x, DataKind::Rate, 1.0, o);
  auto r = computeRobustAllan(x, DataKind::Rate, 1.0, o);
  ASSERT_TRUE(c.ok() && r.ok());
  EXPECT_EQ(r->stat, Statistic::Adev);
  for (std::size_t i = 0; i < c->size(); ++i) {
    EXPECT_EQ(r->points[i].n, (*c)[i].n);
    EXPECT_GE((*c)[i].dev, r->points[i].dev_lo);
    EXPECT_LE((*c)[i].dev, r->points[i].dev_hi);
  }
  o.stat = Statistic::Mdev;
  auto bad = computeRobustAllan(x, DataKind::Rate, 1.0, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::Usage);
  RobustOptions ro;
  ro.huber_c = 0.1;
  o.stat = Statistic::Oadev;
  EXPECT_FALSE(computeRobustAllan(x, DataKind::Rate, 1.0, o, ro).ok());
  // Rate, increment and phase forms of one signal give one robust curve.
  std::vector<double> inc(x), phase(x.size() + 1, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) phase[i + 1] = phase[i] + x[i];
  auto ri = computeRobustAllan(inc, DataKind::Increment, 1.0, octave());
  auto rp = computeRobustAllan(phase, DataKind::Phase, 1.0, octave());
  auto rr = computeRobustAllan(x, DataKind::Rate, 1.0, octave());
  ASSERT_TRUE(ri.ok() && rp.ok() && rr.ok());
  for (std::size_t i = 0; i < rr->points.size(); ++i) {
    EXPECT_NEAR(ri->points[i].dev / rr->points[i].dev, 1.0, 1e-9);
    EXPECT_NEAR(rp->points[i].dev / rr->points[i].dev, 1.0, 1e-9);
  }
}

TEST(RobustAllan, GaussianityFlagPerTau) {
  const auto clean = whiteNoise(1 << 16, 9);
  auto c = computeStatistic(clean, DataKind::Rate, 1.0, octave());
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(flagNonGaussianPoints(clean, DataKind::Rate, 1.0, Statistic::Oadev, *c), 0);
  const auto dirty = contaminate(clean, 0.05, 9);
  auto d = computeStatistic(dirty, DataKind::Rate, 1.0, octave());
  ASSERT_TRUE(d.ok());
  const auto flagged = flagNonGaussianPoints(dirty, DataKind::Rate, 1.0, Statistic::Oadev, *d);
  EXPECT_GT(flagged, 0);
  EXPECT_TRUE((*d)[0].non_gaussian);   // tau0: two samples per difference, 10 % contaminated
  EXPECT_FALSE(d->back().non_gaussian);  // long tau: the outliers average to Gaussian
  // Non-Allan statistics are not checked.
  StatOptions m = octave();
  m.stat = Statistic::Mdev;
  auto md = computeStatistic(dirty, DataKind::Rate, 1.0, m);
  ASSERT_TRUE(md.ok());
  EXPECT_EQ(flagNonGaussianPoints(dirty, DataKind::Rate, 1.0, Statistic::Mdev, *md), 0);
}

// On a long series the checked points are shared between workers: the same flags for any count.
TEST(RobustAllan, GaussianityFlagsAreTheSameOnWorkers) {
  const auto dirty = contaminate(whiteNoise((1 << 21) + 5, 4), 0.02, 4);
  StatOptions many = octave();
  many.grid = TauGrid{TauGridKind::Many, 20, {}};
  for (Statistic stat : {Statistic::Oadev, Statistic::Adev}) {
    many.stat = stat;
    auto one = computeStatistic(dirty, DataKind::Rate, 1.0, many);
    ASSERT_TRUE(one.ok());
    auto two = *one, three = *one;
    const auto flagged = flagNonGaussianPoints(dirty, DataKind::Rate, 1.0, stat, *one, 1);
    EXPECT_GT(flagged, 0);
    EXPECT_EQ(flagNonGaussianPoints(dirty, DataKind::Rate, 1.0, stat, two, 2), flagged);
    EXPECT_EQ(flagNonGaussianPoints(dirty, DataKind::Rate, 1.0, stat, three, 3), flagged);
    for (std::size_t i = 0; i < one->size(); ++i) {
      EXPECT_EQ((*one)[i].non_gaussian, two[i].non_gaussian) << i;
      EXPECT_EQ((*one)[i].non_gaussian, three[i].non_gaussian) << i;
    }
  }
}

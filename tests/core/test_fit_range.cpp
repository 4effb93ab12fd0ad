// SPDX-License-Identifier: GPL-3.0-or-later
// Fit-range detection, the quantisation check and region proposal on simulated sensors with known
// truth (model selection itself: test_pipeline_select).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "allanite/fit_range.hpp"
#include "allanite/model_select.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"
#include "core/simulate_fixtures.hpp"

using namespace allanite;

namespace {

std::vector<DevPoint> curveOf(const AxisNoise& n, double duration, std::uint64_t seed, TauGridKind grid = TauGridKind::Many,
                              double rate = 100.0) {
  Axis axis;
  axis.tau0 = 1.0 / rate;
  axis.data = test::simulate(n, rate, duration, seed);
  StatOptions so;
  so.grid.kind = grid;
  auto c = computeStatistic(axis, so);
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
  return c.ok() ? *c : std::vector<DevPoint>{};
}

}  // namespace

TEST(FitRange, FilteredWhiteNoiseLosesItsBentShortEnd) {
  AxisNoise n;
  n.N = 1e-3;
  n.sensor.lowpass_hz = 8.0;
  const auto curve = curveOf(n, 3600.0, 21);
  const FitRange r = detectFitRange(curve);
  EXPECT_TRUE(r.automatic);
  EXPECT_GT(r.tau_min, 0.02);
  EXPECT_LT(r.tau_min, 0.5);
  EXPECT_GT(r.points_left_out, 0);
  EXPECT_NE(r.reason.find("band-limited"), std::string::npos) << r.reason;
  // Above tau_min the curve is white within 5 % plus 3 sigma of its sampling error (the bulk of the
  // filter's bend is left out; a first-order filter's 1.5 tau_f / tau deficit of sigma^2 has a long
  // tail, which the fit's N absorbs: see BandLimitedSensorFitsTheWhitePlateau); at tau0 it is not.
  for (const auto& p : curve) {
    if (p.tau >= r.tau_min && p.tau < 30.0) {
      EXPECT_NEAR(p.dev * std::sqrt(p.tau) / n.N, 1.0, 0.05 + 3.0 / std::sqrt(2.0 * p.edf)) << p.tau << " " << r.reason;
    }
  }
  EXPECT_LT(curve.front().dev * std::sqrt(curve.front().tau) / n.N, 0.9);
}

TEST(FitRange, UnfilteredCurvesKeepEveryPoint) {
  AxisNoise white;
  white.N = 1e-3;
  EXPECT_EQ(detectFitRange(curveOf(white, 3600.0, 22)).tau_min, 0.0);
  AxisNoise qn;  // quantisation noise: slope -1, steeper than white
  qn.Q = 1e-4;
  qn.N = 1e-4;
  EXPECT_EQ(detectFitRange(curveOf(qn, 3600.0, 23)).tau_min, 0.0);
  AxisNoise flat;  // flicker dominates from tau0: the slope never reaches -1/2, nothing is cut
  flat.N = 1e-5;
  flat.B = 1e-3;
  const FitRange r = detectFitRange(curveOf(flat, 3600.0, 24));
  EXPECT_EQ(r.tau_min, 0.0) << r.reason;
}

TEST(FitRange, UserOverrideWins) {
  AxisNoise n;
  n.N = 1e-3;
  n.sensor.lowpass_hz = 8.0;
  const auto curve = curveOf(n, 600.0, 25);
  FitRangeOptions o;
  o.tau_min = 0.01;
  o.tau_max = 10.0;
  const FitRange r = detectFitRange(curve, o);
  EXPECT_FALSE(r.automatic);
  EXPECT_EQ(r.tau_min, 0.01);
  EXPECT_EQ(r.tau_max, 10.0);
}

TEST(Quantisation, CheckSeedsQAndFlagsCoarseData) {
  AxisNoise n;
  n.N = 3e-4;  // 3e-3 per sample: 0.3 LSB of 1e-2
  n.sensor.lsb = 1e-2;
  const auto curve = curveOf(n, 600.0, 26);
  const auto c = checkQuantisation(1e-2, 0.01, curve, 1e-4);
  EXPECT_TRUE(c.coarse);
  EXPECT_NEAR(c.q_seed, 1e-2 * 0.01 / std::sqrt(12.0), 1e-15);
  EXPECT_NE(c.note.find("below the quantisation floor"), std::string::npos) << c.note;
  AxisNoise fine = n;
  fine.N = 1e-2;  // 10 LSB per sample
  const auto c2 = checkQuantisation(1e-2, 0.01, curveOf(fine, 600.0, 27), 1e-2);
  EXPECT_FALSE(c2.coarse);
  EXPECT_TRUE(c2.note.empty()) << c2.note;
}

TEST(RegionProposal, BandsFollowTheDominantTerm) {
  NoiseModel m = makeNoiseModel(0.0, 1e-3, 0.0, 1e-5, 0.0);
  m.enabled[termIndex(Term::Q)] = false;
  std::vector<double> taus;
  for (double t = 0.01; t < 1e5; t *= 1.5) taus.push_back(t);
  const auto b = proposeRegions(m, taus);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].term, "N");
  EXPECT_EQ(b[1].term, "K");
  // N^2/tau = K^2 tau/3 at tau = sqrt(3) N / K = 173 s.
  EXPECT_LT(b[0].tau_hi, 173.2);
  EXPECT_GT(b[1].tau_lo, 173.2);
  EXPECT_TRUE(proposeRegions(NoiseModel{}, taus).empty());
}

namespace {
// The LSB by the definition: sort every finite sample, keep the distinct levels (== as the
// judge: +0 and -0 are one), refuse one level or more than 4096, then the smallest gap refined
// by least squares over whole multiples of it.
std::optional<double> lsbBySorting(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  if (v.size() < 2 || v.size() > 4096) return std::nullopt;
  double step = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < v.size(); ++i) step = std::min(step, v[i] - v[i - 1]);
  if (!(step > 1e-12 * std::max(std::abs(v.front()), std::abs(v.back())))) return std::nullopt;
  double skk = 0.0, skd = 0.0;
  for (double x : v) {
    const double d = x - v.front(), k = std::nearbyint(d / step);
    if (std::abs(d - k * step) > 0.1 * step) return std::nullopt;
    skk += k * k;
    skd += k * d;
  }
  return skk > 0.0 ? skd / skk : step;
}
}  // namespace

// estimateLsb counts levels in a hash set and stops past 4096: the same answer as sorting every
// sample, on quantised noise (with -0, NaN and infinities among the samples), 4096 and 4097
// levels, one level, two levels and continuous values.
TEST(FitRange, TheLsbByAHashSetEqualsTheSortedLevels) {
  NormalGenerator gen(2024, 1);
  std::vector<double> g(50000);
  gen.fill(g);
  auto quantised = [&](double lsb, double spread) {
    std::vector<double> v(g.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = lsb * std::nearbyint(spread * g[i]);
    return v;
  };
  std::vector<std::vector<double>> cases;
  cases.push_back(quantised(0.01, 3.0));
  cases.back()[7] = -0.0;
  cases.back()[8] = std::numeric_limits<double>::quiet_NaN();
  cases.back()[9] = std::numeric_limits<double>::infinity();
  cases.push_back(quantised(2.5e-6, 200.0));
  for (int levels : {4096, 4097}) {
    std::vector<double> v;
    for (int k = 0; k < levels; ++k) v.push_back(0.125 * (k - 2000));
    for (int k = 0; k < levels; ++k) v.push_back(0.125 * (k - 2000));  // each level twice
    cases.push_back(v);
  }
  cases.push_back(std::vector<double>(100, 3.0));
  cases.push_back({0.0, -0.0, 0.5, 0.0});
  cases.push_back(g);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto fast = estimateLsb(cases[c]);
    const auto ref = lsbBySorting(cases[c]);
    ASSERT_EQ(fast.has_value(), ref.has_value()) << "case " << c;
    if (fast) {
      EXPECT_EQ(*fast, *ref) << "case " << c;
    }
  }
  EXPECT_TRUE(estimateLsb(cases[0]).has_value());
  EXPECT_TRUE(estimateLsb(cases[2]).has_value());   // 4096 levels
  EXPECT_FALSE(estimateLsb(cases[3]).has_value());  // 4097
  EXPECT_FALSE(estimateLsb(cases[6]).has_value());  // continuous
}

// SPDX-License-Identifier: GPL-3.0-or-later
// Fit-range detection, the quantisation check and region proposal on simulated sensors with known
// truth (model selection itself: test_pipeline_select).
#include <gtest/gtest.h>

#include <cmath>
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

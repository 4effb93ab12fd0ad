// SPDX-License-Identifier: GPL-3.0-or-later
// Fit-range detection, model selection and region proposal on simulated sensors with known truth.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "allanite/fit_range.hpp"
#include "allanite/model_select.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"

using namespace allanite;

namespace {

std::vector<DevPoint> curveOf(const AxisNoise& n, double duration, std::uint64_t seed, TauGridKind grid = TauGridKind::Many,
                              double rate = 100.0) {
  SimulationSpec s;
  s.rate_hz = rate;
  s.duration_s = duration;
  s.noise = {n};
  s.seed = seed;
  auto run = simulateRun(s);
  EXPECT_TRUE(run.ok());
  StatOptions so;
  so.grid.kind = grid;
  auto c = computeStatistic(run->axes.front(), so);
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
  return c.ok() ? *c : std::vector<DevPoint>{};
}

}  // namespace

TEST(ModelTerms, NamesAndParsing) {
  ModelTerms t;
  EXPECT_EQ(t.name(), "N,B,K");
  EXPECT_EQ(t.parameters(), 3);
  t.markov = 2;
  t.sinusoid = true;
  EXPECT_EQ(t.name(), "N,B,K,GM1,GM2,SIN1");
  EXPECT_EQ(t.parameters(), 9);
  auto p = parseModelTerms("n, K,GM2,sin");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->name(), "N,K,GM1,GM2,SIN1");
  EXPECT_EQ(parseModelTerms("N,GM,GM")->markov, 2);
  EXPECT_FALSE(parseModelTerms("").has_value());
  EXPECT_FALSE(parseModelTerms("N,N").has_value());
  EXPECT_FALSE(parseModelTerms("N,GM4").has_value());
  EXPECT_FALSE(parseModelTerms("N,,K").has_value());
  EXPECT_FALSE(parseModelTerms("N,X").has_value());
  EXPECT_FALSE(parseModelTerms("SIN,SIN").has_value());
}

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
  for (const auto& p : pointsInRange(curve, r)) EXPECT_TRUE(p.tau >= 0.01 && p.tau <= 10.0);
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

TEST(ModelSelect, WhiteNoiseAloneGivesN) {
  AxisNoise n;
  n.N = 1e-3;
  auto s = selectNoiseModel(curveOf(n, 3 * 3600.0, 31));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(s->selected);
  EXPECT_EQ(s->terms.name(), "N");
  EXPECT_TRUE(s->adequate);
  EXPECT_NEAR(s->fit.coefficient(Term::N).value / n.N, 1.0, 0.02);
  ASSERT_EQ(s->regions.size(), 1u);
  EXPECT_EQ(s->regions[0].term, "N");
}

TEST(ModelSelect, WhiteFlickerAndRandomWalkGiveNBK) {
  AxisNoise n;  // Rudyk Table 2's N and B (X axis, SI), K 8x the paper's: unmistakable in 3 h
  n.N = 1.05e-3;
  n.B = 4.47e-4;
  n.K = 5e-5;
  auto s = selectNoiseModel(curveOf(n, 3 * 3600.0, 32));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->terms.name(), "N,B,K");
  EXPECT_TRUE(s->adequate);
  // The region proposal: N, then B, then K, each band where that term dominates.
  ASSERT_EQ(s->regions.size(), 3u);
  EXPECT_EQ(s->regions[0].term, "N");
  EXPECT_EQ(s->regions[1].term, "B");
  EXPECT_EQ(s->regions[2].term, "K");
  EXPECT_LT(s->regions[0].tau_hi, s->regions[1].tau_lo * 1.5);
}

TEST(ModelSelect, FindsAGaussMarkovHumpWithAPhysicalTime) {
  AxisNoise n;
  n.N = 1e-4;
  n.gauss_markov = GaussMarkov{3e-4, 5.0};
  auto s = selectNoiseModel(curveOf(n, 3 * 3600.0, 33));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->terms.markov, 1) << s->terms.name();
  ASSERT_FALSE(s->markov.empty());
  EXPECT_NEAR(s->markov[0].correlation.value / 5.0, 1.0, 0.3);
  EXPECT_NEAR(s->markov[0].sigma.value / 3e-4, 1.0, 0.2);
  EXPECT_GE(s->markov[0].correlation.value, 3.0 * 0.01);
  EXPECT_TRUE(s->fit.model.gauss_markov.has_value());
}

TEST(ModelSelect, FindsASinusoidBumpInsteadOfFlicker) {
  AxisNoise n;
  n.N = 1e-3;
  n.K = 2e-5;
  n.sinusoid = Sinusoid{4e-3, 0.6};
  auto s = selectNoiseModel(curveOf(n, 3 * 3600.0, 34));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(s->terms.sinusoid) << s->terms.name();
  ASSERT_TRUE(s->sinusoid.has_value());
  EXPECT_NEAR(s->sinusoid->frequency.value / 0.6, 1.0, 0.1);
  EXPECT_NEAR(s->sinusoid->amplitude.value / 4e-3, 1.0, 0.2);
  EXPECT_FALSE(s->fit.coefficient(Term::B).identified) << s->terms.name();
}

TEST(ModelSelect, ForcedSetIsFittedAsIs) {
  AxisNoise n;
  n.N = 1e-3;
  const auto curve = curveOf(n, 3600.0, 35);
  SelectionOptions o;
  o.forced = parseModelTerms("N,B,K");
  auto s = selectNoiseModel(curve, o);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->selected);
  EXPECT_EQ(s->candidates.size(), 1u);
  EXPECT_TRUE(s->fit.coefficient(Term::B).requested);
  o.forced = parseModelTerms("N,GM1");
  auto g = selectNoiseModel(curve, o);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->markov.size(), 1u);
  // Physical bounds: never a correlation time below a few tau0.
  EXPECT_GE(g->markov[0].correlation.value, 3.0 * 0.01 * 0.999);
}

TEST(ModelSelect, BandLimitedSensorFitsTheWhitePlateau) {
  AxisNoise n;
  n.N = 1e-3;
  n.K = 1e-5;
  n.sensor.lowpass_hz = 8.0;
  auto s = selectNoiseModel(curveOf(n, 3 * 3600.0, 36));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_GT(s->range.tau_min, 0.0);
  EXPECT_NEAR(s->fit.coefficient(Term::N).value / n.N, 1.0, 0.03);
  // Residuals are reported on the input curve: the left-out points are marked unused.
  std::size_t unused = 0;
  for (bool u : s->fit.used) unused += u ? 0 : 1;
  EXPECT_EQ(static_cast<int>(unused), s->range.points_left_out);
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

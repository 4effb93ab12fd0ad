// Model selection in the pipeline (issue 10): by default the requested terms are extended by Q, R
// or a Gauss-Markov term where the data ask for them (AnalysisSettings::select_terms), said per
// axis in model_selection; --terms (select_terms = false), regions and the paper's method fit
// exactly what they are given; the setting survives the project JSON.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "allanite/model_select.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_json.hpp"
#include "allanite/simulate.hpp"
#include "calibration_study.hpp"

using namespace allanite;

namespace {

Session simulated(const AxisNoise& n, std::uint64_t seed, double duration_s = 3 * 3600.0) {
  SimulationSpec spec;
  spec.rate_hz = 100.0;
  spec.duration_s = duration_s;
  spec.seed = seed;
  spec.noise = {n};
  std::vector<SimulationSpec> runs{spec};
  auto s = simulateSession("select", runs);
  EXPECT_TRUE(s.ok());
  return s.ok() ? *s : Session{};
}

const TermRecord* termOf(const AxisRecord& a, Term t) {
  for (const auto& x : a.terms)
    if (x.term == t) return &x;
  return nullptr;
}

const ParamRecord* paramOf(const AxisRecord& a, const std::string& name) {
  for (const auto& p : a.params)
    if (p.name == name) return &p;
  return nullptr;
}

AxisRecord analyzed(const Session& s, const AnalysisSettings& settings) {
  auto rec = analyze(s, settings);
  EXPECT_TRUE(rec.ok()) << (rec.ok() ? std::string() : rec.error().message);
  if (!rec.ok() || rec->axes.empty()) return AxisRecord{};
  EXPECT_TRUE(rec->axes.front().has_fit) << rec->axes.front().fit_error;
  return rec->axes.front();
}

}  // namespace

TEST(PipelineSelect, QuantisationNoiseIsAddedWhereTheDataAskForIt) {
  AxisNoise n;
  n.Q = 2e-4;  // dominates the white noise up to tau ~ 0.04 s
  n.N = 1e-3;
  const Session s = simulated(n, 31, 3600.0);
  const AxisRecord a = analyzed(s, AnalysisSettings{});
  EXPECT_NE(a.model_terms.find('Q'), std::string::npos) << a.model_terms << "\n" << a.model_selection;
  EXPECT_FALSE(a.model_selection.empty());
  EXPECT_TRUE(a.fit_quality.adequate) << a.fit_quality.reduced_chi2;
  const TermRecord* q = termOf(a, Term::Q);
  const TermRecord* w = termOf(a, Term::N);
  ASSERT_TRUE(q && q->determined && w && w->determined);
  EXPECT_NEAR(q->coefficient.value, n.Q, 3.0 * q->sigma);
  EXPECT_NEAR(w->coefficient.value, n.N, 3.0 * w->sigma);

  // Without selection the same curve is fitted with N, B, K only: N absorbs Q and misses.
  AnalysisSettings fixed;
  fixed.select_terms = false;
  const AxisRecord b = analyzed(s, fixed);
  EXPECT_EQ(b.model_terms.find('Q'), std::string::npos) << b.model_terms;
  EXPECT_TRUE(b.model_selection.empty());
  const TermRecord* w2 = termOf(b, Term::N);
  ASSERT_TRUE(w2 && w2->determined);
  EXPECT_GT(std::abs(w2->coefficient.value - n.N), 3.0 * w2->sigma);
}

TEST(PipelineSelect, GaussMarkovHumpIsAddedWithAPhysicalCorrelationTime) {
  AxisNoise n;
  n.N = 1e-3;
  n.gauss_markov = GaussMarkov{1e-3, 20.0};
  const Session s = simulated(n, 32);
  const AxisRecord a = analyzed(s, AnalysisSettings{});
  EXPECT_NE(a.model_terms.find("GM1"), std::string::npos) << a.model_terms << "\n" << a.model_selection;
  const ParamRecord* sigma = paramOf(a, "GM_sigma");
  const ParamRecord* time = paramOf(a, "GM_T");
  ASSERT_TRUE(sigma && time);
  ASSERT_TRUE(sigma->determined && time->determined);
  EXPECT_NEAR(time->value.value, 20.0, 3.0 * time->sigma + 0.2 * 20.0);
  EXPECT_NEAR(sigma->value.value, 1e-3, 3.0 * sigma->sigma + 0.1e-3);
  EXPECT_GE(time->value.value, 3.0 * 0.01);  // never below a few sample periods
  EXPECT_TRUE(a.fit_quality.adequate) << a.fit_quality.reduced_chi2;
}

// Two and three Gauss-Markov processes (3 h at 100 Hz): the selection adds a term per hump, each
// with its correlation time, reported in order of T; the fit is adequate.
TEST(PipelineSelect, SeveralGaussMarkovHumpsAreAddedOneByOne) {
  const std::vector<std::vector<GaussMarkov>> cases = {
      {GaussMarkov{1e-3, 0.5}, GaussMarkov{5e-4, 30.0}},
      {GaussMarkov{9e-3, 0.1}, GaussMarkov{7e-3, 3.0}, GaussMarkov{6.5e-3, 60.0}},
  };
  std::uint64_t seed = 37;
  for (const auto& gms : cases) {
    AxisNoise n;
    n.N = 1e-3;
    n.gauss_markov = gms.front();
    n.more_markov.assign(gms.begin() + 1, gms.end());
    const AxisRecord a = analyzed(simulated(n, seed++), AnalysisSettings{});
    SCOPED_TRACE(a.model_terms + "\n" + a.model_selection);
    const std::vector<GaussMarkov> found = a.model().markovTerms();
    ASSERT_EQ(found.size(), gms.size());
    for (std::size_t j = 0; j < gms.size(); ++j) {
      const std::string name = std::string(extraTermName(markovSigmaParam(static_cast<int>(j))));
      EXPECT_NE(a.model_terms.find(name), std::string::npos) << name;
      const ParamRecord* time = paramOf(a, std::string(fitParamName(markovTimeParam(static_cast<int>(j)))));
      ASSERT_TRUE(time && time->determined) << name;
      EXPECT_NEAR(std::log(found[j].correlation / gms[j].correlation), 0.0, std::log(1.5)) << name;
      EXPECT_NEAR(found[j].sigma / gms[j].sigma, 1.0, 0.3) << name;
    }
    EXPECT_TRUE(a.fit_quality.adequate) << a.fit_quality.reduced_chi2;
  }
}

// An oscillation bump (a ~0.55 Hz mechanical mode in white noise, shaped as on a real
// accelerometer: a plateau near 0.6 s, a null at 1/f, a second lobe) is fitted as a sinusoid with
// its amplitude and frequency on truth; without it the same curve is not adequate.
TEST(PipelineSelect, AnOscillationBumpIsFittedAsASinusoid) {
  AxisNoise n;
  n.N = 5e-3;
  n.sinusoid = Sinusoid{9e-3, 0.55};
  const Session s = simulated(n, 35, 3600.0);
  const AxisRecord a = analyzed(s, AnalysisSettings{});
  EXPECT_NE(a.model_terms.find("SIN1"), std::string::npos) << a.model_terms << "\n" << a.model_selection;
  ASSERT_TRUE(a.sinusoid.has_value()) << a.model_selection;
  const ParamRecord* amp = paramOf(a, "SIN_amplitude");
  const ParamRecord* freq = paramOf(a, "SIN_frequency");
  ASSERT_TRUE(amp && freq && amp->determined && freq->determined);
  EXPECT_NEAR(amp->value.value, 9e-3, 3.0 * amp->sigma + 0.05 * 9e-3);
  EXPECT_NEAR(freq->value.value, 0.55, 3.0 * freq->sigma + 0.01 * 0.55);
  EXPECT_GT(amp->sigma, 0.0);
  EXPECT_GT(freq->sigma, 0.0);
  const TermRecord* w = termOf(a, Term::N);
  ASSERT_TRUE(w && w->determined);
  EXPECT_NEAR(w->coefficient.value, n.N, 3.0 * w->sigma);
  EXPECT_TRUE(a.fit_quality.adequate) << a.fit_quality.reduced_chi2 << "\n" << a.model_selection;

  AnalysisSettings fixed;
  fixed.select_terms = false;
  const AxisRecord b = analyzed(s, fixed);
  EXPECT_FALSE(b.sinusoid.has_value());
  EXPECT_FALSE(b.fit_quality.adequate) << b.fit_quality.reduced_chi2;

  // Forced (--sinusoid): the same term, no selection; with a Gauss-Markov term beside it the
  // sinusoid stays where it is.
  AnalysisSettings forced;
  forced.select_terms = false;
  forced.fit.sinusoid = true;
  const AxisRecord c = analyzed(s, forced);
  ASSERT_TRUE(c.sinusoid.has_value());
  EXPECT_NEAR(c.sinusoid->frequency, 0.55, 0.02);
  forced.fit.gauss_markov = 1;
  const AxisRecord d = analyzed(s, forced);
  ASSERT_TRUE(d.sinusoid.has_value()) << d.model_selection;
  EXPECT_NEAR(d.sinusoid->frequency, 0.55, 0.02);
  EXPECT_TRUE(std::any_of(d.params.begin(), d.params.end(), [](const ParamRecord& p) { return p.name == "GM_sigma"; }));

  // On the octave grid the lobes fall between the points (aliased frequencies fit as well): the
  // selection does not claim a sinusoid there.
  AnalysisSettings octave;
  octave.curves.grid.kind = TauGridKind::Octave;
  const AxisRecord o = analyzed(s, octave);
  EXPECT_FALSE(o.sinusoid.has_value()) << o.model_selection;
}

// A ramp over the last decade of a 3 h record (R dominates beyond ~500 s): the chi^2 criterion
// of the Allan curve reads it as a rate random walk (K) as well, but the record's block means do
// not wander about the trend as a walk's would: R is reported, near the truth, and the fit says
// why. A random walk of the same Allan rise keeps its K.
TEST(PipelineSelect, ARampIsToldFromARandomWalkByTheRecord) {
  AxisNoise n;
  n.Q = 1.8e-4;
  n.N = 1e-3;
  n.R = 9e-8;
  for (std::uint64_t seed : {5u, 6u}) {
    const AxisRecord a = analyzed(simulated(n, seed), AnalysisSettings{});
    EXPECT_EQ(a.model_terms.find('K'), std::string::npos) << a.model_selection;
    const TermRecord* r = termOf(a, Term::R);
    ASSERT_NE(r, nullptr) << a.model_selection;
    ASSERT_TRUE(r->determined) << a.model_selection;
    EXPECT_NEAR(r->coefficient.value / n.R, 1.0, 0.3);
    bool said = false;
    for (const auto& w : a.fit_warnings) said = said || w.find("a ramp R in place of K: the record's 64 block means") != std::string::npos;
    EXPECT_TRUE(said) << a.model_selection;
    EXPECT_NE(a.model_selection.find("favour the ramp"), std::string::npos) << a.model_selection;
  }
  AxisNoise w;
  w.N = 1e-3;
  w.K = 5e-6;
  for (std::uint64_t seed : {7u, 8u}) {
    const AxisRecord a = analyzed(simulated(w, seed), AnalysisSettings{});
    EXPECT_NE(a.model_terms.find('K'), std::string::npos) << a.model_selection;
    EXPECT_EQ(a.model_terms.find('R'), std::string::npos) << a.model_selection;
    for (const auto& x : a.fit_warnings) EXPECT_EQ(x.find("in place of K"), std::string::npos) << x;
  }
}

// A candidate the selection leaves out at a BIC gap below its margin still says something about
// the chosen coefficients. On this N+B+K+GM log (the calibration study's seed 4219, flicker as a
// sum of Gauss-Markov processes) the selection keeps N,B against N,B,GM1 at a BIC 5.7 lower, and B
// takes the hump: 3.3 times the truth at 19 of its GLS sigmas. With the candidates' spread in its
// uncertainty the error is about 2 of its sigmas (2.1), and the fit says why the sigma grew.
TEST(PipelineSelect, ACandidateLeftOutWidensTheSigmasItWouldMove) {
  const auto cases = test::calibrationCases();
  const auto gm = std::find_if(cases.begin(), cases.end(), [](const auto& c) { return c.name == "N+B+K+GM"; });
  ASSERT_NE(gm, cases.end());
  const AxisNoise& n = gm->truth;
  const AxisRecord a = analyzed(simulated(n, 4219), AnalysisSettings{});
  const TermRecord* b = termOf(a, Term::B);
  ASSERT_NE(b, nullptr);
  if (a.gauss_markov) GTEST_SKIP() << "the selection now takes the hump: " << a.model_selection;
  ASSERT_TRUE(b->determined) << a.model_selection;
  EXPECT_LE(std::abs(b->coefficient.value - n.B), 3.0 * b->sigma) << b->coefficient.value << " ± " << b->sigma;
  bool said = false;
  for (const auto& w : a.fit_warnings) said = said || (w.find("model choice:") != std::string::npos && w.find("N,B,GM1") != std::string::npos);
  EXPECT_TRUE(said) << a.model_selection;
}

TEST(PipelineSelect, WhiteNoiseStaysWhite) {
  AxisNoise n;
  n.N = 1e-3;
  for (std::uint64_t seed : {41u, 42u}) {
    const AxisRecord a = analyzed(simulated(n, seed, 3600.0), AnalysisSettings{});
    EXPECT_EQ(a.model_terms, "N") << a.model_selection;
  }
}

TEST(PipelineSelect, RegionsAndThePaperMethodFitWhatTheyAreGiven) {
  AxisNoise n;
  n.Q = 2e-4;
  n.N = 1e-3;
  const Session s = simulated(n, 31, 3600.0);
  AnalysisSettings paper;
  paper.fit.method = FitMethod::Paper;
  EXPECT_TRUE(analyzed(s, paper).model_selection.empty());
  AnalysisSettings region;
  region.fit.regions[static_cast<std::size_t>(termIndex(Term::N))] = TauRange{0.1, 100.0};
  const AxisRecord a = analyzed(s, region);
  EXPECT_TRUE(a.model_selection.empty());
  EXPECT_EQ(a.model_terms.find('Q'), std::string::npos) << a.model_terms;
}

TEST(PipelineSelect, TheSettingSurvivesTheProjectJson) {
  // A project written before model selection has no select_terms: it fitted exactly its terms.
  {
    json::Value o = settingsToJson(AnalysisSettings{});
    json::Value without = json::Value::object();
    for (const auto& [k, v] : o.members())
      if (k != "select_terms") without.set(k, v);
    json::Reader reader;
    EXPECT_FALSE(settingsFromJson(reader, without, "analysis").select_terms);
  }
  for (bool select : {true, false}) {
    AnalysisSettings s;
    s.select_terms = select;
    json::Reader reader;
    const AnalysisSettings back = settingsFromJson(reader, settingsToJson(s), "analysis");
    ASSERT_FALSE(reader.failed()) << reader.error();
    EXPECT_EQ(back.select_terms, select);
    EXPECT_TRUE(back == s);
  }
}

// The recoveries the pipeline's selection must make on textbook signals (3 h at 100 Hz).
TEST(PipelineSelect, WhiteNoiseAloneGivesNAndOneRegion) {
  AxisNoise n;
  n.N = 1e-3;
  const AxisRecord a = analyzed(simulated(n, 31), AnalysisSettings{});
  EXPECT_EQ(a.model_terms, "N") << a.model_selection;
  EXPECT_TRUE(a.fit_quality.adequate);
  const TermRecord* w = termOf(a, Term::N);
  ASSERT_TRUE(w && w->determined);
  EXPECT_NEAR(w->coefficient.value / n.N, 1.0, 0.02);
  std::vector<double> taus;
  for (const auto& p : a.curve) taus.push_back(p.tau);
  const auto bands = proposeRegions(a.model(), taus);
  ASSERT_EQ(bands.size(), 1u);
  EXPECT_EQ(bands[0].term, "N");
}

TEST(PipelineSelect, WhiteFlickerAndRandomWalkGiveNBKAndTheirRegions) {
  AxisNoise n;  // Rudyk Table 2's N and B (X axis, SI), K 8x the paper's: unmistakable in 3 h
  n.N = 1.05e-3;
  n.B = 4.47e-4;
  n.K = 5e-5;
  const AxisRecord a = analyzed(simulated(n, 32), AnalysisSettings{});
  EXPECT_EQ(a.model_terms, "N,B,K") << a.model_selection;
  EXPECT_TRUE(a.fit_quality.adequate);
  std::vector<double> taus;
  for (const auto& p : a.curve) taus.push_back(p.tau);
  const auto bands = proposeRegions(a.model(), taus);
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[0].term, "N");
  EXPECT_EQ(bands[1].term, "B");
  EXPECT_EQ(bands[2].term, "K");
  EXPECT_LT(bands[0].tau_hi, bands[1].tau_lo * 1.5);
}

TEST(PipelineSelect, AStrongGaussMarkovHumpIsFoundOnWeakWhiteNoise) {
  AxisNoise n;
  n.N = 1e-4;
  n.gauss_markov = GaussMarkov{3e-4, 5.0};
  const AxisRecord a = analyzed(simulated(n, 33), AnalysisSettings{});
  EXPECT_NE(a.model_terms.find("GM1"), std::string::npos) << a.model_selection;
  const ParamRecord* sigma = paramOf(a, "GM_sigma");
  const ParamRecord* time = paramOf(a, "GM_T");
  ASSERT_TRUE(sigma && time && sigma->determined && time->determined);
  EXPECT_NEAR(time->value.value / 5.0, 1.0, 0.3);
  EXPECT_NEAR(sigma->value.value / 3e-4, 1.0, 0.2);
}

TEST(PipelineSelect, BandLimitedSensorFitsTheWhitePlateau) {
  AxisNoise n;
  n.N = 1e-3;
  n.K = 1e-5;
  n.sensor.lowpass_hz = 8.0;
  const AxisRecord a = analyzed(simulated(n, 36), AnalysisSettings{});
  EXPECT_GT(a.fit_range.tau_min, 0.0);
  const TermRecord* w = termOf(a, Term::N);
  ASSERT_TRUE(w && w->determined);
  EXPECT_NEAR(w->coefficient.value / n.N, 1.0, 0.03) << a.model_selection;
}

TEST(PipelineSelect, AForcedGaussMarkovKeepsAPhysicalCorrelationTime) {
  AxisNoise n;
  n.N = 1e-3;
  AnalysisSettings forced;
  forced.select_terms = false;
  forced.fit.gauss_markov = true;
  const AxisRecord a = analyzed(simulated(n, 35, 3600.0), forced);
  EXPECT_TRUE(a.model_selection.empty());
  const ParamRecord* time = paramOf(a, "GM_T");
  ASSERT_TRUE(time);
  // Never a correlation time below a few tau0, identified or not.
  if (time->determined) {
    EXPECT_GE(time->value.value, 3.0 * 0.01 * 0.999);
  }
}

// The output's LSB, read from the samples, checks the fit: noise that spans less than an LSB is
// not white, and the record says so; the step itself is kept with the axis and in the JSON.
TEST(PipelineQuantisation, TheLsbIsReadFromTheSamplesAndChecksTheFit) {
  AxisNoise coarse;
  coarse.N = 1e-3;                 // sample SD 0.01 at 100 Hz
  coarse.sensor.lsb = 0.05;        // five times the noise: rounding dominates
  const AxisRecord a = analyzed(simulated(coarse, 51, 1800.0), AnalysisSettings{});
  ASSERT_TRUE(std::isfinite(a.lsb));
  EXPECT_NEAR(a.lsb, 0.05, 1e-9);
  bool noted = false;
  for (const auto& w : a.fit_warnings) noted = noted || w.find("quantisation:") == 0;
  EXPECT_TRUE(noted);

  AxisNoise fine = coarse;
  fine.sensor.lsb = 0.0005;        // 1/20 of the noise: white rounding, nothing to say
  const AxisRecord b = analyzed(simulated(fine, 52, 1800.0), AnalysisSettings{});
  EXPECT_NEAR(b.lsb, 0.0005, 1e-12);
  for (const auto& w : b.fit_warnings) EXPECT_NE(w.find("quantisation:"), 0u) << w;

  AxisNoise smooth = coarse;
  smooth.sensor.lsb = 0.0;         // not on a grid
  EXPECT_TRUE(std::isnan(analyzed(simulated(smooth, 53, 1800.0), AnalysisSettings{}).lsb));
}

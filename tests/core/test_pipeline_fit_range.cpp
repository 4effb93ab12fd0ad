// The pipeline's fit range (issue 10): by default the band-limited short-tau end of a sensor with
// an internal low-pass is left out of the fit, said per axis; the user's range replaces it; the
// settings and the axis's range survive the results JSON.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "allanite/pipeline.hpp"
#include "allanite/record_json.hpp"
#include "allanite/simulate.hpp"

using namespace allanite;

namespace {

// 1 h at 100 Hz of white + random-walk rate noise behind a 5 Hz first-order low-pass: the curve
// bends below the -1/2 line for tau below ~0.1 s.
Session filteredSensor(std::uint64_t seed) {
  SimulationSpec spec;
  spec.rate_hz = 100.0;
  spec.duration_s = 3600.0;
  spec.seed = seed;
  AxisNoise n;
  n.N = 1e-3;
  n.K = 2e-6;
  n.sensor.lowpass_hz = 5.0;
  spec.noise = {n};
  std::vector<SimulationSpec> runs{spec};
  auto s = simulateSession("filtered", runs);
  EXPECT_TRUE(s.ok());
  return s.ok() ? *s : Session{};
}

double fittedN(const AxisRecord& a) {
  for (const auto& t : a.terms)
    if (t.term == Term::N && t.determined) return t.coefficient.value;
  return 0.0;
}

}  // namespace

TEST(PipelineFitRange, BandLimitedShortEndIsLeftOutByDefault) {
  const Session s = filteredSensor(11);
  ASSERT_FALSE(s.runs.empty());
  AnalysisSettings settings;
  settings.fit.terms = {false, true, false, true, false};  // N, K
  auto rec = analyze(s, settings);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  const AxisRecord& a = rec->axes.front();
  ASSERT_TRUE(a.has_fit) << a.fit_error;
  EXPECT_TRUE(a.fit_range.automatic);
  EXPECT_GT(a.fit_range.tau_min, 0.02);
  EXPECT_LT(a.fit_range.tau_min, 1.0);
  EXPECT_GT(a.fit_range.points_left_out, 0);
  EXPECT_FALSE(a.fit_range.reason.empty());
  EXPECT_EQ(a.model_terms.find('N'), 0u) << a.model_terms;
  // Without the bent points N comes out at its truth; with every point it is pulled down.
  const double n_default = fittedN(a);
  EXPECT_NEAR(n_default / 1e-3, 1.0, 0.06) << a.model_terms << "\n" << a.model_selection;  // a first-order filter's 1/tau tail reaches past the cut
  AnalysisSettings every = settings;
  every.fit_range = TauRange{};
  auto all = analyze(s, every);
  ASSERT_TRUE(all.ok());
  const AxisRecord& b = all->axes.front();
  EXPECT_FALSE(b.fit_range.automatic);
  EXPECT_EQ(b.fit_range.tau_min, 0.0);
  EXPECT_GT(b.fit_points, a.fit_points);
  EXPECT_LT(fittedN(b), n_default);
}

TEST(PipelineFitRange, UserRangeReplacesTheDetectionAndSurvivesJson) {
  const Session s = filteredSensor(12);
  ASSERT_FALSE(s.runs.empty());
  AnalysisSettings settings;
  settings.fit.terms = {false, true, false, true, false};
  settings.fit_range = TauRange{0.5, 500.0};
  auto rec = analyze(s, settings);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  const AxisRecord& a = rec->axes.front();
  ASSERT_TRUE(a.has_fit);
  EXPECT_FALSE(a.fit_range.automatic);
  EXPECT_EQ(a.fit_range.tau_min, 0.5);
  EXPECT_EQ(a.fit_range.tau_max, 500.0);
  int inside = 0;
  for (const auto& p : a.curve) inside += p.tau >= 0.5 && p.tau <= 500.0 ? 1 : 0;
  EXPECT_EQ(a.fit_points, inside);
  auto back = parseResultsJson(resultsJson(*rec));
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back->settings.fit_range.has_value());
  EXPECT_EQ(back->settings.fit_range->tau_min, 0.5);
  EXPECT_EQ(back->settings.fit_range->tau_max, 500.0);
  EXPECT_EQ(back->axes.front().fit_range.tau_min, 0.5);
  EXPECT_EQ(back->axes.front().fit_range.reason, a.fit_range.reason);
  EXPECT_EQ(back->axes.front().model_terms, a.model_terms);
  EXPECT_TRUE(back->settings == rec->settings);
  // Default settings write "auto" and read back as automatic.
  AnalysisRecord empty;
  auto again = parseResultsJson(resultsJson(empty));
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_FALSE(again->settings.fit_range.has_value());
}

TEST(PipelineFitRange, BadRangeIsAUsageError) {
  AnalysisSettings s;
  s.fit_range = TauRange{2.0, 1.0};
  EXPECT_FALSE(s.validate().ok());
}

namespace {

const TermRecord* termOf(const AxisRecord& a, Term t) {
  for (const auto& r : a.terms)
    if (r.term == t) return &r;
  return nullptr;
}

bool saysModelForm(const AxisRecord& a) {
  for (const auto& w : a.fit_warnings)
    if (w.find("model form:") != std::string::npos) return true;
  return false;
}

}  // namespace

// Behind a first-order 5 Hz low-pass, the default range starts where the curve has come back to
// the -1/2 line (about 0.5 s), yet the filter's 1/tau tail still pulls N a few % below its truth,
// several GLS sigmas (the fit is adequate: no inflation). Refitted without the range's first
// octave N moves beyond its sigma: the shift joins N's uncertainty, which then covers the truth,
// and the axis says so.
TEST(PipelineFitRange, AShiftWithoutTheFirstOctaveJoinsTheSigma) {
  const Session s = filteredSensor(13);
  ASSERT_FALSE(s.runs.empty());
  AnalysisSettings settings;
  settings.fit.terms = {false, true, false, true, false};  // N, K
  settings.select_terms = false;
  auto rec = analyze(s, settings);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  const AxisRecord& a = rec->axes.front();
  ASSERT_TRUE(a.has_fit) << a.fit_error;
  const TermRecord* n = termOf(a, Term::N);
  ASSERT_TRUE(n && n->determined);
  // The fit alone, on the same curve and range: its sigma does not cover the truth.
  FitOptions fo = settings.fitOptionsFor(a.axis, a.unit);
  fo.range = TauRange{a.fit_range.tau_min, a.fit_range.tau_max};
  auto plain = fitNoiseModel(a.curve, fo);
  ASSERT_TRUE(plain.ok());
  const Coefficient& pn = plain->coefficient(Term::N);
  ASSERT_TRUE(pn.identified);
  EXPECT_TRUE(a.fit_quality.adequate) << a.fit_quality.reduced_chi2;
  EXPECT_GT(std::abs(pn.value - 1e-3), 3.0 * pn.sigma) << pn.value << " ± " << pn.sigma;
  // The pipeline's: the same value, a sigma that now covers the truth, and a warning.
  EXPECT_DOUBLE_EQ(n->coefficient.value, pn.value);
  EXPECT_GT(n->sigma, 2.0 * pn.sigma);
  EXPECT_LT(std::abs(n->coefficient.value - 1e-3), 3.0 * n->sigma) << n->coefficient.value << " ± " << n->sigma;
  EXPECT_TRUE(saysModelForm(a));
  EXPECT_NE(a.sigma_kind.find("first octave"), std::string::npos) << a.sigma_kind;
}

// On the model's own noise (white + random walk, no filter, the default range) the shift is
// within its sigma: no model-form term is added on most seeds (about 5 % per coefficient expected).
TEST(PipelineFitRange, NoModelFormTermOnTheModelsOwnNoise) {
  int said = 0;
  const int seeds = 6;
  for (int k = 0; k < seeds; ++k) {
    SimulationSpec spec;
    spec.rate_hz = 100.0;
    spec.duration_s = 3600.0;
    spec.seed = 40 + static_cast<std::uint64_t>(k);
    AxisNoise n;
    n.N = 1e-3;
    n.K = 2e-6;
    spec.noise = {n};
    std::vector<SimulationSpec> runs{spec};
    auto session = simulateSession("clean", runs);
    ASSERT_TRUE(session.ok());
    AnalysisSettings settings;
    settings.fit.terms = {false, true, false, true, false};
    settings.select_terms = false;
    auto rec = analyze(*session, settings);
    ASSERT_TRUE(rec.ok()) << rec.error().message;
    said += saysModelForm(rec->axes.front()) ? 1 : 0;
  }
  EXPECT_LE(said, 1) << said << " of " << seeds;
}

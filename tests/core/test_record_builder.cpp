// The analysis pipeline record: simulated data with known N and K must come back, and the
// Kalibr file written from it must carry those values (SI continuous time).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"
#include "allanite/simulate.hpp"

using namespace allanite;

namespace {

Session simulatedSession(int runs) {
  std::vector<SimulationSpec> specs;
  for (int r = 0; r < runs; ++r) {
    SimulationSpec s;
    s.rate_hz = 100.0;
    s.duration_s = 4000.0;
    s.axes = {"gx", "gy"};
    s.unit = "rad/s";
    AxisNoise n;
    n.N = 2.0e-4;   // rad/s/sqrt(Hz)
    n.K = 4.0e-6;   // rad/s^2/sqrt(Hz)
    s.noise = {n};
    s.seed = 11 + static_cast<std::uint64_t>(r);
    s.run_name = "run " + std::to_string(r + 1);
    specs.push_back(s);
  }
  auto session = simulateSession("sim", specs);
  EXPECT_TRUE(session.ok());
  return *session;
}

AnalysisSettings pipeline() {
  AnalysisSettings o;
  o.curves.stat = Statistic::Oadev;
  o.curves.grid = *parseTauGrid("octave");
  o.fit.terms = {false, true, false, true, false};  // N and K only
  o.select_terms = false;  // exactly these (model selection: test_pipeline_select)
  return o;
}

}  // namespace

TEST(RecordBuilder, RecoversSimulatedNoiseAndBiasOptimum) {
  const Session s = simulatedSession(1);
  auto rec = analyze(s, pipeline(), {});
  ASSERT_TRUE(rec.ok()) << rec.error().toString();
  ASSERT_EQ(rec->axes.size(), 2u);
  for (const auto& a : rec->axes) {
    EXPECT_EQ(a.unit, "rad/s");
    EXPECT_EQ(a.samples, 400000);
    ASSERT_TRUE(a.has_fit);
    ASSERT_EQ(a.terms.size(), 2u);
    EXPECT_EQ(a.terms[0].term, Term::N);
    ASSERT_TRUE(a.terms[0].determined);
    EXPECT_NEAR(a.terms[0].coefficient.value, 2.0e-4, 0.1 * 2.0e-4);
    EXPECT_LT(a.terms[0].coefficient.lo, a.terms[0].coefficient.value);
    ASSERT_TRUE(a.terms[1].determined) << a.axis;
    EXPECT_NEAR(a.terms[1].coefficient.value, 4.0e-6, 0.5 * 4.0e-6);
    // Rudyk eq. 11: tau_opt = sqrt(3) N / K for white noise + random walk.
    ASSERT_TRUE(a.bias.found);
    const double expected = std::sqrt(3.0) * a.terms[0].coefficient.value / a.terms[1].coefficient.value;
    EXPECT_NEAR(a.bias.tau_opt.value, expected, 1e-6 * expected);
    EXPECT_NEAR(a.bias.sigma_min.value * a.bias.sigma_min.value, a.bias.avar_min.value, 1e-12 * a.bias.avar_min.value);
    // Residuals against the fitted model are small where the curve is well estimated.
    const auto res = a.residuals();
    ASSERT_EQ(res.size(), a.curve.size());
    EXPECT_LT(std::abs(res[3]), 0.1);
  }
  EXPECT_TRUE(rec->tables.empty());  // one run: no run-to-run table
  // Same inputs, same numbers (what `run PROJECT` relies on).
  auto again = analyze(s, pipeline(), {});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->axes[1].terms[1].coefficient.value, rec->axes[1].terms[1].coefficient.value);
  EXPECT_EQ(again->axes[0].curve[5].dev, rec->axes[0].curve[5].dev);
}

TEST(RecordBuilder, RunToRunTableAndKalibrInputs) {
  auto rec = analyze(simulatedSession(3), pipeline(), {});
  ASSERT_TRUE(rec.ok()) << rec.error().toString();
  ASSERT_EQ(rec->axes.size(), 6u);
  ASSERT_EQ(rec->tables.size(), 1u);
  const StatsTable& t = rec->tables[0];
  EXPECT_EQ(t.columns, (std::vector<std::string>{"gx", "gy"}));
  ASSERT_EQ(t.rows.size(), 5u);
  EXPECT_EQ(t.rows[0].unit, "rad/s*sqrt(s)");
  EXPECT_NEAR(t.rows[0].cells[0].value, 2.0e-4, 0.1 * 2.0e-4);
  EXPECT_LT(t.rows[0].cells[0].lo, t.rows[0].cells[0].hi);
  EXPECT_TRUE(std::isnan(t.rows[1].cells[0].value));  // B was not fitted

  auto k = kalibrNoise(*rec, {"gx", "gy"});
  ASSERT_TRUE(k.ok());
  ASSERT_EQ(k->size(), 6u);
  EXPECT_EQ((*k)[0].axis, "run 1/gx");
  EXPECT_EQ((*k)[0].noise_density, rec->axes[0].terms[0].coefficient.value);
  EXPECT_FALSE(kalibrNoise(*rec, {"ax"}).ok());

  auto curves = curveExports(*rec);
  ASSERT_EQ(curves.size(), 6u);
  EXPECT_EQ(curves[2].run, "run 2");
  auto coefs = coefficientExports(*rec);
  ASSERT_EQ(coefs.size(), 12u);
  EXPECT_EQ(coefs[1].term, "K");
  EXPECT_EQ(coefs[1].unit, "rad/s/sqrt(s)");
}

TEST(RecordBuilder, TooShortDataFailsNamingTheAxis) {
  Session s;
  s.name = "tiny";
  allanite::Run r;
  r.name = "run";
  r.source_path = "tiny.csv";
  r.axes.push_back(Axis{"gx", "rad/s", 0.01, DataKind::Rate, {1.0}});
  s.runs.push_back(r);
  auto rec = analyze(s, pipeline(), {});
  ASSERT_FALSE(rec.ok());
  EXPECT_NE(rec.error().message.find("gx"), std::string::npos) << rec.error().message;
  EXPECT_EQ(rec.error().path, "tiny.csv");
}

TEST(RecordBuilder, NoIntervalsStillFitsWithEdfWeights) {
  const Session s = simulatedSession(1);
  auto with = analyze(s, pipeline(), {});
  auto o = pipeline();
  o.curves.ci_level = 0.0;
  auto without = analyze(s, o, {});
  ASSERT_TRUE(with.ok() && without.ok());
  EXPECT_TRUE(std::isnan(without->axes[0].curve[2].dev_lo));
  EXPECT_EQ(without->axes[0].curve[2].dev, with->axes[0].curve[2].dev);
  // Same weights, same fit.
  EXPECT_EQ(without->axes[0].terms[0].coefficient.value, with->axes[0].terms[0].coefficient.value);
}

// The one results serializer and the JSON model under it: a record written and read back is the
// same record (every number exact, NaN kept), settings of every kind reload, and bad JSON is a
// Format error with line and column, never a crash.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "allanite/json.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"
#include "allanite/record_json.hpp"
#include "allanite/simulate.hpp"

using namespace allanite;

namespace {

Session simulated(int runs) {
  std::vector<SimulationSpec> specs;
  for (int r = 0; r < runs; ++r) {
    SimulationSpec s;
    s.rate_hz = 50.0;
    s.duration_s = 2000.0;
    s.axes = {"gx", "gy"};
    s.unit = "rad/s";
    AxisNoise n;
    n.N = 2.0e-4;
    n.B = 1.0e-5;
    n.K = 4.0e-6;
    s.noise = {n};
    s.seed = 21 + static_cast<std::uint64_t>(r);
    s.run_name = "run " + std::to_string(r + 1);
    specs.push_back(s);
  }
  return *simulateSession("sim", specs);
}

// Every setting off its default.
AnalysisSettings unusualSettings() {
  AnalysisSettings s;
  s.curves.stat = Statistic::Adev;
  s.curves.grid = *parseTauGrid("0.02,0.1,0.3,1,3,10,30,100,300");
  s.curves.ci_level = 0.9;
  s.fit.terms = {false, true, true, true, true};
  s.fit.gauss_markov = true;
  s.fit.method = FitMethod::Paper;
  s.fit.regions[termIndex(Term::K)] = TauRange{50.0, std::numeric_limits<double>::infinity()};
  s.fit.regions[termIndex(Term::N)] = TauRange{0.0, 1.0};
  s.fit.max_iterations = 40;
  s.fit.tolerance = 1e-7;
  s.fit.identify_sigmas = 2.5;
  s.fit.bound_sigmas = 1.5;
  s.alpha = 0.1;
  s.display_units = {{"gyro", "deg/h"}, {"accel", "mg"}};
  s.scoped_regions["gyro"][termIndex(Term::K)] = TauRange{20.0, std::numeric_limits<double>::infinity()};
  s.scoped_regions["axis:gx"][termIndex(Term::N)] = TauRange{0.0, 0.5};
  return s;
}

AnalysisSettings throughJson(const AnalysisSettings& s) {
  auto text = json::write(settingsToJson(s));
  auto v = json::parse(text);
  EXPECT_TRUE(v.ok());
  json::Reader r;
  AnalysisSettings back = settingsFromJson(r, *v, "settings");
  EXPECT_FALSE(r.failed()) << r.error();
  return back;
}

}  // namespace

TEST(RecordJson, EverySettingReloads) {
  const AnalysisSettings u = unusualSettings();
  EXPECT_TRUE(throughJson(u) == u);
  EXPECT_TRUE(throughJson(AnalysisSettings{}) == AnalysisSettings{});
  // One field at a time: each survives on its own.
  for (int i = 0; i < 14; ++i) {
    AnalysisSettings s;
    switch (i) {
      case 0: s.curves.stat = Statistic::Mdev; s.do_fit = false; break;
      case 1: s.curves.grid = *parseTauGrid("many:33"); break;
      case 2: s.curves.grid = *parseTauGrid("all"); break;
      case 3: s.curves.ci_level = 0.0; break;
      case 4: s.fit.terms = {true, false, false, false, true}; break;
      case 5: s.fit.gauss_markov = true; break;
      case 6: s.fit.method = FitMethod::Paper; break;
      case 7: s.fit.regions[termIndex(Term::B)] = TauRange{0.0, 100.0}; break;
      case 8: s.fit.regions[termIndex(Term::K)] = TauRange{200.0, std::numeric_limits<double>::infinity()}; break;
      case 9: s.alpha = 0.01; break;
      case 10: s.fit.max_iterations = 3; break;
      case 11: s.display_units["gyro"] = "deg/s"; break;
      case 12: s.fit.gauss_markov = 3; break;  // several: stored as their number
      case 13: s.fit.gauss_markov = 2; s.fit.sinusoid = true; break;
    }
    EXPECT_TRUE(throughJson(s) == s) << "setting " << i;
  }
}

TEST(RecordJson, InvalidSettingsAreRejectedWithTheirPath) {
  auto read = [](const std::string& text) {
    auto v = json::parse(text);
    EXPECT_TRUE(v.ok()) << text;
    json::Reader r;
    settingsFromJson(r, *v, "project.analysis");
    return r.error();
  };
  const std::string ok = R"({"statistic":"oadev","tau_grid":"many","ci_level":0.683,"terms":["N","K"])";
  EXPECT_EQ(read(ok + "}"), "");
  EXPECT_NE(read(ok + R"(,"regions":{"K":[5,1]}})").find("project.analysis.regions.K"), std::string::npos);
  EXPECT_NE(read(ok + R"(,"regions":{"B":[1,5]}})").find("not fitted"), std::string::npos);
  EXPECT_EQ(read(ok + R"(,"regions":{"K":[200,"end"],"N":["start",1]}})"), "");
  EXPECT_NE(read(R"({"statistic":"xdev","tau_grid":"many","ci_level":0.683,"terms":["N"]})").find("statistic"), std::string::npos);
  EXPECT_NE(read(R"({"statistic":"oadev","tau_grid":"1,-2","ci_level":0.683,"terms":["N"]})").find("tau_grid"), std::string::npos);
  // The schema-1 project shape still reads (weighted_fit instead of method).
  EXPECT_EQ(read(ok + R"(,"weighted_fit":false,"regions":{"N":[0.01,1]}})"), "");
}

TEST(RecordJson, AnalysedRecordRoundTripsExactly) {
  AnalysisSettings settings = unusualSettings();
  settings.fit.method = FitMethod::Weighted;  // the paper's IWLS has no Gauss-Markov term
  auto rec = analyze(simulated(3), settings);
  ASSERT_TRUE(rec.ok()) << rec.error().toString();
  ImportOptions imp;
  imp.rate_hz = 50.0;
  imp.delimiter = ';';
  imp.time_unit = TimeUnit::Microseconds;
  imp.scales = {1.0, 0.5};
  rec->import = imp;
  rec->sources.push_back(SourceRecord{"/data/a \"quoted\".csv", std::string(64, 'a'), 1234, 100000, 50.0, 2000.0, {"line 3: ü"}, {}});
  // The per-axis spike / tail QA the reports' table shows (a NaN kurtosis: too short to tell).
  rec->sources[0].signal_shape = {AxisSignalShape{"gx", 3, {10, 20, 30}, 0.5, 4.25, 0.01, true},
                                  AxisSignalShape{"gy", 0, {}, 0.25, kNaN, 0.0, false}};
  ASSERT_EQ(rec->axes.size(), 6u);
  ASSERT_FALSE(rec->summary.empty());
  ASSERT_EQ(rec->tables.size(), 1u);
  // Three Gauss-Markov terms and a sinusoid on one axis (GM2, GM3 beside GM1, SIN1).
  rec->axes[1].gauss_markov = GaussMarkov{1e-4, 0.5};
  rec->axes[1].more_markov = {GaussMarkov{2e-5, 12.0}, GaussMarkov{3e-6, 400.0}};
  rec->axes[1].sinusoid = Sinusoid{5e-4, 0.75};
  const std::string text = resultsJson(*rec);
  EXPECT_NE(text.find("\"GM3\""), std::string::npos);
  auto back = parseResultsJson(text, "r.json");
  ASSERT_TRUE(back.ok()) << back.error().toString();
  for (const auto& d : compareRecords(*rec, *back, 100)) ADD_FAILURE() << d;
  // The block means the ramp-or-walk test reads (compared by compareRecords too).
  ASSERT_EQ(back->axes[0].blocks.means.size(), static_cast<std::size_t>(kRampOrWalkBlocks));
  EXPECT_EQ(back->axes[0].blocks.means, rec->axes[0].blocks.means);
  EXPECT_EQ(back->axes[0].blocks.length, rec->axes[0].blocks.length);
  {
    AnalysisRecord moved = *back;
    moved.axes[0].blocks.means[3] += 1e-12;
    bool said = false;
    for (const auto& d : compareRecords(moved, *rec, 100)) said = said || d.find("block means differ") != std::string::npos;
    EXPECT_TRUE(said);
  }
  EXPECT_TRUE(back->settings == rec->settings);
  ASSERT_TRUE(back->import.has_value());
  EXPECT_EQ(back->import->delimiter, ';');
  EXPECT_EQ(back->import->scales, imp.scales);
  EXPECT_EQ(back->sources[0].path, rec->sources[0].path);
  EXPECT_EQ(back->sources[0].warnings, rec->sources[0].warnings);
  ASSERT_EQ(back->sources[0].signal_shape.size(), 2u);
  EXPECT_EQ(back->sources[0].signal_shape[0].axis, "gx");
  EXPECT_EQ(back->sources[0].signal_shape[0].spike_lines, (std::vector<std::int64_t>{10, 20, 30}));
  EXPECT_EQ(back->sources[0].signal_shape[0].excess_kurtosis, 4.25);
  EXPECT_TRUE(back->sources[0].signal_shape[0].non_gaussian);
  EXPECT_TRUE(std::isnan(back->sources[0].signal_shape[1].excess_kurtosis));
  EXPECT_EQ(back->axes[3].run, "run 2");
  EXPECT_EQ(back->axes[3].params.size(), 2u);  // GM_sigma, GM_T
  EXPECT_EQ(back->notes, rec->notes);
  // Written again: the same text.
  EXPECT_EQ(resultsJson(*back), text);
  // The field names other tools read.
  auto doc = json::parse(text);
  ASSERT_TRUE(doc.ok());
  for (const char* key : {"schema_version", "session", "stat", "method", "alpha", "runs", "summary"})
    EXPECT_NE(doc->find(key), nullptr) << key;
  const json::Value& ax = doc->find("runs")->items()[0].find("axes")->items()[0];
  for (const char* key : {"axis", "unit", "coefficients", "tau_opt", "tau_opt_sigma", "tau_opt_lower_bound", "bias_var_min",
                          "bias_sigma_min", "bias_sigma_min_lower_bound", "closed_form", "reduced_chi2", "points", "ieee952",
                          "warnings"})
    EXPECT_NE(ax.find(key), nullptr) << key;
}

TEST(RecordJson, NewerOrOlderSchemasAreClearErrors) {
  AnalysisRecord rec;
  json::Value v = recordToJson(rec);
  v.set("schema_version", kResultsSchemaVersion + 1);
  auto newer = recordFromJson(v);
  ASSERT_FALSE(newer.ok());
  EXPECT_EQ(newer.error().code, ErrorCode::Format);
  EXPECT_NE(newer.error().message.find("newer"), std::string::npos);
  v.set("schema_version", 1);
  EXPECT_FALSE(recordFromJson(v).ok());
}

TEST(Json, ParserIsStrictAndLocatesErrors) {
  auto v = json::parse(R"({"a": [1, -2.5e3, true, false, null], "s": "x\"\\\/\n\u00fc\ud83d\ude00", "o": {}})");
  ASSERT_TRUE(v.ok()) << v.error().toString();
  EXPECT_EQ(v->find("a")->items()[1].asNumber(), -2500.0);
  EXPECT_EQ(v->find("s")->asString(), "x\"\\/\n\xc3\xbc\xf0\x9f\x98\x80");
  EXPECT_TRUE(v->find("o")->isObject());
  for (const char* bad : {"", "{", "[1,]", "{\"a\":1,}", "01", "1.", ".5", "+1", "1e", "nan", "\"\x01\"", "\"\\x\"", "[1] 2",
                          "{\"a\" 1}", "\"\\ud800\"", "1e999", "tru"}) {
    auto r = json::parse(bad, "f.json");
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.error().code, ErrorCode::Format);
    EXPECT_EQ(r.error().path, "f.json");
    EXPECT_NE(r.error().message.find("corrupt or truncated"), std::string::npos);
  }
  auto lined = json::parse("{\n  \"a\": 1,\n  \"b\": ]\n}");
  ASSERT_FALSE(lined.ok());
  EXPECT_EQ(lined.error().line, 3);
  EXPECT_EQ(lined.error().column, 8);
  // Deep nesting is refused, not a stack overflow.
  EXPECT_FALSE(json::parse(std::string(100000, '[')).ok());
}

TEST(Json, WriterIsExactAndReadsBack) {
  json::Value o = json::Value::object();
  o.set("third", 0.1 + 0.2).set("nan", std::nan("")).set("inf", std::numeric_limits<double>::infinity());
  o.set("big", std::int64_t{9007199254740991}).set("text", "tab\there").set("list", json::Value(json::Value::Array{1, "two", nullptr}));
  o.set("third", 1.0 / 3.0);  // replaced in place
  const std::string text = json::write(o);
  EXPECT_LT(text.find("third"), text.find("nan"));
  auto back = json::parse(text);
  ASSERT_TRUE(back.ok()) << text;
  EXPECT_EQ(back->find("third")->asNumber(), 1.0 / 3.0);
  EXPECT_TRUE(back->find("nan")->isNull());
  EXPECT_TRUE(back->find("inf")->isNull());
  EXPECT_EQ(back->find("big")->asNumber(), 9007199254740991.0);
  EXPECT_EQ(back->find("text")->asString(), "tab\there");
  EXPECT_EQ(json::write(*back), text);
  EXPECT_EQ(json::write(o, -1).find('\n'), std::string::npos);
}

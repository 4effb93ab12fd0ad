// One pipeline behind every door: the same inputs and settings through `analyze --json`,
// `report --json --project` and `run PROJECT --json` give the same record (coefficients, tau_opt,
// summaries, curves: compareRecords finds no difference), for the demo session, a fixture log,
// an explicit tau list with N,B,K,R, the Gauss-Markov term and regions with open ends.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "allanite/record_builder.hpp"
#include "allanite/record_json.hpp"
#include "cli/cli_run.hpp"
#include "cli/imu_fixture.hpp"

using allanite::AnalysisRecord;
using allanite::test::runCli;
using allanite::test::slurp;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  static const fs::path d = allanite::test::scratchDir("allanite-pipeline-test");
  return d;
}

const std::vector<std::string> kNoDisplay{"DISPLAY=", "WAYLAND_DISPLAY=", "QT_QPA_PLATFORM="};

AnalysisRecord readRecord(const fs::path& p) {
  auto r = allanite::parseResultsJson(slurp(p), p.string());
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().toString());
  return r.ok() ? *r : AnalysisRecord{};
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

class CliPipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    static const bool has_report = runCli({"--help"}).out.find("  report ") != std::string::npos;
    if (!has_report) GTEST_SKIP() << "allanite-cli was built without ALLANITE_BUILD_UI: no report/run commands";
  }

  // analyze, report --project + run: three records of the same analysis, compared number by number.
  void expectOneResult(const std::string& name, const std::vector<std::string>& options, const std::vector<std::string>& input) {
    const fs::path a = dir() / (name + "-analyze.json"), r = dir() / (name + "-report.json"),
                   j = dir() / (name + "-run.json"), p = dir() / (name + ".allanite");
    std::vector<std::string> analyze{"analyze"}, report{"report"};
    for (const auto& o : options) analyze.push_back(o), report.push_back(o);
    analyze.insert(analyze.end(), {"--json", a.string()});
    report.insert(report.end(), {"--json", r.string(), "--project", p.string()});
    for (const auto& i : input) analyze.push_back(i), report.push_back(i);
    auto ra = runCli(analyze);
    ASSERT_EQ(ra.exit_code, 0) << ra.err;
    auto rr = runCli(report, kNoDisplay);
    ASSERT_EQ(rr.exit_code, 0) << rr.err;
    auto rj = runCli({"run", p.string(), "--json", j.string()}, kNoDisplay);
    ASSERT_EQ(rj.exit_code, 0) << rj.err;
    EXPECT_NE(rj.err.find("identical to the stored ones"), std::string::npos) << rj.err;

    const AnalysisRecord x = readRecord(a), y = readRecord(r), z = readRecord(j);
    ASSERT_FALSE(x.axes.empty());
    EXPECT_TRUE(x.settings == y.settings);
    EXPECT_TRUE(y.settings == z.settings);
    const auto xy = allanite::compareRecords(x, y, 20), yz = allanite::compareRecords(y, z, 20);
    EXPECT_TRUE(xy.empty()) << "analyze vs report:\n" << joined(xy);
    EXPECT_TRUE(yz.empty()) << "report vs run:\n" << joined(yz);
    // Spelled out for the quantities the issue names: coefficients, tau_opt, summaries.
    for (std::size_t i = 0; i < x.axes.size() && i < z.axes.size(); ++i) {
      ASSERT_EQ(x.axes[i].terms.size(), z.axes[i].terms.size());
      for (std::size_t k = 0; k < x.axes[i].terms.size(); ++k) {
        const double u = x.axes[i].terms[k].coefficient.value, v = z.axes[i].terms[k].coefficient.value;
        EXPECT_TRUE((std::isnan(u) && std::isnan(v)) || u == v) << name << " axis " << i << " term " << k;
      }
      const double u = x.axes[i].bias.tau_opt.value, v = z.axes[i].bias.tau_opt.value;
      EXPECT_TRUE((std::isnan(u) && std::isnan(v)) || u == v) << name << " axis " << i << " tau_opt";
    }
    ASSERT_EQ(x.summary.size(), z.summary.size());
    for (std::size_t i = 0; i < x.summary.size(); ++i) {
      ASSERT_EQ(x.summary[i].stats.size(), z.summary[i].stats.size());
      for (std::size_t k = 0; k < x.summary[i].stats.size(); ++k) {
        EXPECT_EQ(x.summary[i].stats[k].quantity, z.summary[i].stats[k].quantity);
        EXPECT_EQ(x.summary[i].stats[k].values, z.summary[i].stats[k].values);
      }
    }
    // The project stores the results in the same document as analyze --json writes.
    EXPECT_NE(slurp(p).find("\"schema_version\": " + std::to_string(allanite::kResultsSchemaVersion)), std::string::npos);
  }

  static const fs::path& log() {
    static const fs::path p = [] {
      const fs::path f = dir() / "imu.csv";
      EXPECT_TRUE(allanite::test::writeImuLog(f, {}));
      return f;
    }();
    return p;
  }
  const std::vector<std::string> units{"--unit", "rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2"};
};

}  // namespace

TEST_F(CliPipeline, DemoSession) { expectOneResult("demo", {"--taus", "octave"}, {"--demo"}); }

TEST_F(CliPipeline, FixtureLog) {
  auto o = units;
  expectOneResult("log", o, {log().string()});
}

TEST_F(CliPipeline, ExplicitTausWithFourTerms) {
  auto o = units;
  o.insert(o.end(), {"--taus", "0.01,0.02,0.05,0.1,0.2,0.5,1,2,5,10,20,50,100,200,500", "--terms", "N,B,K,R", "--ci", "0.95"});
  expectOneResult("explicit", o, {log().string()});
}

TEST_F(CliPipeline, GaussMarkov) {
  auto o = units;
  o.insert(o.end(), {"--gauss-markov", "--taus", "many:10", "--alpha", "0.1"});
  expectOneResult("gm", o, {log().string()});
}

TEST_F(CliPipeline, RegionsWithOpenEnds) {
  auto o = units;
  o.insert(o.end(), {"--region", "K=200:end", "--region", "N=start:1", "--method", "paper", "--ci", "none"});
  expectOneResult("regions", o, {log().string()});
}

// The regression of issue 9: a project written with an open region bound reloads.
TEST_F(CliPipeline, ProjectWithOpenRegionReplays) {
  const fs::path p = dir() / "open.allanite";
  auto r = runCli({"report", "--region", "K=200:end", "--project", p.string(), "--unit", "rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2",
                   log().string()},
                  kNoDisplay);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto run = runCli({"run", p.string()}, kNoDisplay);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err.find("invalid project file"), std::string::npos) << run.err;
  EXPECT_NE(slurp(p).find("\"end\""), std::string::npos);
}

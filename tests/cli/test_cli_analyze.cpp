// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "cli/cli_run.hpp"
#include "core/json_reader.hpp"

using allanite::test::Json;
using allanite::test::JsonReader;
using allanite::test::runCli;
using allanite::test::slurp;

namespace {
std::string tmp(const std::string& name) {
  const auto dir = allanite::test::scratchDir("allanite-analyze-test");
  return (dir / name).string();
}

// A 3-hour 10 Hz log with N, B and K all visible.
std::string simulated(const std::string& name, const std::string& seed) {
  const auto path = tmp(name);
  auto r = runCli({"simulate", "--rate", "10", "--duration", "10800", "--axes", "x,y", "--N", "1e-3", "--B", "1e-4",
                   "--K", "3e-5", "--seed", seed, "-o", path});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return path;
}
}  // namespace

TEST(CliAnalyze, DemoPrintsTable2WithUnits) {
  auto r = runCli({"analyze", "--demo"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"Gemini CAS211/291-like accelerometer", "axis x [m/s^2]", "axis y", "axis z", "N [m/s/√s]",
                        "B [m/s²]", "K [m/s²/√s]", "τ_opt [s]", "σ_min [m/s²]", "run 1", "run 3", "mean",
                        "CI low (95 %)", "CI high (95 %)", "SD (1σ, run to run)"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(CliAnalyze, DemoJsonFollowsTheContract) {
  const auto out = tmp("demo.json");
  auto r = runCli({"analyze", "--demo", "--json", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = JsonReader::parse(slurp(out));
  ASSERT_TRUE(j.has_value());
  const Json& runs = (*j)["runs"];
  ASSERT_EQ(runs.arr.size(), 3u);
  const Json& ax = runs[0]["axes"][0];
  EXPECT_EQ(ax["axis"].str, "x");
  const Json& N = ax["coefficients"]["N"];
  ASSERT_EQ(N["identified"].type, Json::Type::Bool);
  EXPECT_TRUE(N["identified"].b);
  EXPECT_NEAR(N["value"].num / 1.07204e-3, 1.0, 0.01);  // the paper's run-1 X value
  EXPECT_GT(N["sigma"].num, 0.0);
  // An axis with a minimum reports sigma_min; one without (K not identified) only a lower bound,
  // never a value: the floor of the fitted terms is not the minimum of the sensor.
  int with_minimum = 0, without_minimum = 0;
  for (const Json& run : runs.arr) {
    for (const Json& a : run["axes"].arr) {
      if (a["tau_opt"].isNull()) {
        ++without_minimum;
        EXPECT_TRUE(a["bias_sigma_min"].isNull());
        EXPECT_TRUE(a["bias_var_min"].isNull());
        EXPECT_GT(a["bias_sigma_min_lower_bound"].num, 0.0);
      } else {
        ++with_minimum;
        EXPECT_GT(a["bias_sigma_min"].num, 0.0);
        EXPECT_NEAR(a["bias_var_min"].num, a["bias_sigma_min"].num * a["bias_sigma_min"].num, 1e-15);
        EXPECT_TRUE(a["bias_sigma_min_lower_bound"].isNull());
      }
    }
  }
  EXPECT_GT(with_minimum, 0);
  EXPECT_EQ(with_minimum + without_minimum, 9);
  EXPECT_FALSE(runs[0]["file"].str.empty());
  const Json& summary = (*j)["summary"];
  ASSERT_EQ(summary.arr.size(), 3u);
  EXPECT_EQ(summary[2]["axis"].str, "z");
  const Json& sN = summary[0]["N"];
  EXPECT_EQ(sN["n"].num, 3.0);
  EXPECT_LT(sN["ci_low"].num, sN["mean"].num);
  EXPECT_GT(sN["ci_high"].num, sN["mean"].num);
  EXPECT_GT(sN["sd"].num, 0.0);
  EXPECT_NEAR(sN["mean"].num / 1.05398e-3, 1.0, 0.02);  // Table 2 mean, X
  EXPECT_FALSE(summary[0]["tau_opt"].obj.empty());
  EXPECT_FALSE(summary[0]["bias_sigma_min"].obj.empty());
}

TEST(CliAnalyze, FilesAreRunsAndCoefficientsAreRecovered) {
  const auto a = simulated("r1.csv", "1"), b = simulated("r2.csv", "2");
  const auto out = tmp("files.json");
  auto r = runCli({"analyze", "--rate", "10", "--json", out, a, b});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = JsonReader::parse(slurp(out));
  ASSERT_TRUE(j.has_value());
  ASSERT_EQ((*j)["runs"].arr.size(), 2u);
  EXPECT_EQ((*j)["runs"][1]["file"].str, b);
  const Json& s = (*j)["summary"][1];
  EXPECT_EQ(s["axis"].str, "y");
  EXPECT_EQ(s["N"]["n"].num, 2.0);
  EXPECT_NEAR(s["N"]["mean"].num / 1e-3, 1.0, 0.02);
  const Json& ax = (*j)["runs"][0]["axes"][0];
  const Json& K = ax["coefficients"]["K"];
  ASSERT_TRUE(K["identified"].b);
  // One walk is a noisy realisation: only the order of magnitude is checked here
  // (recovery statistics are in test_fit_recovery); tau_opt must follow eq. 11 from the fit.
  EXPECT_GT(K["value"].num, 3e-5 / 5);
  EXPECT_LT(K["value"].num, 3e-5 * 5);
  const double N = ax["coefficients"]["N"]["value"].num;
  EXPECT_NEAR(ax["tau_opt"].num, std::sqrt(3.0) * N / K["value"].num, 1e-6 * ax["tau_opt"].num);
  EXPECT_TRUE(ax["closed_form"].b);
  // Text view, paper method and regions run too.
  auto t = runCli({"analyze", "--rate", "10", "--unit", "m/s^2", "--method", "paper", "--region", "K=100:end", "--region", "N=0:1",
                   "--terms", "N,B,K,Q", "--alpha", "0.1", a});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("Q [m/s]"), std::string::npos);
  EXPECT_NE(t.out.find("CI low (90 %)"), std::string::npos);
  EXPECT_NE(t.out.find("paper fit"), std::string::npos);
}

TEST(CliAnalyze, UsageAndInputErrors) {
  EXPECT_EQ(runCli({"analyze"}).exit_code, 1);
  EXPECT_EQ(runCli({"analyze", "--demo", "x.csv"}).exit_code, 1);
  EXPECT_EQ(runCli({"analyze", "--demo", "--method", "magic"}).exit_code, 1);
  EXPECT_EQ(runCli({"analyze", "--demo", "--region", "K=5:1"}).exit_code, 1);
  EXPECT_EQ(runCli({"analyze", "--demo", "--region", "Z=1:5"}).exit_code, 1);
  EXPECT_EQ(runCli({"analyze", "--demo", "--region", "R=1:5"}).exit_code, 1);  // R not fitted
  EXPECT_EQ(runCli({"analyze", "--demo", "--terms", "N,X"}).exit_code, 1);
  EXPECT_EQ(runCli({"analyze", "--demo", "--alpha", "1.5"}).exit_code, 1);
  EXPECT_EQ(runCli({"analyze", "--demo", "--stat", "tdev"}).exit_code, 1);
  auto r = runCli({"analyze", "--rate", "10", tmp("does-not-exist.csv")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("allanite: error:"), std::string::npos);
  EXPECT_EQ(runCli({"analyze", "--help"}).exit_code, 0);
}

// Issue 15 end to end: spike / kurtosis warnings in info (text and JSON), --spikes remove,
// compute --robust and the non_gaussian flag.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "cli/cli_run.hpp"

using allanite::test::runCli;
namespace fs = std::filesystem;

namespace {

// 20000 samples of N(0, 0.35) on "x" with spikes on lines 1003 and 15003 (data from line 2), and
// heavy-tailed noise on "y" (12 % of the samples 20 times wider).
fs::path spikyLog() {
  const fs::path d = allanite::test::scratchDir("allanite-spikes-test");
  const fs::path p = d / "spiky.csv";
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ofstream f(p);
  f << "x,y\n";
  char buf[64];
  for (int i = 0; i < 20000; ++i) {
    double x = 0.35 * n(rng), y = n(rng);
    if (u(rng) < 0.12) y *= 20.0;
    if (i == 1001) x = -17.0;
    if (i == 15001) x = 11.0;
    auto r = std::to_chars(buf, buf + sizeof buf, x);
    f.write(buf, r.ptr - buf);
    f << ',';
    r = std::to_chars(buf, buf + sizeof buf, y);
    f.write(buf, r.ptr - buf);
    f << '\n';
  }
  return p;
}

}  // namespace

TEST(CliSpikes, InfoWarnsWithCountsAndLines) {
  const fs::path log = spikyLog();
  auto r = runCli({"info", "--rate", "100", log.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[spikes] axis 'x': 2 spike(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("at line(s) 1003, 15003"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[kurtosis] axis 'y'"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[kurtosis] axis 'x'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("signal QA:   x: robust SD"), std::string::npos) << r.out;
  auto j = runCli({"info", "--json", "--rate", "100", log.string()});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_NE(j.out.find("\"code\":\"spikes\""), std::string::npos);
  EXPECT_NE(j.out.find("\"code\":\"kurtosis\""), std::string::npos);
  EXPECT_NE(j.out.find("\"spike_lines\":[1003,15003]"), std::string::npos) << j.out;
}

TEST(CliSpikes, RemoveListsEveryReplacedSample) {
  const fs::path log = spikyLog();
  auto r = runCli({"info", "--rate", "100", "--columns", "x", "--spikes", "remove", log.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("spike changes (2):"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("line 1003: x -17 -> "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("line 15003: x 11 -> "), std::string::npos) << r.out;
  auto bad = runCli({"info", "--rate", "100", "--spikes", "drop", log.string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--spikes must be keep, remove or split"), std::string::npos) << bad.err;
  auto badk = runCli({"info", "--rate", "100", "--spike-k", "2", log.string()});
  EXPECT_EQ(badk.exit_code, 1);
}

TEST(CliSpikes, ComputeRobustMarksItsCurvesAndFlagsNonGaussianPoints) {
  const fs::path log = spikyLog();
  auto r = runCli({"compute", "--rate", "100", "--columns", "y", "--robust", "--format", "json", log.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"robust\":true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"non_gaussian\":true"), std::string::npos) << r.out;
  auto c = runCli({"compute", "--rate", "100", "--columns", "y", "--robust", log.string()});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find(",1,0\n"), std::string::npos);  // a classic point flagged non-Gaussian
  EXPECT_NE(c.out.find(",0,1\n"), std::string::npos);  // a robust point
  auto bad = runCli({"compute", "--rate", "100", "--stat", "mdev", "--robust", log.string()});
  EXPECT_EQ(bad.exit_code, 1);
  auto bad2 = runCli({"compute", "--rate", "100", "--robust", "--streaming", log.string()});
  EXPECT_EQ(bad2.exit_code, 1);
}

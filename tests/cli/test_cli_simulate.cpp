// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli/cli_run.hpp"

using allanite::test::runCli;
using allanite::test::slurp;

namespace {
std::string tmp(const std::string& name) {
  const auto dir = allanite::test::scratchDir("allanite-sim-test");
  return (dir / name).string();
}
std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST(CliSimulate, WritesAHeaderAndOneRowPerSample) {
  const auto out = tmp("a.csv");
  auto r = runCli({"simulate", "--rate", "100", "--duration", "2", "--axes", "x,y,z", "--N", "1e-3",
                   "--B", "1e-4,2e-4,3e-4", "--offset", "0,0,9.80665", "--seed", "5", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto text = slurp(out);
  EXPECT_EQ(text.substr(0, 6), "x,y,z\n");
  EXPECT_EQ(lines(text), 201u);
  // Deterministic: the same seed gives the same bytes; another seed does not.
  const auto again = tmp("b.csv");
  ASSERT_EQ(runCli({"simulate", "--rate", "100", "--duration", "2", "--axes", "x,y,z", "--N", "1e-3", "--B",
                    "1e-4,2e-4,3e-4", "--offset", "0,0,9.80665", "--seed", "5", "-o", again}).exit_code, 0);
  EXPECT_EQ(slurp(again), text);
  ASSERT_EQ(runCli({"simulate", "--rate", "100", "--duration", "2", "--axes", "x,y,z", "--N", "1e-3", "--B",
                    "1e-4,2e-4,3e-4", "--offset", "0,0,9.80665", "--seed", "6", "-o", again}).exit_code, 0);
  EXPECT_NE(slurp(again), text);
}

TEST(CliSimulate, TimeColumnAndStdout) {
  auto r = runCli({"simulate", "--rate", "4", "--duration", "1", "--N", "0.1", "--time-column", "-o", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, 7), "time,x\n");
  EXPECT_NE(r.out.find("\n0.25,"), std::string::npos);
  EXPECT_EQ(lines(r.out), 5u);
}

TEST(CliSimulate, BadArgumentsAreUsageErrors) {
  const auto out = tmp("c.csv");
  EXPECT_EQ(runCli({"simulate", "--duration", "1", "-o", out}).exit_code, 1);  // no rate
  EXPECT_EQ(runCli({"simulate", "--rate", "0", "--duration", "1", "-o", out}).exit_code, 1);
  EXPECT_EQ(runCli({"simulate", "--rate", "10", "--duration", "1", "--N", "-1", "-o", out}).exit_code, 1);
  EXPECT_EQ(runCli({"simulate", "--rate", "10", "--duration", "1", "--N", "abc", "-o", out}).exit_code, 1);
  EXPECT_EQ(runCli({"simulate", "--rate", "10", "--duration", "1", "--axes", "x,y", "--N", "1,2,3", "-o", out}).exit_code, 1);
  EXPECT_EQ(runCli({"simulate", "--rate", "10", "--duration", "1"}).exit_code, 1);  // no -o
  EXPECT_EQ(runCli({"simulate", "--rate", "10", "--duration", "1", "--seed", "-3", "-o", out}).exit_code, 1);
  EXPECT_EQ(runCli({"simulate", "--rate", "10", "--duration", "0.05", "-o", out}).exit_code, 1);  // < 2 samples
  auto r = runCli({"simulate", "--rate", "10", "--duration", "1", "--frobnicate", "-o", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("allanite: error:"), std::string::npos);
  EXPECT_EQ(runCli({"simulate", "--help"}).exit_code, 0);
}

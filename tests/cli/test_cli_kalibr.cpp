// allanite-cli export-kalibr end to end: simulated IMU log -> imu.yaml, parsed back strictly.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include "cli/cli_run.hpp"
#include "cli/imu_fixture.hpp"

using allanite::test::runCli;
using allanite::test::slurp;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  static const fs::path d = allanite::test::scratchDir("allanite-kalibr-test");
  return d;
}

const fs::path& imuLog() {
  const fs::path& p = allanite::test::defaultImuLog("allanite-kalibr-test");
  EXPECT_FALSE(p.empty()) << "the IMU fixture log could not be written";
  return p;
}

// Strict flat-YAML reader (see tests/core/test_kalibr.cpp): every non-comment line is "key: scalar".
std::map<std::string, std::string> readYaml(const std::string& text) {
  std::map<std::string, std::string> kv;
  std::istringstream in(text);
  std::string line;
  const std::regex re(R"(^([a-z_]+): ([^ #]+)( +#.*)?$)");
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::smatch m;
    EXPECT_TRUE(std::regex_match(line, m, re)) << line;
    if (!m.empty()) {
      EXPECT_TRUE(kv.emplace(m[1], m[2]).second) << "duplicate " << m[1];
    }
  }
  return kv;
}

double num(const std::string& s) {
  static const std::regex yaml11(R"(^[-+]?([0-9][0-9_]*)?\.[0-9.]*([eE][-+][0-9]+)?$)");
  EXPECT_TRUE(std::regex_match(s, yaml11)) << s << " is not a YAML 1.1 float";
  double v = NAN;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

std::vector<std::string> baseArgs() {
  return {"export-kalibr", "--unit", "rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2", "--gyro-columns", "gx,gy,gz",
          "--accel-columns", "ax,ay,az", "--terms", "N,K"};
}

}  // namespace

TEST(CliKalibr, SimulatedLogGivesTheTrueNoiseParameters) {
  const fs::path out = dir() / "imu.yaml";
  auto args = baseArgs();
  args.insert(args.end(), {"-o", out.string(), "--rostopic", "/imu0/data", imuLog().string()});
  auto r = runCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string yaml = slurp(out);
  auto kv = readYaml(yaml);
  ASSERT_EQ(kv.size(), 6u) << yaml;
  const allanite::test::ImuTruth truth;
  // N is estimated to a few %, K (few clusters at long tau) to tens of %; max over 3 axes is biased up.
  EXPECT_NEAR(num(kv["gyroscope_noise_density"]), truth.gyro_n, 0.08 * truth.gyro_n);
  EXPECT_NEAR(num(kv["accelerometer_noise_density"]), truth.accel_n, 0.08 * truth.accel_n);
  EXPECT_NEAR(num(kv["gyroscope_random_walk"]), truth.gyro_k, 0.6 * truth.gyro_k);
  EXPECT_NEAR(num(kv["accelerometer_random_walk"]), truth.accel_k, 0.6 * truth.accel_k);
  EXPECT_EQ(num(kv["update_rate"]), 100.0);
  EXPECT_EQ(kv["rostopic"], "/imu0/data");
  // Provenance: the file and its SHA-256 in comments.
  EXPECT_NE(yaml.find("# data: " + imuLog().string() + " (sha256 "), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("200000 rows"), std::string::npos);
}

TEST(CliKalibr, OneAxisAndInflation) {
  const fs::path a = dir() / "axis.yaml", b = dir() / "inflated.yaml";
  auto args = baseArgs();
  args.insert(args.end(), {"--reduce", "y", "-o", a.string(), imuLog().string()});
  auto r1 = runCli(args);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  args = baseArgs();
  args.insert(args.end(), {"--reduce", "gy", "--inflate", "2.5", "-o", b.string(), imuLog().string()});
  auto r2 = runCli(args);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  auto ya = readYaml(slurp(a)), yb = readYaml(slurp(b));
  for (const char* k : {"gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
                        "accelerometer_random_walk"})
    EXPECT_NEAR(num(yb[k]), 2.5 * num(ya[k]), 1e-12 * num(yb[k])) << k;
  EXPECT_NE(slurp(a).find("accelerometer axis ay; gyroscope axis gy"), std::string::npos);
  EXPECT_NE(slurp(b).find("inflated by a factor 2.5"), std::string::npos);
}

TEST(CliKalibr, RefusesAnUndeterminedRandomWalk) {
  allanite::test::ImuTruth no_walk;
  no_walk.accel_k = 0.0;
  no_walk.duration_s = 300.0;
  const fs::path log = dir() / "no_walk.csv";
  ASSERT_TRUE(allanite::test::writeImuLog(log, no_walk, 9));
  const fs::path out = dir() / "refused.yaml";
  auto args = baseArgs();
  args.insert(args.end(), {"-o", out.string(), log.string()});
  auto r = runCli(args);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("accelerometer axis"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("undetermined"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliKalibr, UsageErrors) {
  auto r = runCli({"export-kalibr", "--gyro-columns", "gx", "-o", "x.yaml", imuLog().string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--accel-columns"), std::string::npos);
  auto args = baseArgs();
  args.insert(args.end(), {"--inflate", "-1", "-o", "x.yaml", imuLog().string()});
  EXPECT_EQ(runCli(args).exit_code, 1);
  args = baseArgs();
  args.insert(args.end(), {imuLog().string()});
  EXPECT_EQ(runCli(args).exit_code, 1);  // no -o
  auto bad_axis = runCli({"export-kalibr", "--gyro-columns", "gx,gq", "--accel-columns", "ax", "--columns",
                          "gx,ax", "-o", (dir() / "n.yaml").string(), imuLog().string()});
  EXPECT_EQ(bad_axis.exit_code, 1) << bad_axis.err;
  EXPECT_NE(bad_axis.err.find("gq"), std::string::npos) << bad_axis.err;
}

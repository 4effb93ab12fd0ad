// allanite-cli on a calibration log that is not static: info names the motion with its time range
// and line; --static-only cuts the run to its longest static stretch and says so.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "axis_noise.hpp"
#include "allanite/simulate.hpp"
#include "cli/cli_run.hpp"

using allanite::test::runCli;

namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// 120 s at 100 Hz; after 51 s the sensor turns about z for 3 s (30 deg/s).
std::string writeMovingLog() {
  const auto path = allanite::test::scratchDir("allanite-motion-test") / "moving.csv";
  allanite::SimulationSpec spec;
  spec.duration_s = 120.0;
  spec.axes = {"gyro_x", "gyro_y", "gyro_z"};
  spec.noise = {allanite::test::axisNoise(0.0, 6e-4, 7e-5, 0.0)};
  spec.unit = "rad/s";
  spec.seed = 5;
  allanite::Run run = *allanite::simulateRun(spec);
  for (std::size_t i = 5100; i < 5400; ++i) run.axes[2].data[i] += 30.0 * std::numbers::pi / 180.0;
  std::ofstream f(path);
  f << "time,gyro_x,gyro_y,gyro_z\n";
  char buf[128];
  for (std::size_t i = 0; i < run.axes[0].data.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.2f,%.9g,%.9g,%.9g\n", 0.01 * static_cast<double>(i), run.axes[0].data[i],
                  run.axes[1].data[i], run.axes[2].data[i]);
    f << buf;
  }
  return path.string();
}

}  // namespace

TEST(CliMotion, InfoWarnsWithTimeRangeAndLine) {
  const std::string log = writeMovingLog();
  auto r = runCli({"info", "--unit", "rad/s", log});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "[motion]")) << r.out;
  EXPECT_TRUE(has(r.out, "s (gyro_z")) << r.out;
  auto j = runCli({"info", "--json", "--unit", "rad/s", log});
  EXPECT_TRUE(has(j.out, "\"code\":\"motion\"")) << j.out;
}

TEST(CliMotion, StaticOnlyCutsAndSaysSo) {
  const std::string log = writeMovingLog();
  auto r = runCli({"info", "--json", "--static-only", "--unit", "rad/s", log});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "\"code\":\"static-only\"")) << r.out;
  auto c = runCli({"compute", "--static-only", "--unit", "rad/s", "--stat", "oadev", "--taus", "1", log});
  EXPECT_EQ(c.exit_code, 0) << c.err;
}

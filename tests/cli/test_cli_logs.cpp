// allanite-cli on binary logs: info lists topics, compute gives the CSV's numbers, analyze, report
// and export-kalibr (gyro/accel from the Imu message type; named columns for arrays) work on each
// bag format, HDF5 and MAT v7.3.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <filesystem>

#include "allanite/simulate.hpp"
#include "cli_run.hpp"
#include "imu_fixture.hpp"
#include "log_writers.hpp"

using allanite::test::runCli;
namespace fs = std::filesystem;

namespace {

// A 600 s, 100 Hz static IMU with white noise and rate random walk, in every format.
class CliLogs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = allanite::test::scratchDir("allanite-cli-logs");
    allanite::SimulationSpec s;
    s.rate_hz = 100.0;
    s.duration_s = 600.0;
    s.axes = {"a", "b", "c", "d", "e", "f"};
    allanite::AxisNoise n;
    n.N = 2e-4;
    n.K = 4e-5;
    s.noise = {n};
    s.seed = 3;
    auto run = allanite::simulateRun(s);
    ASSERT_TRUE(run.ok());
    allanite::test::ImuLog log;
    for (std::size_t i = 0; i < run->axes[0].data.size(); ++i) {
      log.t_ns.push_back(500000000000LL + static_cast<std::int64_t>(i) * 10000000);
      std::array<double, 6> v{};
      for (std::size_t k = 0; k < 6; ++k) v[k] = run->axes[k].data[i];
      log.v.push_back(v);
    }
    allanite::test::writeCsv(dir_ / "imu.csv", log);
    allanite::test::writeRos1Bag(dir_ / "imu.bag", log, "bz2");
    allanite::test::writeDb3(dir_ / "imu.db3", {{"/imu0", "sensor_msgs/msg/Imu", &log},
                                                {"/chatter", "std_msgs/msg/String", nullptr}});
    allanite::test::writeMcap(dir_ / "imu.mcap", log, "zstd");
    ASSERT_TRUE(allanite::test::writeMat73(dir_ / "imu.mat", log));
    ASSERT_TRUE(allanite::test::writeHdf5(dir_ / "imu.h5", log));
  }
  static fs::path dir_;
};
fs::path CliLogs::dir_;

// compute's CSV without the file column.
std::string numbersOf(const std::string& out) {
  std::string r;
  std::size_t p = 0;
  while (p < out.size()) {
    auto e = out.find('\n', p);
    if (e == std::string::npos) e = out.size();
    std::string line = out.substr(p, e - p);
    auto c = line.find(',');
    r += (c == std::string::npos ? line : line.substr(c)) + '\n';
    p = e + 1;
  }
  return r;
}

TEST_F(CliLogs, InfoListsTopics) {
  auto r = runCli({"info", (dir_ / "imu.db3").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("format:      ros2-db3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("* /imu0  sensor_msgs/msg/Imu, 60000 messages, 100 Hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/chatter  std_msgs/msg/String, 0 messages"), std::string::npos) << r.out;
  auto j = runCli({"info", "--json", (dir_ / "imu.bag").string()});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_NE(j.out.find("\"candidates\":[{\"name\":\"/imu\",\"type\":\"sensor_msgs/Imu\",\"count\":60000"),
            std::string::npos) << j.out;
}

TEST_F(CliLogs, InfoOnATopicOfAnotherTypeListsAndFails) {
  auto r = runCli({"info", "--topic", "/chatter", (dir_ / "imu.db3").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("imu.db3: topic /chatter is std_msgs/msg/String, not sensor_msgs/Imu"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("/imu0"), std::string::npos) << r.out;
}

TEST_F(CliLogs, ComputeGivesTheCsvNumbers) {
  auto csv = runCli({"compute", (dir_ / "imu.csv").string()});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  for (const char* f : {"imu.bag", "imu.db3", "imu.mcap"}) {
    auto r = runCli({"compute", (dir_ / f).string()});
    ASSERT_EQ(r.exit_code, 0) << f << ": " << r.err;
    EXPECT_EQ(numbersOf(r.out), numbersOf(csv.out)) << f;
  }
  for (const char* f : {"imu.mat", "imu.h5"}) {
    auto m = runCli({"compute", "--dataset", "gyro,accel", (dir_ / f).string()});
    ASSERT_EQ(m.exit_code, 0) << f << ": " << m.err;
    EXPECT_EQ(numbersOf(m.out), numbersOf(csv.out)) << f;
  }
}

TEST_F(CliLogs, ArraysThroughEveryCommand) {
  for (const char* f : {"imu.mat", "imu.h5"}) {
    SCOPED_TRACE(f);
    const std::string path = (dir_ / f).string();
    auto i = runCli({"info", path});
    ASSERT_EQ(i.exit_code, 0) << i.err;
    EXPECT_NE(i.out.find("gyro"), std::string::npos) << i.out;
    auto a = runCli({"analyze", "--dataset", "gyro,accel", "--json", path + ".json", path});
    EXPECT_EQ(a.exit_code, 0) << a.err;
    auto rep = runCli({"report", "--dataset", "gyro,accel", "--html", path + ".html", path});
    EXPECT_EQ(rep.exit_code, 0) << rep.err;
    EXPECT_TRUE(fs::exists(path + ".html"));
    auto k = runCli({"export-kalibr", "--dataset", "gyro,accel", "--gyro-columns", "gyro_x,gyro_y,gyro_z",
                     "--accel-columns", "accel_x,accel_y,accel_z", "-o", "-", path});
    ASSERT_EQ(k.exit_code, 0) << k.err;
    EXPECT_NE(k.out.find("gyroscope_noise_density"), std::string::npos) << k.out;
  }
}

TEST_F(CliLogs, AnalyzeReportAndKalibr) {
  for (const char* f : {"imu.bag", "imu.db3", "imu.mcap"}) {
    SCOPED_TRACE(f);
    auto a = runCli({"analyze", "--json", (dir_ / (std::string(f) + ".json")).string(), (dir_ / f).string()});
    EXPECT_EQ(a.exit_code, 0) << a.err;
    auto rep = runCli({"report", "--html", (dir_ / (std::string(f) + ".html")).string(), (dir_ / f).string()});
    EXPECT_EQ(rep.exit_code, 0) << rep.err;
    EXPECT_TRUE(fs::exists(dir_ / (std::string(f) + ".html")));
    auto k = runCli({"export-kalibr", "-o", "-", (dir_ / f).string()});
    ASSERT_EQ(k.exit_code, 0) << k.err;
    EXPECT_NE(k.out.find("gyroscope_noise_density"), std::string::npos) << k.out;
    EXPECT_NE(k.out.find("accelerometer_random_walk"), std::string::npos) << k.out;
    EXPECT_NE(k.out.find(std::string("rostopic: ") + (std::string(f) == "imu.db3" ? "/imu0" : "/imu")),
              std::string::npos) << k.out;
  }
}

TEST_F(CliLogs, ColumnsPickAxesOfATopic) {
  auto r = runCli({"compute", "--columns", "gyro_z", (dir_ / "imu.mcap").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(",gyro_z,"), std::string::npos);
  EXPECT_EQ(r.out.find(",gyro_x,"), std::string::npos);
  auto bad = runCli({"compute", "--columns", "mag_x", (dir_ / "imu.mcap").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("no axis 'mag_x' in topic /imu"), std::string::npos) << bad.err;
}

}  // namespace

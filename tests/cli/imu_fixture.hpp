// A simulated 6-axis static IMU log (gyro rad/s, accel m/s^2) with known white noise N and rate
// random walk K, written as CSV with a time column: the fixture of the end-to-end CLI tests.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <charconv>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "allanite/simulate.hpp"
#include "scratch_dir.hpp"

namespace allanite::test {

struct ImuTruth {
  double gyro_n = 2.0e-4, gyro_k = 4.0e-6;    // rad/s/sqrt(Hz), rad/s^2/sqrt(Hz)
  double accel_n = 1.5e-3, accel_k = 3.0e-5;  // m/s^2/sqrt(Hz), m/s^3/sqrt(Hz)
  double rate_hz = 100.0;
  double duration_s = 2000.0;
};

// Writes the log and returns false on failure. accel_k = 0 gives an accelerometer without random walk.
inline bool writeImuLog(const std::filesystem::path& path, const ImuTruth& t, std::uint64_t seed = 5) {
  SimulationSpec g;
  g.rate_hz = t.rate_hz;
  g.duration_s = t.duration_s;
  g.axes = {"gx", "gy", "gz"};
  g.unit = "rad/s";
  AxisNoise gn;
  gn.N = t.gyro_n;
  gn.K = t.gyro_k;
  g.noise = {gn};
  g.seed = seed;
  SimulationSpec a = g;
  a.axes = {"ax", "ay", "az"};
  a.unit = "m/s^2";
  AxisNoise an;
  an.N = t.accel_n;
  an.K = t.accel_k;
  a.noise = {an};
  a.seed = seed + 100;
  auto gr = simulateRun(g);
  auto ar = simulateRun(a);
  if (!gr || !ar) return false;
  std::ofstream out(path, std::ios::binary);
  out << "time,gx,gy,gz,ax,ay,az\n";
  const std::size_t n = gr->axes[0].data.size();
  char buf[64];
  std::string line;
  for (std::size_t i = 0; i < n; ++i) {
    line.clear();
    auto r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(i) / t.rate_hz);
    line.append(buf, r.ptr);
    for (const Run* run : {&*gr, &*ar}) {
      for (const auto& axis : run->axes) {
        line += ',';
        r = std::to_chars(buf, buf + sizeof buf, axis.data[i] + (&axis == &ar->axes[2] ? 9.80665 : 0.0));
        line.append(buf, r.ptr);
      }
    }
    line += '\n';
    out << line;
  }
  return static_cast<bool>(out);
}

// The default IMU log (ImuTruth{}) in scratchDir(prefix), written once per test process.
inline const std::filesystem::path& defaultImuLog(const std::string& prefix) {
  static const std::filesystem::path p = [&] {
    std::filesystem::path f = scratchDir(prefix) / "imu.csv";
    if (!writeImuLog(f, {})) f.clear();
    return f;
  }();
  return p;
}

}  // namespace allanite::test

// A real-shaped 6-axis IMU log for UI tests and screenshots: gyro gx, gy, gz in deg/s and accel
// ax, ay, az in g (simulated, fixed seed), with a time column, written with to_chars.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QtGlobal>
#include <string>

#include "axis_noise.hpp"
#include "csv_text.hpp"
#include "allanite/import.hpp"
#include "allanite/simulate.hpp"

namespace allanite::test {

// Writes `path`; `duration_s` at `rate_hz`. Gyro: N = 3e-3 °/s·√s, B = 4e-4 °/s, K = 2e-5 °/s/√s;
// accel: N = 1e-4 g·√s, B = 2e-5 g, K = 1e-6 g/√s (az carries 1 g).
inline void writeImuLog(const QString& path, std::uint64_t seed, double rate_hz = 50.0, double duration_s = 400.0) {
  SimulationSpec gyro;
  gyro.rate_hz = rate_hz;
  gyro.duration_s = duration_s;
  gyro.axes = {"gx", "gy", "gz"};
  gyro.noise = {allanite::test::axisNoise(0.0, 3e-3, 4e-4, 2e-5, 0.0, 0.05)};
  gyro.seed = seed;
  gyro.unit = "deg/s";
  SimulationSpec accel = gyro;
  accel.axes = {"ax", "ay", "az"};
  accel.noise = {allanite::test::axisNoise(0.0, 1e-4, 2e-5, 1e-6),
                 allanite::test::axisNoise(0.0, 1e-4, 2e-5, 1e-6),
                 allanite::test::axisNoise(0.0, 1e-4, 2e-5, 1e-6, 0.0, 1.0)};
  accel.seed = seed + 1000;
  accel.unit = std::string(1, 'g');  // not = "g": GCC 12 warns falsely (-Wrestrict, PR 105329)
  auto g = simulateRun(gyro);
  auto a = simulateRun(accel);
  if (!g || !a) qFatal("simulateRun failed");
  CsvText csv("time,gx,gy,gz,ax,ay,az");
  for (std::int64_t i = 0; i < g->axes[0].size(); ++i) {
    csv.put(static_cast<double>(i) / rate_hz);
    for (const Axis* axes : {g->axes.data(), a->axes.data()})
      for (int k = 0; k < 3; ++k) csv.put(axes[k].data[static_cast<std::size_t>(i)]);
    csv.endRow();
  }
  if (!csv.save(path)) qFatal("cannot write the IMU fixture");
}

// The import options of writeImuLog's columns: deg/s and g, converted to rad/s and m/s².
inline ImportOptions imuImportOptions() {
  ImportOptions o;
  o.units = {"deg/s", "deg/s", "deg/s", "g", "g", "g"};
  return o;
}

}  // namespace allanite::test

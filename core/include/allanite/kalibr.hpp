// Kalibr imu.yaml: the IMU noise parameters that Kalibr and most VIO/VINS tools read.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "allanite/error.hpp"

namespace allanite {

// The two noise-model terms of one axis, in SI continuous-time units. A term that the fit did
// not determine is NaN (or <= 0).
struct KalibrAxisNoise {
  std::string axis;   // axis name, e.g. "gx"
  std::string unit;   // unit of the rate data: "rad/s" (gyro) or "m/s^2" (accel); "" = not checked
  // N, white rate noise (ARW/VRW): rad/s/√Hz = rad/√s (gyro), m/s²/√Hz = m/s/√s (accel).
  double noise_density = std::numeric_limits<double>::quiet_NaN();
  // K, rate random walk (bias random walk): rad/s²/√Hz (gyro), m/s³/√Hz (accel).
  double random_walk = std::numeric_limits<double>::quiet_NaN();
};

enum class KalibrReduce { Max, Mean, Axis };

struct KalibrOptions {
  std::string rostopic = "/imu0";
  double update_rate = 0.0;           // Hz, must be > 0
  KalibrReduce reduce = KalibrReduce::Max;
  // For KalibrReduce::Axis: an axis name of either list (its position is used in both),
  // "x"/"y"/"z" (positions 1-3), or a 1-based position.
  std::string axis;
  double inflate = 1.0;               // multiplies every value (conservative tuning); > 0
  std::vector<std::string> comments;  // provenance lines, written as "# ..." at the top
};

// The four values that go into the file, with the axes each came from.
struct KalibrValues {
  double accelerometer_noise_density = 0.0;
  double accelerometer_random_walk = 0.0;
  double gyroscope_noise_density = 0.0;
  double gyroscope_random_walk = 0.0;
  std::string accel_source;  // e.g. "max over ax, ay, az" or "axis ay"
  std::string gyro_source;
};

// Reduces the per-axis terms to the four Kalibr values. Fails with ErrorCode::Usage on bad options
// (empty lists, unknown axis, update_rate or inflate <= 0, bad topic) and ErrorCode::Computation
// naming the axis and term when a term that would enter the file is undetermined or <= 0.
Result<KalibrValues> reduceKalibr(const std::vector<KalibrAxisNoise>& gyro, const std::vector<KalibrAxisNoise>& accel,
                                  const KalibrOptions& options);

// The imu.yaml text (numbers in YAML 1.1 float syntax, which PyYAML, and so Kalibr, reads as
// floats: always a '.' and a signed exponent). Same failures as reduceKalibr().
Result<std::string> writeKalibrYaml(const std::vector<KalibrAxisNoise>& gyro,
                                    const std::vector<KalibrAxisNoise>& accel, const KalibrOptions& options);

}  // namespace allanite

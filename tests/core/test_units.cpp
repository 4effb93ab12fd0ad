// SPDX-License-Identifier: GPL-3.0-or-later
// Conversions checked against worked datasheet figures.
#include <gtest/gtest.h>

#include <numbers>

#include "allanite/units.hpp"

using namespace allanite;

namespace {
double fromUnit(SensorKind k, Quantity q, std::string_view label, double v) {
  auto u = findDisplayUnit(k, q, label);
  EXPECT_TRUE(u.has_value()) << label;
  return u ? fromDisplay(v, *u) : 0.0;
}
constexpr double kPi = std::numbers::pi;
}  // namespace

TEST(Units, GyroAngleRandomWalk) {
  // ARW 0.1 deg/sqrt(h) = 0.1 (pi/180) / 60 rad/sqrt(s).
  EXPECT_NEAR(fromUnit(SensorKind::Gyro, Quantity::N, "°/√h", 0.1), 0.1 * (kPi / 180) / 60, 1e-18);
  EXPECT_NEAR(fromUnit(SensorKind::Gyro, Quantity::N, "deg/sqrt(h)", 0.1), 2.908882e-5, 1e-11);
  // Noise density 0.005 deg/s/sqrt(Hz) = 0.3 deg/sqrt(h) (x 60).
  const double nd = fromUnit(SensorKind::Gyro, Quantity::N, "°/s/√Hz", 0.005);
  EXPECT_NEAR(toDisplay(nd, *findDisplayUnit(SensorKind::Gyro, Quantity::N, "°/√h")), 0.3, 1e-12);
}

TEST(Units, GyroBiasInstabilityAndRateRandomWalk) {
  // 10 deg/h = 10 pi / (180 * 3600) rad/s = 4.8481e-5 rad/s.
  EXPECT_NEAR(fromUnit(SensorKind::Gyro, Quantity::B, "°/h", 10.0), 4.84813681e-5, 1e-12);
  // RRW 1 deg/h/sqrt(h) = pi/180/3600/60 rad/s/sqrt(s).
  EXPECT_NEAR(fromUnit(SensorKind::Gyro, Quantity::K, "°/h/√h", 1.0), kPi / 180 / 3600 / 60, 1e-20);
  // Rate ramp 1 deg/h^2 = pi/180/3600^2 rad/s^2.
  EXPECT_NEAR(fromUnit(SensorKind::Gyro, Quantity::R, "°/h²", 1.0), kPi / 180 / 3600 / 3600, 1e-22);
}

TEST(Units, AccelerometerVelocityRandomWalkAndNoiseDensity) {
  // VRW 0.02 m/s/sqrt(h) = 0.02/60 m/s/sqrt(s).
  EXPECT_NEAR(fromUnit(SensorKind::Accelerometer, Quantity::N, "m/s/√h", 0.02), 0.02 / 60, 1e-18);
  // ADXL355-like 25 ug/sqrt(Hz) = 25e-6 * 9.80665 m/s^2/sqrt(Hz) = 0.0147 m/s/sqrt(h).
  const double n = fromUnit(SensorKind::Accelerometer, Quantity::N, "µg/√Hz", 25.0);
  EXPECT_NEAR(n, 25e-6 * 9.80665, 1e-18);
  EXPECT_NEAR(toDisplay(n, *findDisplayUnit(SensorKind::Accelerometer, Quantity::N, "m/s/√h")), 0.01470998, 1e-8);
  EXPECT_NEAR(fromUnit(SensorKind::Accelerometer, Quantity::N, "ug/sqrt(Hz)", 25.0), n, 1e-18);
}

TEST(Units, AccelerometerBiasAndRandomWalk) {
  EXPECT_DOUBLE_EQ(fromUnit(SensorKind::Accelerometer, Quantity::B, "µg", 20.0), 20e-6 * 9.80665);
  EXPECT_DOUBLE_EQ(fromUnit(SensorKind::Accelerometer, Quantity::Rate, "g", 1.0), 9.80665);
  EXPECT_DOUBLE_EQ(fromUnit(SensorKind::Accelerometer, Quantity::Rate, "mg", 1.0), 9.80665e-3);
  // K 60 ug/sqrt(h) = 1 ug/sqrt(s) = 9.80665e-6 m/s^2/sqrt(s).
  EXPECT_NEAR(fromUnit(SensorKind::Accelerometer, Quantity::K, "µg/√h", 60.0), 9.80665e-6, 1e-20);
  // 1 m/s^2.5 = 3600^1.5 m/s/h^1.5.
  EXPECT_NEAR(fromUnit(SensorKind::Accelerometer, Quantity::K, "m/s/h^1.5", 216000.0), 1.0, 1e-15);
}

TEST(Units, SiLabelsAndHeaders) {
  EXPECT_EQ(sensorKindForUnit("m/s^2"), SensorKind::Accelerometer);
  EXPECT_EQ(sensorKindForUnit("rad/s"), SensorKind::Gyro);
  EXPECT_EQ(sensorKindForUnit("V"), SensorKind::Generic);
  EXPECT_EQ(siLabel(Quantity::N, "m/s^2"), "m/s/√s");
  EXPECT_EQ(siLabel(Quantity::K, "rad/s"), "rad/s/√s");
  EXPECT_EQ(siLabel(Quantity::N, "V"), "V·√s");
  EXPECT_EQ(siLabel(Quantity::Q, "V"), "V·s");
  EXPECT_EQ(header("N", "m/s/√h"), "N [m/s/√h]");
  for (auto k : {SensorKind::Accelerometer, SensorKind::Gyro})
    for (auto q : {Quantity::Rate, Quantity::Q, Quantity::N, Quantity::B, Quantity::K, Quantity::R, Quantity::Time}) {
      const auto list = displayUnits(k, q);
      ASSERT_FALSE(list.empty());
      EXPECT_EQ(list.front().per_si, 1.0);  // SI first
      for (const auto& u : list) EXPECT_FALSE(u.label.empty());
    }
  EXPECT_FALSE(findDisplayUnit(SensorKind::Gyro, Quantity::N, "furlong"));
}

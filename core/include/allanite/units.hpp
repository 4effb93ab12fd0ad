// Display and export units for accelerometers and gyros; SI inside (g0 = 9.80665 m/s^2 exactly).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "allanite/noise_model.hpp"

namespace allanite {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2, exact (CGPM 1901)

enum class SensorKind { Accelerometer, Gyro, Generic };
// "m/s^2" (or m/s², m/s2) -> Accelerometer, "rad/s" -> Gyro, anything else -> Generic.
SensorKind sensorKindForUnit(std::string_view si_unit);

// What a number is: the sensor output (and B), a noise coefficient, or an averaging time.
enum class Quantity { Rate, Q, N, B, K, R, Time };
Quantity quantityOf(Term term);

// display value = SI value * per_si. label is UTF-8 for table headers, e.g. "°/√h".
struct DisplayUnit {
  std::string_view label;
  double per_si = 1.0;
};

// The units offered for a quantity; the first is SI. Generic sensors get {} (use siLabel).
std::span<const DisplayUnit> displayUnits(SensorKind kind, Quantity quantity);
// Finds a unit by its label (exact UTF-8 match, or the ASCII spelling: "deg/sqrt(h)", "ug/sqrt(Hz)" ...).
std::optional<DisplayUnit> findDisplayUnit(SensorKind kind, Quantity quantity, std::string_view label);

// The SI unit label of a quantity for an axis whose samples are in `base_unit`
// (e.g. N for "m/s^2" is "m/s/√s"; for a generic unit U it is "U·√s").
std::string siLabel(Quantity quantity, std::string_view base_unit);

inline double toDisplay(double value_si, const DisplayUnit& unit) { return value_si * unit.per_si; }
inline double fromDisplay(double value, const DisplayUnit& unit) { return value / unit.per_si; }

// "N [m/s/√h]": a table header with its unit.
std::string header(std::string_view name, std::string_view unit_label);

}  // namespace allanite

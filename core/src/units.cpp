// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/units.hpp"

#include <array>
#include <numbers>

namespace allanite {
namespace {

constexpr double g0 = kStandardGravity;
constexpr double kDeg = 180.0 / std::numbers::pi;  // degrees per radian
constexpr double kSqrtHour = 60.0;                 // sqrt(3600 s)

// Accelerometer (SI: m/s^2).
constexpr DisplayUnit kAccRate[] = {{"m/s²", 1.0}, {"g", 1.0 / g0}, {"mg", 1e3 / g0}, {"µg", 1e6 / g0}};
constexpr DisplayUnit kAccN[] = {{"m/s/√s", 1.0},      {"m/s/√h", kSqrtHour}, {"µg/√Hz", 1e6 / g0},
                                 {"mg/√Hz", 1e3 / g0}, {"g/√Hz", 1.0 / g0}};
constexpr DisplayUnit kAccK[] = {{"m/s²/√s", 1.0},         {"m/s²/√h", kSqrtHour},
                                 {"µg/√s", 1e6 / g0},      {"µg/√h", kSqrtHour * 1e6 / g0},
                                 {"mg/√h", kSqrtHour * 1e3 / g0}, {"m/s/h^1.5", 216000.0}};
constexpr DisplayUnit kAccQ[] = {{"m/s", 1.0}, {"mm/s", 1e3}, {"µg·s", 1e6 / g0}};
constexpr DisplayUnit kAccR[] = {{"m/s³", 1.0}, {"µg/s", 1e6 / g0}, {"µg/h", 3600.0 * 1e6 / g0}, {"m/s/h²", 3600.0 * 3600.0}};
// Gyro (SI: rad/s).
constexpr DisplayUnit kGyroRate[] = {{"rad/s", 1.0}, {"°/s", kDeg}, {"°/h", kDeg * 3600.0}};
constexpr DisplayUnit kGyroN[] = {{"rad/√s", 1.0},      {"rad/s/√Hz", 1.0},         {"°/√h", kDeg * kSqrtHour},
                                  {"°/√s", kDeg},       {"°/h/√Hz", kDeg * 3600.0}, {"°/s/√Hz", kDeg}};
constexpr DisplayUnit kGyroK[] = {{"rad/s/√s", 1.0}, {"°/h/√h", kDeg * 3600.0 * kSqrtHour}, {"°/s/√s", kDeg},
                                  {"°/s/√h", kDeg * kSqrtHour}};
constexpr DisplayUnit kGyroQ[] = {{"rad", 1.0}, {"µrad", 1e6}, {"°", kDeg}, {"arcsec", kDeg * 3600.0}};
constexpr DisplayUnit kGyroR[] = {{"rad/s²", 1.0}, {"°/s²", kDeg}, {"°/h²", kDeg * 3600.0 * 3600.0}};
constexpr DisplayUnit kTime[] = {{"s", 1.0}, {"min", 1.0 / 60.0}, {"h", 1.0 / 3600.0}};

// ASCII spellings accepted by findDisplayUnit.
std::string asciiOf(std::string_view label) {
  std::string out;
  for (std::size_t i = 0; i < label.size();) {
    auto take = [&](std::string_view utf8, std::string_view ascii) {
      if (label.substr(i, utf8.size()) == utf8) {
        out += ascii;
        i += utf8.size();
        return true;
      }
      return false;
    };
    if (take("√", "sqrt") || take("µ", "u") || take("°", "deg") || take("²", "^2") || take("³", "^3") || take("·", "*"))
      continue;
    out += label[i++];
  }
  return out;
}

std::string normaliseAscii(std::string_view s) {
  // "sqrt(h)" -> "sqrth" so that both "sqrt(h)" and "sqrth" match.
  std::string out;
  for (char c : s)
    if (c != '(' && c != ')' && c != ' ') out += c;
  return out;
}

}  // namespace

SensorKind sensorKindForUnit(std::string_view u) {
  if (u == "m/s^2" || u == "m/s²" || u == "m/s2" || u == "m s^-2") return SensorKind::Accelerometer;
  if (u == "rad/s" || u == "rad s^-1") return SensorKind::Gyro;
  return SensorKind::Generic;
}

Quantity quantityOf(Term term) {
  switch (term) {
    case Term::Q: return Quantity::Q;
    case Term::N: return Quantity::N;
    case Term::B: return Quantity::B;
    case Term::K: return Quantity::K;
    case Term::R: return Quantity::R;
  }
  return Quantity::Rate;
}

std::span<const DisplayUnit> displayUnits(SensorKind kind, Quantity q) {
  if (q == Quantity::Time) return kTime;
  if (kind == SensorKind::Accelerometer) {
    switch (q) {
      case Quantity::Rate: case Quantity::B: return kAccRate;
      case Quantity::N: return kAccN;
      case Quantity::K: return kAccK;
      case Quantity::Q: return kAccQ;
      case Quantity::R: return kAccR;
      default: break;
    }
  }
  if (kind == SensorKind::Gyro) {
    switch (q) {
      case Quantity::Rate: case Quantity::B: return kGyroRate;
      case Quantity::N: return kGyroN;
      case Quantity::K: return kGyroK;
      case Quantity::Q: return kGyroQ;
      case Quantity::R: return kGyroR;
      default: break;
    }
  }
  return {};
}

std::optional<DisplayUnit> findDisplayUnit(SensorKind kind, Quantity quantity, std::string_view label) {
  const std::string want = normaliseAscii(asciiOf(label));
  for (const auto& u : displayUnits(kind, quantity))
    if (u.label == label || normaliseAscii(asciiOf(u.label)) == want) return u;
  return std::nullopt;
}

std::string siLabel(Quantity quantity, std::string_view base_unit) {
  const SensorKind kind = sensorKindForUnit(base_unit);
  if (kind != SensorKind::Generic || quantity == Quantity::Time) return std::string(displayUnits(kind, quantity).front().label);
  const std::string u(base_unit.empty() ? "U" : base_unit);
  switch (quantity) {
    case Quantity::Rate: case Quantity::B: return u;
    case Quantity::N: return u + "·√s";
    case Quantity::K: return u + "/√s";
    case Quantity::Q: return u + "·s";
    case Quantity::R: return u + "/s";
    case Quantity::Time: return "s";
  }
  return u;
}

std::string header(std::string_view name, std::string_view unit_label) {
  return std::string(name) + " [" + std::string(unit_label) + "]";
}

}  // namespace allanite

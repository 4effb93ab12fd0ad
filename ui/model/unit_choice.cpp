// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/unit_choice.hpp"

#include <vector>

namespace allanite::ui {
namespace {

QString fromView(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size())); }

// A vector, not an initializer_list: the list's array would not outlive the return.
std::vector<const char*> preferred(SensorKind kind, Quantity q) {
  if (kind == SensorKind::Accelerometer) {
    switch (q) {
      case Quantity::Rate: case Quantity::B: return {"µg", "ug"};
      case Quantity::N: return {"µg/√Hz", "ug/sqrt(Hz)"};
      case Quantity::K: return {"µg/√h", "ug/sqrt(h)"};
      default: return {};
    }
  }
  if (kind == SensorKind::Gyro) {
    switch (q) {
      case Quantity::Rate: case Quantity::B: return {"°/h", "deg/h"};
      case Quantity::N: return {"°/√h", "deg/sqrt(h)"};
      case Quantity::K: return {"°/h/√h", "deg/h/sqrt(h)"};
      default: return {};
    }
  }
  return {};
}

}  // namespace

UnitChoice displayUnitFor(const std::string& si_unit, Quantity quantity, bool datasheet) {
  const SensorKind kind = sensorKindForUnit(si_unit);
  UnitChoice si{fromView(siLabel(quantity, si_unit)), 1.0};
  if (!datasheet || kind == SensorKind::Generic) return si;
  for (const char* label : preferred(kind, quantity))
    if (auto u = findDisplayUnit(kind, quantity, label)) return {fromView(u->label), u->per_si};
  const auto units = displayUnits(kind, quantity);
  if (units.size() > 1) return {fromView(units[1].label), units[1].per_si};
  return si;
}

}  // namespace allanite::ui

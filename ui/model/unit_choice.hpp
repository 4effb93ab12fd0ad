// Display units for tables: SI or datasheet units (µg/√Hz, °/√h, ...) from core's units table.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <string>

#include "allanite/units.hpp"

namespace allanite::ui {

struct UnitChoice {
  QString label;        // e.g. "µg/√Hz"
  double per_si = 1.0;  // display = SI × per_si
};

// The unit to show `quantity` in for an axis whose SI unit is `si_unit`. Datasheet units:
// accelerometers µg, µg/√Hz, µg/√h; gyros °/h, °/√h, °/h/√h (else the first non-SI unit offered).
UnitChoice displayUnitFor(const std::string& si_unit, Quantity quantity, bool datasheet);

}  // namespace allanite::ui

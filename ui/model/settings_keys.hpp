// Every QSettings key the workbench reads or writes, in one place (tests reset them in test mode).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QLatin1String>

namespace allanite::ui::settings_key {

inline constexpr QLatin1String kTheme{"theme"};                  // "system" | "light" | "dark"
inline constexpr QLatin1String kLanguage{"language"};            // "system" | "en" | "uk"
inline constexpr QLatin1String kUnits{"units"};                  // "si" | "datasheet"
inline constexpr QLatin1String kExportScale{"export/scale"};     // PNG scale factor
inline constexpr QLatin1String kRecentFiles{"recentFiles"};      // file sets, one entry per set ('\n'-joined paths)
inline constexpr QLatin1String kOpenFolder{"folders/open"};
inline constexpr QLatin1String kExportFolder{"folders/export"};
inline constexpr QLatin1String kWindowGeometry{"window/geometry"};
inline constexpr QLatin1String kWindowState{"window/state"};
inline constexpr QLatin1String kSpikePolicy{"import/spikePolicy"};  // "keep" | "remove" | "split" (core spikePolicyName)
inline constexpr QLatin1String kSpikeK{"import/spikeK"};            // spike threshold k, robust SD

inline constexpr QLatin1String kUnitsDatasheet{"datasheet"};
inline constexpr QLatin1String kUnitsSi{"si"};

}  // namespace allanite::ui::settings_key

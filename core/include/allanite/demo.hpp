// The built-in demo session: a Gemini CAS211/291-like accelerometer (Rudyk, Table 2).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"
#include "allanite/simulate.hpp"

namespace allanite {

inline constexpr std::string_view kDemoSessionName = "Gemini CAS211/291-like accelerometer";
inline constexpr int kDemoRuns = 3;
inline constexpr int kDemoAxes = 3;
inline constexpr double kDemoRateHz = 100.0;
inline constexpr double kDemoDurationS = 3.0 * 3600.0;

// The paper's per-run Table 2 values in SI: [run][axis] with axes x, y, z;
// N in m/s/sqrt(s), B in m/s^2, K in m/s^2/sqrt(s) (Q = R = 0), plus a static offset.
const std::array<std::array<AxisNoise, kDemoAxes>, kDemoRuns>& demoNoise();

// The simulation specs of the three runs (fixed seeds, 3 h at 100 Hz, axes x, y, z, m/s^2).
std::vector<SimulationSpec> demoSpecs();

// Simulates the demo session deterministically (identical on every call). Only fails on cancel.
Result<Session> makeDemoSession(const ProgressFn& progress = {});

}  // namespace allanite

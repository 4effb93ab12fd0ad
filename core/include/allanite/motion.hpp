// Static-ness check of a calibration log: finds where the sensor moved or changed level (a rotation,
// a knock, a new orientation, handling vibration), so that a log which is not static is never
// analysed as if it were. Works per run on rate data (sensor output or increments).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "allanite/series.hpp"

namespace allanite {

struct MotionOptions {
  double window_s = 1.0;         // analysis window, s (at least 10 samples)
  double k_level = 8.0;          // a step between window medians beyond k robust SDs of such steps
  double k_spread = 4.0;         // a window's robust spread beyond k times the record's median spread
  double min_static_s = 10.0;    // a static piece shorter than this between two motions is motion too
  int threads = 0;               // threads for long records (at most 2 used); 0: hardware; 1: this thread only
};

// One stretch of the record where the sensor was not static.
struct MotionSegment {
  std::int64_t begin = 0;        // first sample (0-based, within the run)
  std::int64_t end = 0;          // one past the last sample
  double t_begin = 0.0;          // s from the first sample of the run
  double t_end = 0.0;
  std::vector<std::string> axes; // the axes that showed it
  bool level_change = false;     // the level differs before and after (a new orientation or a step)
  bool spread = false;           // the noise spread rose (vibration, handling)
};

struct MotionReport {
  bool checked = false;          // false: too short (fewer than 20 windows) or phase data
  double window_s = 0.0;         // the window used, s
  std::vector<MotionSegment> segments;
  std::int64_t static_begin = 0; // the longest static stretch, samples [begin, end)
  std::int64_t static_end = 0;
  [[nodiscard]] bool isStatic() const { return segments.empty(); }
};

// Checks one run. Window medians and interquartile spreads per axis make the check blind to
// isolated spikes (those are reported by the spike check); thresholds scale with each axis's own
// noise, with a physical floor for known units (rad/s, m/s^2).
MotionReport detectMotion(const Run& run, const MotionOptions& options = {});

// "motion or level change at 51.0–63.0 s (gyro_z, accel_x)" lines for a report.
std::vector<std::string> describeMotion(const MotionReport& report);

// A copy of run cut to [report.static_begin, report.static_end), its start time and first line
// moved accordingly. The caller says so to the user.
Run cutToStatic(const Run& run, const MotionReport& report);

}  // namespace allanite

// The data model: a session holds runs, a run holds axes (channels).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <optional>
#include <vector>

namespace allanite {

// What the samples of an axis are.
enum class DataKind {
  Rate,       // sensor output (m/s², rad/s): the "frequency" form
  Increment,  // Δv, Δθ per sample: rate integrated over one sample period
  Phase,      // integrated quantity (velocity, angle)
};

std::string_view dataKindName(DataKind kind);                       // "rate", "increment", "phase"
std::optional<DataKind> parseDataKind(std::string_view name);

// One channel: a contiguous series in SI units, sampled every tau0 seconds.
struct Axis {
  std::string name;
  std::string unit;            // SI unit of the samples, e.g. "m/s^2", "rad/s", "rad"
  double tau0 = 0.0;           // sample period, s
  DataKind kind = DataKind::Rate;
  std::vector<double> data;

  [[nodiscard]] std::int64_t size() const { return static_cast<std::int64_t>(data.size()); }
  [[nodiscard]] double duration() const { return tau0 * static_cast<double>(data.size()); }
};

// One run: a file or a gap-free segment of a file, with the axes recorded together.
struct Run {
  std::string name;            // shown to the user, e.g. file stem or "file #2"
  std::string source_path;     // the file the run came from (may be empty for simulated data)
  std::int64_t first_line = 0; // first data line of this run in the source (1-based; 0 if n/a)
  double start_time = 0.0;     // time of the first sample, s (0 when the file had no time column)
  std::vector<Axis> axes;

  [[nodiscard]] const Axis* axis(std::string_view axis_name) const;
};

struct Session {
  std::string name;
  std::vector<Run> runs;
};

}  // namespace allanite

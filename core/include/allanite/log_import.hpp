// Binary logs: ROS 1 bags, ROS 2 bags (.db3 SQLite and MCAP), HDF5 and MATLAB .mat files, read
// into the importer's runs and summary (importFile/streamFile dispatch here by magic bytes).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/import.hpp"
#include "allanite/progress.hpp"

namespace allanite {

enum class LogFormat { Text, Ros1Bag, Ros2Sqlite, Mcap, Hdf5, Mat };

std::string_view logFormatName(LogFormat format);  // "text", "ros1-bag", "ros2-db3", "mcap", "hdf5", "mat"

// The format of a file (by its magic bytes; a directory holding a ROS 2 bag counts as that bag).
// Text for anything else, including files that cannot be opened (the text importer reports those).
LogFormat detectLogFormat(const std::string& path);

// True when the name ends in an extension the log readers accept (.bag .db3 .mcap .h5 .hdf5 .mat).
bool hasLogExtension(std::string_view path);

// What a log offers: a topic (bags) or a numeric array (HDF5 dataset, MAT variable).
struct LogCandidate {
  std::string name;            // topic, HDF5 path ("/imu/gyro") or MAT variable name
  std::string type;            // message type ("sensor_msgs/msg/Imu") or array type ("float64 720000x3")
  std::int64_t count = 0;      // messages, or samples (rows)
  std::int64_t columns = 0;    // values per sample an import would give (0 = not importable)
  double rate_hz = 0.0;        // from the record or time stamps; 0 when unknown
  bool is_time = false;        // an HDF5/MAT time vector
  bool selected = false;       // what an import without --topic/--dataset takes
};

struct LogContents {
  LogFormat format = LogFormat::Text;
  std::vector<LogCandidate> candidates;
};

// Lists every topic or numeric array of a log. Fails with Io or Format (not a readable log).
Result<LogContents> listLog(const std::string& path, const ImportOptions& options = {});

// Imports a log: options.topic / options.datasets choose what (default: the one IMU topic, or the
// arrays sharing the time vector's length); rate, gaps, units and scales as for text. Errors name
// the file, the topic or dataset and the 1-based message (sample) index: Io, Format (corrupt),
// Layout (nothing to import, ambiguous choice), Number (NaN/Inf), Time, Usage, Cancelled.
Result<ImportResult> importLog(const std::string& path, LogFormat format, const ImportOptions& options,
                               const ProgressFn& progress = {});

// The same with bounded memory: rows reach sink in chunks of up to 65536, as streamFile does.
Status streamLog(const std::string& path, LogFormat format, const ImportOptions& options,
                 const std::function<bool(const StreamChunk&)>& sink, ImportSummary* summary = nullptr,
                 const ProgressFn& progress = {});

// The first max_rows samples of what importLog would read (a preview: time QA over those only).
Result<ImportResult> previewLog(const std::string& path, const ImportOptions& options, std::int64_t max_rows);

}  // namespace allanite

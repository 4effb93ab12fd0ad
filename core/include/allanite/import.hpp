// Importer: delimited-text (optionally .gz), raw binary and NumPy .npy sensor logs -> runs of SI
// axes, with an import summary.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"
#include "allanite/spikes.hpp"

namespace allanite {

// What to do with time-stamp problems (gaps dt > 1.5 tau0, steps back, duplicate stamps).
enum class GapPolicy {
  Stop,    // fail with ErrorCode::Time at the first problem (default)
  Split,   // start a new gap-free run at each problem row
  Ignore,  // keep every sample as if equally spaced; problems become warnings
};
enum class TimeUnit { Seconds, Milliseconds, Microseconds, Nanoseconds };

std::string_view gapPolicyName(GapPolicy policy);                 // "stop", "split", "ignore"
std::optional<GapPolicy> parseGapPolicy(std::string_view name);
std::string_view timeUnitName(TimeUnit unit);                     // "s", "ms", "us", "ns"
std::optional<TimeUnit> parseTimeUnit(std::string_view name);     // also "sec", "µs", "nsec", ...
double timeUnitSeconds(TimeUnit unit);                            // 1, 1e-3, 1e-6, 1e-9

// Lines longer than this are refused (ErrorCode::Layout): bounds memory on binary junk.
inline constexpr std::int64_t kMaxLineLength = std::int64_t{1} << 20;

// Raw binary input as loggers write it: little-endian samples of one type, `columns` values
// per row, rows back to back, no header (a time stamp, if any, is just one of the columns).
enum class RawType { F32, F64, I16, I32 };
struct RawFormat {
  RawType type = RawType::F32;
  int columns = 1;
};
// "f32", "f64", "i16", "i32", optionally ":COLUMNS" (e.g. "f32:6"); nullopt when malformed.
std::optional<RawFormat> parseRawFormat(std::string_view spec);
std::string rawFormatName(const RawFormat& format);  // "f32:6"

struct ImportOptions {
  // Field delimiter: ',', ';', '\t', or ' ' for runs of spaces/tabs; nullopt = auto-detect.
  std::optional<char> delimiter;
  bool decimal_comma = false;               // "1,5" means 1.5 (delimiter must not be ',')
  std::optional<double> rate_hz;            // nominal sample rate; tau0 = 1 / rate
  std::optional<std::string> time_column;   // header name or 1-based index; nullopt = auto ("time", "t", ...)
  bool no_time_column = false;              // do not auto-detect a time column
  std::optional<TimeUnit> time_unit;        // nullopt = from the column name ("time_ns", "[us]"), else seconds
  std::vector<std::string> columns;         // axis columns: names or 1-based indices; empty = all numeric
  std::vector<double> scales;               // raw value multiplier (e.g. LSB): none, one for all, or one per axis
  std::vector<std::string> units;           // input unit ("g", "deg/s", "m/s^2", "rad/s", "deg", "counts"...):
                                            // none, one for all, or one per axis. SI = raw * scale * unit factor
  bool static_only = false;                 // cut each run to its longest static stretch (motion check)
  DataKind kind = DataKind::Rate;
  GapPolicy gaps = GapPolicy::Stop;
  int threads = 0;                          // parse threads for large files; 0 = up to 2 (hardware)
  std::optional<RawFormat> raw;             // the files are raw binary (--raw); NumPy .npy is recognised by itself
  SpikeOptions spikes;                      // spike QA threshold and policy (spikes.hpp)
  // Binary logs (log_import.hpp): the bag topic, and the HDF5 datasets / MAT variables, to read.
  std::optional<std::string> topic;         // nullopt = the one IMU topic
  std::vector<std::string> datasets;        // empty = the arrays that share the time vector's length
};

// What an import warning is about. Its name (warningCodeName) is the stable id that `info`
// prints and JSON carries; every code is listed once, in import.cpp's name table.
enum class WarningCode {
  TruncatedLastLine,  // "truncated-last-line"
  ConstantSignal,     // "constant-signal"
  Clipped,            // "clipped"
  Quantization,       // "quantization"
  Gap,                // "gap"
  NonMonotonic,       // "non-monotonic"
  DuplicateTime,      // "duplicate-time"
  CounterWrap,        // "counter-wrap"
  Jitter,             // "jitter"
  RateMismatch,       // "rate-mismatch"
  Latin1Header,       // "latin1-header"
  Preamble,           // "preamble"
  ColumnName,         // "column-name"
  IgnoredColumn,      // "ignored-column"
  TimeUnit,           // "time-unit"
  Motion,             // "motion"
  StaticOnly,         // "static-only"
  Spikes,             // "spikes"
  Kurtosis,           // "kurtosis"
};
std::string_view warningCodeName(WarningCode code);
std::optional<WarningCode> parseWarningCode(std::string_view name);

struct ImportWarning {
  WarningCode code = WarningCode::Gap;
  std::string message;
  std::int64_t line = 0;   // 1-based, 0 when not tied to a line
  std::int64_t column = 0; // 1-based byte column, 0 when n/a
};

// Rows (lines) that were not data, by reason.
struct SkippedRows {
  std::string reason;          // "preamble", "comment", "blank", "truncated"
  std::int64_t count = 0;
  std::int64_t first_line = 0;
};

// Time-stamp quality of a file with a time column (all zero / empty without one).
struct TimeQa {
  bool has_time_column = false;
  std::string column;                       // its header name
  TimeUnit unit = TimeUnit::Seconds;
  double median_dt = 0.0;                   // s, over the strictly positive steps
  double mean_dt = 0.0;                     // s
  double min_dt = 0.0, max_dt = 0.0;        // s, over all steps
  double jitter_sd = 0.0;                   // s, SD of the steps that are not gaps
  double jitter_max = 0.0;                  // s, max |dt - median| over the steps that are not gaps
  std::int64_t gaps = 0;                    // dt > 1.5 tau0
  std::int64_t non_monotonic = 0;           // dt < 0 (counter wraps excluded)
  std::int64_t duplicates = 0;              // dt == 0
  std::int64_t wraps = 0;                   // integer tick counter wrapped at 2^16 / 2^32 (unwrapped)
  std::vector<std::int64_t> gap_lines;      // first lines (up to 20) of each kind (logs: message indices)
  std::vector<std::int64_t> non_monotonic_lines;
  std::vector<std::int64_t> duplicate_lines;
  double start_time = 0.0;                  // first stamp, s (absolute, as a double)
};

struct ImportSummary {
  std::string path;
  std::string format = "text";              // logFormatName(): "text", "ros1-bag", "ros2-db3", "mcap", "hdf5", "mat"
  std::string selection;                    // logs: what was read ("topic /imu", "datasets /gyro, /accel")
  std::int64_t bytes = 0;                   // size of the (decompressed) text
  bool gzip = false;
  std::string encoding;                     // "utf-8", "utf-8 bom", "utf-16le", "utf-16be", "latin-1 header"
  char delimiter = ',';                     // ' ' = runs of whitespace
  std::string delimiter_name;               // "comma", "semicolon", "tab", "whitespace"
  bool decimal_comma = false;
  bool has_header = false;
  std::int64_t header_line = 0;
  std::int64_t first_data_line = 0;
  std::vector<std::string> column_names;    // every column of the file
  std::vector<std::string> axis_names;      // the imported axes, in order
  std::vector<std::string> axis_units;      // their SI units ("" when the input unit was not given)
  std::vector<double> axis_factors;         // SI value = raw * factor
  DataKind kind = DataKind::Rate;
  std::int64_t lines = 0;                   // lines in the file
  std::int64_t rows_read = 0;               // data rows imported
  std::vector<SkippedRows> skipped;
  double tau0 = 0.0;                        // s
  double rate_hz = 0.0;
  double duration = 0.0;                    // rows * tau0, s
  bool rate_from_option = false;            // tau0 from --rate rather than the time column
  std::int64_t runs = 0;                    // runs produced (several under GapPolicy::Split)
  TimeQa time;
  std::vector<ImportWarning> warnings;
  std::int64_t warnings_dropped = 0;        // beyond the first 100
  std::vector<AxisSignalShape> signal_shape;// spike / kurtosis QA per axis (spikes.hpp)
  std::vector<SpikeChange> spike_changes;   // every sample --spikes remove|split changed or dropped
  double read_seconds = 0.0;                // time in read calls (summed over the parse threads)
  double parse_seconds = 0.0;               // time parsing (summed over the parse threads)
};

struct ImportResult {
  std::vector<Run> runs;
  ImportSummary summary;
};

// Imports one file ("-" is not accepted; ".gz" is decompressed). Fails with Io, Encoding, Layout,
// Number, Time, Usage (bad options) or Cancelled, always with the path and, where it applies,
// the 1-based line and column.
Result<ImportResult> importFile(const std::string& path, const ImportOptions& options,
                                const ProgressFn& progress = {});

// The same parser over text already in memory; display_path names it in errors.
Result<ImportResult> importBuffer(std::string_view text, const std::string& display_path,
                                  const ImportOptions& options, const ProgressFn& progress = {});

// Several files = several runs of the same axes (a file may give several runs under Split).
// Axis names differing between files fail with ErrorCode::Layout naming the file.
Result<Session> importFiles(const std::vector<std::string>& paths, const ImportOptions& options,
                            std::vector<ImportSummary>* summaries = nullptr,
                            const ProgressFn& progress = {});

// A block of consecutive rows delivered by streamFile. The spans are valid only during the call.
struct StreamChunk {
  std::int64_t segment = 0;                 // gap-free run index (changes only under GapPolicy::Split)
  std::int64_t first_sample = 0;            // index of the first row within its segment
  std::int64_t first_line = 0;              // source line of the first row
  double tau0 = 0.0;                        // s; fixed for the whole stream
  std::vector<std::string_view> axis_names; // valid during the call
  std::vector<std::span<const double>> axes;// SI values, one span per axis, all of rows() length
  [[nodiscard]] std::int64_t rows() const { return axes.empty() ? 0 : static_cast<std::int64_t>(axes[0].size()); }
};

// Parses a file of any size with bounded memory, handing rows to sink in chunks of up to
// 65536 rows; sink returning false cancels (ErrorCode::Cancelled). With a time column, tau0 is
// the median step of the first chunk; later problems follow options.gaps (Stop fails at the
// first, after the earlier chunks were delivered). summary (optional) is filled at the end.
Status streamFile(const std::string& path, const ImportOptions& options,
                  const std::function<bool(const StreamChunk&)>& sink, ImportSummary* summary = nullptr,
                  const ProgressFn& progress = {});

// What an import of a file will hold, from its first bytes: rows (estimated from the mean line
// length of the head for text, exact for binary), axes, and the bytes of the samples as doubles.
struct ImportEstimate {
  std::int64_t rows = 0;
  std::int64_t axes = 0;
  bool exact = false;
  [[nodiscard]] double sampleBytes() const { return 8.0 * static_cast<double>(rows) * static_cast<double>(axes); }
};
// Fails as importFile does on a file it cannot open or whose layout it cannot detect.
Result<ImportEstimate> estimateImport(const std::string& path, const ImportOptions& options);

// Maps an input unit to SI: factor and SI unit name ("g" -> 9.80665, "m/s^2"). nullopt if unknown.
struct UnitConversion {
  double factor = 1.0;
  std::string si_unit;
};
std::optional<UnitConversion> lookupInputUnit(std::string_view unit, DataKind kind);

}  // namespace allanite

// Text layer of the importer (internal): layout detection and the row parser over a buffer.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/import.hpp"
#include "import_number.hpp"

namespace allanite::detail {

// What the importer decided about a file's layout from its first lines.
struct Layout {
  char delim = ',';               // ' ' = runs of spaces and tabs
  bool whitespace = false;
  char point = '.';               // decimal separator
  int nfields = 0;
  bool has_header = false;
  std::int64_t header_line = 0;
  std::vector<std::string> names; // nfields names (col1... without a header)
  int time_col = -1;              // 0-based, -1 = none
  TimeUnit time_unit = TimeUnit::Seconds;
  std::vector<int> axis_cols;     // 0-based field of each axis
  std::vector<double> factors;    // SI = raw * factor, per axis
  std::vector<std::string> units; // SI unit per axis
  std::vector<int> role;          // per field: -1 skip, -2 time, k >= 0 axis k
  std::size_t data_offset = 0;    // byte offset of the first data line in the analysed text
  std::int64_t data_line = 1;     // its line number
  std::int64_t preamble_lines = 0, preamble_first = 0;
  std::int64_t comment_lines = 0, comment_first = 0;  // comment lines inside the preamble
  std::vector<ImportWarning> warnings;
  [[nodiscard]] int axes() const { return static_cast<int>(axis_cols.size()); }
};

// Analyses the start of a text (BOM already removed). `complete` = the sample is the whole text.
// first_line is the line number of sample[0]. Fails with Layout/Number/Usage/Time errors.
Result<Layout> analyzeLayout(std::string_view sample, bool complete, const ImportOptions& options,
                             const std::string& path);

// Sets the axis factors and SI units from the options' scales and units, and the field roles;
// fails with Usage. Used by analyzeLayout and by the readers of other formats.
std::optional<Error> assignAxisFactors(const ImportOptions& options, Layout& layout, const std::string& path);

struct TimeEvent {
  std::int64_t row;
  TimeFixed dt;  // exact step in 1e-18 time units, <= 0
};
struct LineJump {
  std::int64_t row;
  std::int64_t line;
};
struct TimeCheckpoint {
  std::int64_t row;
  TimeFixed t;
};

// Where parsed rows go: axis k of local row r is axes[k][r]; dt[r] the step to the previous row (s).
struct RowOutput {
  double* const* axes = nullptr;
  float* dt = nullptr;
  std::int64_t capacity = 0;
};

// State of parsing one contiguous region of data lines.
struct RegionState {
  std::int64_t line = 1;          // number of the next line to read
  std::int64_t rows = 0;          // rows written
  std::int64_t blank = 0, blank_first = 0;
  std::int64_t comment = 0, comment_first = 0;
  bool truncated = false;
  std::int64_t truncated_line = 0;
  std::string truncated_reason;
  bool have_time = false;
  TimeFixed first_time = 0, prev_time = 0;
  bool time_integral = true;
  std::vector<TimeEvent> events;
  std::vector<LineJump> jumps;
  std::vector<TimeCheckpoint> checkpoints;
  std::int64_t next_expected_line = -1;
  std::vector<int> frac_digits;   // per axis, max printed fraction digits
  std::vector<char> exponent;     // per axis, an exponent was seen
  std::int64_t fast_rows = 0;     // rows the plain-row path of parseLines took (a statistic)
  std::optional<Error> error;

  void reset(const Layout& layout, std::int64_t first_line);
  [[nodiscard]] std::int64_t lineOfRow(std::int64_t row) const;
};

// Parses the lines of [p, end). `at_eof`: end is the end of the text (the last line may lack a
// newline and a short last line is a truncation warning). Returns where it stopped: end when done,
// earlier when out.capacity rows were written, nullptr on error (st.error set).
const char* parseLines(const Layout& layout, const char* p, const char* end, bool at_eof,
                       const std::string& path, double time_unit_s, RegionState& st, const RowOutput& out);

// A run of plain rows for parseLines (import_plain_rows.cpp): from p, a line start, while each
// line holds nfields numbers split by the delimiter, every field an axis in order and no time
// column (at most 64 fields); stops at the first other line, a full output or the last 64 bytes
// of the buffer. Returns where it stopped; rows, lines and the per-axis digit counts advance.
const char* plainAxisRows(const Layout& layout, const char* p, const char* end, RegionState& st, const RowOutput& out);

// Counts line terminators (\n, \r\n, lone \r) in [p, end).
std::int64_t countLines(const char* p, const char* end);

// Returns the first line start at or after p (after the next terminator), or end.
const char* nextLineStart(const char* p, const char* end);

// Converts Latin-1 to UTF-8 unless the text already is valid UTF-8; sets `converted`.
std::string toUtf8(std::string_view text, bool* converted);

// UTF-16 (with BOM) to UTF-8; nullopt on malformed surrogates.
std::optional<std::string> utf16ToUtf8(std::string_view bytes, bool little_endian);

}  // namespace allanite::detail

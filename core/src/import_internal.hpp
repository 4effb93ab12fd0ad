// The importer's plug-in points (internal): input formats other than delimited text, and the
// signal-QA checks run on every imported axis.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/import.hpp"

namespace allanite::detail {

// Adds a warning to a summary (the first 100 are kept, the rest counted).
void addWarning(ImportSummary& s, ImportWarning w);
// A number for a message: 6 significant digits, locale-free.
std::string formatShort(double v);

// ---- input formats ----------------------------------------------------------------------------
// importFile, importFiles and streamFile open the file, read its first bytes and ask each reader
// of formatReaders() in turn; the first that claims the file reads it, and delimited text (plain
// or .gz) is the fallback. A new format is one more entry in formatReaders() (import_formats.cpp).
struct FormatReader {
  const char* name;  // for messages: "raw binary", "NumPy .npy", ...
  // Whether this reader takes the file: from its name, its first bytes (up to 1 MiB + 1, raw, not
  // decompressed) or the options (e.g. ImportOptions::raw).
  bool (*claims)(const std::string& path, std::string_view head, const ImportOptions& options);
  // Reads the whole file; the same errors as importFile.
  Result<ImportResult> (*read)(const std::string& path, const ImportOptions& options, const ProgressFn& progress);
  // Streams the file as streamFile does; nullptr = this format cannot be streamed (streamFile
  // refuses with the reason).
  Status (*stream)(const std::string& path, const ImportOptions& options,
                   const std::function<bool(const StreamChunk&)>& sink, ImportSummary* summary,
                   const ProgressFn& progress);
};
const std::vector<FormatReader>& formatReaders();
const FormatReader* findFormatReader(const std::string& path, std::string_view head, const ImportOptions& options);

// Columns read by a non-text reader, handed to importColumns for the common end of every import
// (scales and units, time QA, gap policy, signal QA, runs, the summary).
struct ImportedColumns {
  std::vector<std::string> names;           // one per axis
  std::vector<std::vector<double>> axes;    // raw values (ImportOptions scales/units are applied here)
  std::vector<std::int64_t> time_ns;        // one per row, or empty: no time column (--rate is needed)
  std::string time_name;                    // the time column's name
  std::int64_t first_index = 1;             // the message index of row 0 (a line, record or message number)
};
// summary: path, bytes, encoding/format already set by the reader.
Result<ImportResult> importColumns(ImportedColumns columns, const ImportOptions& options, ImportSummary summary);

// ---- signal QA -------------------------------------------------------------------------------
// What a check knows about the axis it looked at.
struct AxisQaInfo {
  std::string name;
  double factor = 1.0;      // SI = raw * factor
  int frac_digits = 0;      // the most fraction digits printed (text input), 0 otherwise
  bool exponent = true;     // an exponent was printed (or the input is binary): no printed resolution
  double tau0 = 0.0;        // s
  DataKind kind = DataKind::Rate;
};

// One signal-QA check: fed an axis's SI samples in blocks (the whole axis at once in memory,
// chunk by chunk when streaming), then asked for its warnings.
class SignalCheck {
 public:
  virtual ~SignalCheck() = default;
  virtual void add(const double* x, std::int64_t n) = 0;
  virtual void report(const AxisQaInfo& axis, ImportSummary& summary) const = 0;
};
// The checks run on every axis (import_signal_qa.cpp): a new check is one more entry there.
std::vector<std::unique_ptr<SignalCheck>> makeSignalChecks(const ImportOptions& options);

// Runs every check over one axis held in memory.
void signalQa(const double* x, std::int64_t n, const AxisQaInfo& axis, const ImportOptions& options,
              ImportSummary& summary);

// The threads the importer uses for one file (its parse and the helpers beside it: first touch of
// big columns, the spike scan, the motion check): ImportOptions::threads, at most 2; 0: up to 2
// (hardware). 1: every helper runs on the calling thread.
int parseThreads(int requested);

// ---- run QA ------------------------------------------------------------------------------------
// Checks every run of an import as a whole (import_run_qa.cpp): the static-ness check (motion,
// level changes, handling) with a warning per motion and, under ImportOptions::static_only, each
// run cut to its longest static stretch (said in a warning). line_of maps (run, sample) to the
// source line (or message index).
void runQa(std::vector<Run>& runs, const ImportOptions& options, ImportSummary& summary,
           const std::function<std::int64_t(std::size_t, std::int64_t)>& line_of);

}  // namespace allanite::detail

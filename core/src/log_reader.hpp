// Log readers (internal): one interface over ROS 1 bags, ROS 2 .db3/MCAP, HDF5 and MAT files, and
// the message decoders the bag formats share.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/log_import.hpp"

namespace allanite::detail {

// What a reader will deliver once a topic or datasets are chosen.
struct SampleSpec {
  std::string source;                // "topic /imu" or "datasets /gyro, /accel": names the data in errors
  std::string index_word = "message";// what a sample is called in errors ("message", "sample")
  std::vector<std::string> names;    // one per value
  std::vector<std::string> units;    // SI unit per value, "" when the log does not say
  std::string time_name;             // "header.stamp", or the time dataset's name
};

// One sample: time in ns and the values (spec.names.size() of them). Returning false stops (cancel).
using SampleFn = std::function<bool(std::int64_t t_ns, const double* values)>;

class LogReader {
 public:
  virtual ~LogReader() = default;
  virtual Result<LogContents> list() = 0;
  // Chooses what to read from options.topic / options.datasets (or the default) and fills spec.
  virtual Status select(const ImportOptions& options, SampleSpec& spec) = 0;
  // Delivers every sample of the selection in file order; progress in [0, 1].
  virtual Status read(const SampleFn& fn, const ProgressFn& progress) = 0;
};

Result<std::unique_ptr<LogReader>> openLogReader(const std::string& path, LogFormat format);
// The log format a file's first bytes announce (its magic); Text when none.
LogFormat formatOfHead(std::string_view head);

// The importer's format-reader entry for the logs (import_formats.cpp): claims a file by its
// magic bytes (`head`; a directory: a ROS 2 bag folder), reads it with importLog, streams it
// with streamLog.
bool logClaims(const std::string& path, std::string_view head, const ImportOptions& options);
Result<ImportResult> logRead(const std::string& path, const ImportOptions& options, const ProgressFn& progress);
Status logStream(const std::string& path, const ImportOptions& options,
                 const std::function<bool(const StreamChunk&)>& sink, ImportSummary* summary,
                 const ProgressFn& progress);
// The bag parsers over bytes in memory (also what the fuzz harness drives).
std::unique_ptr<LogReader> ros1ReaderFromBytes(std::span<const std::uint8_t> bytes, const std::string& path);
std::unique_ptr<LogReader> mcapReaderFromBytes(std::span<const std::uint8_t> bytes, const std::string& path);
std::unique_ptr<LogReader> ros2SqliteReader(const std::vector<std::string>& files, const std::string& path);
std::unique_ptr<LogReader> hdf5Reader(const std::string& path);
std::unique_ptr<LogReader> matReader(const std::string& path);

// The message types the bag readers decode.
enum class MsgKind { None, Imu, Vector3Stamped };
enum class MsgEncoding { Ros1, Cdr };  // ROS 1 serialization; CDR (little or big endian, with its header)

MsgKind msgKindOf(std::string_view type);  // "sensor_msgs/Imu", "sensor_msgs/msg/Imu", ...
int msgValueCount(MsgKind kind);           // 6 for Imu, 3 for Vector3Stamped
// Axis names and SI units for a message type; `topic` names the Vector3Stamped axes.
void msgAxes(MsgKind kind, std::string_view topic, std::vector<std::string>& names, std::vector<std::string>& units);
// Decodes the header stamp (ns) and the values; false with *why set when the bytes are too short
// or malformed.
bool decodeMessage(MsgKind kind, MsgEncoding enc, const std::uint8_t* data, std::size_t size, std::int64_t* t_ns,
                   double* values, std::string* why);

// Shared topic choice for the bag readers over a listing (its error passes through): the named
// topic (must be a known type), else the one Imu topic (else the one Vector3Stamped topic).
// Fills spec; returns the chosen candidate.
Result<LogCandidate> chooseTopic(const Result<LogContents>& listing, const ImportOptions& options,
                                 const std::string& path, SampleSpec& spec);

// Per-topic message counts and record-time spans, merged over connections, channels or files.
class TopicTable {
 public:
  void add(const std::string& topic, const std::string& type, std::int64_t count, std::int64_t first_ns,
           std::int64_t last_ns);
  // By topic name, the rate from the span, the default choice marked.
  [[nodiscard]] std::vector<LogCandidate> candidates() const;

 private:
  struct Entry {
    std::string type;
    std::int64_t count = 0, first = 0, last = 0;
  };
  std::map<std::string, Entry> by_topic_;
};

// Marks the default choice in a bag listing (the one IMU topic).
void markDefaultTopic(std::vector<LogCandidate>& candidates);

// A read-only whole-file mapping (empty files map to an empty span).
class MappedFile {
 public:
  MappedFile() = default;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();
  Status open(const std::string& path);
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

std::string formatRate(double hz);

// Decompresses a bag chunk ("bz2", "lz4" or "zstd") that claims `size` uncompressed bytes into out
// (which ends that size); false with *why ("a bz2 chunk does not decompress (corrupt chunk, ...)",
// "unknown chunk compression 'x'") when it is corrupt, does not give exactly `size` bytes or the
// compression is unknown. Memory grows with the data, not with the claim.
bool decompressChunk(std::string_view compression, std::span<const std::uint8_t> in, std::size_t size,
                     std::vector<std::uint8_t>& out, std::string* why);

}  // namespace allanite::detail

namespace allanite::detail {

// The values of one array (row-major), in memory `owner` keeps alive: a vector, or the shared
// mapping a child process filled.
template <class T>
struct ArrayValues {
  std::span<const T> values;
  std::shared_ptr<const void> owner;
};

// A numeric array of an HDF5 or MAT file, loaded on demand (row-major d0 x d1; d1 = 1 for vectors).
struct NamedArray {
  std::string name;            // "/imu/gyro" (HDF5 path) or "gyro" (MAT variable)
  std::string type;            // "float64", "int64", ...
  std::int64_t d0 = 0, d1 = 1;
  bool integer = false;        // stored as integers: time stamps are then read exactly
  std::function<Status(ArrayValues<double>&, const ProgressFn&)> load;
  std::function<Status(ArrayValues<std::int64_t>&, const ProgressFn&)> load_int;  // set when integer
};

// In a child process: reports the fraction done in [0, 1] to the parent.
using ChildProgress = std::function<void(double)>;

// One library's access to the numeric arrays of a file, called only in a child process
// (isolatedArrayReader): list gives the arrays without loaders; read / read_int fill `out` with
// the a.d0 * a.d1 values of array `a` (row-major), or fail when the file no longer matches.
struct ArrayLibrary {
  std::string name;  // "libhdf5", "libmatio": named when it crashes
  std::function<Result<std::vector<NamedArray>>(const std::string& path)> list;
  std::function<Status(const std::string& path, const NamedArray& a, double* out, const ChildProgress&)> read;
  std::function<Status(const std::string& path, const NamedArray& a, std::int64_t* out, const ChildProgress&)> read_int;
};

// An array reader over `library` whose every call into the library runs in a forked child
// process (log_child.cpp), opened at the first list() or select(): a crash, an abnormal exit or
// silence past the timeout inside the library is an Error (Format) naming the file and the library.
std::unique_ptr<LogReader> isolatedArrayReader(std::string path, std::string what, ArrayLibrary library);

// Runs work in a forked child and returns its answer (or its Error, given `path`). Progress the
// child reports reaches `progress`, which may cancel (the child is killed: Cancelled). The child's
// death by a signal, a non-zero exit, no answer, or no word from it for the timeout: Format errors
// that name `library`.
constexpr int kChildTimeoutMs = 120000;
Result<std::string> runInChild(const std::string& library, const std::string& path,
                               const std::function<Result<std::string>(const ChildProgress&)>& work,
                               const ProgressFn& progress);
void setChildTimeoutMs(int ms);  // for tests; 0 restores kChildTimeoutMs

// The shared HDF5/MAT logic: time vector by name, selection, orientation, sample delivery.
// `what` is "dataset" or "variable".
std::unique_ptr<LogReader> arrayReader(std::vector<NamedArray> arrays, std::string path, std::string what);
// A reader that opens its file (finds the arrays) at the first list() or select().
std::unique_ptr<LogReader> lazyReader(std::function<Result<std::unique_ptr<LogReader>>()> open);

}  // namespace allanite::detail

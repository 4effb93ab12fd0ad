// The importer: file access (plain, .gz, UTF-16), parallel parse, time and signal QA, runs.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/import.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numbers>
#include <exception>
#include <system_error>
#include <thread>

#include "import_internal.hpp"
#include "import_text.hpp"
#include "spike_qa.hpp"

namespace allanite {

using detail::Layout;
using detail::RegionState;
using detail::RowOutput;
using detail::TimeFixed;
using detail::addWarning;

std::string_view gapPolicyName(GapPolicy policy) {
  switch (policy) {
    case GapPolicy::Stop: return "stop";
    case GapPolicy::Split: return "split";
    case GapPolicy::Ignore: return "ignore";
  }
  return "stop";
}

std::optional<GapPolicy> parseGapPolicy(std::string_view name) {
  if (name == "stop") return GapPolicy::Stop;
  if (name == "split") return GapPolicy::Split;
  if (name == "ignore") return GapPolicy::Ignore;
  return std::nullopt;
}

namespace {
constexpr std::pair<WarningCode, std::string_view> kWarningNames[] = {
    {WarningCode::TruncatedLastLine, "truncated-last-line"},
    {WarningCode::ConstantSignal, "constant-signal"},
    {WarningCode::Clipped, "clipped"},
    {WarningCode::Quantization, "quantization"},
    {WarningCode::Gap, "gap"},
    {WarningCode::NonMonotonic, "non-monotonic"},
    {WarningCode::DuplicateTime, "duplicate-time"},
    {WarningCode::CounterWrap, "counter-wrap"},
    {WarningCode::Jitter, "jitter"},
    {WarningCode::RateMismatch, "rate-mismatch"},
    {WarningCode::Latin1Header, "latin1-header"},
    {WarningCode::Preamble, "preamble"},
    {WarningCode::ColumnName, "column-name"},
    {WarningCode::IgnoredColumn, "ignored-column"},
    {WarningCode::TimeUnit, "time-unit"},
    {WarningCode::Motion, "motion"},
    {WarningCode::StaticOnly, "static-only"},
    {WarningCode::Spikes, "spikes"},
    {WarningCode::Kurtosis, "kurtosis"},
};
}  // namespace

std::string_view warningCodeName(WarningCode code) {
  for (const auto& [c, name] : kWarningNames)
    if (c == code) return name;
  return "unknown";
}

std::optional<WarningCode> parseWarningCode(std::string_view name) {
  for (const auto& [c, n] : kWarningNames)
    if (n == name) return c;
  return std::nullopt;
}

std::string_view timeUnitName(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::Seconds: return "s";
    case TimeUnit::Milliseconds: return "ms";
    case TimeUnit::Microseconds: return "us";
    case TimeUnit::Nanoseconds: return "ns";
  }
  return "s";
}

std::optional<TimeUnit> parseTimeUnit(std::string_view n) {
  if (n == "s" || n == "sec" || n == "secs" || n == "second" || n == "seconds") return TimeUnit::Seconds;
  if (n == "ms" || n == "msec" || n == "millisecond" || n == "milliseconds") return TimeUnit::Milliseconds;
  if (n == "us" || n == "usec" || n == "\xC2\xB5s" || n == "\xCE\xBCs" || n == "microsecond" || n == "microseconds")
    return TimeUnit::Microseconds;
  if (n == "ns" || n == "nsec" || n == "nanosecond" || n == "nanoseconds") return TimeUnit::Nanoseconds;
  return std::nullopt;
}

double timeUnitSeconds(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::Seconds: return 1.0;
    case TimeUnit::Milliseconds: return 1e-3;
    case TimeUnit::Microseconds: return 1e-6;
    case TimeUnit::Nanoseconds: return 1e-9;
  }
  return 1.0;
}

std::optional<UnitConversion> lookupInputUnit(std::string_view unit, DataKind kind) {
  constexpr double kG0 = 9.80665;  // standard gravity, m/s^2 (CGPM 1901)
  constexpr double kDeg = std::numbers::pi / 180.0;
  struct Entry {
    const char* name;
    double factor;
    const char* si;
    bool rate;  // a rate unit (sensor output) rather than an integrated one
  };
  static const Entry kUnits[] = {
      {"m/s^2", 1.0, "m/s^2", true},         {"m/s2", 1.0, "m/s^2", true},
      {"m/s\xC2\xB2", 1.0, "m/s^2", true},   {"mps2", 1.0, "m/s^2", true},
      {"g", kG0, "m/s^2", true},             {"mg", kG0 * 1e-3, "m/s^2", true},
      {"ug", kG0 * 1e-6, "m/s^2", true},     {"\xC2\xB5g", kG0 * 1e-6, "m/s^2", true},
      {"\xCE\xBCg", kG0 * 1e-6, "m/s^2", true},
      {"rad/s", 1.0, "rad/s", true},         {"mrad/s", 1e-3, "rad/s", true},
      {"deg/s", kDeg, "rad/s", true},        {"dps", kDeg, "rad/s", true},
      {"\xC2\xB0/s", kDeg, "rad/s", true},   {"deg/h", kDeg / 3600.0, "rad/s", true},
      {"dph", kDeg / 3600.0, "rad/s", true}, {"\xC2\xB0/h", kDeg / 3600.0, "rad/s", true},
      {"rad/h", 1.0 / 3600.0, "rad/s", true},
      {"m/s", 1.0, "m/s", false},            {"mm/s", 1e-3, "m/s", false},
      {"rad", 1.0, "rad", false},            {"mrad", 1e-3, "rad", false},
      {"urad", 1e-6, "rad", false},          {"deg", kDeg, "rad", false},
      {"\xC2\xB0", kDeg, "rad", false},      {"arcsec", kDeg / 3600.0, "rad", false},
  };
  if (unit == "counts" || unit == "count" || unit == "lsb" || unit == "raw" || unit == "1" || unit.empty())
    return UnitConversion{1.0, ""};
  const bool want_rate = kind == DataKind::Rate;
  for (const auto& e : kUnits)
    if (unit == e.name && e.rate == want_rate) return UnitConversion{e.factor, e.si};
  return std::nullopt;
}

namespace detail {

void addWarning(ImportSummary& s, ImportWarning w) {
  constexpr std::size_t kMaxWarnings = 100;
  if (s.warnings.size() < kMaxWarnings) s.warnings.push_back(std::move(w));
  else ++s.warnings_dropped;
}

std::string formatShort(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

int parseThreads(int requested) {
  if (requested > 0) return std::min(requested, 2);
  return static_cast<int>(std::min(2u, std::max(1u, std::thread::hardware_concurrency())));
}

}  // namespace detail

namespace {

constexpr std::size_t kWindow = std::size_t{4} << 20;       // parse window
constexpr std::size_t kHead = std::size_t{1} << 20;         // bytes given to layout detection
constexpr std::int64_t kParallelMin = std::int64_t{8} << 20; // smaller data is parsed on one thread
int unitExp(TimeUnit u) {
  return u == TimeUnit::Seconds ? 0 : u == TimeUnit::Milliseconds ? 3 : u == TimeUnit::Microseconds ? 6 : 9;
}
constexpr std::size_t kMaxLines = 20;

Error ioError(const std::string& path, const std::string& what) {
  return Error::io(what, path);
}

// ---- byte sources and a reader that hands out windows of complete lines -----------------

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Reads up to n bytes; 0 at the end, -1 on error.
  virtual std::int64_t read(char* dst, std::size_t n) = 0;
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class FileRange final : public ByteSource {
 public:
  FileRange(int fd, std::int64_t begin, std::int64_t end) : fd_(fd), pos_(begin), end_(end) {}
  std::int64_t read(char* dst, std::size_t n) override {
    std::size_t want = static_cast<std::size_t>(std::min<std::int64_t>(static_cast<std::int64_t>(n), end_ - pos_));
    if (want == 0) return 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      ssize_t r = ::pread(fd_, dst, want, pos_);
      if (r < 0 && errno == EINTR) continue;
      read_seconds_ += secondsSince(t0);
      if (r < 0) return -1;
      pos_ += r;
      return r;
    }
  }
  [[nodiscard]] double readSeconds() const { return read_seconds_; }

 private:
  int fd_;
  std::int64_t pos_, end_;
  double read_seconds_ = 0.0;
};

class GzSource final : public ByteSource {
 public:
  explicit GzSource(gzFile f) : f_(f) {}
  std::int64_t read(char* dst, std::size_t n) override {
    unsigned want = static_cast<unsigned>(std::min<std::size_t>(n, 1u << 30));
    int r = gzread(f_, dst, want);
    if (r < 0) return -1;
    return r;
  }

 private:
  gzFile f_;
};

class WindowReader {
 public:
  WindowReader(ByteSource& src, std::size_t window) : src_(src), buf_(window + static_cast<std::size_t>(kMaxLineLength) + 16) {}
  // Bytes given before the source's own (e.g. the part of the head after the header).
  void prime(std::string_view bytes) {
    if (bytes.size() > buf_.size()) buf_.resize(bytes.size());
    std::memcpy(buf_.data(), bytes.data(), bytes.size());
    fill_ = bytes.size();
  }
  // Next window of complete lines. 0 = done, 1 = window, -1 = read error, -2 = line too long.
  int next(const char** b, const char** e, bool* at_eof) {
    if (start_ > 0) {
      std::memmove(buf_.data(), buf_.data() + start_, fill_ - start_);
      fill_ -= start_;
      start_ = 0;
    }
    while (!eof_ && fill_ < buf_.size()) {
      std::int64_t r = src_.read(buf_.data() + fill_, buf_.size() - fill_);
      if (r < 0) return -1;
      if (r == 0) eof_ = true;
      fill_ += static_cast<std::size_t>(r);
      consumed_ += r;
    }
    if (fill_ == 0) return 0;
    if (eof_) {
      *b = buf_.data();
      *e = buf_.data() + fill_;
      *at_eof = true;
      start_ = fill_;
      return 1;
    }
    // the last terminator; a final '\r' may pair with a '\n' still to come
    std::size_t i = fill_;
    while (i > 0) {
      char c = buf_[i - 1];
      if (c == '\n' || (c == '\r' && i < fill_)) break;
      --i;
    }
    if (i == 0) return -2;
    *b = buf_.data();
    *e = buf_.data() + i;
    *at_eof = false;
    start_ = i;
    return 1;
  }
  [[nodiscard]] std::int64_t consumed() const { return consumed_; }

 private:
  ByteSource& src_;
  std::vector<char> buf_;
  std::size_t fill_ = 0, start_ = 0;
  bool eof_ = false;
  std::int64_t consumed_ = 0;
};

// Reads up to n bytes (fewer at the end); false on a read error.
bool readUpTo(ByteSource& src, std::size_t n, std::string& out) {
  out.assign(n, '\0');
  std::size_t got = 0;
  while (got < n) {
    auto r = src.read(out.data() + got, n - got);
    if (r < 0) return false;
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  out.resize(got);
  return true;
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Sizes a big column; asks for transparent huge pages before the first touch (a 4 KiB page
// fault costs ~10 us on the target VMs, a 2 MiB one far less per byte).
template <class T>
void allocateColumn(std::vector<T>& v, std::size_t n, int threads) {
  v.clear();
  v.reserve(n);
  const std::size_t bytes = n * sizeof(T);
#ifdef MADV_HUGEPAGE
  if (bytes >= (std::size_t{4} << 20)) {
    auto b = (reinterpret_cast<std::uintptr_t>(v.data()) + 4095) & ~std::uintptr_t{4095};
    auto e = reinterpret_cast<std::uintptr_t>(v.data() + n) & ~std::uintptr_t{4095};
    if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
  }
#endif
  // The first touch (a fault and the kernel's zeroing per page, slow on small VMs) of a large
  // column's second half on a second thread, so that the value-initialisation below runs over
  // pages that are mostly there already.
  if (bytes >= (std::size_t{16} << 20) && threads >= 2) {
    unsigned char* raw = reinterpret_cast<unsigned char*>(v.data());
    auto touch = [raw](std::size_t from, std::size_t to) {
      for (std::size_t i = from; i < to; i += 4096) reinterpret_cast<volatile unsigned char*>(raw)[i] = 0;
    };
    try {
      std::thread other(touch, bytes / 2, bytes);
      touch(0, bytes / 2);
      other.join();
    } catch (const std::system_error&) {  // no thread: resize touches every page itself
    }
  }
  v.resize(n);
}

// ---- parsed columns ------------------------------------------------------------------

struct Parsed {
  std::vector<std::vector<double>> axes;
  std::vector<float> dt;
  RegionState st;  // merged: counts, events, jumps, checkpoints with global rows
  std::vector<TimeFixed> sample_steps;
};

std::string fmt(double v) { return detail::formatShort(v); }

// What the signal-QA checks know about axis k.
detail::AxisQaInfo axisQaInfo(const Layout& L, const RegionState& st, std::size_t k, double tau0,
                              const ImportOptions& opt) {
  return {L.names[static_cast<std::size_t>(L.axis_cols[k])], L.factors[k], st.frac_digits[k], st.exponent[k] != 0,
          tau0, opt.kind};
}

std::string stemOf(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  if (name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0) name.resize(name.size() - 3);
  auto dot = name.rfind('.');
  if (dot != std::string::npos && dot > 0) name.resize(dot);
  return name.empty() ? path : name;
}

// Exact lower median of the strictly positive floats dt[1..n) (radix select on the bit pattern).
float medianPositive(const float* dt, std::int64_t n, std::int64_t* count) {
  if (n <= 65536) {  // small: a copy and nth_element is cheaper than the histograms
    std::vector<float> pos;
    for (std::int64_t i = 1; i < n; ++i)
      if (dt[i] > 0.0f) pos.push_back(dt[i]);
    *count = static_cast<std::int64_t>(pos.size());
    if (pos.empty()) return 0.0f;
    auto mid = pos.begin() + static_cast<std::ptrdiff_t>((pos.size() - 1) / 2);
    std::nth_element(pos.begin(), mid, pos.end());
    return *mid;
  }
  std::vector<std::int64_t> hist(65536, 0);
  std::int64_t k = 0;
  for (std::int64_t i = 1; i < n; ++i) {
    if (dt[i] > 0.0f) {
      std::uint32_t b;
      std::memcpy(&b, &dt[i], 4);
      ++hist[b >> 16];
      ++k;
    }
  }
  *count = k;
  if (k == 0) return 0.0f;
  std::int64_t target = (k - 1) / 2, acc = 0;
  std::uint32_t hi = 0;
  for (std::uint32_t h = 0; h < 65536; ++h) {
    if (acc + hist[h] > target) {
      hi = h;
      break;
    }
    acc += hist[h];
  }
  target -= acc;
  std::fill(hist.begin(), hist.end(), 0);
  for (std::int64_t i = 1; i < n; ++i) {
    if (dt[i] > 0.0f) {
      std::uint32_t b;
      std::memcpy(&b, &dt[i], 4);
      if ((b >> 16) == hi) ++hist[b & 0xFFFF];
    }
  }
  acc = 0;
  for (std::uint32_t l = 0; l < 65536; ++l) {
    if (acc + hist[l] > target) {
      std::uint32_t b = (hi << 16) | l;
      float f;
      std::memcpy(&f, &b, 4);
      return f;
    }
    acc += hist[l];
  }
  return 0.0f;
}

// Classifies time steps and applies the gap policy; shared by importFile and streamFile.
class TimeChecker {
 public:
  enum Kind { Ok, Gap, Duplicate, Back, Wrap };
  TimeChecker(const Layout& L, const ImportOptions& opt, double tau0, double median, bool integral, TimeQa& qa,
              ImportSummary& summary)
      : tau0_(tau0), median_(median), integral_(integral), qa_(qa) {
    (void)opt;
    (void)summary;
    unit_s_ = timeUnitSeconds(L.time_unit);
    median_f_ = static_cast<float>(median);
  }
  // Classifies the step d (exact when `exact` is set, the float dt otherwise); wraps fix dt.
  Kind classify(float& dt, const TimeFixed* exact) {
    double v = dt;
    if (exact) {
      v = detail::timeFixedToDouble(*exact) * unit_s_;
      if (*exact == 0) return note(Duplicate, 0.0, true);
      if (integral_ && *exact < 0) {
        for (int k : {16, 32, 64}) {
          TimeFixed m = static_cast<TimeFixed>(1) << k;
          TimeFixed one = static_cast<TimeFixed>(1000000000) * 1000000000;  // 1 unit in fixed
          double unwrapped = detail::timeFixedToDouble(*exact + m * one) * unit_s_;
          if (std::abs(unwrapped - tau0_) <= 0.5 * tau0_) {
            dt = static_cast<float>(unwrapped);
            ++qa_.wraps;
            kind_bits_ = k;
            return note(Wrap, unwrapped, true);
          }
        }
      }
      return note(Back, v, true);
    }
    if (v > 1.5 * tau0_) return note(Gap, v);
    return note(Ok, v);
  }
  int wrapBits() const { return kind_bits_; }
  void finish() {
    if (n_ok_ > 0) {
      double mean_dev = sum_ / static_cast<double>(n_ok_);
      qa_.jitter_sd = std::sqrt(std::max(0.0, sumsq_ / static_cast<double>(n_ok_) - mean_dev * mean_dev));
      qa_.jitter_max = maxdev_;
    }
    if (n_all_ > 0) {
      qa_.mean_dt = median_ + all_sum_ / static_cast<double>(n_all_);
      qa_.min_dt = median_ + min_;
      qa_.max_dt = median_ + max_;
    }
  }

 private:
  // Deviations from the median are taken in the precision the step was stored in (float steps
  // against the float median), so that perfectly regular stamps show zero jitter.
  Kind note(Kind k, double v, bool exact = false) {
    const double dev = exact ? v - median_ : v - static_cast<double>(median_f_);
    ++n_all_;
    all_sum_ += dev;
    min_ = std::min(min_, dev);
    max_ = std::max(max_, dev);
    if (k == Ok || k == Wrap) {
      ++n_ok_;
      sum_ += dev;
      sumsq_ += dev * dev;
      maxdev_ = std::max(maxdev_, std::abs(dev));
    }
    return k;
  }
  double tau0_, median_;
  float median_f_ = 0.0f;
  bool integral_;
  TimeQa& qa_;
  double unit_s_ = 1.0;
  std::int64_t n_ok_ = 0, n_all_ = 0;
  double sum_ = 0, sumsq_ = 0, maxdev_ = 0, all_sum_ = 0;
  double min_ = INFINITY, max_ = -INFINITY;
  int kind_bits_ = 0;
};

// Records a time problem; returns an Error under the Stop policy.
std::optional<Error> timeProblem(TimeChecker::Kind kind, double dt, double tau0, std::int64_t line,
                                 const ImportOptions& opt, ImportSummary& s, int wrap_bits) {
  TimeQa& qa = s.time;
  std::string msg;
  WarningCode code = WarningCode::Gap;
  switch (kind) {
    case TimeChecker::Gap:
      ++qa.gaps;
      if (qa.gap_lines.size() < kMaxLines) qa.gap_lines.push_back(line);
      msg = "gap in the time column: step " + fmt(dt) + " s = " + fmt(dt / tau0) + " tau0 (tau0 " + fmt(tau0) +
            " s) before this line";
      code = WarningCode::Gap;
      break;
    case TimeChecker::Duplicate:
      ++qa.duplicates;
      if (qa.duplicate_lines.size() < kMaxLines) qa.duplicate_lines.push_back(line);
      msg = "duplicate time stamp (same as the previous row)";
      code = WarningCode::DuplicateTime;
      break;
    case TimeChecker::Back:
      ++qa.non_monotonic;
      if (qa.non_monotonic_lines.size() < kMaxLines) qa.non_monotonic_lines.push_back(line);
      msg = "time goes backwards by " + fmt(-dt) + " s";
      code = WarningCode::NonMonotonic;
      break;
    case TimeChecker::Wrap:
      addWarning(s, {WarningCode::CounterWrap, "the time counter wrapped at 2^" + std::to_string(wrap_bits) +
                                         " ticks; unwrapped (step " + fmt(dt) + " s)", line, 0});
      return std::nullopt;
    case TimeChecker::Ok: return std::nullopt;
  }
  if (opt.gaps == GapPolicy::Stop)
    return Error::time(msg + " (use --gaps split or --gaps ignore)", s.path, line);
  addWarning(s, {code, msg + (opt.gaps == GapPolicy::Split ? "; a new run starts here" : "; ignored as asked"),
                 line, 0});
  return std::nullopt;
}

// The layout part of a summary: delimiter, header, columns, axes, layout warnings.
void describeLayout(const Layout& L, const ImportOptions& opt, ImportSummary& s) {
  s.has_header = L.has_header;
  s.header_line = L.header_line;
  s.first_data_line = L.data_line;
  s.column_names = L.names;
  s.delimiter = L.whitespace ? ' ' : L.delim;
  s.delimiter_name = L.whitespace ? "whitespace" : L.delim == ',' ? "comma" : L.delim == ';' ? "semicolon"
                                                 : L.delim == '\t' ? "tab" : std::string(1, L.delim);
  s.decimal_comma = L.point == ',';
  s.kind = opt.kind;
  for (std::size_t k = 0; k < L.axis_cols.size(); ++k) {
    s.axis_names.push_back(L.names[static_cast<std::size_t>(L.axis_cols[k])]);
    s.axis_units.push_back(L.units[k]);
    s.axis_factors.push_back(L.factors[k]);
  }
  for (const auto& w : L.warnings) addWarning(s, w);
}

// Skipped lines by reason, and the truncated-last-line warning.
void describeSkipped(const Layout& L, const RegionState& st, ImportSummary& s) {
  if (L.preamble_lines) s.skipped.push_back({"preamble", L.preamble_lines, L.preamble_first});
  if (L.comment_lines || st.comment)
    s.skipped.push_back({"comment", L.comment_lines + st.comment, L.comment_lines ? L.comment_first : st.comment_first});
  if (st.blank) s.skipped.push_back({"blank", st.blank, st.blank_first});
  if (st.truncated) {
    s.skipped.push_back({"truncated", 1, st.truncated_line});
    addWarning(s, {WarningCode::TruncatedLastLine, "the last line is cut off (" + st.truncated_reason + "); skipped",
                   st.truncated_line, 0});
  }
}

// Everything after the parse: time QA, policy, warnings, runs.
Result<ImportResult> finish(const Layout& L, Parsed& P, const ImportOptions& opt, ImportSummary s) {
  RegionState& st = P.st;
  const std::int64_t rows = st.rows;
  describeLayout(L, opt, s);
  describeSkipped(L, st, s);
  s.rows_read = rows;
  if (rows == 0) {
    return Error::layout(L.has_header ? "header only: the file has no data rows" : "the file has no data rows", s.path, st.truncated ? st.truncated_line : L.data_line);
  }

  // time
  std::vector<std::int64_t> starts{0};
  double tau0 = 0.0;
  const double unit_s = timeUnitSeconds(L.time_unit);
  if (L.time_col >= 0) {
    TimeQa& qa = s.time;
    qa.has_time_column = true;
    qa.column = L.names[static_cast<std::size_t>(L.time_col)];
    qa.unit = L.time_unit;
    qa.start_time = detail::timeFixedToSeconds(st.first_time, unitExp(L.time_unit));
    std::int64_t npos = 0;
    float med = medianPositive(P.dt.data(), rows, &npos);
    double median = med;
    for (TimeFixed d : P.sample_steps) {  // the exact value of the median step, when seen early
      if (static_cast<float>(detail::timeFixedToDouble(d) * unit_s) == med) {
        median = detail::timeFixedToSeconds(d, unitExp(L.time_unit));
        break;
      }
    }
    qa.median_dt = median;
    if (rows == 1 && !opt.rate_hz)
      return Error::time("a single data row: the sample period cannot be found from the time column; "
                         "give --rate HZ", s.path, L.data_line);
    if (npos == 0 && !opt.rate_hz) {
      bool constant = std::all_of(st.events.begin(), st.events.end(), [](const auto& e) { return e.dt == 0; });
      if (constant)
        return Error::time("the time column is constant", s.path, st.lineOfRow(1));
      return Error::time("the time column never increases", s.path, st.lineOfRow(1));
    }
    tau0 = opt.rate_hz ? 1.0 / *opt.rate_hz : median;
    if (opt.rate_hz && npos > 0 && std::abs(median - tau0) > 0.01 * tau0)
      addWarning(s, {WarningCode::RateMismatch, "the time column's median step " + fmt(median) + " s differs from 1/--rate = " +
                                          fmt(tau0) + " s", 0, 0});
    if (st.time_integral && median >= 1000.0)
      addWarning(s, {WarningCode::TimeUnit, "the time stamps are integers with a median step of " + fmt(median) +
                                      " s; if they are device ticks give --time-unit ms|us|ns", 0, 0});
    TimeChecker tc(L, opt, tau0, median, st.time_integral, qa, s);
    std::size_t ei = 0;
    for (std::int64_t r = 1; r < rows; ++r) {
      const TimeFixed* exact = nullptr;
      if (ei < st.events.size() && st.events[ei].row == r) exact = &st.events[ei++].dt;
      auto kind = tc.classify(P.dt[static_cast<std::size_t>(r)], exact);
      if (kind == TimeChecker::Ok) continue;
      auto err = timeProblem(kind, P.dt[static_cast<std::size_t>(r)], tau0, st.lineOfRow(r), opt, s, tc.wrapBits());
      if (err) return *err;
      if (kind != TimeChecker::Wrap && opt.gaps == GapPolicy::Split) starts.push_back(r);
    }
    tc.finish();
    if (qa.jitter_sd > 0.05 * tau0)
      addWarning(s, {WarningCode::Jitter, "the time steps jitter: SD " + fmt(qa.jitter_sd) + " s = " +
                                   fmt(100.0 * qa.jitter_sd / tau0) + " % of tau0; tau0 is the median step", 0, 0});
  } else {
    tau0 = 1.0 / *opt.rate_hz;
  }
  s.tau0 = tau0;
  s.rate_hz = 1.0 / tau0;
  s.rate_from_option = opt.rate_hz.has_value();
  s.duration = static_cast<double>(rows) * tau0;

  // The spike scan of every axis only reads the samples, as the level checks do: on a second
  // thread beside them for long records.
  std::vector<SignalShape> shapes;
  std::exception_ptr shape_error;
  std::thread shaper;
  const int threads = detail::parseThreads(opt.threads);
  if (rows >= (std::int64_t{1} << 20) && threads >= 2) {
    try {
      shaper = std::thread([&] {
        try {
          // The axes two at a time beside the level checks by default; under an explicit
          // limit this thread and the level checks' are the two allowed.
          shapes = detail::scanSignals(P.axes, opt.spikes, opt.threads > 0 ? threads - 1 : threads);
        } catch (...) {
          shape_error = std::current_exception();
        }
      });
    } catch (const std::system_error&) {  // no thread: signalShapeQa scans
    }
  }
  struct Joiner {
    std::thread& t;
    ~Joiner() {
      if (t.joinable()) t.join();
    }
  } joiner{shaper};
  for (std::size_t k = 0; k < P.axes.size(); ++k)
    detail::signalQa(P.axes[k].data(), static_cast<std::int64_t>(P.axes[k].size()), axisQaInfo(L, st, k, tau0, opt), opt,
                     s);
  const bool scanned = shaper.joinable();
  if (scanned) shaper.join();
  if (shape_error) std::rethrow_exception(shape_error);
  // spikes and heavy tails (spike_qa.hpp): warnings, and --spikes remove|split
  const auto spike_drops = detail::signalShapeQa(
      P.axes, s.axis_names, opt.spikes, [&st](std::int64_t r) { return st.lineOfRow(r); },
      [&s](ImportWarning w) { addWarning(s, std::move(w)); }, s, scanned ? &shapes : nullptr);

  // runs: the gap-free segments, less the spike clusters under --spikes split
  ImportResult result;
  const std::string stem = stemOf(s.path);
  starts.push_back(rows);
  std::vector<detail::RowRange> segments;
  for (std::size_t g = 0; g + 1 < starts.size(); ++g) segments.emplace_back(starts[g], starts[g + 1]);
  if (!spike_drops.empty()) segments = detail::cutSegments(segments, spike_drops);
  if (segments.empty())
    return Error::layout("no samples are left once the spike clusters are dropped", s.path);
  const std::size_t nseg = segments.size();
  for (std::size_t g = 0; g < nseg; ++g) {
    const std::int64_t a = segments[g].first, b = segments[g].second;
    Run run;
    run.name = nseg == 1 ? stem : stem + " #" + std::to_string(g + 1);
    run.source_path = s.path;
    run.first_line = st.lineOfRow(a);
    if (L.time_col >= 0) {
      // exact checkpoint + float steps after it
      auto it = std::upper_bound(st.checkpoints.begin(), st.checkpoints.end(), a,
                                 [](std::int64_t r, const detail::TimeCheckpoint& c) { return r < c.row; });
      double t = s.time.start_time;
      if (it != st.checkpoints.begin()) {
        --it;
        t = detail::timeFixedToSeconds(it->t, unitExp(L.time_unit));
        for (std::int64_t r = it->row + 1; r <= a; ++r) t += P.dt[static_cast<std::size_t>(r)];
      }
      run.start_time = t;
    }
    for (std::size_t k = 0; k < P.axes.size(); ++k) {
      Axis ax;
      ax.name = s.axis_names[k];
      ax.unit = s.axis_units[k];
      ax.tau0 = tau0;
      ax.kind = opt.kind;
      if (nseg == 1 && a == 0 && b == rows) ax.data = std::move(P.axes[k]);
      else ax.data.assign(P.axes[k].begin() + a, P.axes[k].begin() + b);
      run.axes.push_back(std::move(ax));
    }
    result.runs.push_back(std::move(run));
  }
  detail::runQa(result.runs, opt, s, [&](std::size_t run, std::int64_t sample) { return st.lineOfRow(starts[run] + sample); });
  s.runs = static_cast<std::int64_t>(result.runs.size());
  result.summary = std::move(s);
  return result;
}

Error regionError(const RegionState& st, int code, const std::string& path) {
  if (code == -1) return ioError(path, "read error");
  return Error::layout("line longer than 1 MiB", path, st.line);
}


// Parses the windows of a reader. make_out() gives where rows go; on_full() runs when the output
// is full (grow or flush; an Error stops); tick(bytes) after each window, false = cancel.
template <class MakeOut, class OnFull, class Tick>
std::optional<Error> parseWindows(const Layout& L, WindowReader& reader, const std::string& path, RegionState& st,
                                  MakeOut&& make_out, OnFull&& on_full, Tick&& tick) {
  const double unit_s = timeUnitSeconds(L.time_unit);
  for (;;) {
    const char* b = nullptr;
    const char* e = nullptr;
    bool at_eof = false;
    int r = reader.next(&b, &e, &at_eof);
    if (r == 0) break;
    if (r < 0) return regionError(st, r, path);
    while (b < e) {
      const char* stop = detail::parseLines(L, b, e, at_eof, path, unit_s, st, make_out());
      if (!stop) return *st.error;
      if (stop < e) {
        if (auto err = on_full()) return err;
      }
      b = stop;
    }
    if (!tick(reader.consumed())) return Error::cancelled(path);
  }
  return std::nullopt;
}

// Parses one region into preallocated columns starting at `base`, growing them when `grow` is set.
template <class Tick>
std::optional<Error> parseRegion(const Layout& L, WindowReader& reader, const std::string& path, RegionState& st,
                                 Parsed& P, std::int64_t base, std::int64_t capacity, bool grow, Tick&& tick) {
  const std::size_t na = static_cast<std::size_t>(L.axes());
  std::vector<double*> ptrs(na);
  auto make_out = [&] {
    for (std::size_t k = 0; k < na; ++k) ptrs[k] = P.axes[k].data() + base;
    return RowOutput{ptrs.data(), L.time_col >= 0 ? P.dt.data() + base : nullptr, capacity};
  };
  auto on_full = [&]() -> std::optional<Error> {
    if (!grow) return Error::layout("internal: more rows than lines", path, st.line);
    std::int64_t cap = std::max<std::int64_t>(capacity * 3 / 2, capacity + 65536);
    for (auto& v : P.axes) v.resize(static_cast<std::size_t>(base + cap));
    if (L.time_col >= 0) P.dt.resize(static_cast<std::size_t>(base + cap));
    capacity = cap;
    return std::nullopt;
  };
  return parseWindows(L, reader, path, st, make_out, on_full, tick);
}

// Collects the first exact positive steps (for an exact tau0) from the start of the data.
void collectSampleSteps(const Layout& L, std::string_view data, const std::string& path, Parsed& P) {
  if (L.time_col < 0) return;
  constexpr std::int64_t kRows = 64;
  RegionState st;
  st.reset(L, L.data_line);
  std::vector<std::vector<double>> cols(static_cast<std::size_t>(L.axes()), std::vector<double>(kRows));
  std::vector<double*> ptrs;
  for (auto& c : cols) ptrs.push_back(c.data());
  std::vector<float> dt(kRows);
  std::vector<TimeFixed> times;
  // parse row by row to get the exact stamps; complete lines only
  const char* p = data.data();
  const char* end = data.data() + data.size();
  while (end > p && end[-1] != '\n' && end[-1] != '\r') --end;
  RowOutput out{ptrs.data(), dt.data(), 1};
  TimeFixed prev = 0;
  bool have = false;
  for (std::int64_t i = 0; i < kRows && p < end; ++i) {
    st.rows = 0;
    const char* stop = detail::parseLines(L, p, end, false, path, 1.0, st, out);
    if (!stop || st.rows == 0) break;
    if (have && st.prev_time - prev > 0) P.sample_steps.push_back(st.prev_time - prev);
    prev = st.prev_time;
    have = true;
    p = stop;
  }
}


}  // namespace

// ---- the one open / detect / validate step ------------------------------------------------
// importFile, importBuffer, importFiles and streamFile all start here: the options are checked
// once, the file opened, its first bytes offered to the other format readers, the encoding
// found (UTF-16 decoded, a BOM skipped) and the text layout detected. What follows is only the
// parse of the data, in memory, from a plain file (two threads) or from a stream.

namespace {

// The options every entry point checks once, before reading (as Ceres' Options::IsValid).
std::optional<Error> validateOptions(const ImportOptions& opt, const std::string& path) {
  if (opt.rate_hz && !(std::isfinite(*opt.rate_hz) && *opt.rate_hz > 0 && *opt.rate_hz <= 1e9))
    return Error::usage("the rate must be a finite number in (0, 1e9] Hz", path);
  if (auto bad = opt.spikes.validate(); !bad.empty()) return Error::usage(bad, path);
  return std::nullopt;
}

enum class Encoding { Utf8, Utf8Bom, Utf16Le, Utf16Be };

Encoding detectEncoding(std::string_view head) {
  if (head.size() >= 2 && head[0] == '\xFF' && head[1] == '\xFE') return Encoding::Utf16Le;
  if (head.size() >= 2 && head[0] == '\xFE' && head[1] == '\xFF') return Encoding::Utf16Be;
  if (head.size() >= 3 && head.compare(0, 3, "\xEF\xBB\xBF") == 0) return Encoding::Utf8Bom;
  return Encoding::Utf8;
}
bool isUtf16(Encoding e) { return e == Encoding::Utf16Le || e == Encoding::Utf16Be; }
const char* encodingName(Encoding e) {
  switch (e) {
    case Encoding::Utf8: return "utf-8";
    case Encoding::Utf8Bom: return "utf-8 bom";
    case Encoding::Utf16Le: return "utf-16le";
    case Encoding::Utf16Be: return "utf-16be";
  }
  return "utf-8";
}

bool isGzPath(const std::string& path) {
  return path.size() > 3 && (path.compare(path.size() - 3, 3, ".gz") == 0 || path.compare(path.size() - 3, 3, ".GZ") == 0);
}

Result<int> openChecked(const std::string& path, struct stat* sb) {
  if (path.empty()) return ioError(path, "no file name given");
  if (::stat(path.c_str(), sb) != 0) {
    if (errno == ENOENT) return ioError(path, "no such file");
    return ioError(path, std::string("cannot access the file: ") + std::strerror(errno));
  }
  if (S_ISDIR(sb->st_mode)) return ioError(path, "is a directory, not a file");
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return ioError(path, std::string("cannot open the file: ") + std::strerror(errno));
  return fd;
}

enum class OpenMode { Whole, Stream };

// An input opened, its encoding handled and its layout detected.
struct OpenedText {
  ImportSummary summary;            // path, gzip, encoding, bytes (set at the end for streams)
  Layout layout;
  Parsed parsed;                    // sample_steps only, so far
  // Where the data is: the whole text in memory, a plain file from data_begin on, or a stream
  // (.gz) whose first data bytes are data_head.
  enum class Where { Memory, File, Stream } where = Where::Memory;
  std::string owned;                // storage of `text` when the importer read or decoded it
  std::string_view text;            // Memory: the whole text, BOM removed
  Fd fd;
  std::int64_t size = 0;            // File: the file size
  std::int64_t data_begin = 0;      // File: byte offset of the first data line
  std::unique_ptr<gzFile_s, int (*)(gzFile)> gz{nullptr, gzclose};
  std::unique_ptr<ByteSource> source;  // Stream: the bytes after the head
  std::string head;                 // File/Stream: the first bytes read
  std::string_view data_head;       // Stream: the head from the first data line on
  std::int64_t compressed = 0;      // Stream: the .gz file size
};

// The layout of the text at `sample` (a head, or the whole text when `complete`) and the first
// exact time steps after its data start.
std::optional<Error> detectLayout(OpenedText& O, std::string_view sample, bool complete, const ImportOptions& opt) {
  auto layout = detail::analyzeLayout(sample, complete, opt, O.summary.path);
  if (!layout) return layout.error();
  O.layout = std::move(layout.value());
  collectSampleSteps(O.layout, sample.substr(O.layout.data_offset), O.summary.path, O.parsed);
  return std::nullopt;
}

// Text in memory (a buffer, a small or UTF-16 file, a small .gz): decodes UTF-16, skips a BOM.
std::optional<Error> openMemory(OpenedText& O, std::string_view text, const ImportOptions& opt) {
  ImportSummary& s = O.summary;
  const Encoding enc = detectEncoding(text);
  if (isUtf16(enc)) {
    auto u = detail::utf16ToUtf8(text.substr(2), enc == Encoding::Utf16Le);
    if (!u) return Error::encoding("malformed UTF-16 text", s.path);
    if (s.bytes == 0) s.bytes = static_cast<std::int64_t>(text.size());
    O.owned = std::move(*u);
    text = O.owned;
    s.encoding = encodingName(enc);
  } else if (enc == Encoding::Utf8Bom) {
    text.remove_prefix(3);
    s.encoding = encodingName(enc);
  } else {
    s.encoding = encodingName(enc);
  }
  if (s.bytes == 0) s.bytes = static_cast<std::int64_t>(text.size());
  O.where = OpenedText::Where::Memory;
  O.text = text;
  return detectLayout(O, text.substr(0, std::min(text.size(), kHead)), text.size() <= kHead, opt);
}

// A .gz file: small ones are decompressed whole, larger ones streamed after the head.
std::optional<Error> openGz(OpenedText& O, const ImportOptions& opt, OpenMode mode) {
  const std::string& path = O.summary.path;
  O.compressed = O.size;
  ::close(O.fd.fd);
  O.fd.fd = -1;
  O.gz.reset(gzopen(path.c_str(), "rb"));
  if (!O.gz) return ioError(path, "cannot open the file");
  gzbuffer(O.gz.get(), 256 * 1024);
  O.summary.gzip = true;
  O.source = std::make_unique<GzSource>(O.gz.get());
  if (!readUpTo(*O.source, kHead + 1, O.head)) {
    int errnum = 0;
    return Error::io(std::string("cannot decompress: ") + gzerror(O.gz.get(), &errnum), path);
  }
  if (O.head.size() <= kHead) {
    O.summary.bytes = static_cast<std::int64_t>(O.head.size());
    O.owned = std::move(O.head);
    return openMemory(O, O.owned, opt);
  }
  const Encoding enc = detectEncoding(O.head);
  if (isUtf16(enc))
    return Error::encoding(mode == OpenMode::Stream
                     ? "UTF-16 text cannot be streamed; import it whole or save it as UTF-8"
                     : "UTF-16 text larger than 1 MiB inside .gz is not supported; save it as UTF-8", path);
  O.summary.encoding = encodingName(enc);
  const std::size_t bom = enc == Encoding::Utf8Bom ? 3 : 0;
  O.where = OpenedText::Where::Stream;
  const std::string_view hv(O.head);
  if (auto err = detectLayout(O, hv.substr(bom, kHead - bom), false, opt)) return err;
  O.data_head = hv.substr(bom + O.layout.data_offset);
  return std::nullopt;
}

// A plain file: small or UTF-16 ones are read whole, larger ones parsed from the file.
std::optional<Error> openPlain(OpenedText& O, const ImportOptions& opt, OpenMode mode) {
  const std::string& path = O.summary.path;
  const Encoding enc = detectEncoding(O.head);
  if (isUtf16(enc) && mode == OpenMode::Stream && O.size > static_cast<std::int64_t>(kHead))
    return Error::encoding("UTF-16 text cannot be streamed; import it whole or save it as UTF-8", path);
  if (isUtf16(enc) || O.size <= static_cast<std::int64_t>(kHead)) {
    if (O.size <= static_cast<std::int64_t>(kHead)) {
      O.owned = std::move(O.head);
    } else {
      FileRange src(O.fd.fd, 0, O.size);
      if (!readUpTo(src, static_cast<std::size_t>(O.size), O.owned)) return ioError(path, "read error");
    }
    return openMemory(O, O.owned, opt);
  }
  O.summary.encoding = encodingName(enc);
  O.summary.bytes = O.size;
  const std::size_t bom = enc == Encoding::Utf8Bom ? 3 : 0;
  O.where = OpenedText::Where::File;
  const std::string_view hv(O.head);
  if (auto err = detectLayout(O, hv.substr(bom, kHead - bom), false, opt)) return err;
  O.data_begin = static_cast<std::int64_t>(bom + O.layout.data_offset);
  return std::nullopt;
}

// Opens a file: validates the options, offers the file to the other format readers (*reader is
// set when one claims it; nothing else is done then), else opens it as text.
Result<std::unique_ptr<OpenedText>> openFile(const std::string& path, const ImportOptions& opt, OpenMode mode,
                                  const detail::FormatReader** reader) {
  if (auto err = validateOptions(opt, path)) return *err;
  auto O = std::make_unique<OpenedText>();
  O->summary.path = path;
  struct stat sb {};
  if (::stat(path.c_str(), &sb) == 0 && S_ISDIR(sb.st_mode)) {  // a reader may take a folder (a ROS 2 bag)
    *reader = detail::findFormatReader(path, {}, opt);
    if (*reader) return O;
  }
  auto fdr = openChecked(path, &sb);
  if (!fdr) return fdr.error();
  O->fd.fd = fdr.value();
  O->size = sb.st_size;
  {
    FileRange src(O->fd.fd, 0, O->size);
    if (!readUpTo(src, kHead + 1, O->head)) return ioError(path, std::string("read error: ") + std::strerror(errno));
  }
  *reader = detail::findFormatReader(path, O->head, opt);
  if (*reader) return O;
  if (auto err = isGzPath(path) ? openGz(*O, opt, mode) : openPlain(*O, opt, mode)) return *err;
  return O;
}

// Opens text already in memory (not copied: `text` must outlive the result).
Result<std::unique_ptr<OpenedText>> openBuffer(std::string_view text, const std::string& path,
                                    const ImportOptions& opt) {
  if (auto err = validateOptions(opt, path)) return *err;
  auto O = std::make_unique<OpenedText>();
  O->summary.path = path;
  if (auto err = openMemory(*O, text, opt)) return *err;
  return O;
}

class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::string_view text) : text_(text) {}
  std::int64_t read(char* dst, std::size_t n) override {
    const std::size_t k = std::min(n, text_.size() - pos_);
    std::memcpy(dst, text_.data() + pos_, k);
    pos_ += k;
    return static_cast<std::int64_t>(k);
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

// ---- the parse of the data, by where it is -------------------------------------------------

// The columns trimmed to the rows read, then the common end (time QA, signal QA, runs).
Result<ImportResult> finishParsed(OpenedText& O, const ImportOptions& opt) {
  Parsed& P = O.parsed;
  for (auto& v : P.axes) v.resize(static_cast<std::size_t>(P.st.rows));
  if (!P.dt.empty()) P.dt.resize(static_cast<std::size_t>(P.st.rows));
  O.summary.lines = P.st.line - 1;
  return finish(O.layout, P, opt, std::move(O.summary));
}

// The whole text in memory.
Result<ImportResult> parseMemory(OpenedText& O, const ImportOptions& opt, const ProgressFn& progress) {
  const Layout& L = O.layout;
  Parsed& P = O.parsed;
  const std::string& path = O.summary.path;
  const std::string_view text = O.text;
  const char* b = text.data() + L.data_offset;
  const char* e = text.data() + text.size();
  const std::int64_t cap = detail::countLines(b, e) + 1;
  P.axes.assign(static_cast<std::size_t>(L.axes()), std::vector<double>());
  const int threads = detail::parseThreads(opt.threads);
  for (auto& v : P.axes) allocateColumn(v, static_cast<std::size_t>(cap), threads);
  if (L.time_col >= 0) allocateColumn(P.dt, static_cast<std::size_t>(cap), threads);
  P.st.reset(L, L.data_line);
  std::vector<double*> ptrs;
  for (auto& v : P.axes) ptrs.push_back(v.data());
  RowOutput out{ptrs.data(), P.dt.empty() ? nullptr : P.dt.data(), cap};
  // in slices so that progress is reported
  const char* p = b;
  const double unit_s = timeUnitSeconds(L.time_unit);
  while (p < e) {
    const char* slice_end = p + std::min<std::ptrdiff_t>(e - p, static_cast<std::ptrdiff_t>(kWindow));
    if (slice_end < e) slice_end = detail::nextLineStart(slice_end, e);
    const char* stop = detail::parseLines(L, p, slice_end, slice_end == e, path, unit_s, P.st, out);
    if (!stop) return *P.st.error;
    if (stop < slice_end) return Error::layout("internal: more rows than lines", path, P.st.line);
    p = stop;
    if (!reportProgress(progress, static_cast<double>(p - text.data()) / static_cast<double>(text.size())))
      return Error::cancelled(path);
  }
  return finishParsed(O, opt);
}

// A stream of unknown length (.gz): columns grow as rows come.
Result<ImportResult> parseStream(OpenedText& O, const ImportOptions& opt, const ProgressFn& progress) {
  const Layout& L = O.layout;
  Parsed& P = O.parsed;
  const std::string& path = O.summary.path;
  WindowReader reader(*O.source, kWindow);
  reader.prime(O.data_head);
  std::int64_t cap = std::max<std::int64_t>(65536, O.compressed * 4 / 40);
  P.axes.assign(static_cast<std::size_t>(L.axes()), std::vector<double>());
  for (auto& v : P.axes) v.resize(static_cast<std::size_t>(cap));
  if (L.time_col >= 0) P.dt.resize(static_cast<std::size_t>(cap));
  P.st.reset(L, L.data_line);
  gzFile f = O.gz.get();
  const std::int64_t compressed = O.compressed;
  auto tick = [&](std::int64_t) {
    double frac = compressed > 0 ? static_cast<double>(gzoffset(f)) / static_cast<double>(compressed) : 0.0;
    return reportProgress(progress, std::min(0.99, frac));
  };
  if (auto err = parseRegion(L, reader, path, P.st, P, 0, cap, true, tick)) return *err;
  O.summary.bytes = reader.consumed() + static_cast<std::int64_t>(O.head.size());
  return finishParsed(O, opt);
}

// One piece of a region's rows: in its slice of the shared columns, or (after the slice filled
// up) in columns of its own that grow.
struct Piece {
  RegionState st;
  std::int64_t base = 0;                   // shared: first row's index in the shared columns
  bool own = false;
  std::vector<std::vector<double>> axes;   // own storage
  std::vector<float> dt;
};

// Parses a region [from, to) of the file into pieces: first the shared columns at `base` with
// `capacity` rows, then own growing columns if that is not enough. Line numbers start at
// `first_line` (1 for a region whose first line is not known yet: shifted after).
template <class Tick>
std::optional<Error> parsePieces(const Layout& L, int fd, std::int64_t from, std::int64_t to, const std::string& path,
                                 Parsed& P, std::int64_t base, std::int64_t capacity, std::int64_t first_line,
                                 std::vector<Piece>& pieces, double* read_s, double* parse_s, Tick&& tick) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t na = static_cast<std::size_t>(L.axes());
  const bool has_time = L.time_col >= 0;
  pieces.clear();
  pieces.emplace_back();
  pieces.back().base = base;
  RegionState st;
  st.reset(L, first_line);
  std::vector<double*> ptrs(na);
  std::int64_t cap = capacity;
  auto make_out = [&] {
    Piece& pc = pieces.back();
    for (std::size_t k = 0; k < na; ++k) ptrs[k] = pc.own ? pc.axes[k].data() : P.axes[k].data() + pc.base;
    float* dt = !has_time ? nullptr : pc.own ? pc.dt.data() : P.dt.data() + pc.base;
    return RowOutput{ptrs.data(), dt, cap};
  };
  auto on_full = [&]() -> std::optional<Error> {
    Piece& pc = pieces.back();
    if (pc.own) {  // grow
      cap = std::max<std::int64_t>(cap * 3 / 2, cap + 65536);
      for (auto& v : pc.axes) v.resize(static_cast<std::size_t>(cap));
      if (has_time) pc.dt.resize(static_cast<std::size_t>(cap));
      return std::nullopt;
    }
    // the slice is full: close this piece, go on in own columns
    const std::int64_t line = st.line;
    pc.st = std::move(st);
    st.reset(L, line);
    pieces.emplace_back();
    Piece& next = pieces.back();
    next.own = true;
    cap = std::max<std::int64_t>(65536, capacity / 8);
    next.axes.assign(na, std::vector<double>(static_cast<std::size_t>(cap)));
    if (has_time) next.dt.assign(static_cast<std::size_t>(cap), 0.0f);
    return std::nullopt;
  };
  FileRange src(fd, from, to);
  WindowReader reader(src, kWindow);
  auto err = parseWindows(L, reader, path, st, make_out, on_full, tick);
  pieces.back().st = std::move(st);
  *read_s = src.readSeconds();
  *parse_s = secondsSince(t0) - *read_s;
  return err;
}

// Adds d to every line number of a region state (a region parsed before its first line was known).
void shiftLines(RegionState& st, std::int64_t d) {
  st.line += d;
  if (st.blank) st.blank_first += d;
  if (st.comment) st.comment_first += d;
  if (st.truncated) st.truncated_line += d;
  for (auto& j : st.jumps) j.line += d;
  if (st.next_expected_line >= 0) st.next_expected_line += d;
  if (st.error) st.error->line += d;
}

// Appends region state b (rows already moved to start at st.rows) to st; dt holds the joined steps.
void appendState(const Layout& L, RegionState& st, const RegionState& b, float* dt) {
  const std::int64_t r1 = st.rows;
  if (b.rows > 0) {
    if (L.time_col >= 0) {
      if (st.have_time) {
        TimeFixed d = b.first_time - st.prev_time;
        dt[r1] = static_cast<float>(detail::timeFixedToDouble(d) * timeUnitSeconds(L.time_unit));
        if (d <= 0) st.events.push_back({r1, d});
      } else {
        st.first_time = b.first_time;
        st.have_time = true;
      }
      st.prev_time = b.prev_time;
      st.time_integral = st.time_integral && b.time_integral;
    }
    for (const auto& e : b.events) st.events.push_back({e.row + r1, e.dt});
    for (const auto& j : b.jumps) st.jumps.push_back({j.row + r1, j.line});
    for (const auto& c : b.checkpoints) st.checkpoints.push_back({c.row + r1, c.t});
    for (std::size_t k = 0; k < st.frac_digits.size(); ++k) {
      st.frac_digits[k] = std::max(st.frac_digits[k], b.frac_digits[k]);
      st.exponent[k] = static_cast<char>(st.exponent[k] | b.exponent[k]);
    }
    st.rows = r1 + b.rows;
  }
  if (b.blank) {
    if (!st.blank) st.blank_first = b.blank_first;
    st.blank += b.blank;
  }
  if (b.comment) {
    if (!st.comment) st.comment_first = b.comment_first;
    st.comment += b.comment;
  }
  if (b.truncated) {
    st.truncated = true;
    st.truncated_line = b.truncated_line;
    st.truncated_reason = b.truncated_reason;
  }
  st.line = b.line;
}

// Rows per byte of data, from the complete lines of the head (at least 1 per 1 MiB).
double rowsPerByte(std::string_view data_head) {
  while (!data_head.empty() && data_head.back() != '\n' && data_head.back() != '\r') data_head.remove_suffix(1);
  if (data_head.empty()) return 1.0 / static_cast<double>(kMaxLineLength);
  return static_cast<double>(detail::countLines(data_head.data(), data_head.data() + data_head.size())) /
         static_cast<double>(data_head.size());
}

// A plain file, read once: in two regions on two threads when large, each into its slice of
// columns sized from the head's line length (a region that outgrows its slice goes on in
// columns of its own); the second region's line numbers are shifted once the first is done.
Result<ImportResult> parseFile(OpenedText& O, const ImportOptions& opt, const ProgressFn& progress) {
  const Layout& L = O.layout;
  Parsed& P = O.parsed;
  const std::string& path = O.summary.path;
  const int fd = O.fd.fd;
  const std::int64_t size = O.size;
  const std::int64_t data_begin = O.data_begin;
  const std::int64_t data_bytes = size - data_begin;
  const int threads = detail::parseThreads(opt.threads);
  // region split at a line start near the middle
  std::int64_t split = size;
  if (threads >= 2 && data_bytes >= kParallelMin) {
    std::int64_t mid = data_begin + data_bytes / 2;
    std::string probe;
    FileRange src(fd, mid, size);
    if (!readUpTo(src, static_cast<std::size_t>(std::min<std::int64_t>(size - mid, kMaxLineLength + 2)), probe))
      return ioError(path, "read error");
    const char* pb = probe.data();
    const char* pe = pb + probe.size();
    const char* q = pb;
    while (q < pe && *q != '\n' && *q != '\r') ++q;
    if (q + 1 < pe) split = mid + (detail::nextLineStart(q, pe) - pb);  // a terminator with a known next byte
  }
  const bool two = split < size;
  const double per_byte = rowsPerByte(std::string_view(O.head).substr(static_cast<std::size_t>(data_begin)));
  auto estimate = [&](std::int64_t bytes) {
    return static_cast<std::int64_t>(static_cast<double>(bytes) * per_byte * 1.04) + 4096;
  };
  const std::int64_t cap_a = estimate(split - data_begin);
  const std::int64_t cap_b = two ? estimate(size - split) : 0;
  P.axes.assign(static_cast<std::size_t>(L.axes()), std::vector<double>());
  for (auto& v : P.axes) allocateColumn(v, static_cast<std::size_t>(cap_a + cap_b), threads);
  if (L.time_col >= 0) allocateColumn(P.dt, static_cast<std::size_t>(cap_a + cap_b), threads);

  const double total = static_cast<double>(std::max<std::int64_t>(1, data_bytes));
  std::atomic<std::int64_t> done_b{0};
  std::atomic<bool> cancel{false};
  std::vector<Piece> pieces_a, pieces_b;
  std::optional<Error> err_a, err_b;
  std::int64_t done_a = 0;
  auto tick_a = [&](std::int64_t bytes) {
    done_a = bytes;
    if (cancel.load()) return false;
    if (!reportProgress(progress, 0.95 * static_cast<double>(done_a + done_b.load()) / total)) {
      cancel = true;
      return false;
    }
    return true;
  };
  auto tick_b = [&](std::int64_t bytes) {
    done_b = bytes;
    return !cancel.load();
  };
  std::atomic<bool> b_finished{false};
  double read_a = 0, parse_a = 0, read_b = 0, parse_b = 0;
  std::thread tb;
  if (two) {
    tb = std::thread([&] {
      try {
        err_b = parsePieces(L, fd, split, size, path, P, cap_a, cap_b, 1, pieces_b, &read_b, &parse_b, tick_b);
      } catch (const std::bad_alloc&) {
        err_b = Error::io("out of memory while importing", path);
      }
      b_finished = true;
    });
  }
  try {
    err_a = parsePieces(L, fd, data_begin, split, path, P, 0, cap_a, L.data_line, pieces_a, &read_a, &parse_a, tick_a);
  } catch (const std::bad_alloc&) {
    err_a = Error::io("out of memory while importing", path);
  }
  if (err_a) cancel = true;  // region B's result no longer matters
  if (two) {
    while (!b_finished.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const double frac = 0.95 * static_cast<double>(done_a + done_b.load()) / total;
      if (!cancel.load() && !reportProgress(progress, frac)) cancel = true;
    }
    tb.join();
  }
  if (err_a) return *err_a;
  const std::int64_t shift = pieces_a.back().st.line - 1;  // region B's first line is A's next line
  if (err_b) {
    if (err_b->code != ErrorCode::Cancelled && err_b->line > 0) err_b->line += shift;
    return *err_b;
  }
  if (cancel) return Error::cancelled(path);
  for (auto& pc : pieces_b) shiftLines(pc.st, shift);

  // join the pieces: A's, then B's
  std::vector<Piece*> all;
  for (auto& pc : pieces_a) all.push_back(&pc);
  for (auto& pc : pieces_b) all.push_back(&pc);
  std::int64_t rows = 0;
  bool any_own = false;
  for (const Piece* pc : all) {
    rows += pc->st.rows;
    any_own = any_own || pc->own;
  }
  const std::size_t na = static_cast<std::size_t>(L.axes());
  const bool has_time = L.time_col >= 0;
  if (!any_own) {
    if (two && pieces_b[0].st.rows > 0 && pieces_a[0].st.rows != cap_a) {  // close the hole after A
      const auto r1 = static_cast<std::size_t>(pieces_a[0].st.rows);
      const auto rb = static_cast<std::size_t>(pieces_b[0].st.rows);
      for (auto& v : P.axes) std::memmove(v.data() + r1, v.data() + cap_a, rb * sizeof(double));
      if (has_time) std::memmove(P.dt.data() + r1, P.dt.data() + cap_a, rb * sizeof(float));
    }
  } else {  // an estimate was short: gather every piece into new columns
    std::vector<std::vector<double>> axes(na);
    for (auto& v : axes) allocateColumn(v, static_cast<std::size_t>(rows), threads);
    std::vector<float> dt;
    if (has_time) allocateColumn(dt, static_cast<std::size_t>(rows), threads);
    std::size_t at = 0;
    for (const Piece* pc : all) {
      const auto n = static_cast<std::size_t>(pc->st.rows);
      for (std::size_t k = 0; k < na; ++k)
        std::memcpy(axes[k].data() + at, (pc->own ? pc->axes[k].data() : P.axes[k].data() + pc->base), n * sizeof(double));
      if (has_time) std::memcpy(dt.data() + at, pc->own ? pc->dt.data() : P.dt.data() + pc->base, n * sizeof(float));
      at += n;
    }
    P.axes = std::move(axes);
    P.dt = std::move(dt);
  }
  P.st = std::move(all[0]->st);
  for (std::size_t i = 1; i < all.size(); ++i) appendState(L, P.st, all[i]->st, P.dt.data());
  O.summary.read_seconds = read_a + read_b;
  O.summary.parse_seconds = parse_a + parse_b;
  auto res = finishParsed(O, opt);
  if (res) reportProgress(progress, 1.0);
  return res;
}

}  // namespace

// ---- columns from the other format readers ----------------------------------------------

namespace detail {

Result<ImportResult> importColumns(ImportedColumns c, const ImportOptions& opt, ImportSummary s) {
  const std::string path = s.path;
  if (auto err = validateOptions(opt, path)) return *err;
  const bool has_time = !c.time_ns.empty();
  if (!has_time && !opt.rate_hz)
    return Error::time("no time stamps in the file; give --rate HZ", path);
  Layout L;
  if (has_time) L.names.push_back(c.time_name.empty() ? std::string("time") : c.time_name);
  for (const auto& n : c.names) L.names.push_back(n);
  L.nfields = static_cast<int>(L.names.size());
  L.time_col = has_time ? 0 : -1;
  L.time_unit = TimeUnit::Nanoseconds;
  L.data_line = c.first_index;
  const int first_axis = has_time ? 1 : 0;
  std::vector<std::size_t> picked;  // indices into c.axes
  if (opt.columns.empty()) {
    for (std::size_t k = 0; k < c.axes.size(); ++k) picked.push_back(k);
  } else {
    for (const auto& spec : opt.columns) {
      std::optional<std::size_t> at;
      const bool digits = std::all_of(spec.begin(), spec.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
      if (digits && spec.size() < 10) {
        const auto idx = static_cast<std::size_t>(std::stoul(spec));
        if (idx >= 1 && idx <= c.names.size()) at = idx - 1;
      } else {
        for (std::size_t k = 0; k < c.names.size(); ++k)
          if (c.names[k] == spec) at = k;
      }
      if (!at) {
        std::string list;
        for (const auto& n : c.names) list += (list.empty() ? "" : ", ") + n;
        return Error::layout("no column '" + spec + "' (columns: " + list + ")", path);
      }
      if (std::find(picked.begin(), picked.end(), *at) != picked.end())
        return Error::usage("column '" + spec + "' is selected twice", path);
      picked.push_back(*at);
    }
  }
  for (std::size_t k : picked) L.axis_cols.push_back(first_axis + static_cast<int>(k));
  if (L.axis_cols.empty()) return Error::layout("no numeric columns to import", path);
  if (auto err = detail::assignAxisFactors(opt, L, path)) return *err;
  const std::int64_t n = c.axes.empty() ? 0 : static_cast<std::int64_t>(c.axes[picked[0]].size());
  Parsed P;
  for (std::size_t j = 0; j < picked.size(); ++j) {
    std::vector<double>& v = c.axes[picked[j]];
    if (static_cast<std::int64_t>(v.size()) != n)
      return Error::layout("the columns differ in length", path);
    if (L.factors[j] != 1.0)
      for (double& x : v) x *= L.factors[j];
    for (std::int64_t i = 0; i < n; ++i)
      if (!std::isfinite(v[static_cast<std::size_t>(i)]))
        return Error::number("column '" + c.names[picked[j]] + "' holds a non-finite value (NaN or infinity)", path, c.first_index + i);
    P.axes.push_back(std::move(v));
  }
  RegionState& st = P.st;
  st.reset(L, c.first_index);
  for (auto& e : st.exponent) e = 1;  // binary: no printed resolution
  st.rows = n;
  st.line = c.first_index + n;
  if (n > 0) st.jumps.push_back({0, c.first_index});
  if (has_time) {
    if (static_cast<std::int64_t>(c.time_ns.size()) != n)
      return Error::layout("the time stamps and the samples differ in count", path);
    constexpr TimeFixed kNs = static_cast<TimeFixed>(1000000000) * 1000000000;  // 1 ns in 1e-18 ns
    P.dt.assign(static_cast<std::size_t>(n), 0.0f);
    st.have_time = n > 0;
    st.first_time = n > 0 ? static_cast<TimeFixed>(c.time_ns[0]) * kNs : 0;
    for (std::int64_t r = 0; r < n; ++r) {
      const TimeFixed t = static_cast<TimeFixed>(c.time_ns[static_cast<std::size_t>(r)]) * kNs;
      if (r > 0) {
        const TimeFixed d = t - st.prev_time;
        if (d <= 0) st.events.push_back({r, d});
        else if (P.sample_steps.size() < 64) P.sample_steps.push_back(d);
        P.dt[static_cast<std::size_t>(r)] = static_cast<float>(detail::timeFixedToDouble(d) * 1e-9);
        if (P.dt[static_cast<std::size_t>(r)] > 1.25f * P.dt[static_cast<std::size_t>(r - 1)] && r % 4096 != 0)
          st.checkpoints.push_back({r, t});
      }
      if (r % 4096 == 0) st.checkpoints.push_back({r, t});
      st.prev_time = t;
    }
  }
  auto res = finish(L, P, opt, std::move(s));
  if (res) {
    res.value().summary.delimiter = 0;
    res.value().summary.delimiter_name.clear();
  }
  return res;
}

}  // namespace detail

// ---- entry points -------------------------------------------------------------------------

Result<ImportResult> importBuffer(std::string_view text, const std::string& display_path, const ImportOptions& options,
                                  const ProgressFn& progress) {
  try {
    auto opened = openBuffer(text, display_path, options);
    if (!opened) return opened.error();
    return parseMemory(*opened.value(), options, progress);
  } catch (const std::bad_alloc&) {
    return Error::io("out of memory while importing", display_path);
  }
}

Result<ImportResult> importFile(const std::string& path, const ImportOptions& opt, const ProgressFn& progress) {
  try {
    const detail::FormatReader* reader = nullptr;
    auto opened = openFile(path, opt, OpenMode::Whole, &reader);
    if (!opened) return opened.error();
    if (reader) {
      opened.value().reset();  // the reader opens the file itself
      return reader->read(path, opt, progress);
    }
    OpenedText& O = *opened.value();
    switch (O.where) {
      case OpenedText::Where::Memory: return parseMemory(O, opt, progress);
      case OpenedText::Where::Stream: return parseStream(O, opt, progress);
      case OpenedText::Where::File: break;
    }
    return parseFile(O, opt, progress);
  } catch (const std::bad_alloc&) {
    return Error::io("out of memory while importing", path);
  }
}
Result<ImportEstimate> estimateImport(const std::string& path, const ImportOptions& opt) {
  try {
    const detail::FormatReader* reader = nullptr;
    auto opened = openFile(path, opt, OpenMode::Stream, &reader);
    if (!opened) return opened.error();
    OpenedText& O = *opened.value();
    ImportEstimate e;
    if (reader) {
      // another format: its samples as doubles are at most ~2x the file (4-byte samples); the
      // row count is not known without the reader
      e.axes = 1;
      e.rows = O.size / 4;
      return e;
    }
    e.axes = O.layout.axes();
    if (O.where == OpenedText::Where::Memory) {
      e.rows = detail::countLines(O.text.data() + O.layout.data_offset, O.text.data() + O.text.size()) + 1;
      return e;
    }
    std::string_view data_head = O.where == OpenedText::Where::File
                                     ? std::string_view(O.head).substr(static_cast<std::size_t>(O.data_begin))
                                     : O.data_head;
    double total_bytes = static_cast<double>(O.size - O.data_begin);
    if (O.where == OpenedText::Where::Stream) {  // .gz: the head's compression ratio
      const double in = static_cast<double>(gzoffset(O.gz.get()));
      total_bytes = in > 0 ? static_cast<double>(O.size) * static_cast<double>(O.head.size()) / in
                           : static_cast<double>(O.size) * 4.0;
    }
    e.rows = static_cast<std::int64_t>(total_bytes * rowsPerByte(data_head)) + 1;
    return e;
  } catch (const std::bad_alloc&) {
    return Error::io("out of memory while importing", path);
  }
}

Result<Session> importFiles(const std::vector<std::string>& paths, const ImportOptions& options,
                            std::vector<ImportSummary>* summaries, const ProgressFn& progress) {
  Session session;
  if (paths.empty()) return Error::usage("no input file given");
  std::vector<std::string> axes;
  const double n = static_cast<double>(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    ProgressFn sub;
    if (progress) sub = [&, i](double f) { return progress((static_cast<double>(i) + f) / n); };
    auto r = importFile(paths[i], options, sub);
    if (!r) return r.error();
    auto& res = r.value();
    if (i == 0) {
      axes = res.summary.axis_names;
      session.name = stemOf(paths[0]);
    } else if (res.summary.axis_names != axes) {
      std::string a, b;
      for (const auto& x : axes) a += (a.empty() ? "" : ", ") + x;
      for (const auto& x : res.summary.axis_names) b += (b.empty() ? "" : ", ") + x;
      return Error::layout("the axes (" + b + ") differ from those of " + paths[0] + " (" + a + ")", paths[i], res.summary.header_line);
    } else if (!session.runs.empty() && session.runs[0].axes[0].tau0 > 0) {
      double t0 = session.runs[0].axes[0].tau0;
      if (std::abs(res.summary.tau0 - t0) > 0.01 * t0)
        addWarning(res.summary, {WarningCode::RateMismatch, "tau0 " + fmt(res.summary.tau0) + " s differs from " + fmt(t0) +
                                                      " s of " + paths[0], 0, 0});
    }
    for (auto& run : res.runs) session.runs.push_back(std::move(run));
    if (summaries) summaries->push_back(std::move(res.summary));
  }
  return session;
}

// ---- streaming ----------------------------------------------------------------------------

Status streamFile(const std::string& path, const ImportOptions& opt, const std::function<bool(const StreamChunk&)>& sink,
                  ImportSummary* summary_out, const ProgressFn& progress) {
  try {
    const detail::FormatReader* format = nullptr;
    auto opened = openFile(path, opt, OpenMode::Stream, &format);
    if (!opened) return opened.error();
    if (format) {
      if (!format->stream)
        return Error::usage(std::string(format->name) + " input cannot be streamed; import it whole", path);
      opened.value().reset();  // the reader opens the file itself
      return format->stream(path, opt, sink, summary_out, progress);
    }
    OpenedText& O = *opened.value();
    const Layout& L = O.layout;
    Parsed& P = O.parsed;
    ImportSummary& s = O.summary;
    std::unique_ptr<ByteSource> own_src;
    ByteSource* src = O.source.get();
    if (O.where == OpenedText::Where::Memory) {
      own_src = std::make_unique<MemorySource>(O.text.substr(L.data_offset));
      src = own_src.get();
    } else if (O.where == OpenedText::Where::File) {
      own_src = std::make_unique<FileRange>(O.fd.fd, O.data_begin, O.size);
      src = own_src.get();
    }
    WindowReader reader(*src, kWindow);
    if (O.where == OpenedText::Where::Stream) reader.prime(O.data_head);
    const bool gz = O.where == OpenedText::Where::Stream;
    gzFile gzf = O.gz.get();
    const std::int64_t size = O.where == OpenedText::Where::Memory ? static_cast<std::int64_t>(O.text.size())
                                                                   : O.size;

    constexpr std::int64_t kChunk = 65536;
    const std::size_t na = static_cast<std::size_t>(L.axes());
    std::vector<std::vector<double>> cols(na, std::vector<double>(kChunk));
    std::vector<float> dt(kChunk);
    std::vector<double*> ptrs;
    for (auto& c : cols) ptrs.push_back(c.data());
    RowOutput out{ptrs.data(), L.time_col >= 0 ? dt.data() : nullptr, kChunk};
    RegionState st;
    st.reset(L, L.data_line);
    const double unit_s = timeUnitSeconds(L.time_unit);

    double tau0 = opt.rate_hz ? 1.0 / *opt.rate_hz : 0.0;
    std::optional<TimeChecker> tc;
    std::int64_t total_rows = 0, segment = 0, seg_sample = 0;
    TimeFixed last_time = 0;
    bool have_last = false;
    // running signal stats per axis
    std::vector<std::vector<std::unique_ptr<detail::SignalCheck>>> checks(na);
    for (auto& c : checks) c = detail::makeSignalChecks(opt);
    s.time.has_time_column = L.time_col >= 0;
    if (L.time_col >= 0) {
      s.time.column = L.names[static_cast<std::size_t>(L.time_col)];
      s.time.unit = L.time_unit;
    }
    std::vector<std::string_view> names;
    for (int c : L.axis_cols) names.push_back(L.names[static_cast<std::size_t>(c)]);

    auto deliver = [&](std::int64_t a, std::int64_t b, std::int64_t first_line) -> bool {
      if (b <= a) return true;
      StreamChunk ch;
      ch.segment = segment;
      ch.first_sample = seg_sample;
      ch.first_line = first_line;
      ch.tau0 = tau0;
      ch.axis_names = names;
      for (std::size_t k = 0; k < na; ++k)
        ch.axes.emplace_back(cols[k].data() + a, static_cast<std::size_t>(b - a));
      seg_sample += b - a;
      return sink(ch);
    };
    auto flush = [&]() -> std::optional<Error> {
      const std::int64_t n = st.rows;
      if (n == 0) return std::nullopt;
      for (std::size_t k = 0; k < na; ++k)
        for (auto& c : checks[k]) c->add(cols[k].data(), n);
      std::int64_t seg_begin = 0;
      if (L.time_col >= 0) {
        // the step into this chunk
        if (have_last) {
          TimeFixed d = st.first_time - last_time;
          dt[0] = static_cast<float>(detail::timeFixedToDouble(d) * unit_s);
          if (d <= 0) st.events.insert(st.events.begin(), detail::TimeEvent{0, d});
        } else {
          s.time.start_time = detail::timeFixedToSeconds(st.first_time, unitExp(L.time_unit));
        }
        if (!tc) {
          std::int64_t npos = 0;
          float med = medianPositive(dt.data(), n, &npos);
          double median = med;
          for (TimeFixed d : P.sample_steps)
            if (static_cast<float>(detail::timeFixedToDouble(d) * unit_s) == med) {
              median = detail::timeFixedToSeconds(d, unitExp(L.time_unit));
              break;
            }
          if (npos == 0 && !opt.rate_hz)
            return Error::time(n == 1 ? "a single data row: give --rate HZ" : "the time column is constant", path, st.lineOfRow(n > 1 ? 1 : 0));
          s.time.median_dt = median;
          if (!opt.rate_hz) tau0 = median;
          tc.emplace(L, opt, tau0, median, st.time_integral, s.time, s);
        }
        std::size_t ei = 0;
        for (std::int64_t r = (have_last ? 0 : 1); r < n; ++r) {
          const TimeFixed* exact = nullptr;
          if (ei < st.events.size() && st.events[ei].row == r) exact = &st.events[ei++].dt;
          auto kind = tc->classify(dt[static_cast<std::size_t>(r)], exact);
          if (kind == TimeChecker::Ok) continue;
          auto err = timeProblem(kind, dt[static_cast<std::size_t>(r)], tau0, st.lineOfRow(r), opt, s, tc->wrapBits());
          if (err) return err;
          if (kind != TimeChecker::Wrap && opt.gaps == GapPolicy::Split) {
            if (!deliver(seg_begin, r, st.lineOfRow(seg_begin))) return Error::cancelled(path);
            ++segment;
            seg_sample = 0;
            seg_begin = r;
          }
        }
        last_time = st.prev_time;
        have_last = true;
      }
      if (!deliver(seg_begin, n, st.lineOfRow(seg_begin))) return Error::cancelled(path);
      total_rows += n;
      // keep counters, reset the per-chunk parts
      st.rows = 0;
      st.events.clear();
      st.jumps.clear();
      st.checkpoints.clear();
      st.have_time = false;
      st.next_expected_line = -1;
      return std::nullopt;
    };

    auto tick = [&](std::int64_t consumed) {
      double frac = gz ? (size > 0 ? static_cast<double>(gzoffset(gzf)) / static_cast<double>(size) : 0.0)
                       : static_cast<double>(consumed) / static_cast<double>(std::max<std::int64_t>(1, size));
      return reportProgress(progress, std::min(0.99, frac));
    };
    if (auto err = parseWindows(L, reader, path, st, [&] { return out; }, flush, tick)) return *err;
    if (st.rows > 0 || total_rows == 0) {
      if (st.rows == 0 && total_rows == 0)
        return Error::layout(L.has_header ? "header only: the file has no data rows" : "no data rows", path, L.data_line);
      if (auto err = flush()) return *err;
    }
    if (tc) tc->finish();
    // summary
    s.rows_read = total_rows;
    describeLayout(L, opt, s);
    for (std::size_t k = 0; k < na; ++k)
      for (auto& c : checks[k]) c->report(axisQaInfo(L, st, k, tau0, opt), s);
    describeSkipped(L, st, s);
    s.tau0 = tau0;
    s.rate_hz = tau0 > 0 ? 1.0 / tau0 : 0.0;
    s.rate_from_option = opt.rate_hz.has_value();
    s.duration = static_cast<double>(total_rows) * tau0;
    s.runs = segment + 1;
    s.lines = st.line - 1;
    if (gz) s.bytes = reader.consumed() + static_cast<std::int64_t>(O.head.size());
    if (summary_out) *summary_out = std::move(s);
    reportProgress(progress, 1.0);
    return Ok{};
  } catch (const std::bad_alloc&) {
    return Error::io("out of memory while importing", path);
  }
}

}  // namespace allanite

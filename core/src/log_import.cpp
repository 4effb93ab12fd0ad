// Binary logs into runs: format detection, then one sample stage for every reader that applies the
// text importer's rules (units and scales, finite values, time-stamp QA by message index, --gaps,
// runs or streamed chunks).
// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/log_import.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "log_reader.hpp"

namespace allanite {

std::string_view logFormatName(LogFormat format) {
  switch (format) {
    case LogFormat::Text: return "text";
    case LogFormat::Ros1Bag: return "ros1-bag";
    case LogFormat::Ros2Sqlite: return "ros2-db3";
    case LogFormat::Mcap: return "mcap";
    case LogFormat::Hdf5: return "hdf5";
    case LogFormat::Mat: return "mat";
  }
  return "text";
}

namespace {

bool endsWith(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    char a = s[s.size() - suffix.size() + i];
    if (a >= 'A' && a <= 'Z') a = static_cast<char>(a - 'A' + 'a');
    if (a != suffix[i]) return false;
  }
  return true;
}

// The bag files of a ROS 2 bag folder, in metadata.yaml's order when it lists them, else by name.
std::vector<std::string> bagFolderFiles(const std::string& dir, LogFormat* format) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::ifstream meta(fs::path(dir) / "metadata.yaml");
  std::string line;
  bool in_list = false;
  while (meta && std::getline(meta, line)) {
    auto p = line.find_first_not_of(' ');
    if (p == std::string::npos) continue;
    std::string_view t(line);
    t.remove_prefix(p);
    if (t.starts_with("relative_file_paths:")) {
      in_list = true;
      continue;
    }
    if (in_list) {
      if (!t.starts_with("- ")) {
        in_list = false;
        continue;
      }
      std::string name(t.substr(2));
      while (!name.empty() && (name.back() == ' ' || name.back() == '\r')) name.pop_back();
      if (name.size() >= 2 && (name.front() == '"' || name.front() == '\'')) name = name.substr(1, name.size() - 2);
      if (!name.empty()) files.push_back((fs::path(dir) / name).string());
    }
  }
  if (files.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file() && (endsWith(e.path().string(), ".db3") || endsWith(e.path().string(), ".mcap")))
        files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  *format = LogFormat::Text;
  if (!files.empty()) *format = endsWith(files[0], ".mcap") ? LogFormat::Mcap : LogFormat::Ros2Sqlite;
  return files;
}

LogFormat detectFileFormat(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  return detail::formatOfHead(std::string_view(head, static_cast<std::size_t>(in.gcount())));
}

}  // namespace

bool hasLogExtension(std::string_view path) {
  for (std::string_view e : {".bag", ".db3", ".mcap", ".h5", ".hdf5", ".he5", ".mat"})
    if (endsWith(path, e)) return true;
  return false;
}

LogFormat detectLogFormat(const std::string& path) {
  struct stat sb {};
  if (::stat(path.c_str(), &sb) != 0) return LogFormat::Text;
  if (S_ISDIR(sb.st_mode)) {
    LogFormat f = LogFormat::Text;
    bagFolderFiles(path, &f);
    return f;
  }
  return detectFileFormat(path);
}

namespace detail {

LogFormat formatOfHead(std::string_view h) {
  if (h.starts_with("#ROSBAG V")) return LogFormat::Ros1Bag;
  if (h.starts_with("SQLite format 3")) return LogFormat::Ros2Sqlite;
  if (h.starts_with("\x89MCAP")) return LogFormat::Mcap;
  if (h.starts_with("\x89HDF\r\n\x1a\n")) return LogFormat::Hdf5;
  if (h.starts_with("MATLAB 5.0 MAT-file") || (h.size() >= 10 && h.starts_with("MATLAB 7.")))
    return LogFormat::Mat;
  // MAT v7.3 is HDF5 with a 512-byte user block that starts with the MATLAB text header
  if (h.starts_with("MATLAB")) return LogFormat::Mat;
  return LogFormat::Text;
}

bool logClaims(const std::string& path, std::string_view head, const ImportOptions& options) {
  (void)options;
  return (head.empty() ? detectLogFormat(path) : formatOfHead(head)) != LogFormat::Text;
}

Result<ImportResult> logRead(const std::string& path, const ImportOptions& options, const ProgressFn& progress) {
  return importLog(path, detectLogFormat(path), options, progress);
}

Status logStream(const std::string& path, const ImportOptions& options,
                 const std::function<bool(const StreamChunk&)>& sink, ImportSummary* summary,
                 const ProgressFn& progress) {
  return streamLog(path, detectLogFormat(path), options, sink, summary, progress);
}

Result<std::unique_ptr<LogReader>> openLogReader(const std::string& path, LogFormat format) {
  struct stat sb {};
  if (::stat(path.c_str(), &sb) != 0) return Error::io("no such file", path);
  const bool dir = S_ISDIR(sb.st_mode);
  std::vector<std::string> files{path};
  if (dir) {
    LogFormat f = LogFormat::Text;
    files = bagFolderFiles(path, &f);
    if (files.empty()) return Error::io("is a directory without a ROS 2 bag (.db3 or .mcap)", path);
  }
  switch (format) {
    case LogFormat::Ros1Bag:
    case LogFormat::Mcap: {
      // several MCAP files of one bag folder: only the first is read (split recordings are rare for IMU logs)
      struct Mapped final : LogReader {
        MappedFile file;
        std::unique_ptr<LogReader> inner;
        Result<LogContents> list() override { return inner->list(); }
        Status select(const ImportOptions& o, SampleSpec& s) override { return inner->select(o, s); }
        Status read(const SampleFn& fn, const ProgressFn& p) override { return inner->read(fn, p); }
      };
      auto m = std::make_unique<Mapped>();
      if (auto st = m->file.open(files[0]); !st) return st.error();
      m->inner = format == LogFormat::Ros1Bag ? ros1ReaderFromBytes(m->file.bytes(), files[0])
                                              : mcapReaderFromBytes(m->file.bytes(), files[0]);
      return std::unique_ptr<LogReader>(std::move(m));
    }
    case LogFormat::Ros2Sqlite: return ros2SqliteReader(files, path);
    case LogFormat::Hdf5: return hdf5Reader(path);
    case LogFormat::Mat: return matReader(path);
    case LogFormat::Text: break;
  }
  return Error::format("not a binary log", path);
}

}  // namespace detail

namespace {

using detail::SampleSpec;

constexpr std::size_t kMaxWarnings = 100;
constexpr std::size_t kMaxIndices = 20;
constexpr std::int64_t kChunk = 65536;

std::string fmt(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

void addWarning(ImportSummary& s, ImportWarning w) {
  if (s.warnings.size() < kMaxWarnings) s.warnings.push_back(std::move(w));
  else ++s.warnings_dropped;
}

std::string stemOf(const std::string& path) {
  std::filesystem::path p(path);
  std::string name = p.filename().string();
  if (name.empty()) name = p.parent_path().filename().string();  // a folder given with a trailing '/'
  auto dot = name.rfind('.');
  if (dot != std::string::npos && dot > 0) name.resize(dot);
  return name.empty() ? path : name;
}

// A segment of consecutive samples handed on by the sample stage.
struct Segment {
  std::int64_t segment = 0;        // run index
  std::int64_t first_sample = 0;   // within the run
  std::int64_t first_index = 0;    // 1-based message index of the first sample
  std::int64_t start_ns = 0;       // its time stamp
  std::vector<std::span<const double>> axes;
};

// Collects samples, fixes tau0 from the median step of the first `window` samples, checks every
// step (gap > 1.5 tau0, step back, duplicate) under options.gaps, and hands segments on.
class SampleStage {
 public:
  SampleStage(const std::string& path, const SampleSpec& spec, const ImportOptions& opt, std::int64_t window,
              ImportSummary& s, std::function<bool(const Segment&)> out)
      : path_(path), spec_(spec), opt_(opt), window_(window), s_(s), out_(std::move(out)) {
    const std::size_t na = spec.names.size();
    cols_.assign(na, {});
    factors_.assign(na, 1.0);
    units_ = spec.units;
  }

  // Input units and scales (as for text columns); Usage errors for a count mismatch.
  std::optional<Error> configure() {
    const std::size_t na = cols_.size();
    auto per_axis = [&](std::size_t n, const char* what) -> std::optional<Error> {
      if (n > 1 && n != na)
        return Error::usage(std::string(what) + " needs one value or one per axis (" +
                                std::to_string(na) + " axes), got " + std::to_string(n), path_);
      return std::nullopt;
    };
    if (auto e = per_axis(opt_.scales.size(), "--scale")) return e;
    if (auto e = per_axis(opt_.units.size(), "--unit")) return e;
    for (std::size_t k = 0; k < na; ++k) {
      if (!opt_.scales.empty()) factors_[k] *= opt_.scales[opt_.scales.size() == 1 ? 0 : k];
      if (!opt_.units.empty()) {
        auto u = lookupInputUnit(opt_.units[opt_.units.size() == 1 ? 0 : k], opt_.kind);
        if (!u) return Error::usage("unknown unit '" + opt_.units[k] + "'", path_);
        factors_[k] *= u->factor;
        units_[k] = u->si_unit;
      }
    }
    return std::nullopt;
  }

  // One sample; an Error stops the read.
  std::optional<Error> add(std::int64_t t_ns, const double* v) {
    ++index_;
    for (std::size_t k = 0; k < cols_.size(); ++k) {
      if (!std::isfinite(v[k]))
        return Error::number(spec_.source + ", " + spec_.index_word + " " + std::to_string(index_) + ": " +
                                 spec_.names[k] + " is " + (std::isnan(v[k]) ? "NaN" : "infinite") +
                                 " (not a finite number)", path_);
      cols_[k].push_back(v[k] * factors_[k]);
    }
    times_.push_back(t_ns);
    if (static_cast<std::int64_t>(times_.size()) >= (tau0_ns_ > 0 ? kChunk : window_)) return flush();
    return std::nullopt;
  }

  std::optional<Error> finish() {
    if (index_ == 0)
      return Error::layout(spec_.source + " has no " + spec_.index_word + "s", path_);
    if (auto e = flush()) return e;
    if (n_ok_ > 0) {
      const double mean = ok_sum_ / static_cast<double>(n_ok_);
      s_.time.jitter_sd = std::sqrt(std::max(0.0, ok_sumsq_ / static_cast<double>(n_ok_) - mean * mean));
      s_.time.jitter_max = ok_maxdev_;
    }
    if (n_all_ > 0) {
      s_.time.mean_dt = s_.time.median_dt + all_sum_ / static_cast<double>(n_all_);
      s_.time.min_dt = s_.time.median_dt + min_dev_;
      s_.time.max_dt = s_.time.median_dt + max_dev_;
    }
    if (s_.time.jitter_sd > 0.05 * tau0_)
      addWarning(s_, {WarningCode::Jitter, "the time steps jitter: SD " + fmt(s_.time.jitter_sd) + " s = " +
                                    fmt(100.0 * s_.time.jitter_sd / tau0_) + " % of tau0; tau0 is the median step", 0, 0});
    for (std::size_t k = 0; k < cols_.size(); ++k)
      if (n_const_[k] && index_ > 1)
        addWarning(s_, {WarningCode::ConstantSignal, "axis '" + spec_.names[k] + "' is constant (" + fmt(first_[k]) +
                                               "): zero variance, no noise to analyse", 0, 0});
    s_.rows_read = index_;
    s_.tau0 = tau0_;
    s_.rate_hz = 1.0 / tau0_;
    s_.rate_from_option = opt_.rate_hz.has_value();
    s_.duration = static_cast<double>(index_) * tau0_;
    s_.runs = segment_ + 1;
    s_.axis_units = units_;
    s_.axis_factors = factors_;
    return std::nullopt;
  }

  [[nodiscard]] double tau0() const { return tau0_; }

 private:
  std::optional<Error> fixTau0() {
    const std::size_t n = times_.size();
    std::vector<std::int64_t> pos;
    pos.reserve(n);
    for (std::size_t i = 1; i < n; ++i)
      if (times_[i] > times_[i - 1]) pos.push_back(times_[i] - times_[i - 1]);
    const std::string where = spec_.source + " (time " + spec_.time_name + ")";
    if (pos.empty() && !opt_.rate_hz) {
      if (n == 1)
        return Error::time(where + ": a single " + spec_.index_word +
                               ": the sample period cannot be found from the stamps; give --rate HZ", path_);
      return Error::time(where + ": the time stamps never increase", path_);
    }
    std::int64_t med = 0;
    if (!pos.empty()) {
      auto mid = pos.begin() + static_cast<std::ptrdiff_t>((pos.size() - 1) / 2);
      std::nth_element(pos.begin(), mid, pos.end());
      med = *mid;
    }
    const double median = static_cast<double>(med) / 1e9;
    s_.time.median_dt = median;
    tau0_ = opt_.rate_hz ? 1.0 / *opt_.rate_hz : median;
    tau0_ns_ = tau0_ * 1e9;
    if (opt_.rate_hz && med > 0 && std::abs(median - tau0_) > 0.01 * tau0_)
      addWarning(s_, {WarningCode::RateMismatch, "the time stamps' median step " + fmt(median) + " s differs from 1/--rate = " +
                                           fmt(tau0_) + " s", 0, 0});
    s_.time.start_time = static_cast<double>(times_[0]) / 1e9;
    return std::nullopt;
  }

  // Checks the step into sample i (global index gi, 1-based); true = a new run starts there.
  std::optional<Error> check(std::int64_t d, std::int64_t gi, bool* split) {
    *split = false;
    const double dt = static_cast<double>(d) / 1e9;
    const double dev = dt - s_.time.median_dt;
    ++n_all_;
    all_sum_ += dev;
    min_dev_ = std::min(min_dev_, dev);
    max_dev_ = std::max(max_dev_, dev);
    TimeQa& qa = s_.time;
    std::string msg;
    WarningCode code = WarningCode::Gap;
    if (d < 0) {
      ++qa.non_monotonic;
      if (qa.non_monotonic_lines.size() < kMaxIndices) qa.non_monotonic_lines.push_back(gi);
      msg = "time goes backwards by " + fmt(-dt) + " s";
      code = WarningCode::NonMonotonic;
    } else if (d == 0) {
      ++qa.duplicates;
      if (qa.duplicate_lines.size() < kMaxIndices) qa.duplicate_lines.push_back(gi);
      msg = "duplicate time stamp (same as the previous " + spec_.index_word + ")";
      code = WarningCode::DuplicateTime;
    } else if (static_cast<double>(d) > 1.5 * tau0_ns_) {
      ++qa.gaps;
      if (qa.gap_lines.size() < kMaxIndices) qa.gap_lines.push_back(gi);
      msg = "gap in the time stamps: step " + fmt(dt) + " s = " + fmt(dt / tau0_) + " tau0 (tau0 " + fmt(tau0_) +
            " s) before this " + spec_.index_word;
      code = WarningCode::Gap;
    } else {
      ++n_ok_;
      ok_sum_ += dev;
      ok_sumsq_ += dev * dev;
      ok_maxdev_ = std::max(ok_maxdev_, std::abs(dev));
      return std::nullopt;
    }
    const std::string where = spec_.source + ", " + spec_.index_word + " " + std::to_string(gi) + ": ";
    if (opt_.gaps == GapPolicy::Stop)
      return Error::time(where + msg + " (use --gaps split or --gaps ignore)", path_);
    addWarning(s_, {code, where + msg + (opt_.gaps == GapPolicy::Split ? "; a new run starts here" : "; ignored as asked"),
                    gi, 0});
    *split = opt_.gaps == GapPolicy::Split;
    return std::nullopt;
  }

  std::optional<Error> flush() {
    const std::int64_t n = static_cast<std::int64_t>(times_.size());
    if (n == 0) return std::nullopt;
    if (tau0_ns_ <= 0)
      if (auto e = fixTau0()) return e;
    const std::size_t na = cols_.size();
    if (n_const_.empty()) {
      n_const_.assign(na, 1);
      first_.resize(na);
      for (std::size_t k = 0; k < na; ++k) first_[k] = cols_[k][0];
    }
    for (std::size_t k = 0; k < na; ++k)
      if (n_const_[k])
        for (double x : cols_[k])
          if (x != first_[k]) {
            n_const_[k] = 0;
            break;
          }
    const std::int64_t base = index_ - n + 1;  // 1-based index of times_[0]
    std::int64_t seg_begin = 0;
    auto deliver = [&](std::int64_t a, std::int64_t b) {
      if (b <= a) return true;
      Segment g;
      g.segment = segment_;
      g.first_sample = seg_sample_;
      g.first_index = base + a;
      g.start_ns = times_[static_cast<std::size_t>(a)];
      for (std::size_t k = 0; k < na; ++k)
        g.axes.emplace_back(cols_[k].data() + a, static_cast<std::size_t>(b - a));
      seg_sample_ += b - a;
      return out_(g);
    };
    for (std::int64_t i = 0; i < n; ++i) {
      if (!have_prev_) {
        have_prev_ = true;
        prev_ = times_[0];
        continue;
      }
      const std::int64_t t = times_[static_cast<std::size_t>(i)];
      bool split = false;
      if (auto e = check(t - prev_, base + i, &split)) return e;
      prev_ = t;
      if (split) {
        if (!deliver(seg_begin, i)) return Error::cancelled(path_);
        ++segment_;
        seg_sample_ = 0;
        seg_begin = i;
      }
    }
    if (!deliver(seg_begin, n)) return Error::cancelled(path_);
    times_.clear();
    for (auto& c : cols_) c.clear();
    return std::nullopt;
  }

  const std::string& path_;
  const SampleSpec& spec_;
  const ImportOptions& opt_;
  std::int64_t window_;
  ImportSummary& s_;
  std::function<bool(const Segment&)> out_;
  std::vector<std::vector<double>> cols_;
  std::vector<std::int64_t> times_;
  std::vector<double> factors_;
  std::vector<std::string> units_;
  std::vector<char> n_const_;
  std::vector<double> first_;
  std::int64_t index_ = 0, segment_ = 0, seg_sample_ = 0;
  std::int64_t prev_ = 0;
  bool have_prev_ = false;
  double tau0_ = 0.0, tau0_ns_ = 0.0;
  std::int64_t n_ok_ = 0, n_all_ = 0;
  double ok_sum_ = 0, ok_sumsq_ = 0, ok_maxdev_ = 0, all_sum_ = 0;
  double min_dev_ = INFINITY, max_dev_ = -INFINITY;
};

// Opens, selects and reads a log through a SampleStage; shared by importLog and streamLog.
Status runLog(const std::string& path, LogFormat format, const ImportOptions& opt, std::int64_t window,
              ImportSummary& s, std::function<bool(const Segment&, const SampleSpec&)> out, const ProgressFn& progress,
              std::int64_t max_rows = INT64_MAX) {
  try {
    if (opt.rate_hz && !(std::isfinite(*opt.rate_hz) && *opt.rate_hz > 0 && *opt.rate_hz <= 1e9))
      return Error::usage("the rate must be a finite number in (0, 1e9] Hz", path);
    auto reader = detail::openLogReader(path, format);
    if (!reader) return reader.error();
    SampleSpec spec;
    if (auto st = (*reader)->select(opt, spec); !st) return st.error();
    // --columns: a subset of the values, by name or 1-based index
    std::vector<std::size_t> pick;
    for (const auto& c : opt.columns) {
      std::optional<std::size_t> k;
      for (std::size_t i = 0; i < spec.names.size(); ++i)
        if (spec.names[i] == c) k = i;
      if (!k && !c.empty() && c.find_first_not_of("0123456789") == std::string::npos) {
        std::size_t idx = 0;
        std::from_chars(c.data(), c.data() + c.size(), idx);
        if (idx >= 1 && idx <= spec.names.size()) k = idx - 1;
      }
      if (!k) {
        std::string all;
        for (const auto& n : spec.names) all += (all.empty() ? "" : ", ") + n;
        return Error::layout("no axis '" + c + "' in " + spec.source + " (axes: " + all + ")", path);
      }
      pick.push_back(*k);
    }
    const SampleSpec full = spec;
    if (!pick.empty()) {
      spec.names.clear();
      spec.units.clear();
      for (auto k : pick) {
        spec.names.push_back(full.names[k]);
        spec.units.push_back(full.units[k]);
      }
    }
    s.path = path;
    s.format = std::string(logFormatName(format));
    s.selection = spec.source;
    s.encoding = "binary";
    s.delimiter_name = "none";
    s.kind = opt.kind;
    s.column_names = spec.names;
    s.axis_names = spec.names;
    s.time.has_time_column = true;
    s.time.column = spec.time_name;
    s.time.unit = TimeUnit::Nanoseconds;
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) s.bytes = static_cast<std::int64_t>(std::filesystem::file_size(path, ec));
    SampleStage stage(path, spec, opt, window, s, [&](const Segment& g) { return out(g, spec); });
    if (auto e = stage.configure()) return *e;
    std::optional<Error> stop;
    std::vector<double> picked(pick.size());
    std::int64_t rows = 0;
    bool cut = false;
    auto st = (*reader)->read([&](std::int64_t t, const double* v) {
      if (rows++ >= max_rows) {
        cut = true;
        return false;
      }
      if (!pick.empty()) {
        for (std::size_t k = 0; k < pick.size(); ++k) picked[k] = v[pick[k]];
        v = picked.data();
      }
      stop = stage.add(t, v);
      return !stop;
    }, [&](double f) { return reportProgress(progress, 0.95 * f); });
    if (stop) return *stop;
    if (!st && !cut) return st.error();
    if (auto e = stage.finish()) return *e;
    s.lines = s.rows_read;
    s.first_data_line = 1;
    reportProgress(progress, 1.0);
    return Ok{};
  } catch (const std::bad_alloc&) {
    return Error::io("out of memory while reading the log", path);
  }
}


// The format of a log named without one (listLog, previewLog): an error for anything else.
Result<LogFormat> detectedLog(const std::string& path) {
  const LogFormat f = detectLogFormat(path);
  if (f == LogFormat::Text) return Error::format("not a ROS bag, MCAP, HDF5 or MAT file", path);
  return f;
}

}  // namespace

Result<LogContents> listLog(const std::string& path, const ImportOptions& options) {
  (void)options;
  try {
    auto format = detectedLog(path);
    if (!format) return format.error();
    const LogFormat f = *format;
    auto reader = detail::openLogReader(path, f);
    if (!reader) return reader.error();
    auto r = (*reader)->list();
    if (r) r->format = f;
    return r;
  } catch (const std::bad_alloc&) {
    return Error::io("out of memory while reading the log", path);
  }
}

namespace {

Result<ImportResult> importLogImpl(const std::string& path, LogFormat format, const ImportOptions& options,
                        const ProgressFn& progress, std::int64_t max_rows) {
  ImportResult result;
  const std::string stem = stemOf(path);
  auto st = runLog(path, format, options, INT64_MAX, result.summary, [&](const Segment& g, const SampleSpec& spec) {
    if (g.segment >= static_cast<std::int64_t>(result.runs.size())) {
      Run run;
      run.source_path = path;
      run.first_line = g.first_index;
      run.start_time = static_cast<double>(g.start_ns) / 1e9;
      for (std::size_t k = 0; k < spec.names.size(); ++k) {
        Axis ax;
        ax.name = spec.names[k];
        ax.kind = options.kind;
        run.axes.push_back(std::move(ax));
      }
      result.runs.push_back(std::move(run));
    }
    Run& run = result.runs.back();
    for (std::size_t k = 0; k < g.axes.size(); ++k)
      run.axes[k].data.insert(run.axes[k].data.end(), g.axes[k].begin(), g.axes[k].end());
    return true;
  }, progress, max_rows);
  if (!st) return st.error();
  const auto& s = result.summary;
  for (std::size_t r = 0; r < result.runs.size(); ++r) {
    Run& run = result.runs[r];
    run.name = result.runs.size() == 1 ? stem : stem + " #" + std::to_string(r + 1);
    for (std::size_t k = 0; k < run.axes.size(); ++k) {
      run.axes[k].unit = s.axis_units[k];
      run.axes[k].tau0 = s.tau0;
    }
  }
  return result;
}

}  // namespace

Result<ImportResult> importLog(const std::string& path, LogFormat format, const ImportOptions& options,
                               const ProgressFn& progress) {
  return importLogImpl(path, format, options, progress, INT64_MAX);
}

Result<ImportResult> previewLog(const std::string& path, const ImportOptions& options, std::int64_t max_rows) {
  auto format = detectedLog(path);
  if (!format) return format.error();
  return importLogImpl(path, *format, options, {}, max_rows);
}

Status streamLog(const std::string& path, LogFormat format, const ImportOptions& options,
                 const std::function<bool(const StreamChunk&)>& sink, ImportSummary* summary,
                 const ProgressFn& progress) {
  ImportSummary s;
  double tau0 = 0.0;
  auto st = runLog(path, format, options, kChunk, s, [&](const Segment& g, const SampleSpec& spec) {
    if (tau0 == 0.0) tau0 = options.rate_hz ? 1.0 / *options.rate_hz : s.time.median_dt;
    StreamChunk ch;
    ch.segment = g.segment;
    ch.first_sample = g.first_sample;
    ch.first_line = g.first_index;
    ch.tau0 = tau0;
    for (const auto& n : spec.names) ch.axis_names.emplace_back(n);
    ch.axes = g.axes;
    return sink(ch);
  }, progress);
  if (!st) return st;
  if (summary) *summary = std::move(s);
  return Ok{};
}

}  // namespace allanite

// Numeric arrays (HDF5 datasets, MAT variables) as samples: the time vector is found by name, the
// arrays are those named by --dataset or that share its length, a 2-D array gives one axis per
// column (its sample dimension is the one of the time vector's length, so MATLAB's N x 3 and its
// HDF5 image 3 x N both work).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}

std::string baseName(std::string_view name) {
  auto p = name.find_last_of("/.");
  return std::string(p == std::string_view::npos ? name : name.substr(p + 1));
}

// Rank of a time-vector name (lower = better), -1 when not a time name; *ns_per_unit from a suffix.
int timeRank(std::string_view name, double* ns_per_unit) {
  const std::string b = lower(baseName(name));
  struct T {
    const char* n;
    double ns;
  };
  static const T kNames[] = {{"time", 1e9},       {"t", 1e9},           {"timestamp", 1e9},    {"timestamps", 1e9},
                             {"time_s", 1e9},     {"times", 1e9},       {"stamp", 1e9},        {"stamps", 1e9},
                             {"t_s", 1e9},        {"time_sec", 1e9},    {"time_ms", 1e6},      {"timestamp_ms", 1e6},
                             {"time_us", 1e3},    {"timestamp_us", 1e3}, {"time_ns", 1.0},     {"timestamp_ns", 1.0},
                             {"t_ns", 1.0},       {"t_us", 1e3},        {"t_ms", 1e6}};
  int i = 0;
  for (const auto& t : kNames) {
    if (b == t.n) {
      *ns_per_unit = t.ns;
      return i;
    }
    ++i;
  }
  return -1;
}

class ArrayReader final : public LogReader {
 public:
  ArrayReader(std::vector<NamedArray> arrays, std::string path, std::string what)
      : arrays_(std::move(arrays)), path_(std::move(path)), what_(std::move(what)) {
    int best = -1;
    for (std::size_t i = 0; i < arrays_.size(); ++i) {
      const auto& a = arrays_[i];
      if (a.d0 <= 1 && a.d1 <= 1) continue;
      if (a.d0 > 1 && a.d1 > 1) continue;  // a time vector is 1-D (or N x 1 / 1 x N)
      double ns = 1e9;
      int r = timeRank(a.name, &ns);
      if (r >= 0 && (best < 0 || r < best)) {
        best = r;
        time_ = static_cast<int>(i);
        time_ns_ = ns;
      }
    }
  }

  Result<LogContents> list() override {
    LogContents c;
    const std::int64_t n = time_ >= 0 ? length(arrays_[static_cast<std::size_t>(time_)]) : 0;
    for (std::size_t i = 0; i < arrays_.size(); ++i) {
      const auto& a = arrays_[i];
      LogCandidate cand;
      cand.name = a.name;
      cand.type = a.type + " " + std::to_string(a.d0) + "x" + std::to_string(a.d1);
      cand.is_time = static_cast<int>(i) == time_;
      const std::int64_t len = n > 0 && (a.d0 == n || a.d1 == n) ? n : std::max(a.d0, a.d1);
      cand.count = len;
      cand.columns = cand.is_time ? 0 : (a.d0 == len ? a.d1 : a.d0);
      cand.selected = !cand.is_time && n > 0 && (a.d0 == n || a.d1 == n);
      if (cand.is_time) {
        std::vector<std::int64_t> t;
        if (loadTime(t) && t.size() > 1 && t.back() > t.front())
          cand.rate_hz = static_cast<double>(t.size() - 1) * 1e9 / static_cast<double>(t.back() - t.front());
      }
      c.candidates.push_back(std::move(cand));
    }
    return c;
  }

  Status select(const ImportOptions& options, SampleSpec& spec) override {
    std::string all;
    for (const auto& a : arrays_) all += (all.empty() ? "" : ", ") + a.name;
    if (all.empty()) all = "none";
    if (options.datasets.empty()) {
      if (time_ < 0 && !options.rate_hz)
        return Error::layout("no time " + what_ + " (named time, t, timestamp, time_ns...) among " + all +
                                 ": name the " + what_ + "s with --dataset and give --rate HZ", path_);
    }
    std::int64_t n = time_ >= 0 ? length(arrays_[static_cast<std::size_t>(time_)]) : 0;
    if (!options.datasets.empty()) {
      for (const auto& want : options.datasets) {
        auto idx = find(want);
        if (!idx) return Error::layout("no " + what_ + " " + want + " (" + what_ + "s: " + all + ")", path_);
        chosen_.push_back(*idx);
      }
    } else {
      for (std::size_t i = 0; i < arrays_.size(); ++i) {
        if (static_cast<int>(i) == time_) continue;
        if (n > 0 && (arrays_[i].d0 == n || arrays_[i].d1 == n)) chosen_.push_back(i);
      }
      if (time_ < 0) {  // --rate without a time vector: the longest arrays
        for (std::size_t i = 0; i < arrays_.size(); ++i) n = std::max(n, std::max(arrays_[i].d0, arrays_[i].d1));
        for (std::size_t i = 0; i < arrays_.size(); ++i)
          if (arrays_[i].d0 == n || arrays_[i].d1 == n) chosen_.push_back(i);
      }
      if (chosen_.empty())
        return Error::layout("no " + what_ + " shares the length " + std::to_string(n) + " of the time " +
                                 what_ + " " + arrays_[static_cast<std::size_t>(time_)].name + " (" + what_ +
                                 "s: " + all + "); name them with --dataset", path_);
    }
    if (n == 0) {
      const auto& a = arrays_[chosen_[0]];
      n = std::max(a.d0, a.d1);
    }
    n_ = n;
    std::string names;
    for (std::size_t i : chosen_) {
      const auto& a = arrays_[i];
      if (static_cast<int>(i) == time_)
        return Error::layout(a.name + " is the time " + what_ + ", not data", path_);
      if (a.d0 != n && a.d1 != n)
        return Error::layout(what_ + " " + a.name + " is " + std::to_string(a.d0) + "x" + std::to_string(a.d1) +
                                 ": no dimension has the " + std::to_string(n) + " samples of " +
                                 (time_ >= 0 ? arrays_[static_cast<std::size_t>(time_)].name : "the others"),
                             path_);
      const std::int64_t cols = a.d0 == n ? a.d1 : a.d0;
      const std::string base = baseName(a.name);
      if (cols == 1) {
        spec.names.push_back(base);
      } else {
        static const char* kXyz[] = {"_x", "_y", "_z"};
        for (std::int64_t k = 0; k < cols; ++k) {
          std::string nm = base;
          if (cols == 3) nm.append(kXyz[k]);
          else nm.append("_").append(std::to_string(k + 1));
          spec.names.push_back(std::move(nm));
        }
      }
      if (!names.empty()) names.append(", ");
      names.append(a.name);
    }
    for (std::size_t i = 0; i < spec.names.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (spec.names[i] == spec.names[j]) spec.names[i].append("_").append(std::to_string(i + 1));
    spec.units.assign(spec.names.size(), "");
    spec.source = what_ + (chosen_.size() > 1 ? "s " : " ") + names;
    spec.index_word = "sample";
    spec.time_name = time_ >= 0 ? arrays_[static_cast<std::size_t>(time_)].name : "none (--rate)";
    rate_ = options.rate_hz.value_or(0.0);
    source_ = spec.source;
    return Ok{};
  }

  Status read(const SampleFn& fn, const ProgressFn& progress) override {
    // loading the arrays takes the first half of the progress, handing on the samples the rest
    const double parts = static_cast<double>(chosen_.size() + (time_ >= 0 ? 1 : 0));
    double done = 0.0;
    auto part = [&](const ProgressFn& p) -> ProgressFn {
      if (!p) return {};
      return [&p, &done, parts](double f) { return p(0.5 * (done + f) / parts); };
    };
    std::vector<std::int64_t> t;
    if (time_ >= 0) {
      if (auto st = loadTime(t, part(progress)); !st) return st;
      done += 1.0;
    } else {
      t.resize(static_cast<std::size_t>(n_));
      for (std::int64_t i = 0; i < n_; ++i) t[static_cast<std::size_t>(i)] = std::llround(static_cast<double>(i) * 1e9 / rate_);
    }
    // columns: pointer + stride per axis
    std::vector<ArrayValues<double>> store(chosen_.size());
    struct Col {
      const double* p;
      std::int64_t stride;
    };
    std::vector<Col> cols;
    for (std::size_t c = 0; c < chosen_.size(); ++c) {
      const auto& a = arrays_[chosen_[c]];
      if (auto st = a.load(store[c], part(progress)); !st) return st;
      done += 1.0;
      if (static_cast<std::int64_t>(store[c].values.size()) != a.d0 * a.d1)
        return Error::format(what_ + " " + a.name + ": read " + std::to_string(store[c].values.size()) +
                                 " values instead of " + std::to_string(a.d0 * a.d1), path_);
      const bool rows_are_samples = a.d0 == n_;
      const std::int64_t ncol = rows_are_samples ? a.d1 : a.d0;
      const double* data = store[c].values.data();
      for (std::int64_t k = 0; k < ncol; ++k) {
        // row-major d0 x d1: element (i, j) at i * d1 + j
        if (rows_are_samples) cols.push_back({data + k, a.d1});
        else cols.push_back({data + k * a.d1, 1});
      }
    }
    std::vector<double> v(cols.size());
    for (std::int64_t i = 0; i < n_; ++i) {
      for (std::size_t k = 0; k < cols.size(); ++k) v[k] = cols[k].p[i * cols[k].stride];
      if (!fn(t[static_cast<std::size_t>(i)], v.data())) return Error::cancelled(path_);
      if ((i & 65535) == 0 && !reportProgress(progress, 0.5 + 0.5 * static_cast<double>(i) / static_cast<double>(n_)))
        return Error::cancelled(path_);
    }
    return Ok{};
  }

 private:
  static std::int64_t length(const NamedArray& a) { return std::max(a.d0, a.d1); }

  std::optional<std::size_t> find(const std::string& want) const {
    auto strip = [](std::string_view s) { return s.starts_with("/") ? s.substr(1) : s; };
    for (std::size_t i = 0; i < arrays_.size(); ++i)
      if (strip(arrays_[i].name) == strip(want)) return i;
    std::optional<std::size_t> only;
    for (std::size_t i = 0; i < arrays_.size(); ++i)
      if (baseName(arrays_[i].name) == want) {
        if (only) return std::nullopt;  // ambiguous: the full path is needed
        only = i;
      }
    return only;
  }

  Status loadTime(std::vector<std::int64_t>& t, const ProgressFn& progress = {}) {
    const auto& a = arrays_[static_cast<std::size_t>(time_)];
    if (a.integer && a.load_int) {
      ArrayValues<std::int64_t> raw;
      if (auto st = a.load_int(raw, progress); !st) return st;
      t.assign(raw.values.begin(), raw.values.end());
      // the factors (1, 1e3, 1e6, 1e9 ns per unit) are integers: exact, with overflow checked
      const auto factor = static_cast<std::int64_t>(time_ns_);
      if (factor != 1)
        for (std::size_t i = 0; i < t.size(); ++i)
          if (__builtin_mul_overflow(t[i], factor, &t[i]))
            return Error::number("time " + what_ + " " + a.name + ", sample " + std::to_string(i + 1) + ": " +
                                     std::to_string(raw.values[i]) + " does not fit in 64-bit nanoseconds", path_);
      return Ok{};
    }
    ArrayValues<double> d;
    if (auto st = a.load(d, progress); !st) return st;
    t.resize(d.values.size());
    for (std::size_t i = 0; i < d.values.size(); ++i) {
      const double ns = d.values[i] * time_ns_;
      if (!std::isfinite(ns) || std::abs(ns) > 9.2e18)
        return Error::number("time " + what_ + " " + a.name + ", sample " + std::to_string(i + 1) +
                                 ": not a finite time stamp", path_);
      t[i] = std::llround(ns);  // stamps are kept to 1 ns
    }
    return Ok{};
  }

  std::vector<NamedArray> arrays_;
  std::string path_, what_, source_;
  int time_ = -1;
  double time_ns_ = 1e9;
  std::vector<std::size_t> chosen_;
  std::int64_t n_ = 0;
  double rate_ = 0.0;
};

class LazyReader final : public LogReader {
 public:
  explicit LazyReader(std::function<Result<std::unique_ptr<LogReader>>()> open) : open_(std::move(open)) {}
  Result<LogContents> list() override {
    if (auto st = open(); !st) return st.error();
    return inner_->list();
  }
  Status select(const ImportOptions& o, SampleSpec& s) override {
    if (auto st = open(); !st) return st;
    return inner_->select(o, s);
  }
  Status read(const SampleFn& fn, const ProgressFn& p) override {
    if (auto st = open(); !st) return st;
    return inner_->read(fn, p);
  }

 private:
  Status open() {
    if (inner_) return Ok{};
    auto r = open_();
    if (!r) return r.error();
    inner_ = std::move(r.value());
    return Ok{};
  }
  std::function<Result<std::unique_ptr<LogReader>>()> open_;
  std::unique_ptr<LogReader> inner_;
};

}  // namespace

std::unique_ptr<LogReader> lazyReader(std::function<Result<std::unique_ptr<LogReader>>()> open) {
  return std::make_unique<LazyReader>(std::move(open));
}

std::unique_ptr<LogReader> arrayReader(std::vector<NamedArray> arrays, std::string path, std::string what) {
  return std::make_unique<ArrayReader>(std::move(arrays), std::move(path), std::move(what));
}

}  // namespace allanite::detail

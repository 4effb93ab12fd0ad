// allanite-cli compute: Allan-family deviations with confidence intervals as CSV or JSON.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "allanite/import.hpp"
#include "allanite/robust_allan.hpp"
#include "allanite/statistics.hpp"
#include "allanite/streaming.hpp"
#include "allanite/text_format.hpp"
#include "cli_common.hpp"
#include "cli_import.hpp"

namespace allanite::cli {
namespace {

// Streaming keeps a window of up to ~2 span m phase points per axis for its largest in-memory
// octave m (span 3 for mdev/tdev/ohdev, 2 for oadev/totdev); the windows together get this share
// of the available memory (at least 64 MB each); longer octaves are read from the phase file.
constexpr double kStreamingWindowShare = 0.25;

const char* kHelp =
    "usage: allanite-cli compute [import options] [--stat LIST] [--taus GRID] [--ci LEVEL|none]\n"
    "                            [--format csv|json] [-o FILE] [--streaming] [--robust] [--threads N] FILE...\n"
    "Computes Allan-family deviations of every axis of every file.\n\n"
    "  --stat LIST             comma list of adev, oadev (default), mdev, tdev, hdev, ohdev, totdev\n"
    "  --taus GRID             octave (default), decade, many (many:N for N per decade), all,\n"
    "                          or a comma list of taus in s (rounded to the nearest sample multiple)\n"
    "  --ci LEVEL|none         two-sided chi-square confidence level in (0,1) (default 0.683)\n"
    "  --format csv|json       output format (default csv)\n"
    "  -o FILE                 write to FILE instead of stdout\n"
    "  --streaming             read the file in chunks with bounded memory: every statistic on\n"
    "                          octave taus up to the record's limit (CIs from the B1 ratio); the\n"
    "                          overlapping sums of octaves whose window (~6 m phase points per axis)\n"
    "                          does not fit a quarter of the available memory are read back from a\n"
    "                          temporary phase file (8 bytes per sample per axis, in TMPDIR). Chosen\n"
    "                          automatically for octave taus when the samples would not fit in the\n"
    "                          available memory; other grids and --robust need the samples in memory\n"
    "  --robust                also a robust curve (M-estimator) for adev and oadev, with its own\n"
    "                          intervals (robust: true in JSON, 1 in the CSV robust column)\n"
    "  --threads N             threads for the import and the statistics, at most N (default: all cores)\n"
    "  --timings               print where the time went on stderr (read, parse, statistics, output)\n\n"
    "CSV columns: file,axis,stat,tau,m,n,dev,dev_lo,dev_hi,alpha,edf,non_gaussian,robust (empty cells: no\n"
    "value). non_gaussian = 1: the Allan differences at that tau are far from Gaussian, its chi-square\n"
    "interval is unreliable (adev and oadev; empty with --ci none, which has no interval, and in\n"
    "--streaming mode).\n\n";

struct Series {
  std::string file;
  std::string axis;
  Statistic stat;
  std::vector<DevPoint> points;
  bool robust = false;
  bool gauss_checked = true;  // false: non_gaussian was not evaluated (empty CSV cell)
};

std::string cell(double v) { return std::isnan(v) ? std::string() : formatNumber(v, 10); }
std::string jnum(double v) { return std::isfinite(v) ? formatNumber(v, 10) : std::string("null"); }

std::string toCsv(const std::vector<Series>& all) {
  std::string out = "file,axis,stat,tau,m,n,dev,dev_lo,dev_hi,alpha,edf,non_gaussian,robust\n";
  for (const auto& s : all) {
    const std::string head = csvField(s.file) + ',' + csvField(s.axis) + ',' + std::string(statisticName(s.stat)) + ',';
    for (const auto& p : s.points) {
      out += head + formatNumber(p.tau, 10) + ',' + std::to_string(p.m) + ',' + std::to_string(p.n) + ',' +
             formatNumber(p.dev, 10) + ',' + cell(p.dev_lo) + ',' + cell(p.dev_hi) + ',' + cell(p.alpha) + ',' +
             cell(p.edf) + ',' + (s.gauss_checked ? (p.non_gaussian ? "1" : "0") : "") + ',' + (s.robust ? '1' : '0') + '\n';
    }
  }
  return out;
}

std::string toJson(const std::vector<Series>& all) {
  std::string out = "{\"results\":[";
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& s = all[i];
    out += (i ? ",\n" : "\n");
    out += "{\"file\":" + jsonString(s.file) + ",\"axis\":" + jsonString(s.axis) + ",\"stat\":" +
           jsonString(statisticName(s.stat)) + (s.robust ? ",\"robust\":true" : "") + ",\"points\":[";
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const auto& p = s.points[k];
      out += (k ? "," : "");
      out += "{\"tau\":" + jnum(p.tau) + ",\"m\":" + std::to_string(p.m) + ",\"n\":" + std::to_string(p.n) +
             ",\"dev\":" + jnum(p.dev) + ",\"dev_lo\":" + jnum(p.dev_lo) + ",\"dev_hi\":" + jnum(p.dev_hi) +
             ",\"alpha\":" + jnum(p.alpha) + ",\"edf\":" + jnum(p.edf) +
             (p.non_gaussian ? ",\"non_gaussian\":true" : "") + "}";
    }
    out += "]}";
  }
  out += "\n]}\n";
  return out;
}

void warn(const std::string& file, const std::string& message) {
  std::cerr << "allanite: warning: " << file << ": " << message << '\n';
}

// The label of run k of a file that gave `runs` runs.
std::string runLabel(const std::string& path, std::size_t k, std::size_t runs) {
  return runs <= 1 ? path : path + "#" + std::to_string(k + 1);
}

// Wall-clock split of a compute run, printed with --timings.
struct Timings {
  double read = 0, parse = 0;     // summed over the parse threads
  double import = 0, stats = 0, output = 0;
};

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int computeInMemory(const std::string& path, const ImportOptions& import, const std::vector<Statistic>& stats,
                    const StatOptions& options, bool robust, std::vector<Series>& out, Timings& timings) {
  Session session;
  std::vector<ImportSummary> summaries;
  auto t0 = std::chrono::steady_clock::now();
  const int rc = loadSessionOrReport({path}, import, session, &summaries);
  if (rc != kExitOk) return rc;
  timings.import += since(t0);
  for (const auto& s : summaries) {
    timings.read += s.read_seconds;
    timings.parse += s.parse_seconds;
  }
  t0 = std::chrono::steady_clock::now();
  int code = kExitOk;
  for (std::size_t k = 0; k < session.runs.size(); ++k) {
    const Run& run = session.runs[k];
    const std::string label = runLabel(path, k, session.runs.size());
    for (const Axis& axis : run.axes) {
      auto r = computeStatistics(axis.data, axis.kind, axis.tau0, stats, options);
      if (!r) {
        Error e = r.error();
        if (e.path.empty()) e.path = label;
        e.message = "axis " + axis.name + ": " + e.message;
        printError(e);
        if (code == kExitOk) code = exitCodeFor(e);
        continue;
      }
      for (auto& curve : r.value()) {
        for (const auto& w : curve.warnings) warn(label, "axis " + axis.name + ": " + w);
        // The flag is about the chi-square interval: without intervals there is nothing to flag.
        const bool check = options.ci_level > 0.0 && options.ci_level < 1.0;
        if (check) flagNonGaussianPoints(axis.data, axis.kind, axis.tau0, curve.stat, curve.points);
        out.push_back({label, axis.name, curve.stat, std::move(curve.points), false, check});
        if (!robust || (curve.stat != Statistic::Adev && curve.stat != Statistic::Oadev)) continue;
        StatOptions ro = options;
        ro.stat = curve.stat;
        auto rc = computeRobustAllan(axis.data, axis.kind, axis.tau0, ro);
        if (!rc) {
          Error e = rc.error();
          if (e.path.empty()) e.path = label;
          e.message = "axis " + axis.name + ": robust " + std::string(statisticName(curve.stat)) + ": " + e.message;
          printError(e);
          if (code == kExitOk) code = exitCodeFor(e);
          continue;
        }
        for (const auto& w : rc->warnings) warn(label, "axis " + axis.name + ": robust: " + w);
        out.push_back({label, axis.name, curve.stat, std::move(rc->points), true});
      }
    }
  }
  timings.stats += since(t0);
  return code;
}

int computeStreaming(const std::string& path, const ImportOptions& import, const std::vector<Statistic>& stats,
                     const StatOptions& options, std::int64_t window_m, std::vector<Series>& out, Timings& timings) {
  // One accumulator per (segment, axis), created at the first chunk of a segment.
  std::map<std::int64_t, std::vector<std::unique_ptr<StreamingAllan>>> acc;
  std::vector<std::string> names;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int workers = options.threads > 0 ? options.threads : static_cast<int>(std::min(hw, 2u));
  auto sink = [&](const StreamChunk& c) {
    auto& list = acc[c.segment];
    if (list.empty()) {
      names.assign(c.axis_names.begin(), c.axis_names.end());
      // two or more axes share the workers below; a single axis takes them inside its accumulator
      const int inner = c.axes.size() >= 2 && workers >= 2 ? 1 : workers;
      for (std::size_t a = 0; a < c.axes.size(); ++a)
        list.push_back(std::make_unique<StreamingAllan>(
            StreamingOptions{c.tau0, import.kind, window_m, options.ci_level, stats, {}, inner}));
    }
    // The axes are independent: with two or more, the second worker takes every other one (the
    // spans are valid during this call only, so it is joined before returning).
    const std::size_t axes = std::min(c.axes.size(), list.size());
    auto pushEvery = [&](std::size_t first) {
      for (std::size_t a = first; a < axes; a += 2) list[a]->push(c.axes[a]);
    };
    if (axes >= 2 && workers >= 2) {
      auto other = std::async(std::launch::async, pushEvery, 1);
      pushEvery(0);
      other.get();
    } else {
      for (std::size_t a = 0; a < axes; ++a) list[a]->push(c.axes[a]);
    }
    return true;
  };
  auto t0 = std::chrono::steady_clock::now();
  ImportSummary summary;
  Status st = streamFile(path, import, sink, &summary);
  if (!st) {
    printError(st.error());
    return exitCodeFor(st.error());
  }
  timings.import += since(t0);
  timings.read += summary.read_seconds;
  timings.parse += summary.parse_seconds;
  t0 = std::chrono::steady_clock::now();
  int code = kExitOk;
  std::size_t k = 0;
  for (auto& [segment, list] : acc) {
    const std::string label = runLabel(path, k++, acc.size());
    for (std::size_t a = 0; a < list.size(); ++a) {
      auto r = list[a]->finish();
      const std::string axis = a < names.size() ? names[a] : "col" + std::to_string(a + 1);
      if (!r) {
        Error e = r.error();
        e.path = label;
        e.message = "axis " + axis + ": " + e.message;
        printError(e);
        if (code == kExitOk) code = exitCodeFor(e);
        continue;
      }
      for (auto& c : r->curves) out.push_back({label, axis, c.stat, std::move(c.points), false, false});
    }
  }
  timings.stats += since(t0);
  return code;
}

// MemAvailable of /proc/meminfo (ALLANITE_MEMORY_BYTES overrides it: tests, constrained
// containers); the physical memory when that cannot be read.
double availableMemory() {
  if (const char* v = std::getenv("ALLANITE_MEMORY_BYTES")) {
    if (auto b = parseDouble(v); b && *b > 0.0) return *b;
  }
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (f >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

std::string gib(double bytes) { return formatNumber(bytes / 1e9, 3); }
std::string mib(double bytes) { return std::to_string(std::llround(bytes / 1e6)); }

int usage(const std::string& message) {
  printUsageError(message);
  return kExitUsage;
}

int runCompute(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    std::cout << kHelp << importOptionsHelp();
    return kExitOk;
  }
  StatOptions options;
  std::vector<Statistic> stats{Statistic::Oadev};
  if (auto v = args.value("--stat")) {
    stats.clear();
    std::string_view rest = *v;
    while (true) {
      const auto comma = rest.find(',');
      const std::string_view name = rest.substr(0, comma);
      auto s = parseStatistic(name);
      if (!s) return usage("--stat takes a comma list of adev, oadev, mdev, tdev, hdev, ohdev, totdev (got '" + *v + "')");
      if (std::find(stats.begin(), stats.end(), *s) == stats.end()) stats.push_back(*s);
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  if (auto v = args.value("--taus")) {
    auto g = parseTauGrid(*v);
    if (!g) return usage("--taus must be octave, decade, many, many:N, all or a comma list of taus in s (got '" + *v + "')");
    options.grid = *g;
  }
  if (auto v = args.value("--ci")) {
    if (*v == "none") {
      options.ci_level = 0.0;
    } else {
      auto c = parseDouble(*v);
      if (!c || !(*c > 0.0 && *c < 1.0)) return usage("--ci must be a level in (0,1) or none (got '" + *v + "')");
      options.ci_level = *c;
    }
  }
  bool json = false;
  if (auto v = args.value("--format")) {
    if (*v == "json") json = true;
    else if (*v != "csv") return usage("--format must be csv or json (got '" + *v + "')");
  }
  std::string output;
  if (auto v = args.value("-o")) output = *v;
  if (auto v = args.value("--output")) output = *v;
  if (auto v = args.value("--threads")) {
    auto t = parseDouble(*v);
    if (!t || *t < 1 || *t > 256 || *t != std::floor(*t)) return usage("--threads must be an integer in 1..256");
    options.threads = static_cast<int>(*t);
  }
  const bool streaming = args.flag("--streaming");
  const bool robust = args.flag("--robust");
  const bool show_timings = args.flag("--timings");
  auto import = takeImportOptions(args);
  if (!import) return usage(import.error().message);
  import->threads = options.threads;  // the import's helpers too: no thread beyond --threads
  auto files = args.operands();
  if (!files) return usage(files.error().message);
  if (files->empty()) return usage("compute needs at least one FILE");
  if (robust) {
    if (streaming) return usage("--robust needs the samples in memory: it does not work with --streaming");
    if (std::none_of(stats.begin(), stats.end(), [](Statistic s) { return s == Statistic::Adev || s == Statistic::Oadev; }))
      return usage("--robust is defined for adev and oadev: add one of them to --stat");
  }
  if (streaming && options.grid.kind != TauGridKind::Octave)
    return usage("--streaming works on octave taus only: the other grids need every sample in memory");

  // Without --streaming, a file whose samples would not fit in the available memory is streamed
  // when the request allows it (octave taus, no --robust). In memory a run holds its samples
  // (8 bytes per sample per axis) and, per axis at a time, a phase and a work buffer of as many.
  const bool streamable = options.grid.kind == TauGridKind::Octave;
  const double memory = availableMemory();

  std::vector<Series> all;
  Timings timings;
  int code = kExitOk;
  for (const auto& path : *files) {
    bool stream = streaming;
    std::int64_t window_m = 0;
    auto estimate = estimateImport(path, import.value());
    if (estimate) {
      const ImportEstimate& e = estimate.value();
      const double need = e.sampleBytes() + 16.0 * static_cast<double>(e.rows);
      const bool large = e.sampleBytes() >= 256.0 * (1 << 20);
      if (!stream && streamable && !robust && memory > 0.0 && need > 0.8 * memory) stream = true;
      if (stream) {
        // the largest octave m whose window fits the share, and no larger than the record needs
        const double axes = static_cast<double>(std::max<std::int64_t>(1, e.axes));
        const double budget = std::max(64.0 * (1 << 20), kStreamingWindowShare * memory / axes);
        const std::int64_t n_phase = phasePointCount(import->kind, e.rows);
        std::int64_t m_top = 0;
        for (Statistic s : stats)
          if (s != Statistic::Adev && s != Statistic::Hdev) m_top = std::max(m_top, maxAveragingFactor(s, n_phase));
        StreamingOptions so{1.0, import->kind, 1, 0.0, stats, {}};
        while (so.window_m < m_top) {
          so.window_m *= 2;
          if (8.0 * static_cast<double>(so.windowPoints()) > budget) {
            so.window_m /= 2;
            break;
          }
        }
        window_m = m_top > 0 ? so.window_m : 0;
        const double window_bytes = 8.0 * static_cast<double>(so.windowPoints()) * axes;
        std::cerr << "allanite: note: " << path << ": ~" << gib(e.sampleBytes()) << " GB of samples"
                  << (streaming ? "" : " for " + gib(memory) + " GB available") << ": streaming mode (bounded memory, ~"
                  << mib(window_bytes + 4.0 * (1 << 20) * axes + 2.0 * (1 << 20)) << " MB)\n";
        if (m_top > window_m) {
          const char* tmp = std::getenv("TMPDIR");
          std::cerr << "allanite: note: " << path << ": overlapping sums above m = " << window_m
                    << " are read back from a temporary phase file (~" << gib(8.0 * static_cast<double>(n_phase) * axes)
                    << " GB in " << (tmp && *tmp ? tmp : "/tmp") << "), one pass per octave\n";
        }
      } else if (large) {
        std::cerr << "allanite: note: " << path << ": ~" << gib(e.sampleBytes()) << " GB of samples, "
                  << gib(memory) << " GB available: computing in memory"
                  << (need > memory && !streamable ? " (this request cannot stream: only octave taus can)" : "")
                  << "\n";
      }
    }
    if (stream && !estimate) {  // no size known: the largest window the share allows
      StreamingOptions so{1.0, import->kind, 1, 0.0, stats, {}};
      const double budget = std::max(64.0 * (1 << 20), kStreamingWindowShare * memory / 8.0);
      while (so.window_m < (std::int64_t{1} << 40) && 16.0 * static_cast<double>(so.windowPoints()) <= budget) so.window_m *= 2;
      window_m = so.window_m;
    }
    const int rc = stream ? computeStreaming(path, import.value(), stats, options, window_m, all, timings)
                          : computeInMemory(path, import.value(), stats, options, robust, all, timings);
    if (rc != kExitOk && (code == kExitOk || rc == kExitCancelled)) code = rc;
  }
  if (all.empty() && code != kExitOk) return code;  // nothing to show: the errors said why
  const auto t_out = std::chrono::steady_clock::now();
  if (!writeOutput(output, json ? toJson(all) : toCsv(all))) return kExitInput;
  timings.output = since(t_out);
  if (show_timings)
    std::cerr << "allanite: timings: import " << formatNumber(timings.import, 3) << " s (read "
              << formatNumber(timings.read, 3) << " s + parse " << formatNumber(timings.parse, 3)
              << " s, summed over the parse threads), phase + statistics " << formatNumber(timings.stats, 3)
              << " s, output " << formatNumber(timings.output, 3) << " s\n";
  return code;
}

const Command kCommand("compute", "Allan-family deviations with confidence intervals (CSV or JSON)", runCompute);

}  // namespace
}  // namespace allanite::cli

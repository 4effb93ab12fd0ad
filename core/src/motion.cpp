// Static-ness check: window medians and interquartile spreads, steps between neighbouring windows
// against each axis's own robust scale of such steps, pieces between steps compared with the
// longest piece's level.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <thread>

#include "select_rank.hpp"
#include "stat_engine.hpp"

namespace allanite {
namespace {

struct WindowStats {
  std::vector<double> median;
  std::vector<double> spread;  // IQR / 1.349: the SD for Gaussian noise
};

double medianOf(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// 1.4826 x median absolute deviation from the median: the SD for Gaussian values.
double robustScale(const std::vector<double>& values, std::vector<double>& scratch) {
  scratch = values;
  const double med = medianOf(scratch);
  for (double& x : scratch) x = std::fabs(x - med);
  return 1.4826 * medianOf(scratch);
}

// Median and IQR of windows [first, last) into w; buf is scratch.
void windowRange(const std::vector<double>& x, std::int64_t n_w, std::int64_t first, std::int64_t last, double scale,
                 WindowStats& w, std::vector<double>& buf) {
  const auto n = static_cast<std::size_t>(n_w);
  buf.resize(2 * n);
  double* b = buf.data();
  const std::size_t ranks[3] = {n / 4, n / 2, (3 * n) / 4};  // the quartiles and the median
  for (std::int64_t i = first; i < last; ++i) {
    const auto begin = x.begin() + i * n_w;
    std::transform(begin, begin + n_w, buf.begin(), [scale](double v) { return v * scale; });
    double q[3];
    detail::selectRanks(b, b + n, n, ranks, 3, q);
    w.median[static_cast<std::size_t>(i)] = q[1];
    w.spread[static_cast<std::size_t>(i)] = (q[2] - q[0]) / 1.349;
  }
}

WindowStats windowStats(const std::vector<double>& x, std::int64_t n_w, std::int64_t windows, double scale,
                        std::vector<double>& buf, int threads) {
  WindowStats w;
  w.median.resize(static_cast<std::size_t>(windows));
  w.spread.resize(static_cast<std::size_t>(windows));
  // long records: the second half of the windows on a second thread
  const double work = static_cast<double>(windows * n_w);
  const bool two = work >= static_cast<double>(std::int64_t{1} << 20) && detail::workerCount(threads, work) >= 2;
  if (!two) {
    windowRange(x, n_w, 0, windows, scale, w, buf);
    return w;
  }
  const std::int64_t half = windows / 2;
  std::vector<double> buf2;
  std::thread t([&] { windowRange(x, n_w, half, windows, scale, w, buf2); });
  windowRange(x, n_w, 0, half, scale, w, buf);
  t.join();
  return w;
}

// A change of level below this is never called motion: it is far inside what a static sensor of
// any grade shows over a 3-hour log (0.006 deg/s; 0.1 mg).
double physicalFloor(const std::string& unit) {
  if (unit == "rad/s") return 1e-4;
  if (unit == "m/s^2") return 1e-3;
  return 0.0;
}

std::string formatSeconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", t);  // C locale is not assumed for data; this is a label
  std::string s(buf);
  for (char& c : s)
    if (c == ',') c = '.';
  return s;
}

}  // namespace

MotionReport detectMotion(const Run& run, const MotionOptions& options) {
  MotionReport report;
  if (run.axes.empty()) return report;
  const Axis& first = run.axes.front();
  const std::int64_t n = first.size();
  const double tau0 = first.tau0;
  if (tau0 <= 0.0 || !(options.window_s > 0.0)) return report;
  std::int64_t n_w = std::max<std::int64_t>(10, std::llround(options.window_s / tau0));
  const std::int64_t windows = n / n_w;
  if (windows < 20) return report;
  report.window_s = static_cast<double>(n_w) * tau0;

  const auto W = static_cast<std::size_t>(windows);
  std::vector<char> moving(W, 0);
  std::vector<std::vector<std::string>> who(W);
  std::vector<char> level(W, 0), spread(W, 0);
  std::vector<double> buf, scratch;
  auto mark = [&](std::size_t i, const std::string& axis, bool is_level) {
    moving[i] = 1;
    (is_level ? level : spread)[i] = 1;
    if (who[i].empty() || who[i].back() != axis) who[i].push_back(axis);
  };

  for (const Axis& axis : run.axes) {
    if (axis.kind == DataKind::Phase || axis.size() != n) continue;
    // Increments are rates times tau0: the check is scale-free, but the floor is in rate units.
    const double to_rate = axis.kind == DataKind::Increment ? 1.0 / axis.tau0 : 1.0;
    const WindowStats ws = windowStats(axis.data, n_w, windows, to_rate, buf, options.threads);
    report.checked = true;

    // Noise level: the median window spread; the steps between window medians of white noise have
    // SD sqrt(2) * 1.2533 * spread / sqrt(n_w) (the median's efficiency), a floor for their scale
    // when the record is so quiet or so coarsely quantised that most steps are exactly zero.
    scratch = ws.spread;
    const double typical_spread = medianOf(scratch);
    std::vector<double> steps(W - 1);
    for (std::size_t i = 0; i + 1 < W; ++i) steps[i] = ws.median[i + 1] - ws.median[i];
    double step_scale = robustScale(steps, scratch);
    step_scale = std::max(step_scale, 1.7725 * typical_spread / std::sqrt(static_cast<double>(n_w)));
    double threshold = std::max(options.k_level * step_scale, physicalFloor(axis.unit));
    if (!(threshold > 0.0)) {  // constant within the windows: any change of the median is a change
      double quantum = 0.0;
      for (double s : steps)
        if (s != 0.0 && (quantum == 0.0 || std::fabs(s) < quantum)) quantum = std::fabs(s);
      threshold = 1.5 * quantum;
      if (!(threshold > 0.0)) continue;  // a constant axis: the importer already says so
    }

    // Steps: both windows beside a step moved (the change happened somewhere inside them).
    for (std::size_t i = 0; i + 1 < W; ++i)
      if (std::fabs(steps[i]) > threshold) {
        mark(i, axis.name, true);
        mark(i + 1, axis.name, true);
      }
    // Handling or vibration: a spread well above the record's own.
    if (typical_spread > 0.0)
      for (std::size_t i = 0; i < W; ++i)
        if (ws.spread[i] > options.k_spread * typical_spread) mark(i, axis.name, false);

    // A gyro turning at a steady rate between two steps: the piece's level differs from the level
    // of the record's longest quiet piece. (An accelerometer at another level between two steps is
    // static in another orientation: its steps are motion, the piece itself is not.)
    if (axis.unit != "rad/s") continue;
    std::size_t best_begin = 0, best_len = 0;
    for (std::size_t i = 0; i < W;) {
      if (moving[i]) { ++i; continue; }
      std::size_t j = i;
      while (j < W && !moving[j]) ++j;
      if (j - i > best_len) { best_begin = i; best_len = j - i; }
      i = j;
    }
    if (best_len == 0 || best_len == W) continue;
    scratch.assign(ws.median.begin() + static_cast<std::ptrdiff_t>(best_begin),
                   ws.median.begin() + static_cast<std::ptrdiff_t>(best_begin + best_len));
    const double reference = medianOf(scratch);
    // The reference piece itself wanders (flicker, random walk, temperature): allow its own
    // robust spread of window medians as well.
    const double wander = robustScale(std::vector<double>(scratch), buf);
    for (std::size_t i = 0; i < W; ++i)
      if (!moving[i] && std::fabs(ws.median[i] - reference) > threshold + options.k_level * wander) mark(i, axis.name, true);
  }

  // Static pieces shorter than min_static_s between motions belong to the motion.
  const auto min_static = static_cast<std::size_t>(std::ceil(options.min_static_s / report.window_s));
  for (std::size_t i = 0; i < W;) {
    if (moving[i]) { ++i; continue; }
    std::size_t j = i;
    while (j < W && !moving[j]) ++j;
    if (i > 0 && j < W && j - i < min_static)
      for (std::size_t k = i; k < j; ++k) moving[k] = 1;
    i = j;
  }

  // Segments of consecutive moving windows; the longest static stretch between them.
  std::int64_t best_b = 0, best_e = 0, quiet_b = 0;
  auto closeQuiet = [&](std::int64_t end) {
    if (end - quiet_b > best_e - best_b) { best_b = quiet_b; best_e = end; }
  };
  for (std::size_t i = 0; i < W;) {
    if (!moving[i]) { ++i; continue; }
    std::size_t j = i;
    MotionSegment seg;
    while (j < W && moving[j]) {
      for (const std::string& a : who[j])
        if (std::find(seg.axes.begin(), seg.axes.end(), a) == seg.axes.end()) seg.axes.push_back(a);
      seg.level_change = seg.level_change || level[j];
      seg.spread = seg.spread || spread[j];
      ++j;
    }
    seg.begin = static_cast<std::int64_t>(i) * n_w;
    seg.end = j == W ? n : static_cast<std::int64_t>(j) * n_w;
    seg.t_begin = static_cast<double>(seg.begin) * tau0;
    seg.t_end = static_cast<double>(seg.end) * tau0;
    closeQuiet(seg.begin);
    quiet_b = seg.end;
    report.segments.push_back(std::move(seg));
    i = j;
  }
  closeQuiet(n);
  report.static_begin = best_b;
  report.static_end = best_e;
  return report;
}

std::vector<std::string> describeMotion(const MotionReport& report) {
  std::vector<std::string> lines;
  for (const MotionSegment& s : report.segments) {
    std::string axes;
    for (const std::string& a : s.axes) axes += (axes.empty() ? "" : ", ") + a;
    std::string what = s.level_change && s.spread ? "motion" : s.level_change ? "level change or motion" : "vibration or handling";
    lines.push_back(what + " at " + formatSeconds(s.t_begin) + "–" + formatSeconds(s.t_end) + " s (" + axes + ")");
  }
  return lines;
}

Run cutToStatic(const Run& run, const MotionReport& report) {
  Run out;
  out.name = run.name;
  out.source_path = run.source_path;
  const std::int64_t b = report.static_begin, e = report.static_end;
  const double tau0 = run.axes.empty() ? 0.0 : run.axes.front().tau0;
  out.first_line = run.first_line > 0 ? run.first_line + b : 0;  // exact when the rows were consecutive lines
  out.start_time = run.start_time + static_cast<double>(b) * tau0;
  for (const Axis& a : run.axes) {
    Axis c;
    c.name = a.name;
    c.unit = a.unit;
    c.tau0 = a.tau0;
    c.kind = a.kind;
    if (e > b && e <= a.size()) c.data.assign(a.data.begin() + b, a.data.begin() + e);
    out.axes.push_back(std::move(c));
  }
  return out;
}

}  // namespace allanite

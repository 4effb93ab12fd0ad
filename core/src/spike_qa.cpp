// The importer's spike / heavy-tail QA step.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "spike_qa.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <system_error>
#include <thread>

namespace allanite::detail {

namespace {

constexpr std::size_t kListedLines = 20;

std::string num(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4);
  return std::string(buf, r.ptr);
}

std::vector<RowRange> mergeRanges(std::vector<RowRange> r) {
  std::sort(r.begin(), r.end());
  std::vector<RowRange> out;
  for (const RowRange& x : r) {
    if (!out.empty() && x.first <= out.back().second + 1) out.back().second = std::max(out.back().second, x.second);
    else out.push_back(x);
  }
  return out;
}

}  // namespace

std::vector<RowRange> signalShapeQa(std::vector<std::vector<double>>& axes, const std::vector<std::string>& names,
                                    const SpikeOptions& options,
                                    const std::function<std::int64_t(std::int64_t)>& line_of_row,
                                    const std::function<void(ImportWarning)>& warn, ImportSummary& s,
                                    std::vector<SignalShape>* scanned) {
  std::vector<RowRange> drops;
  std::vector<std::vector<SpikeSample>> found(axes.size());
  const bool have = scanned && scanned->size() == axes.size();
  for (std::size_t k = 0; k < axes.size(); ++k) {
    SignalShape shape = have ? std::move((*scanned)[k]) : scanSignal(axes[k], options);
    AxisSignalShape a;
    a.axis = k < names.size() ? names[k] : std::to_string(k + 1);
    a.spikes = static_cast<std::int64_t>(shape.spikes.size());
    a.robust_sd = shape.robust_sd;
    a.excess_kurtosis = shape.excess_kurtosis;
    a.tail_fraction = shape.tail_fraction;
    a.non_gaussian = shape.non_gaussian;
    for (std::size_t i = 0; i < shape.spikes.size() && i < kListedLines; ++i)
      a.spike_lines.push_back(line_of_row(shape.spikes[i].index));
    if (!shape.spikes.empty()) {
      std::string lines;
      for (std::size_t i = 0; i < a.spike_lines.size() && i < 10; ++i)
        lines += (i ? ", " : "") + std::to_string(a.spike_lines[i]);
      if (shape.spikes.size() > 10) lines += ", ...";
      const char* what = options.policy == SpikePolicy::Remove ? "; replaced by the running median as asked"
                         : options.policy == SpikePolicy::Split ? "; dropped, a new run starts after each cluster"
                                                                : "; kept (--spikes remove|split to handle them)";
      warn({WarningCode::Spikes, "axis '" + a.axis + "': " + std::to_string(shape.spikes.size()) + " spike(s) beyond " +
                          num(options.k) + " robust SD (" + num(shape.robust_sd) + ") of the running median, at line(s) " +
                          lines + what,
            a.spike_lines.front(), 0});
    }
    if (shape.non_gaussian)
      warn({WarningCode::Kurtosis, "axis '" + a.axis + "': the noise is clearly non-Gaussian (excess kurtosis " +
                            num(shape.excess_kurtosis) + " of the sample differences, " +
                            num(100.0 * shape.tail_fraction) + " % of the samples beyond 5 robust SD); " +
                            "chi-square intervals do not hold (try --robust)",
            0, 0});
    s.signal_shape.push_back(std::move(a));
    found[k] = std::move(shape.spikes);
    if (options.policy == SpikePolicy::Split)
      for (const RowRange& c : spikeClusters(found[k], options.half_window)) drops.push_back(c);
  }
  if (options.policy == SpikePolicy::Remove) {
    for (std::size_t k = 0; k < axes.size(); ++k) {
      for (const SpikeSample& sp : found[k]) {
        axes[k][static_cast<std::size_t>(sp.index)] = sp.median;
        s.spike_changes.push_back({s.signal_shape[k].axis, line_of_row(sp.index), sp.value, sp.median});
      }
    }
  }
  if (options.policy == SpikePolicy::Split) {
    drops = mergeRanges(std::move(drops));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const RowRange& d : drops)
      for (std::int64_t r = d.first; r <= d.second; ++r)
        for (std::size_t k = 0; k < axes.size(); ++k)
          s.spike_changes.push_back({s.signal_shape[k].axis, line_of_row(r), axes[k][static_cast<std::size_t>(r)], nan});
  }
  return drops;
}

std::vector<SignalShape> scanSignals(const std::vector<std::vector<double>>& axes, const SpikeOptions& options,
                                     int threads) {
  std::vector<SignalShape> shapes(axes.size());
  std::int64_t rows = 0;
  for (const auto& a : axes) rows += static_cast<std::int64_t>(a.size());
  auto scan = [&](std::size_t first, std::size_t step) {
    for (std::size_t k = first; k < axes.size(); k += step) shapes[k] = scanSignal(axes[k], options);
  };
  if (axes.size() < 2 || rows < (std::int64_t{1} << 20) || threads < 2) {
    scan(0, 1);
    return shapes;
  }
  std::exception_ptr failed;
  std::thread other;
  try {
    other = std::thread([&] {
      try {
        scan(1, 2);
      } catch (...) {
        failed = std::current_exception();
      }
    });
  } catch (const std::system_error&) {
    scan(0, 1);
    return shapes;
  }
  try {
    scan(0, 2);
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (failed) std::rethrow_exception(failed);
  return shapes;
}

std::vector<RowRange> cutSegments(const std::vector<RowRange>& segments, const std::vector<RowRange>& drops) {
  std::vector<RowRange> out;
  for (RowRange seg : segments) {
    for (const RowRange& d : drops) {
      if (d.second < seg.first || d.first >= seg.second) continue;
      if (d.first > seg.first) out.emplace_back(seg.first, d.first);
      seg.first = d.second + 1;
      if (seg.first >= seg.second) break;
    }
    if (seg.first < seg.second) out.push_back(seg);
  }
  return out;
}

}  // namespace allanite::detail

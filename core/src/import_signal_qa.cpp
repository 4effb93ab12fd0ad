// Signal QA of imported axes: constant, clipped and quantised signals. Each concern is one
// SignalCheck; makeSignalChecks is the one list of them.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>

#include "import_internal.hpp"

namespace allanite::detail {
namespace {

// Level statistics: min, max, sums shifted by the first sample, and the longest runs at the
// running min and max (a new extreme restarts its run count: earlier runs were at another value).
// Warns of a constant signal, a clipped/saturated one, and a printed resolution whose
// quantisation noise is near the sample SD.
class LevelCheck final : public SignalCheck {
 public:
  void add(const double* x, std::int64_t count) override {
    if (count <= 0) return;
    if (n == 0) mn = mx = shift = x[0];
    double lo = mn, hi = mx, a1 = 0, a2 = 0;
    const double c = shift;
    for (std::int64_t i = 0; i < count; ++i) {
      const double v = x[i];
      if (v < lo) {
        lo = v;
        run_min = cur_min = 0;
      }
      if (v > hi) {
        hi = v;
        run_max = cur_max = 0;
      }
      cur_min = v == lo ? cur_min + 1 : 0;
      cur_max = v == hi ? cur_max + 1 : 0;
      run_min = std::max(run_min, cur_min);
      run_max = std::max(run_max, cur_max);
      a1 += v - c;
      a2 += (v - c) * (v - c);
    }
    mn = lo;
    mx = hi;
    s1 += a1;
    s2 += a2;
    n += count;
  }

  void report(const AxisQaInfo& axis, ImportSummary& s) const override {
    if (n == 0) return;
    const std::string& name = axis.name;
    const double nn = static_cast<double>(n);
    const double sd = n > 1 ? std::sqrt(std::max(0.0, s2 - s1 * s1 / nn) / (nn - 1.0)) : 0.0;
    if (mn == mx) {
      if (n > 1)
        addWarning(s, {WarningCode::ConstantSignal, "axis '" + name + "' is constant (" + formatShort(mn) +
                                              "): zero variance, no noise to analyse" +
                                              (axis.exponent ? "" : " (or the printed resolution, " +
                                                                        std::to_string(axis.frac_digits) +
                                                                        " decimals, hides it)"),
                       0, 0});
      return;
    }
    constexpr std::int64_t kClipRun = 20;
    if (run_max >= kClipRun || run_min >= kClipRun) {
      bool hi = run_max >= kClipRun;
      addWarning(s, {WarningCode::Clipped, "axis '" + name + "' looks clipped/saturated: " +
                                    std::to_string(hi ? run_max : run_min) + " consecutive samples at its " +
                                    (hi ? "maximum " + formatShort(mx) : "minimum " + formatShort(mn)), 0, 0});
    }
    if (!axis.exponent) {
      // printed resolution: a step of 10^-digits (in the file's unit) -> quantization SD step/sqrt(12)
      double step = std::pow(10.0, -axis.frac_digits) * std::abs(axis.factor);
      double q = step / std::sqrt(12.0);
      if (q > 0.3 * sd)
        addWarning(s, {WarningCode::Quantization, "axis '" + name + "': the printed resolution (" +
                                           std::to_string(axis.frac_digits) + " decimals, step " + formatShort(step) +
                                           ") gives a quantization noise " + formatShort(q) + " near the sample SD " +
                                           formatShort(sd) + "; the short-tau results show it", 0, 0});
    }
  }

 private:
  std::int64_t n = 0;
  double mn = 0, mx = 0, shift = 0, s1 = 0, s2 = 0;
  std::int64_t run_min = 0, run_max = 0, cur_min = 0, cur_max = 0;
};

}  // namespace

std::vector<std::unique_ptr<SignalCheck>> makeSignalChecks(const ImportOptions& options) {
  (void)options;  // for checks that only run when asked
  std::vector<std::unique_ptr<SignalCheck>> checks;
  checks.push_back(std::make_unique<LevelCheck>());
  return checks;
}

void signalQa(const double* x, std::int64_t n, const AxisQaInfo& axis, const ImportOptions& options,
              ImportSummary& summary) {
  for (auto& check : makeSignalChecks(options)) {
    check->add(x, n);
    check->report(axis, summary);
  }
}

}  // namespace allanite::detail

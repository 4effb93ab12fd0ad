// Run-to-run statistics of a quantity (the paper's Table 2): mean, Student-t CI, SD.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "allanite/error.hpp"

namespace allanite {

struct RunStatistics {
  std::vector<double> values;  // the per-run values that entered (missing runs left out)
  int runs_total = 0;          // runs offered, including missing ones
  int n = 0;                   // values.size()
  double mean = 0.0;
  double sd = 0.0;             // run-to-run sample standard deviation (n - 1); 0 when n == 1
  bool has_interval = false;   // n >= 2
  double ci_low = 0.0;         // mean -/+ t_{1-alpha/2, n-1} sd / sqrt(n); = mean when n == 1
  double ci_high = 0.0;
  double alpha = 0.05;
};

// Statistics of the values; fails (Usage) on no value, a non-finite value, or alpha outside (0, 1).
Result<RunStatistics> runStatistics(std::span<const double> values, double alpha = 0.05);

// The same over runs where some have no value (e.g. the term was not identified in that run).
Result<RunStatistics> runStatistics(std::span<const std::optional<double>> per_run, double alpha = 0.05);

}  // namespace allanite

// Run-to-run statistics of a quantity (the paper's Table 2): mean, Student-t CI, SD.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "allanite/bias.hpp"
#include "allanite/error.hpp"
#include "allanite/fit.hpp"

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

// One term of Table 2 without selection: the statistics of every run's estimate
// (Coefficient::estimate, whether identified or not), each run flagged. Coefficients are
// non-negative, so ci_low is clamped at 0 (the clamped interval keeps its coverage).
struct TermSummary {
  bool requested = false;
  RunStatistics stats;
  std::vector<bool> identified;  // per run
  int n_identified = 0;
};

// A derived value with its propagated 1-sigma and a +/- 2 sigma log-scale interval.
struct SummaryValue {
  bool known = false;
  double value = 0.0;
  double sigma = 0.0;
  double lo = 0.0, hi = 0.0;
  std::string reason;  // why it is unknown ("" when known)
};

struct RunSummary {
  int runs = 0;
  std::array<TermSummary, kNumTerms> terms{};
  // Rudyk's way: tau_opt and sigma^2_min of the model built from the mean coefficients, with the
  // uncertainty propagated from the covariance of the mean (run-to-run sample covariance / n;
  // the fit's own covariance when there is one run).
  SummaryValue tau_opt;
  SummaryValue var_min;
  SummaryValue sigma_min;
};

// Fails (Usage) on no fit or alpha outside (0, 1).
Result<RunSummary> summarizeRuns(std::span<const FitResult* const> fits, double alpha = 0.05);

}  // namespace allanite

// Curve and coefficient exports as CSV and JSON (locale-free, exact round-trip numbers).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <span>
#include <string>
#include <vector>

#include "allanite/statistics.hpp"

namespace allanite {

// One stability curve of one axis.
struct CurveExport {
  std::string run;                // run name ("" for a single-run session)
  std::string axis;
  std::string unit;               // unit of dev (that of the rate data; tdev: unit*s)
  Statistic stat = Statistic::Oadev;
  double ci_level = 0.683;        // the confidence level of dev_lo/dev_hi (NaN: none)
  std::vector<DevPoint> points;
};

// One fitted noise-model coefficient with its confidence interval (NaN when unknown).
struct CoefficientExport {
  std::string run;
  std::string axis;
  std::string term;               // "Q", "N", "B", "K", "R", or e.g. "GM_sigma"
  double value = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  std::string unit;               // e.g. "m/s^2*sqrt(s)"
  bool determined = true;         // false: the term is not resolved by the data (value is a bound or 0)
};

// CSV with a header row, one row per point:
// run,axis,statistic,unit,tau_s,m,n,dev,dev_lo,dev_hi,alpha,edf,ci_level. NaN is an empty field.
std::string curvesCsv(std::span<const CurveExport> curves);
// {"format":"allanite-curves","version":1,"software":...,"curves":[{...,"points":[{...}]}]};
// NaN is null.
std::string curvesJson(std::span<const CurveExport> curves);

// CSV: run,axis,term,value,lo,hi,unit,determined.
std::string coefficientsCsv(std::span<const CoefficientExport> rows);
// {"format":"allanite-coefficients","version":1,"software":...,"coefficients":[{...}]}.
std::string coefficientsJson(std::span<const CoefficientExport> rows);

}  // namespace allanite

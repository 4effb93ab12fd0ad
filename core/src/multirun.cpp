// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/multirun.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <cmath>

#include "model_error.hpp"

namespace allanite {

Result<RunStatistics> runStatistics(std::span<const double> values, double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) return detail::modelError(ErrorCode::Usage, "alpha must lie in (0, 1)");
  if (values.empty()) return detail::modelError(ErrorCode::Usage, "no value to summarise");
  RunStatistics s;
  s.alpha = alpha;
  s.values.assign(values.begin(), values.end());
  s.n = static_cast<int>(values.size());
  s.runs_total = s.n;
  double sum = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) return detail::modelError(ErrorCode::Usage, "a per-run value is not finite");
    sum += v;
  }
  s.mean = sum / s.n;
  s.ci_low = s.ci_high = s.mean;
  if (s.n < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  // Two-sided Student-t interval of the mean with n - 1 degrees of freedom.
  const boost::math::students_t dist(static_cast<double>(s.n - 1));
  const double t = boost::math::quantile(boost::math::complement(dist, alpha / 2.0));
  const double half = t * s.sd / std::sqrt(static_cast<double>(s.n));
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  s.has_interval = true;
  return s;
}

Result<RunStatistics> runStatistics(std::span<const std::optional<double>> per_run, double alpha) {
  std::vector<double> v;
  for (const auto& x : per_run)
    if (x) v.push_back(*x);
  auto r = runStatistics(v, alpha);
  if (r.ok()) r->runs_total = static_cast<int>(per_run.size());
  return r;
}

}  // namespace allanite

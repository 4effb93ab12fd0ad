// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/multirun.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <Eigen/Dense>

#include <algorithm>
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

Result<RunSummary> summarizeRuns(std::span<const FitResult* const> fits, double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) return detail::modelError(ErrorCode::Usage, "alpha must lie in (0, 1)");
  if (fits.empty()) return detail::modelError(ErrorCode::Usage, "no run to summarise");
  for (const FitResult* f : fits)
    if (!f) return detail::modelError(ErrorCode::Usage, "a run has no fit");
  RunSummary out;
  out.runs = static_cast<int>(fits.size());
  const auto n = static_cast<Eigen::Index>(fits.size());
  Eigen::MatrixXd est = Eigen::MatrixXd::Zero(n, kNumTerms);
  for (int j = 0; j < kNumTerms; ++j) {
    TermSummary& t = out.terms[static_cast<std::size_t>(j)];
    std::vector<double> v;
    for (Eigen::Index r = 0; r < n; ++r) {
      const Coefficient& c = fits[static_cast<std::size_t>(r)]->coefficients[static_cast<std::size_t>(j)];
      t.requested = t.requested || c.requested;
      v.push_back(c.estimate);
      est(r, j) = c.estimate;
      t.identified.push_back(c.identified);
      t.n_identified += c.identified ? 1 : 0;
    }
    if (!t.requested) continue;
    auto s = runStatistics(v, alpha);
    if (!s.ok()) return s.error();
    t.stats = *s;
    t.stats.ci_low = std::max(0.0, t.stats.ci_low);
  }
  // The model of the mean coefficients and the covariance of the mean.
  NoiseModel mean_model;
  mean_model.enabled.fill(false);
  for (int j = 0; j < kNumTerms; ++j)
    if (out.terms[static_cast<std::size_t>(j)].requested && out.terms[static_cast<std::size_t>(j)].stats.mean > 0.0)
      mean_model.set(static_cast<Term>(j), out.terms[static_cast<std::size_t>(j)].stats.mean);
  Eigen::Matrix<double, kNumFitParams, kNumFitParams> cov = Eigen::Matrix<double, kNumFitParams, kNumFitParams>::Zero();
  if (n >= 2) {
    const Eigen::RowVectorXd mu = est.colwise().mean();
    const Eigen::MatrixXd d = est.rowwise() - mu;
    cov.topLeftCorner<kNumTerms, kNumTerms>() = d.transpose() * d / (static_cast<double>(n - 1) * static_cast<double>(n));
  } else {
    cov = fits.front()->covariance;
  }
  auto b = biasAccuracy(mean_model, &cov);
  auto fill = [&](SummaryValue& sv, bool known, double v, double s, double lo, double hi) {
    sv.known = known;
    sv.value = known ? v : 0.0;
    sv.sigma = known ? s : 0.0;
    sv.lo = known ? lo : 0.0;
    sv.hi = known ? hi : 0.0;
  };
  if (!b.ok()) {
    out.tau_opt.reason = out.var_min.reason = out.sigma_min.reason = b.error().message;
    return out;
  }
  fill(out.tau_opt, b->has_minimum, b->tau_opt, b->tau_opt_sigma, b->tau_opt_lo, b->tau_opt_hi);
  fill(out.var_min, b->has_minimum, b->var_min, b->var_min_sigma, b->var_min_lo, b->var_min_hi);
  fill(out.sigma_min, b->has_minimum, b->sigma_min, b->sigma_min_sigma, b->sigma_min_lo, b->sigma_min_hi);
  if (!b->has_minimum) out.tau_opt.reason = out.var_min.reason = out.sigma_min.reason = "mean model: " + b->reason;
  return out;
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
// The statistically weighted fit: var(sigma^2_i) = 2 model_i^2 / edf_i (chi-square with edf
// degrees of freedom), reweighted until the weights match the model; coefficients c = exp(q)
// (never negative) solved with Ceres, whose Covariance gives the uncertainties.
#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "fit_internal.hpp"

namespace allanite::detail {
namespace {

constexpr double kMaxLog = 300.0;

// Residuals r_i = (y_i - sum_j A_ij exp(2 q_j) - GM) / s_i; one parameter block of size 1 per
// coefficient (q = log c), plus log T for the Gauss-Markov term.
class ModelCost final : public ceres::CostFunction {
 public:
  ModelCost(const FitProblem& prob, std::vector<int> params, Eigen::VectorXd sd, bool has_gm)
      : prob_(prob), params_(std::move(params)), sd_(std::move(sd)), has_gm_(has_gm) {
    set_num_residuals(static_cast<int>(prob.tau.size()));
    for (std::size_t j = 0; j < params_.size() + (has_gm ? 1 : 0); ++j) mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t p = params_.size();
    const double gm_time = has_gm_ ? std::exp(parameters[p][0]) : 1.0;
    for (std::size_t i = 0; i < prob_.tau.size(); ++i) {
      const double tau = prob_.tau[i];
      double m = 0.0;
      for (std::size_t j = 0; j < p; ++j) {
        const double theta = std::exp(2.0 * parameters[j][0]);
        const double a = basisValue(params_[j], tau, gm_time);
        m += a * theta;
        if (jacobians && jacobians[j]) jacobians[j][i] = -2.0 * a * theta / sd_(static_cast<Eigen::Index>(i));
      }
      if (has_gm_ && jacobians && jacobians[p]) {
        const auto g = static_cast<std::size_t>(std::find(params_.begin(), params_.end(), 5) - params_.begin());
        const double theta = std::exp(2.0 * parameters[g][0]);
        const double h = 1e-5;
        const double d = theta * (gaussMarkovAvar(1.0, gm_time * std::exp(h), tau) -
                                  gaussMarkovAvar(1.0, gm_time * std::exp(-h), tau)) / (2.0 * h);
        jacobians[p][i] = -d / sd_(static_cast<Eigen::Index>(i));
      }
      residuals[i] = (prob_.y[i] - m) / sd_(static_cast<Eigen::Index>(i));
      if (!std::isfinite(residuals[i])) return false;
    }
    return true;
  }

 private:
  const FitProblem& prob_;
  std::vector<int> params_;
  Eigen::VectorXd sd_;
  bool has_gm_;
};

class CancelCallback final : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const ProgressFn& fn) : fn_(fn) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (!reportProgress(fn_, 0.5)) {
      cancelled = true;
      return ceres::SOLVER_ABORT;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool cancelled = false;

 private:
  const ProgressFn& fn_;
};

Eigen::VectorXd variances(const FitProblem& prob, const Eigen::VectorXd& model) {
  Eigen::VectorXd v(model.size());
  for (Eigen::Index i = 0; i < model.size(); ++i) {
    const double y = prob.y[static_cast<std::size_t>(i)];
    const double m = std::max(model(i), 1e-3 * y);
    v(i) = 2.0 * m * m / prob.edf[static_cast<std::size_t>(i)];
  }
  return v;
}

Eigen::MatrixXd equationWeights(const FitProblem& prob, const std::vector<int>& params, const Eigen::VectorXd& v) {
  Eigen::MatrixXd W = regionMask(prob, params);
  for (Eigen::Index i = 0; i < W.rows(); ++i) W.row(i) /= v(i);
  return W;
}

// Reweighted linear solve at a fixed correlation time.
struct LinearPass {
  Eigen::VectorXd theta;
  Eigen::VectorXd variance;
  int iterations = 0;
  bool converged = false;
};

LinearPass linearPass(const FitProblem& prob, const std::vector<int>& params, double gm_time, int max_it) {
  LinearPass out;
  const Eigen::MatrixXd A = basisMatrix(prob, params, gm_time);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(prob.y.data(), static_cast<Eigen::Index>(prob.y.size()));
  out.variance = variances(prob, y);
  out.theta = Eigen::VectorXd::Zero(A.cols());
  for (int it = 0; it < max_it; ++it) {
    const Eigen::MatrixXd W = equationWeights(prob, params, out.variance);
    const Eigen::VectorXd next = solveNonNegative(A, y, W, out.variance.cwiseInverse());
    ++out.iterations;
    const double change = relativeChange(next, out.theta);
    out.theta = next;
    out.variance = variances(prob, A * out.theta);
    if (change <= prob.options.tolerance) {
      out.converged = true;
      break;
    }
  }
  return out;
}

double weightedCost(const FitProblem& prob, const std::vector<int>& params, double gm_time, const LinearPass& lp) {
  const Eigen::MatrixXd A = basisMatrix(prob, params, gm_time);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(prob.y.data(), static_cast<Eigen::Index>(prob.y.size()));
  return ((y - A * lp.theta).array().square() / lp.variance.array()).sum();
}

}  // namespace

FitSolution solveWeighted(const FitProblem& prob, const std::vector<int>& params) {
  // Ceres reports solver trouble through glog on stderr; a fit reports it in its warnings instead.
  static std::once_flag quiet;
  std::call_once(quiet, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
  FitSolution s;
  s.params = params;
  const bool has_gm = std::find(params.begin(), params.end(), 5) != params.end();
  double gm_time = 1.0;
  if (has_gm) {  // start value of T: grid search on the weighted cost
    double best = std::numeric_limits<double>::infinity();
    for (double t : markovTimeGrid(prob)) {
      const LinearPass lp = linearPass(prob, params, t, 3);
      const double c = weightedCost(prob, params, t, lp);
      if (c < best) {
        best = c;
        gm_time = t;
      }
    }
  }
  LinearPass lp = linearPass(prob, params, gm_time, prob.options.max_iterations);
  s.theta = lp.theta;
  s.gm_time = gm_time;
  s.variance = lp.variance;
  s.iterations = lp.iterations;
  s.converged = lp.converged;

  const bool regions = anyRegion(prob.options);
  const bool all_positive = (s.theta.array() > 0.0).all() && s.theta.size() > 0;
  if (!regions && all_positive) {
    // Ceres on q = log c with the converged weights; a second pass updates the weights.
    std::vector<double> q(params.size() + (has_gm ? 1 : 0));
    for (std::size_t j = 0; j < params.size(); ++j) q[j] = 0.5 * std::log(s.theta(static_cast<Eigen::Index>(j)));
    if (has_gm) q.back() = std::log(gm_time);
    bool ok = true;
    for (double v : q) ok = ok && std::isfinite(v) && std::abs(v) < kMaxLog;
    const double tau_lo = prob.tau.front(), tau_hi = prob.tau.back();
    for (int pass = 0; pass < 2 && ok; ++pass) {
      ceres::Problem::Options po;
      ceres::Problem problem(po);
      std::vector<double*> blocks;
      for (double& v : q) blocks.push_back(&v);
      auto* cost = new ModelCost(prob, params, s.variance.cwiseSqrt(), has_gm);
      problem.AddResidualBlock(cost, nullptr, blocks);
      for (std::size_t j = 0; j < q.size(); ++j) {
        problem.SetParameterLowerBound(blocks[j], 0, -kMaxLog);
        problem.SetParameterUpperBound(blocks[j], 0, kMaxLog);
      }
      if (has_gm) {  // keep T where the curve can see it
        problem.SetParameterLowerBound(blocks.back(), 0, std::log(tau_lo / 10.0));
        problem.SetParameterUpperBound(blocks.back(), 0, std::log(tau_hi * 10.0));
      }
      ceres::Solver::Options so;
      so.linear_solver_type = ceres::DENSE_QR;
      so.max_num_iterations = 200;
      so.function_tolerance = 1e-12;
      so.gradient_tolerance = 1e-14;
      so.parameter_tolerance = 1e-12;
      so.logging_type = ceres::SILENT;
      so.minimizer_progress_to_stdout = false;
      so.num_threads = 1;
      CancelCallback cancel(prob.progress);
      so.callbacks.push_back(&cancel);
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      s.iterations += static_cast<int>(summary.iterations.size());
      if (cancel.cancelled) {
        s.cancelled = true;
        return s;
      }
      if (!summary.IsSolutionUsable()) {
        s.warnings.emplace_back("Ceres found no usable solution; the linear solution is reported");
        break;
      }
      Eigen::VectorXd theta(static_cast<Eigen::Index>(params.size()));
      for (std::size_t j = 0; j < params.size(); ++j) theta(static_cast<Eigen::Index>(j)) = std::exp(2.0 * q[j]);
      const double t = has_gm ? std::exp(q.back()) : gm_time;
      s.theta = theta;
      s.gm_time = t;
      const Eigen::VectorXd model = basisMatrix(prob, params, t) * theta;
      if (pass == 1) {
        // Covariance of q at the solution; converted to (theta, log T).
        ceres::Covariance::Options co;
        co.algorithm_type = ceres::DENSE_SVD;
        co.null_space_rank = -1;
        co.min_reciprocal_condition_number = 1e-14;
        ceres::Covariance covariance(co);
        std::vector<std::pair<const double*, const double*>> pairs;
        for (auto* a : blocks)
          for (auto* b : blocks) pairs.emplace_back(a, b);
        if (covariance.Compute(pairs, &problem)) {
          const auto k = static_cast<Eigen::Index>(blocks.size());
          Eigen::MatrixXd c(k, k);
          Eigen::VectorXd d(k);
          for (Eigen::Index a = 0; a < k; ++a)
            d(a) = a < static_cast<Eigen::Index>(params.size()) ? 2.0 * theta(a) : 1.0;
          for (Eigen::Index a = 0; a < k; ++a)
            for (Eigen::Index b = 0; b < k; ++b) {
              double v = 0.0;
              covariance.GetCovarianceBlock(blocks[a], blocks[b], &v);
              c(a, b) = v * d(a) * d(b);
            }
          if (c.allFinite()) s.solver_covariance = c;
        }
      }
      s.variance = variances(prob, model);
    }
  }
  s.weights = equationWeights(prob, params, s.variance);
  if (!s.converged) s.warnings.emplace_back("the reweighting did not converge within the iteration limit");
  return s;
}

}  // namespace allanite::detail

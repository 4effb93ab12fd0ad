// SPDX-License-Identifier: GPL-3.0-or-later
// Rudyk's identification: least squares on sigma^2_A(tau_i) with relative weights
// P = 1/sigma^4_A(tau_i), then per-term refinement where the equation of each coefficient is
// weighted by P times that term's share of the model, squared (the paper's eq. 13), iterated.
#include <algorithm>
#include <cmath>

#include "fit_internal.hpp"

namespace allanite::detail {
namespace {

struct PaperCore {
  Eigen::VectorXd theta;
  Eigen::MatrixXd weights;
  int iterations = 0;
  bool converged = false;
  bool cancelled = false;
};

PaperCore paperCore(const FitProblem& prob, const std::vector<int>& params, const ExtraTimes& gm_time, bool final_run) {
  PaperCore out;
  const Eigen::MatrixXd A = basisMatrix(prob, params, gm_time);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(prob.y.data(), static_cast<Eigen::Index>(prob.y.size()));
  const Eigen::VectorXd P = y.array().square().inverse().matrix();
  const Eigen::MatrixXd R = regionMask(prob, params);
  Eigen::MatrixXd W = R;
  for (Eigen::Index i = 0; i < W.rows(); ++i) W.row(i) *= P(i);
  out.theta = solveNonNegative(A, y, W, P);
  out.weights = W;
  const int max_it = final_run ? prob.options.max_iterations : std::min(prob.options.max_iterations, 8);
  for (int it = 0; it < max_it; ++it) {
    if (final_run && (it % 8) == 7 && !reportProgress(prob.progress, 0.5)) {
      out.cancelled = true;
      return out;
    }
    const Eigen::VectorXd p = A * out.theta;
    for (Eigen::Index i = 0; i < W.rows(); ++i)
      for (Eigen::Index j = 0; j < W.cols(); ++j) {
        const double share = p(i) > 0.0 ? A(i, j) * out.theta(j) / p(i) : 0.0;
        W(i, j) = P(i) * R(i, j) * share * share;
      }
    const Eigen::VectorXd next = solveNonNegative(A, y, W, P);
    ++out.iterations;
    const double change = relativeChange(next, out.theta);
    out.theta = next;
    out.weights = W;
    if (change <= prob.options.tolerance) {
      out.converged = true;
      break;
    }
  }
  return out;
}

double paperCost(const FitProblem& prob, const std::vector<int>& params, const ExtraTimes& gm_time, const Eigen::VectorXd& theta) {
  const Eigen::MatrixXd A = basisMatrix(prob, params, gm_time);
  double c = 0.0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const double y = prob.y[static_cast<std::size_t>(i)];
    const double r = (y - A.row(i).dot(theta)) / y;
    c += r * r;
  }
  return c;
}

}  // namespace

FitSolution solvePaper(const FitProblem& prob, const std::vector<int>& params) {
  FitSolution s;
  s.params = params;
  ExtraTimes gm_time = startTimes(prob, params);
  // The paper has no Markov term or sinusoid; each extra term's time scale is found by a 1-D
  // search on the same relative-error cost (grid, then golden section in log T), the others at
  // their current values; with several, round again (a bracket of 3x around each) until the
  // times settle.
  const std::vector<int> extras = extraIds(params);
  const std::size_t sweeps = extras.size() > 1 ? 12 : extras.size();
  for (std::size_t sweep = 0; sweep < sweeps; ++sweep) {
    double moved = 0.0;
    for (int id : extras) {
      const int slot = extraSlot(id);
      ExtraTimes trial = gm_time;
      auto f = [&](double lt) {
        trial[static_cast<std::size_t>(slot)] = std::exp(lt);
        return paperCost(prob, params, trial, paperCore(prob, params, trial, false).theta);
      };
      const auto grid = markovTimeGrid(prob, slot);
      const double now = gm_time[static_cast<std::size_t>(slot)];
      double lo = std::log(std::max(grid.front(), now / 3.0)), hi = std::log(std::min(grid.back(), now * 3.0));
      if (sweep == 0) {
        std::vector<double> cost(grid.size());
        for (std::size_t k = 0; k < grid.size(); ++k) cost[k] = f(std::log(grid[k]));
        const std::size_t best = static_cast<std::size_t>(std::min_element(cost.begin(), cost.end()) - cost.begin());
        lo = std::log(grid[best == 0 ? 0 : best - 1]);
        hi = std::log(grid[std::min(grid.size() - 1, best + 1)]);
      }
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      double f1 = f(x1), f2 = f(x2);
      for (int it = 0; it < 24; ++it) {
        if (f1 < f2) {
          hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = f(x1);
        } else {
          lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = f(x2);
        }
      }
      gm_time[static_cast<std::size_t>(slot)] = std::exp(0.5 * (lo + hi));
      moved = std::max(moved, std::abs(0.5 * (lo + hi) - std::log(now)));
      if (sweep == 0 && (std::exp(lo) <= grid.front() * 1.0001 || std::exp(hi) >= grid.back() * 0.9999))
        s.warnings.emplace_back(slot == kSinSlot ? "the sinusoid's period lies at the edge of the curve"
                                                 : "the Gauss-Markov correlation time lies at the edge of the curve");
    }
    if (sweep > 0 && moved < 1e-5) break;
  }
  PaperCore core = paperCore(prob, params, gm_time, true);
  s.theta = core.theta;
  s.times = gm_time;
  s.weights = core.weights;
  s.iterations = core.iterations;
  s.converged = core.converged;
  s.cancelled = core.cancelled;
  if (!core.converged && !core.cancelled)
    s.warnings.emplace_back("the per-term refinement did not converge within the iteration limit");
  return s;
}

}  // namespace allanite::detail

// SPDX-License-Identifier: GPL-3.0-or-later
// The statistically weighted fit: generalised least squares on sigma^2 with the covariance of
// the overlapping estimates across tau computed from the current model (avar_covariance.hpp),
// re-evaluated at each new model until the coefficients settle (iteratively reweighted GLS,
// fit-uncertainty method of GMWM: Guerrier et al. 2013, JASA 108(503), with the asymptotic
// covariance of Percival 1995 as the weight matrix). Coefficient covariance (J^T C^-1 J)^-1.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fit_internal.hpp"

namespace allanite::detail {
namespace {

Eigen::VectorXd dataVector(const FitProblem& prob) {
  return Eigen::Map<const Eigen::VectorXd>(prob.y.data(), static_cast<Eigen::Index>(prob.y.size()));
}

struct Pass {
  Eigen::VectorXd theta;
  double cost = 0.0;
};

// The basis of one reweighting step and its whitened form. The power-law columns do not depend
// on the extra terms' time scales: a search over one re-evaluates and whitens that one column per
// trial (n^2) instead of every column (n^2 p).
struct StepBasis {
  StepBasis(const FitProblem& prob, const std::vector<int>& params, const Whitener& w, const ExtraTimes& t)
      : A(basisMatrix(prob, params, t)), Aw(w.apply(A)), times(t), ids(params) {}
  void at(const FitProblem& prob, const Whitener& w, const ExtraTimes& t) {
    for (std::size_t j = 0; j < ids.size(); ++j) {
      if (!isExtra(ids[j])) continue;
      const auto slot = static_cast<std::size_t>(extraSlot(ids[j]));
      if (t[slot] == times[slot]) continue;
      const auto c = static_cast<Eigen::Index>(j);
      for (Eigen::Index i = 0; i < A.rows(); ++i) A(i, c) = basisValue(ids[j], prob.tau[static_cast<std::size_t>(i)], t);
      Aw.col(c) = w.apply(A.col(c));
      times[slot] = t[slot];
    }
  }
  Eigen::MatrixXd A, Aw;
  ExtraTimes times;
  std::vector<int> ids;
};

Pass solveAt(const FitProblem& prob, const ExtraTimes& times, const Whitener& w, const Eigen::VectorXd& yw,
             const Eigen::MatrixXd& mask, bool regions, StepBasis& basis) {
  basis.at(prob, w, times);
  const Eigen::MatrixXd& A = basis.A;
  const Eigen::MatrixXd& Aw = basis.Aw;
  if (regions) {
    // Per-term regions: each coefficient's equation sees its own points only, weighted by
    // 1/var_i (a full C^-1 would mix in the points outside the region); the covariance is the
    // sandwich of these equations under the full C.
    const Eigen::VectorXd iv = w.inverseVariances();
    Eigen::MatrixXd W = mask;
    for (Eigen::Index i = 0; i < W.rows(); ++i) W.row(i) *= iv(i);
    Pass out;
    out.theta = solveNonNegative(A, dataVector(prob), W, iv);
    out.cost = (yw - Aw * out.theta).squaredNorm();
    return out;
  }
  Pass out;
  out.theta = solveNonNegative(Aw, yw, Eigen::MatrixXd::Ones(Aw.rows(), Aw.cols()), Eigen::VectorXd::Ones(Aw.rows()));
  out.cost = (yw - Aw * out.theta).squaredNorm();
  return out;
}

// Grid points either side of the current period that a sinusoid's reweighting step searches
// (40 per decade: +-15 % in f). A step changes the weights only, which moves the cost's minimum
// within its lobe alignment; the whole grid is searched at the first step and checked again at
// convergence (solveWeighted).
constexpr std::ptrdiff_t kSinWindow = 6;

// The time scale of extra slot `slot` minimising the GLS cost at a fixed covariance, the other
// slots at `times`: a log grid (first pass) or a bracket of 3x around the current value, then
// golden section in log T. *cost: the cost at the returned time.
double searchMarkovTime(const FitProblem& prob, const std::vector<int>& params, int slot, const ExtraTimes& times,
                        bool grid, const Whitener& w, const Eigen::VectorXd& yw, const Eigen::MatrixXd& mask,
                        bool regions, double* cost = nullptr) {
  const double current = times[static_cast<std::size_t>(slot)];
  const double t_lo = prob.clampTime(slot, prob.tau.front() / 10.0);
  const double t_hi = prob.clampTime(slot, prob.tau.back() * 10.0);
  StepBasis basis(prob, params, w, times);
  ExtraTimes trial = times;
  auto f = [&](double lt) {
    trial[static_cast<std::size_t>(slot)] = std::exp(lt);
    return solveAt(prob, trial, w, yw, mask, regions, basis).cost;
  };
  double lo = std::log(std::max(t_lo, current / 3.0)), hi = std::log(std::min(t_hi, current * 3.0));
  // A sinusoid's cost is multimodal in its period (one minimum per alignment of its lobes with
  // the data's): the grid (whole, or the window around the current period), then golden section
  // between the best's neighbours.
  const bool sin = slot == kSinSlot;
  if (grid || sin) {
    const auto g = markovTimeGrid(prob, slot);
    std::ptrdiff_t first = 0, last = static_cast<std::ptrdiff_t>(g.size()) - 1;
    if (!grid) {
      const auto near = std::lower_bound(g.begin(), g.end(), current) - g.begin();
      first = std::max<std::ptrdiff_t>(0, near - kSinWindow);
      last = std::min<std::ptrdiff_t>(last, near + kSinWindow);
    }
    double best = std::numeric_limits<double>::infinity();
    std::ptrdiff_t k_best = first;
    for (std::ptrdiff_t k = first; k <= last; ++k)
      if (const double c = f(std::log(g[static_cast<std::size_t>(k)])); c < best) {
        best = c;
        k_best = k;
      }
    lo = std::log(g[static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, k_best - 1))]);
    hi = std::log(g[static_cast<std::size_t>(std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(g.size()) - 1, k_best + 1))]);
  }
  if (!(hi > lo)) {
    if (cost) *cost = f(std::log(current));
    return current;
  }
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 30; ++it) {
    if (f1 < f2) {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - gr * (hi - lo); f1 = f(x1);
    } else {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + gr * (hi - lo); f2 = f(x2);
    }
  }
  const double t = std::clamp(std::exp(0.5 * (lo + hi)), t_lo, t_hi);
  if (cost) *cost = f(std::log(t));
  return t;
}

// The running median of y over five neighbouring taus (y is in tau order): the start weights
// 1/y^2 must not follow one low estimate (at long tau a chi-square with a few edf can be 0.1 of
// its mean), which would pin the first model to it and start the reweighting from nothing.
Eigen::VectorXd smoothedData(const Eigen::VectorXd& y) {
  const Eigen::Index n = y.size();
  Eigen::VectorXd out(n);
  std::vector<double> w;
  for (Eigen::Index i = 0; i < n; ++i) {
    w.clear();
    for (Eigen::Index k = std::max<Eigen::Index>(0, i - 2); k <= std::min<Eigen::Index>(n - 1, i + 2); ++k) w.push_back(y(k));
    std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(w.size() / 2), w.end());
    out(i) = std::max(y(i), w[w.size() / 2]);
  }
  return out;
}

}  // namespace

FitSolution solveWeighted(const FitProblem& prob, const std::vector<int>& params) {
  FitSolution s;
  s.params = params;
  std::vector<int> slots;  // the extra terms' slots, in params order
  for (int id : extraIds(params)) slots.push_back(extraSlot(id));
  const bool has_gm = !slots.empty();
  const bool has_sin = std::find(slots.begin(), slots.end(), kSinSlot) != slots.end();
  const bool regions = anyRegion(prob.options);
  const Eigen::VectorXd y = dataVector(prob);
  const Eigen::MatrixXd mask = regionMask(prob, params);
  // One pass over the extra terms' time scales (coordinate descent: each searched with the
  // others at their current values).
  auto searchTimes = [&](ExtraTimes t, bool grid, const Whitener& w, const Eigen::VectorXd& yw) {
    for (int slot : slots) t[static_cast<std::size_t>(slot)] = searchMarkovTime(prob, params, slot, t, grid, w, yw, mask, regions);
    return t;
  };
  auto logChange = [&](const ExtraTimes& a, const ExtraTimes& b) {
    double c = 0.0;
    for (int slot : slots) c = std::max(c, std::abs(std::log(a[static_cast<std::size_t>(slot)] / b[static_cast<std::size_t>(slot)])));
    return c;
  };

  // Start: relative weights 1/y^2 (the paper's first step) on the smoothed curve, T from the
  // grid under them (twice round when there are several extra terms).
  ExtraTimes gm_time = startTimes(prob, params);
  {
    const Eigen::MatrixXd C0 = Eigen::MatrixXd((smoothedData(y).array().square()).matrix().asDiagonal());
    const Whitener w0(C0);
    const Eigen::VectorXd yw0 = w0.apply(y);
    for (std::size_t sweep = 0; sweep < std::min<std::size_t>(slots.size(), 2); ++sweep) gm_time = searchTimes(gm_time, true, w0, yw0);
    StepBasis basis(prob, params, w0, gm_time);
    s.theta = solveAt(prob, gm_time, w0, yw0, mask, regions, basis).theta;
  }
  // Iterated GLS: the covariance follows the model.
  int max_it = std::min(prob.options.max_iterations, 40);
  if (prob.options.reweight_steps > 0) max_it = std::min(max_it, prob.options.reweight_steps);
  // The covariance is an asymptotic approximation: a relative change of 1e-5 in c^2 (5e-6 in c)
  // is far inside any sigma, and the fixed point converges only linearly.
  const double tol = std::max(prob.options.tolerance, 1e-5);
  double last_change = std::numeric_limits<double>::infinity();
  // A sinusoid's later steps search a window around the current period: at convergence the whole
  // grid is searched once more under the final covariance, and a better lobe alignment elsewhere
  // restarts the iteration from it (once).
  bool sin_checked = !has_sin;
  for (int it = 0; it < max_it; ++it) {
    if (!reportProgress(prob.progress, 0.5)) {
      s.cancelled = true;
      return s;
    }
    const Whitener w(dataCovariance(prob, params, s.theta, gm_time));
    const Eigen::VectorXd yw = w.apply(y);
    const ExtraTimes next_time = has_gm ? searchTimes(gm_time, it == 0, w, yw) : gm_time;
    StepBasis basis(prob, params, w, next_time);
    const Eigen::VectorXd next = solveAt(prob, next_time, w, yw, mask, regions, basis).theta;
    ++s.iterations;
    const double change = std::max(relativeChange(next, s.theta), logChange(next_time, gm_time));
    if (change <= tol) {
      s.theta = next;
      gm_time = next_time;
      if (!sin_checked) {
        sin_checked = true;
        const Whitener wf(dataCovariance(prob, params, s.theta, gm_time));
        const Eigen::VectorXd ywf = wf.apply(y);
        double here = 0.0, there = 0.0;
        (void)searchMarkovTime(prob, params, kSinSlot, gm_time, false, wf, ywf, mask, regions, &here);
        const double elsewhere = searchMarkovTime(prob, params, kSinSlot, gm_time, true, wf, ywf, mask, regions, &there);
        double& period = gm_time[static_cast<std::size_t>(kSinSlot)];
        if (there < here * (1.0 - 1e-9) && std::abs(std::log(elsewhere / period)) > 1e-6) {
          period = elsewhere;
          last_change = std::numeric_limits<double>::infinity();
          continue;
        }
      }
      s.converged = true;
      break;
    }
    // A term at the edge of significance can make the map a 2-cycle (K = 0 -> small long-tau
    // variances -> K > 0 -> larger ones -> K = 0): when a step does not contract, the next
    // covariance is taken halfway between the two models (damped fixed-point iteration).
    const bool damp = it >= 2 && change > 0.7 * last_change;
    s.theta = damp ? Eigen::VectorXd(0.5 * (next + s.theta)) : next;
    for (int slot : slots) {
      const auto k = static_cast<std::size_t>(slot);
      gm_time[k] = damp ? std::sqrt(next_time[k] * gm_time[k]) : next_time[k];
    }
    last_change = change;
  }
  s.times = gm_time;

  // Covariance of (theta..., log T) at the solution, under the final model's covariance.
  const Eigen::MatrixXd C = dataCovariance(prob, params, s.theta, gm_time);
  s.weights = mask;
  const Whitener w(C);
  const Eigen::MatrixXd J = extendedJacobian(prob, params, s.theta, gm_time);
  const Eigen::MatrixXd Jmask = extendedWeights(params, mask);
  const Eigen::MatrixXd Jw = w.apply(J);
  const Eigen::Index q = J.cols();
  if (regions && q > 0) {
    Eigen::MatrixXd W = Jmask;
    const Eigen::VectorXd iv = w.inverseVariances();
    for (Eigen::Index i = 0; i < W.rows(); ++i) W.row(i) *= iv(i);
    s.solver_covariance = sandwichCovarianceFull(J, W, C);
  } else if (q > 0) {
    const Eigen::MatrixXd& Zw = Jw;
    Eigen::VectorXd scale(q);
    bool ok = true;
    for (Eigen::Index j = 0; j < q; ++j) {
      const double d = Jw.col(j).norm();
      ok = ok && d > 0.0 && std::isfinite(d);
      scale(j) = ok ? 1.0 / d : 0.0;
    }
    if (ok) {
      const Eigen::MatrixXd Js = Jw * scale.asDiagonal(), Zs = Zw * scale.asDiagonal();
      const Eigen::MatrixXd M = Zs.transpose() * Js;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
      lu.setThreshold(1e-13);
      if (lu.rank() == q) {
        const Eigen::MatrixXd Minv = lu.inverse();
        Eigen::MatrixXd cov = Minv;
        cov = scale.asDiagonal() * cov * scale.asDiagonal();
        cov = 0.5 * (cov + cov.transpose());
        if (cov.allFinite()) s.solver_covariance = cov;
      }
    }
  }
  if (!s.converged && prob.options.reweight_steps == 0)
    s.warnings.emplace_back("the GLS reweighting did not converge within the iteration limit");
  s.points_covariance = C;
  return s;
}

}  // namespace allanite::detail

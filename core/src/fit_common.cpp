// SPDX-License-Identifier: GPL-3.0-or-later
// The parts of the noise-model fit shared by both methods: validation, the non-negative
// solver, identification of terms, covariance, residuals and the IEEE 952 read-offs.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "allanite/fit.hpp"
#include "fit_internal.hpp"
#include "model_error.hpp"

namespace allanite {

std::string_view fitMethodName(FitMethod method) {
  return method == FitMethod::Paper ? "paper" : "weighted";
}

std::optional<FitMethod> parseFitMethod(std::string_view name) {
  if (name == "paper") return FitMethod::Paper;
  if (name == "weighted") return FitMethod::Weighted;
  return std::nullopt;
}

std::string_view fitParamName(int index) {
  static constexpr std::string_view names[kNumFitParams] = {"Q", "N", "B", "K", "R", "GM_sigma", "GM_T"};
  return index >= 0 && index < kNumFitParams ? names[index] : "?";
}

namespace detail {

bool anyRegion(const FitOptions& options) {
  return std::any_of(options.regions.begin(), options.regions.end(), [](const auto& r) { return r.has_value(); });
}

double relativeChange(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double change = 0.0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double ref = std::max(std::abs(a(j)), std::abs(b(j)));
    if (ref > 0.0) change = std::max(change, std::abs(a(j) - b(j)) / ref);
  }
  return change;
}

double basisValue(int id, double tau, double gm_time) {
  if (id < kNumTerms) return termBasis(static_cast<Term>(id), tau);
  return gaussMarkovAvar(1.0, gm_time, tau);
}

Eigen::MatrixXd basisMatrix(const FitProblem& prob, const std::vector<int>& params, double gm_time) {
  const auto n = static_cast<Eigen::Index>(prob.tau.size());
  Eigen::MatrixXd A(n, static_cast<Eigen::Index>(params.size()));
  for (Eigen::Index i = 0; i < n; ++i)
    for (std::size_t j = 0; j < params.size(); ++j)
      A(i, static_cast<Eigen::Index>(j)) = basisValue(params[j], prob.tau[static_cast<std::size_t>(i)], gm_time);
  return A;
}

Eigen::VectorXd modelValues(const Eigen::MatrixXd& A, const Eigen::VectorXd& theta) { return A * theta; }

Eigen::MatrixXd regionMask(const FitProblem& prob, const std::vector<int>& params) {
  Eigen::MatrixXd R(prob.region.rows(), static_cast<Eigen::Index>(params.size()));
  for (std::size_t j = 0; j < params.size(); ++j) R.col(static_cast<Eigen::Index>(j)) = prob.region.col(params[j]);
  return R;
}

namespace {

// M_jk = sum_i W_ij A_ij A_ik and b_j = sum_i W_ij A_ij y_i, with columns scaled to unit
// diagonal so that terms of very different magnitude (3/tau^2 vs tau^2/2) stay well conditioned.
struct ScaledSystem {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;
  Eigen::VectorXd scale;  // theta = scale .* x
  std::vector<bool> usable;
};

ScaledSystem buildSystem(const Eigen::MatrixXd& A, const Eigen::VectorXd& y, const Eigen::MatrixXd& W) {
  const Eigen::Index p = A.cols();
  ScaledSystem s;
  s.scale = Eigen::VectorXd::Ones(p);
  s.usable.assign(static_cast<std::size_t>(p), false);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double d = (W.col(j).array() * A.col(j).array().square()).sum();
    if (std::isfinite(d) && d > 0.0) {
      s.scale(j) = 1.0 / std::sqrt(d);
      s.usable[static_cast<std::size_t>(j)] = true;
    }
  }
  const Eigen::MatrixXd As = A * s.scale.asDiagonal();
  const Eigen::MatrixXd WA = (W.array() * As.array()).matrix();
  s.M = WA.transpose() * As;
  s.b = WA.transpose() * y;
  return s;
}

}  // namespace

Eigen::VectorXd solveNonNegative(const Eigen::MatrixXd& A, const Eigen::VectorXd& y, const Eigen::MatrixXd& W,
                                 const Eigen::VectorXd& wbase) {
  const Eigen::Index p = A.cols();
  Eigen::VectorXd best = Eigen::VectorXd::Zero(p);
  if (p == 0) return best;
  const ScaledSystem s = buildSystem(A, y, W);
  // Same weights in every column: an ordinary weighted least-squares problem, solved by QR on
  // sqrt(w) A (the normal equations would square its condition number, ~1e6 for five terms).
  bool symmetric = true;
  for (Eigen::Index j = 1; j < p && symmetric; ++j) symmetric = W.col(j) == W.col(0);
  Eigen::MatrixXd As;
  Eigen::VectorXd ys;
  if (symmetric) {
    const Eigen::VectorXd sw = W.col(0).cwiseMax(0.0).cwiseSqrt();
    As = sw.asDiagonal() * A * s.scale.asDiagonal();
    ys = sw.cwiseProduct(y);
  }
  double best_cost = std::numeric_limits<double>::infinity();
  bool best_kkt = false;
  int best_size = -1;
  const unsigned subsets = 1u << static_cast<unsigned>(p);
  for (unsigned mask = 0; mask < subsets; ++mask) {
    std::vector<Eigen::Index> idx;
    bool ok = true;
    for (Eigen::Index j = 0; j < p; ++j)
      if (mask & (1u << j)) {
        if (!s.usable[static_cast<std::size_t>(j)]) ok = false;
        idx.push_back(j);
      }
    if (!ok) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
    if (!idx.empty()) {
      const auto k = static_cast<Eigen::Index>(idx.size());
      if (symmetric) {
        Eigen::MatrixXd Asub(As.rows(), k);
        for (Eigen::Index a = 0; a < k; ++a) Asub.col(a) = As.col(idx[a]);
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Asub);
        qr.setThreshold(1e-13);
        if (qr.rank() < k) continue;
        const Eigen::VectorXd xs = qr.solve(ys);
        if (!xs.allFinite() || (xs.array() <= 0.0).any()) continue;
        for (Eigen::Index a = 0; a < k; ++a) x(idx[a]) = xs(a);
      } else {
      Eigen::MatrixXd Ms(k, k);
      Eigen::VectorXd bs(k);
      for (Eigen::Index a = 0; a < k; ++a) {
        bs(a) = s.b(idx[a]);
        for (Eigen::Index c = 0; c < k; ++c) Ms(a, c) = s.M(idx[a], idx[c]);
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(Ms);
      lu.setThreshold(1e-15);
      if (lu.rank() < k) continue;
      const Eigen::VectorXd xs = lu.solve(bs);
      if (!xs.allFinite() || (xs.array() <= 0.0).any()) continue;
      for (Eigen::Index a = 0; a < k; ++a) x(idx[a]) = xs(a);
      }
    }
    // KKT for the excluded columns: moving them off zero must not lower the cost.
    const Eigen::VectorXd grad = s.b - s.M * x;
    bool kkt = true;
    for (Eigen::Index j = 0; j < p; ++j)
      if (!(mask & (1u << j)) && s.usable[static_cast<std::size_t>(j)] && grad(j) > 1e-10 * (1.0 + s.b.cwiseAbs().maxCoeff()))
        kkt = false;
    const Eigen::VectorXd theta = s.scale.cwiseProduct(x);
    const double cost = (wbase.array() * (y - A * theta).array().square()).sum();
    const int size = static_cast<int>(idx.size());
    // The lowest cost wins (for equal weights that is the exact NNLS optimum; for per-term
    // weights, several active sets can solve their equations, and the one that fits the data
    // best is taken); KKT breaks near-ties.
    const bool better = cost < best_cost * (1.0 - 1e-9) ||
                        (cost <= best_cost * (1.0 + 1e-9) && ((kkt && !best_kkt) || (kkt == best_kkt && size > best_size)));
    if (better) {
      best = theta;
      best_cost = cost;
      best_kkt = kkt;
      best_size = size;
    }
  }
  return best;
}

std::optional<Eigen::VectorXd> solveUnconstrained(const Eigen::MatrixXd& A, const Eigen::VectorXd& y,
                                                  const Eigen::MatrixXd& W) {
  const ScaledSystem s = buildSystem(A, y, W);
  for (bool u : s.usable)
    if (!u) return std::nullopt;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(s.M);
  lu.setThreshold(1e-15);
  if (lu.rank() < s.M.rows()) return std::nullopt;
  const Eigen::VectorXd x = lu.solve(s.b);
  if (!x.allFinite()) return std::nullopt;
  return Eigen::VectorXd(s.scale.cwiseProduct(x));
}

std::optional<Eigen::MatrixXd> sandwichCovariance(const Eigen::MatrixXd& J, const Eigen::MatrixXd& W,
                                                  const Eigen::VectorXd& v) {
  const Eigen::Index p = J.cols();
  if (p == 0) return Eigen::MatrixXd(0, 0);
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double d = (W.col(j).array() * J.col(j).array().square()).sum();
    if (!std::isfinite(d) || d <= 0.0) return std::nullopt;
    scale(j) = 1.0 / std::sqrt(d);
  }
  const Eigen::MatrixXd Js = J * scale.asDiagonal();
  const Eigen::MatrixXd WJ = (W.array() * Js.array()).matrix();  // n x p
  const Eigen::MatrixXd M = WJ.transpose() * Js;
  const Eigen::MatrixXd S = WJ.transpose() * v.asDiagonal() * WJ;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  lu.setThreshold(1e-15);
  if (lu.rank() < p) return std::nullopt;
  const Eigen::MatrixXd Minv = lu.inverse();
  Eigen::MatrixXd cov = Minv * S * Minv.transpose();
  cov = scale.asDiagonal() * cov * scale.asDiagonal();
  if (!cov.allFinite()) return std::nullopt;
  return cov;
}

Eigen::VectorXd markovTimeDerivative(const FitProblem& prob, double theta_gm, double gm_time) {
  const auto n = static_cast<Eigen::Index>(prob.tau.size());
  Eigen::VectorXd d(n);
  const double h = 1e-5;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = prob.tau[static_cast<std::size_t>(i)];
    d(i) = theta_gm * (gaussMarkovAvar(1.0, gm_time * std::exp(h), t) - gaussMarkovAvar(1.0, gm_time * std::exp(-h), t)) /
           (2.0 * h);
  }
  return d;
}

std::vector<double> markovTimeGrid(const FitProblem& prob) {
  const double lo = prob.tau.front() / 3.0;
  const double hi = prob.tau.back() * 3.0;
  std::vector<double> grid;
  const int count = 24;  // 3 per decade over a typical curve; refined afterwards
  for (int k = 0; k < count; ++k) grid.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / (count - 1)));
  return grid;
}

}  // namespace detail

namespace {

using detail::FitProblem;
using detail::FitSolution;

Status validateOptions(const FitOptions& o) {
  const bool any = std::any_of(o.terms.begin(), o.terms.end(), [](bool b) { return b; });
  if (!any && !o.gauss_markov) return detail::modelError(ErrorCode::Usage, "no noise term to fit");
  for (int j = 0; j < kNumTerms; ++j) {
    const auto& r = o.regions[static_cast<std::size_t>(j)];
    if (!r) continue;
    if (!(r->tau_min >= 0.0) || std::isnan(r->tau_max) || !(r->tau_max > r->tau_min) || std::isinf(r->tau_min))
      return detail::modelError(ErrorCode::Usage, "the region of " + std::string(termName(static_cast<Term>(j))) +
                                                      " must have 0 <= tau_min < tau_max");
  }
  if (o.max_iterations < 1 || o.max_iterations > 100000)
    return detail::modelError(ErrorCode::Usage, "max_iterations must be in 1..100000");
  if (!(o.tolerance > 0.0) || !(o.identify_sigmas >= 0.0) || !(o.bound_sigmas >= 0.0) ||
      !std::isfinite(o.identify_sigmas) || !std::isfinite(o.bound_sigmas))
    return detail::modelError(ErrorCode::Usage, "tolerance must be > 0 and the sigma factors finite and >= 0");
  return Ok{};
}

// The points that drive each linear parameter (see FitOptions::regions).
Eigen::MatrixXd buildRegions(const std::vector<double>& tau, const FitOptions& o, std::vector<std::string>& warnings) {
  const auto n = static_cast<Eigen::Index>(tau.size());
  Eigen::MatrixXd R = Eigen::MatrixXd::Ones(n, 6);
  if (!detail::anyRegion(o)) return R;
  Eigen::VectorXd claimed = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < kNumTerms; ++j) {
    const auto& r = o.regions[static_cast<std::size_t>(j)];
    if (!r || !o.terms[static_cast<std::size_t>(j)]) continue;
    for (Eigen::Index i = 0; i < n; ++i) {
      const bool in = r->contains(tau[static_cast<std::size_t>(i)]);
      R(i, j) = in ? 1.0 : 0.0;
      if (in) claimed(i) = 1.0;
    }
  }
  const bool free_points = (claimed.array() == 0.0).any();
  if (!free_points) warnings.emplace_back("the regions cover every point: terms without a region use all points");
  for (int j = 0; j < 6; ++j) {
    if (j < kNumTerms && o.regions[static_cast<std::size_t>(j)] && o.terms[static_cast<std::size_t>(j)]) continue;
    for (Eigen::Index i = 0; i < n; ++i) R(i, j) = free_points ? 1.0 - claimed(i) : 1.0;
  }
  return R;
}

// Local density of the curve: points within a factor sqrt(2) either side. Overlapping estimates
// that close in tau share most of their data, so their errors are strongly correlated.
std::vector<double> pointsPerOctave(const std::vector<double>& tau) {
  std::vector<double> k(tau.size(), 1.0);
  for (std::size_t i = 0; i < tau.size(); ++i) {
    int c = 0;
    for (double t : tau)
      if (t >= tau[i] / std::numbers::sqrt2 && t < tau[i] * std::numbers::sqrt2) ++c;
    k[i] = std::max(1, c);
  }
  return k;
}

FitSolution solve(const FitProblem& prob, const std::vector<int>& params) {
  return prob.options.method == FitMethod::Paper ? detail::solvePaper(prob, params)
                                                 : detail::solveWeighted(prob, params);
}

// Jacobian of the model with respect to (theta..., log T when GM is active).
Eigen::MatrixXd jacobian(const FitProblem& prob, const FitSolution& s) {
  const Eigen::MatrixXd A = detail::basisMatrix(prob, s.params, s.gm_time);
  auto it = std::find(s.params.begin(), s.params.end(), kParamMarkovSigma);
  if (it == s.params.end()) return A;
  const auto gm = static_cast<Eigen::Index>(it - s.params.begin());
  Eigen::MatrixXd J(A.rows(), A.cols() + 1);
  J.leftCols(A.cols()) = A;
  J.col(A.cols()) = detail::markovTimeDerivative(prob, s.theta(gm), s.gm_time);
  return J;
}

Eigen::MatrixXd jacobianWeights(const FitSolution& s) {
  auto it = std::find(s.params.begin(), s.params.end(), kParamMarkovSigma);
  if (it == s.params.end()) return s.weights;
  Eigen::MatrixXd W(s.weights.rows(), s.weights.cols() + 1);
  W.leftCols(s.weights.cols()) = s.weights;
  W.col(s.weights.cols()) = s.weights.col(it - s.params.begin());
  return W;
}

std::optional<Eigen::MatrixXd> thetaCovariance(const FitProblem& prob, const FitSolution& s) {
  Eigen::VectorXd v = s.variance;
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) *= prob.kappa[static_cast<std::size_t>(i)];
  if (s.solver_covariance && !detail::anyRegion(prob.options) && prob.options.method == FitMethod::Weighted) {
    // Ceres's covariance assumes independent points; scale it by the mean points per octave.
    double kbar = 0.0;
    for (double k : prob.kappa) kbar += k;
    kbar /= static_cast<double>(prob.kappa.size());
    return Eigen::MatrixXd(*s.solver_covariance * kbar);
  }
  return detail::sandwichCovariance(jacobian(prob, s), jacobianWeights(s), v);
}

}  // namespace

SlopeReadoffs readOffSlopes(std::span<const DevPoint> curve) {
  SlopeReadoffs out;
  std::vector<std::pair<double, double>> pts;
  for (const auto& p : curve)
    if (std::isfinite(p.tau) && p.tau > 0.0 && std::isfinite(p.dev) && p.dev > 0.0) pts.emplace_back(p.tau, p.dev);
  std::sort(pts.begin(), pts.end());
  if (pts.empty()) return out;
  // Slope of log dev around point i (central where possible).
  auto localSlope = [&](std::size_t i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = std::min(pts.size() - 1, i + 1);
    if (a == b) return std::numeric_limits<double>::quiet_NaN();
    return std::log(pts[b].second / pts[a].second) / std::log(pts[b].first / pts[a].first);
  };
  std::size_t imin = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].second < pts[imin].second) imin = i;
  out.dev_min = pts[imin].second;
  out.tau_min = pts[imin].first;
  constexpr double kReadTau[kNumTerms] = {std::numbers::sqrt3, 1.0, 0.0, 3.0, std::numbers::sqrt2};
  for (Term t : kAllTerms) {
    const int j = termIndex(t);
    SlopeReadoff& r = out.terms[static_cast<std::size_t>(j)];
    if (t == Term::B) {
      r.value = out.dev_min / std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi);  // 0.6643
      r.tau = out.tau_min;
      r.valid = std::abs(localSlope(imin)) <= 0.25 || pts.size() < 3;
      continue;
    }
    // The line of slope mu under every point: dev * tau^-mu is smallest where it touches.
    const double mu = termSlope(t);
    std::size_t best = 0;
    double best_level = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double level = pts[i].second * std::pow(pts[i].first, -mu);
      if (level < best_level) {
        best_level = level;
        best = i;
      }
    }
    r.value = best_level * std::pow(kReadTau[j], mu);
    r.tau = pts[best].first;
    const double s = localSlope(best);
    r.valid = std::isfinite(s) && std::abs(s - mu) <= 0.25;
  }
  return out;
}

Result<FitResult> fitNoiseModel(std::span<const DevPoint> curve, const FitOptions& options, const ProgressFn& progress) {
  auto st = validateOptions(options);
  if (!st.ok()) return st.error();
  FitResult result;
  result.method = options.method;
  result.residuals.assign(curve.size(), 0.0);
  result.used.assign(curve.size(), false);

  // Usable points, sorted by tau.
  std::vector<std::size_t> order;
  int skipped = 0, no_edf = 0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const auto& p = curve[i];
    // Beyond these the squares and basis functions (3/tau^2, tau^2/2) leave the double range.
    if (std::isfinite(p.tau) && p.tau >= 1e-100 && p.tau <= 1e100 && std::isfinite(p.dev) && p.dev > 1e-150 &&
        p.dev < 1e150)
      order.push_back(i);
    else
      ++skipped;
  }
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return curve[a].tau < curve[b].tau; });
  if (skipped > 0)
    result.warnings.push_back(std::to_string(skipped) + " point(s) with a non-finite, non-positive or out-of-range tau or deviation skipped");

  // The log length the curve implies, T = max (n + 2m) tau0. No estimate at tau can have more
  // than ~1.5 T/tau degrees of freedom (white noise, overlapping estimator); larger edf values
  // (e.g. a mis-identified noise type at the last tau) are capped so they cannot dominate.
  double total_time = 0.0;
  for (std::size_t i : order) {
    const auto& p = curve[i];
    if (p.m > 0 && p.n > 0)
      total_time = std::max(total_time, static_cast<double>(p.n + 2 * p.m) * p.tau / static_cast<double>(p.m));
  }
  int capped = 0;

  FitProblem prob;
  prob.options = options;
  prob.progress = progress;
  for (std::size_t i : order) {
    const auto& p = curve[i];
    double edf = p.edf;
    if (!(std::isfinite(edf) && edf > 0.0)) {
      ++no_edf;
      edf = p.n > 0 ? static_cast<double>(p.n) : 1.0;
    }
    if (total_time > 0.0) {
      const double cap = 1.5 * total_time / p.tau + 2.0;
      if (edf > cap) {
        edf = cap;
        ++capped;
      }
    }
    prob.tau.push_back(p.tau);
    prob.y.push_back(p.dev * p.dev);
    prob.edf.push_back(std::max(edf, 0.5));
  }
  if (capped > 0)
    result.warnings.push_back(std::to_string(capped) + " point(s) had an edf above 1.5 T/tau; capped");
  if (no_edf > 0)
    result.warnings.push_back(std::to_string(no_edf) + " point(s) without edf: their number of terms was used instead");

  std::vector<int> requested;
  for (int j = 0; j < kNumTerms; ++j)
    if (options.terms[static_cast<std::size_t>(j)]) requested.push_back(j);
  if (options.gauss_markov) requested.push_back(kParamMarkovSigma);
  const int nparams = static_cast<int>(requested.size()) + (options.gauss_markov ? 1 : 0);
  if (static_cast<int>(prob.tau.size()) < nparams + 1)
    return detail::modelError(ErrorCode::TooShort, "the curve has " + std::to_string(prob.tau.size()) +
                                                       " usable point(s); the fit needs at least " +
                                                       std::to_string(nparams + 1));
  prob.kappa = pointsPerOctave(prob.tau);
  prob.region = buildRegions(prob.tau, options, result.warnings);
  for (int j : requested) {
    if (prob.region.col(j).sum() == 0.0)
      result.warnings.push_back("no point lies in the region of " + std::string(fitParamName(j)));
  }

  // Identification: fit, drop the least significant term while any is not significant.
  std::vector<int> active = requested;
  FitSolution sol;
  std::optional<Eigen::MatrixXd> cov;
  int total_iterations = 0;
  for (int round = 0; round <= kNumFitParams; ++round) {
    if (!reportProgress(progress, 0.1 + 0.8 * round / (kNumFitParams + 1.0)))
      return detail::modelError(ErrorCode::Cancelled, "fit cancelled");
    sol = solve(prob, active);
    total_iterations += sol.iterations;
    if (sol.cancelled) return detail::modelError(ErrorCode::Cancelled, "fit cancelled");
    std::vector<int> kept;
    for (std::size_t j = 0; j < sol.params.size(); ++j)
      if (sol.theta(static_cast<Eigen::Index>(j)) > 0.0) kept.push_back(sol.params[j]);
    if (kept.size() != sol.params.size()) {
      active = kept;
      if (active.empty()) break;
      continue;
    }
    cov = thetaCovariance(prob, sol);
    if (!cov) {
      // Singular: drop the smallest contribution and try again.
      const Eigen::MatrixXd A = detail::basisMatrix(prob, sol.params, sol.gm_time);
      std::size_t worst = 0;
      double worst_share = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < sol.params.size(); ++j) {
        const double share = (A.col(static_cast<Eigen::Index>(j)) * sol.theta(static_cast<Eigen::Index>(j))).maxCoeff();
        if (share < worst_share) {
          worst_share = share;
          worst = j;
        }
      }
      active.erase(std::find(active.begin(), active.end(), sol.params[worst]));
      if (active.empty()) break;
      continue;
    }
    std::size_t worst = 0;
    double worst_ratio = std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd A_kept = detail::basisMatrix(prob, sol.params, sol.gm_time);
    for (std::size_t j = 0; j < sol.params.size(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      const double sd = std::sqrt(std::max(0.0, (*cov)(jj, jj)));
      // A term whose largest share of the data is negligible was driven to the boundary of the
      // parametrisation (its variance underflows to 0): it is not identified, whatever sd says.
      double share = 0.0;
      for (Eigen::Index i = 0; i < A_kept.rows(); ++i)
        share = std::max(share, A_kept(i, jj) * sol.theta(jj) / prob.y[static_cast<std::size_t>(i)]);
      // c / sigma_c = 2 theta / sigma_theta (sigma_c = sigma_theta / (2 c)).
      const double ratio = !(share > 1e-9) ? 0.0
                           : sd > 0.0     ? 2.0 * sol.theta(jj) / sd
                                          : std::numeric_limits<double>::infinity();
      if (ratio < worst_ratio) {
        worst_ratio = ratio;
        worst = j;
      }
    }
    if (worst_ratio >= options.identify_sigmas) break;
    active.erase(std::find(active.begin(), active.end(), sol.params[worst]));
    cov.reset();
    if (active.empty()) break;
  }
  if (active.empty()) {
    sol = FitSolution{};
    cov = Eigen::MatrixXd(0, 0);
    result.warnings.emplace_back("no term could be identified from this curve");
  }
  result.iterations = total_iterations;
  result.converged = active.empty() || sol.converged;
  for (auto& w : sol.warnings) result.warnings.push_back(w);

  // Coefficients and their covariance in c = sqrt(theta) (and T).
  const auto p = static_cast<Eigen::Index>(sol.params.size());
  const bool has_gm = std::find(sol.params.begin(), sol.params.end(), kParamMarkovSigma) != sol.params.end();
  std::vector<int> ids(sol.params.begin(), sol.params.end());
  if (has_gm) ids.push_back(kParamMarkovTime);
  Eigen::VectorXd dcdtheta(static_cast<Eigen::Index>(ids.size()));
  Eigen::VectorXd values(static_cast<Eigen::Index>(ids.size()));
  for (Eigen::Index j = 0; j < p; ++j) {
    values(j) = std::sqrt(sol.theta(j));
    dcdtheta(j) = 0.5 / values(j);
  }
  if (has_gm) {
    values(p) = sol.gm_time;
    dcdtheta(p) = sol.gm_time;  // d T / d log T
  }
  Eigen::MatrixXd cov_c = Eigen::MatrixXd::Zero(values.size(), values.size());
  if (cov && cov->rows() == values.size()) cov_c = dcdtheta.asDiagonal() * (*cov) * dcdtheta.asDiagonal();
  for (Eigen::Index a = 0; a < values.size(); ++a)
    for (Eigen::Index b = 0; b < values.size(); ++b) result.covariance(ids[a], ids[b]) = cov_c(a, b);
  for (Eigen::Index a = 0; a < values.size(); ++a)
    for (Eigen::Index b = 0; b < values.size(); ++b) {
      const double d = std::sqrt(cov_c(a, a) * cov_c(b, b));
      result.correlation(ids[a], ids[b]) = a == b ? 1.0 : (d > 0.0 ? cov_c(a, b) / d : 0.0);
    }

  NoiseModel& model = result.model;
  model.enabled.fill(false);
  model.coef.fill(0.0);
  for (int j = 0; j < kNumTerms; ++j) result.coefficients[static_cast<std::size_t>(j)].requested = options.terms[static_cast<std::size_t>(j)];
  result.markov_sigma.requested = result.markov_time.requested = options.gauss_markov;
  for (Eigen::Index a = 0; a < values.size(); ++a) {
    Coefficient& c = ids[a] < kNumTerms ? result.coefficients[static_cast<std::size_t>(ids[a])]
                                       : (ids[a] == kParamMarkovSigma ? result.markov_sigma : result.markov_time);
    c.identified = true;
    c.value = values(a);
    c.sigma = std::sqrt(std::max(0.0, cov_c(a, a)));
    if (ids[a] < kNumTerms) {
      model.coef[static_cast<std::size_t>(ids[a])] = values(a);
      model.enabled[static_cast<std::size_t>(ids[a])] = true;
    }
  }
  if (has_gm) {
    const auto g = static_cast<Eigen::Index>(std::find(sol.params.begin(), sol.params.end(), kParamMarkovSigma) -
                                             sol.params.begin());
    model.gauss_markov = GaussMarkov{values(g), sol.gm_time};
  }

  // Upper bounds of the requested but not identified terms: refit with the identified terms plus
  // this one, without the sign constraint, and take max(theta_hat, 0) + k sigma.
  {
    const Eigen::MatrixXd A0 = detail::basisMatrix(prob, sol.params, sol.gm_time);
    const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(prob.y.data(), static_cast<Eigen::Index>(prob.y.size()));
    Eigen::VectorXd pm = sol.params.empty() ? Eigen::VectorXd(y) : Eigen::VectorXd(A0 * sol.theta);
    for (Eigen::Index i = 0; i < pm.size(); ++i) pm(i) = std::max(pm(i), 1e-3 * y(i));
    Eigen::VectorXd v(pm.size());
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = 2.0 * pm(i) * pm(i) / prob.edf[static_cast<std::size_t>(i)];
    Eigen::VectorXd vk = v;
    for (Eigen::Index i = 0; i < v.size(); ++i) vk(i) *= prob.kappa[static_cast<std::size_t>(i)];
    for (int id : requested) {
      if (std::find(sol.params.begin(), sol.params.end(), id) != sol.params.end()) continue;
      std::vector<int> with = sol.params;
      with.push_back(id);
      const double gm_time = id == kParamMarkovSigma ? std::sqrt(prob.tau.front() * prob.tau.back()) : sol.gm_time;
      const Eigen::MatrixXd A = detail::basisMatrix(prob, with, gm_time);
      Eigen::MatrixXd W = detail::regionMask(prob, with);
      Eigen::Index last = W.cols() - 1;
      if (W.col(last).sum() == 0.0) W.col(last).setOnes();  // empty region: judge on every point
      for (Eigen::Index i = 0; i < W.rows(); ++i) W.row(i) /= v(i);
      double theta_hat = 0.0, sd = 0.0;
      auto th = detail::solveUnconstrained(A, y, W);
      auto cv = th ? detail::sandwichCovariance(A, W, vk) : std::nullopt;
      if (th && cv) {
        theta_hat = (*th)(last);
        sd = std::sqrt(std::max(0.0, (*cv)(last, last)));
      } else {
        // Conditional on the others: one column against the residual.
        const Eigen::VectorXd r = sol.params.empty() ? Eigen::VectorXd(y) : Eigen::VectorXd(y - A0 * sol.theta);
        const Eigen::VectorXd a = A.col(last);
        const double info = (W.col(last).array() * a.array().square()).sum();
        theta_hat = info > 0.0 ? (W.col(last).array() * a.array() * r.array()).sum() / info : 0.0;
        sd = info > 0.0 ? std::sqrt((W.col(last).array().square() * a.array().square() * vk.array()).sum()) / info : 0.0;
      }
      const double ub2 = std::max(theta_hat, 0.0) + options.bound_sigmas * sd;
      Coefficient& c = id < kNumTerms ? result.coefficients[static_cast<std::size_t>(id)] : result.markov_sigma;
      c.identified = false;
      c.value = 0.0;
      c.sigma = 0.0;
      c.upper_bound = std::isfinite(ub2) && ub2 > 0.0 ? std::sqrt(ub2) : 0.0;
      if (id == kParamMarkovSigma) result.markov_time.identified = false;
    }
  }

  // Residuals and chi-square against the final model.
  double chi2 = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    // Against a model that is 0 there (no term identified) the scale is the data's own.
    const double m = model.avar(prob.tau[k]);
    const double sd = std::max(m, 1e-3 * prob.y[k]) * std::sqrt(2.0 / prob.edf[k]);
    const double r = std::clamp((prob.y[k] - m) / sd, -1e100, 1e100);  // chi2 stays finite
    result.residuals[order[k]] = r;
    result.used[order[k]] = true;
    chi2 += r * r;
  }
  result.points_used = static_cast<int>(order.size());
  result.chi2 = chi2;
  result.dof = result.points_used - static_cast<int>(values.size());
  result.reduced_chi2 = result.dof > 0 ? chi2 / result.dof : 0.0;
  result.ieee952 = readOffSlopes(curve);
  if (!reportProgress(progress, 1.0)) return detail::modelError(ErrorCode::Cancelled, "fit cancelled");
  return result;
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
// The parts of the noise-model fit shared by both methods: validation, the non-negative
// solver, identification of terms, covariance, residuals and the IEEE 952 read-offs.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <boost/math/distributions/chi_squared.hpp>

#include "allanite/confidence.hpp"
#include "allanite/fit.hpp"
#include "allanite/text_format.hpp"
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
  static constexpr std::string_view names[kNumFitParams] = {"Q",         "N",     "B",         "K",     "R",
                                                            "GM_sigma",  "GM_T",  "GM2_sigma", "GM2_T", "GM3_sigma",
                                                            "GM3_T",     "SIN_amplitude", "SIN_frequency"};
  return index >= 0 && index < kNumFitParams ? names[index] : "?";
}

int fitParamIndex(std::string_view name) {
  for (int j = 0; j < kNumFitParams; ++j)
    if (fitParamName(j) == name) return j;
  return -1;
}

bool requestsParameter(const FitOptions& options, int index) {
  if (index < 0 || index >= kNumFitParams) return false;
  if (index < kNumTerms) return options.terms[static_cast<std::size_t>(index)];
  if (index >= kParamSinAmplitude) return options.sinusoid;
  return (index - kNumTerms) / 2 < options.gauss_markov;
}

std::string_view extraTermName(int index) {
  static constexpr std::string_view names[kNumExtraTerms] = {"GM1", "GM2", "GM3", "SIN1"};
  return index >= kNumTerms && index < kNumFitParams ? names[(index - kNumTerms) / 2] : "";
}

const Coefficient& FitResult::parameter(int index) const {
  if (index >= 0 && index < kNumTerms) return coefficients[static_cast<std::size_t>(index)];
  if (index == kParamSinAmplitude) return sin_amplitude;
  if (index == kParamSinFrequency) return sin_frequency;
  const auto j = static_cast<std::size_t>(std::clamp((index - kNumTerms) / 2, 0, kMaxMarkov - 1));
  return (index - kNumTerms) % 2 == 0 ? markov_sigma[j] : markov_time[j];
}

Coefficient& FitResult::parameter(int index) {
  return const_cast<Coefficient&>(static_cast<const FitResult&>(*this).parameter(index));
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

double basisValue(int id, double tau, const ExtraTimes& times) {
  if (id < kNumTerms) return termBasis(static_cast<Term>(id), tau);
  const int slot = extraSlot(id);
  const double t = times[static_cast<std::size_t>(slot)];
  return slot == kSinSlot ? sinusoidAvar(1.0, 1.0 / t, tau) : gaussMarkovAvar(1.0, t, tau);
}

Eigen::MatrixXd basisMatrix(const FitProblem& prob, const std::vector<int>& params, const ExtraTimes& times) {
  const auto n = static_cast<Eigen::Index>(prob.tau.size());
  Eigen::MatrixXd A(n, static_cast<Eigen::Index>(params.size()));
  for (Eigen::Index i = 0; i < n; ++i)
    for (std::size_t j = 0; j < params.size(); ++j)
      A(i, static_cast<Eigen::Index>(j)) = basisValue(params[j], prob.tau[static_cast<std::size_t>(i)], times);
  return A;
}

std::vector<int> extraIds(const std::vector<int>& params) {
  std::vector<int> out;
  for (int id : params)
    if (isExtra(id)) out.push_back(id);
  return out;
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
  // One QR of the whole (n x p) system, sqrt(w) A = Q R: every subset's problem
  // min |sqrt(w) y - sqrt(w) A_S x|^2 is then min |Q^T sqrt(w) y - R_S x|^2 plus a constant, a
  // p x k problem (R_S: R's columns S). The same solutions as a QR of each n x k subset
  // (Q is orthogonal), at 2^p tiny factorisations instead of 2^p of the n rows.
  Eigen::MatrixXd As;
  Eigen::VectorXd ys;
  if (symmetric) {
    const Eigen::VectorXd sw = W.col(0).cwiseMax(0.0).cwiseSqrt();
    As = sw.asDiagonal() * A * s.scale.asDiagonal();
    ys = sw.cwiseProduct(y);
    if (As.rows() > p) {
      const Eigen::HouseholderQR<Eigen::MatrixXd> full(As);
      const Eigen::VectorXd z = full.householderQ().adjoint() * ys;
      As = full.matrixQR().topRows(p).triangularView<Eigen::Upper>();
      ys = z.head(p);
    }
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

Eigen::VectorXd markovTimeDerivative(const FitProblem& prob, int id, double theta, const ExtraTimes& times) {
  const auto n = static_cast<Eigen::Index>(prob.tau.size());
  Eigen::VectorXd d(n);
  const double h = 1e-5;
  ExtraTimes up = times, dn = times;
  const auto slot = static_cast<std::size_t>(extraSlot(id));
  up[slot] *= std::exp(h);
  dn[slot] *= std::exp(-h);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = prob.tau[static_cast<std::size_t>(i)];
    d(i) = theta * (basisValue(id, t, up) - basisValue(id, t, dn)) / (2.0 * h);
  }
  return d;
}

std::vector<double> markovTimeGrid(const FitProblem& prob, int slot) {
  const double lo = prob.clampTime(slot, prob.tau.front() / 3.0);
  const double hi = prob.clampTime(slot, prob.tau.back() * 3.0);
  std::vector<double> grid;
  // 3 per decade over a typical curve, refined afterwards; a sinusoid's cost has a narrow minimum
  // per lobe alignment (its AVAR has nulls at tau = k/f): 40 per decade (steps of 6 % in f).
  const int count = slot == kSinSlot ? std::max(24, static_cast<int>(std::ceil(40.0 * std::log10(hi / lo))) + 1) : 24;
  for (int k = 0; k < count; ++k) grid.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / (count - 1)));
  return grid;
}

ExtraTimes startTimes(const FitProblem& prob, const std::vector<int>& params) {
  ExtraTimes t{};
  t.fill(1.0);
  if (prob.tau.empty()) return t;
  // Several Gauss-Markov terms start apart (evenly in log over the curve), so that the searches
  // find different humps; a single one and the sinusoid start at the curve's middle.
  int gms = 0;
  for (int id : params) gms += isExtra(id) && extraSlot(id) != kSinSlot ? 1 : 0;
  const double lo = std::log(prob.tau.front()), hi = std::log(prob.tau.back());
  int k = 0;
  for (int id : params) {
    if (!isExtra(id)) continue;
    const int slot = extraSlot(id);
    const double frac = slot == kSinSlot ? 0.5 : static_cast<double>(++k) / (gms + 1);
    t[static_cast<std::size_t>(slot)] = prob.clampTime(slot, std::exp(lo + frac * (hi - lo)));
  }
  return t;
}

Eigen::MatrixXd extendedJacobian(const FitProblem& prob, const std::vector<int>& params, const Eigen::VectorXd& theta,
                                 const ExtraTimes& times) {
  const Eigen::MatrixXd A = basisMatrix(prob, params, times);
  const std::vector<int> extras = extraIds(params);
  if (extras.empty()) return A;
  Eigen::MatrixXd J(A.rows(), A.cols() + static_cast<Eigen::Index>(extras.size()));
  J.leftCols(A.cols()) = A;
  for (std::size_t e = 0; e < extras.size(); ++e) {
    const auto g = static_cast<Eigen::Index>(std::find(params.begin(), params.end(), extras[e]) - params.begin());
    J.col(A.cols() + static_cast<Eigen::Index>(e)) = markovTimeDerivative(prob, extras[e], theta(g), times);
  }
  return J;
}

Eigen::MatrixXd extendedWeights(const std::vector<int>& params, const Eigen::MatrixXd& weights) {
  const std::vector<int> extras = extraIds(params);
  if (extras.empty()) return weights;
  Eigen::MatrixXd W(weights.rows(), weights.cols() + static_cast<Eigen::Index>(extras.size()));
  W.leftCols(weights.cols()) = weights;
  for (std::size_t e = 0; e < extras.size(); ++e)
    W.col(weights.cols() + static_cast<Eigen::Index>(e)) =
        weights.col(std::find(params.begin(), params.end(), extras[e]) - params.begin());
  return W;
}

Eigen::MatrixXd dataCovariance(const FitProblem& prob, const std::vector<int>& params, const Eigen::VectorXd& theta,
                               const ExtraTimes& times) {
  const auto n = static_cast<Eigen::Index>(prob.tau.size());
  NoiseModel model;
  model.enabled.fill(false);
  model.coef.fill(0.0);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  for (std::size_t j = 0; j < params.size(); ++j) {
    const double th = std::max(theta(static_cast<Eigen::Index>(j)), 0.0);
    const int id = params[j];
    const double t = isExtra(id) ? times[static_cast<std::size_t>(extraSlot(id))] : 0.0;
    if (id < kNumTerms)
      model.set(static_cast<Term>(id), std::sqrt(th));
    else if (extraSlot(id) == kSinSlot && th > 0.0)
      model.sinusoid = Sinusoid{std::sqrt(th), 1.0 / t};
    else if (th > 0.0 && !model.gauss_markov)
      model.gauss_markov = GaussMarkov{std::sqrt(th), t};
    else if (th > 0.0)
      model.more_markov.push_back(GaussMarkov{std::sqrt(th), t});
    for (Eigen::Index i = 0; i < n; ++i) p(i) += th * basisValue(id, prob.tau[static_cast<std::size_t>(i)], times);
  }
  // 2 p^2 / edf: the chi-square marginal of each point (with p floored at 1e-3 y so that a
  // vanishing model cannot give a point infinite weight).
  Eigen::VectorXd v(n), v_floor(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double pm = std::max(p(i), 1e-3 * prob.y[k]);
    v(i) = 2.0 * pm * pm / prob.edf[k];
    v_floor(i) = 2.0 * std::pow(1e-3 * prob.y[k], 2) / prob.edf[k];
  }
  if (!prob.structure) return Eigen::MatrixXd(v.asDiagonal());
  Eigen::MatrixXd C = prob.structure->covariance(model);
  if (!prob.structure_rows.empty()) C = Eigen::MatrixXd(C(prob.structure_rows, prob.structure_rows));
  Eigen::VectorXd target(n);
  for (Eigen::Index i = 0; i < n; ++i) target(i) = prob.exact_structure ? std::max(C(i, i), v_floor(i)) : v(i);
  // Rescale rows and columns to the target variances: keeps the correlations (and definiteness).
  Eigen::VectorXd f(n);
  for (Eigen::Index i = 0; i < n; ++i) f(i) = C(i, i) > 0.0 ? std::sqrt(target(i) / C(i, i)) : 0.0;
  C = f.asDiagonal() * C * f.asDiagonal();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(C(i, i) > 0.0)) C(i, i) = target(i);
  return C;
}

std::optional<Eigen::MatrixXd> sandwichCovarianceFull(const Eigen::MatrixXd& J, const Eigen::MatrixXd& W,
                                                      const Eigen::MatrixXd& C) {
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
  const Eigen::MatrixXd S = WJ.transpose() * C * WJ;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  lu.setThreshold(1e-15);
  if (lu.rank() < p) return std::nullopt;
  const Eigen::MatrixXd Minv = lu.inverse();
  Eigen::MatrixXd cov = Minv * S * Minv.transpose();
  cov = scale.asDiagonal() * cov * scale.asDiagonal();
  cov = 0.5 * (cov + cov.transpose());
  if (!cov.allFinite()) return std::nullopt;
  return cov;
}

}  // namespace detail

namespace {

using detail::FitProblem;
using detail::FitSolution;

Status validateOptions(const FitOptions& o) {
  const bool any = std::any_of(o.terms.begin(), o.terms.end(), [](bool b) { return b; });
  if (o.gauss_markov < 0 || o.gauss_markov > kMaxMarkov)
    return detail::modelError(ErrorCode::Usage, "the fit takes 0 to " + std::to_string(kMaxMarkov) + " Gauss-Markov terms");
  if (!any && o.gauss_markov == 0 && !o.sinusoid) return detail::modelError(ErrorCode::Usage, "no noise term to fit");
  for (int j = 0; j < kNumTerms; ++j) {
    const auto& r = o.regions[static_cast<std::size_t>(j)];
    if (!r) continue;
    if (!(r->tau_min >= 0.0) || std::isnan(r->tau_max) || !(r->tau_max > r->tau_min) || std::isinf(r->tau_min))
      return detail::modelError(ErrorCode::Usage, "the region of " + std::string(termName(static_cast<Term>(j))) +
                                                      " must have 0 <= tau_min < tau_max");
  }
  if (!(o.range.tau_min >= 0.0) || std::isnan(o.range.tau_max) || !(o.range.tau_max > o.range.tau_min))
    return detail::modelError(ErrorCode::Usage, "the fit range must have 0 <= tau_min < tau_max");
  if (o.reweight_steps < 0) return detail::modelError(ErrorCode::Usage, "reweight_steps must be >= 0");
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
  Eigen::MatrixXd R = Eigen::MatrixXd::Ones(n, kNumFitParams);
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
  for (int j = 0; j < kNumFitParams; ++j) {
    if (j < kNumTerms && o.regions[static_cast<std::size_t>(j)] && o.terms[static_cast<std::size_t>(j)]) continue;
    for (Eigen::Index i = 0; i < n; ++i) R(i, j) = free_points ? 1.0 - claimed(i) : 1.0;
  }
  return R;
}

FitSolution solve(const FitProblem& prob, const std::vector<int>& params) {
  FitSolution s = prob.options.method == FitMethod::Paper ? detail::solvePaper(prob, params)
                                                          : detail::solveWeighted(prob, params);
  if (!s.cancelled && !s.params.empty() && s.points_covariance.rows() == 0)
    s.points_covariance = detail::dataCovariance(prob, s.params, s.theta, s.times);
  return s;
}

std::optional<Eigen::MatrixXd> thetaCovariance(const FitProblem& prob, const FitSolution& s) {
  if (prob.options.method == FitMethod::Weighted) return s.solver_covariance;
  // The paper's estimating equations, with the model's covariance of the points (sandwich).
  return detail::sandwichCovarianceFull(detail::extendedJacobian(prob, s.params, s.theta, s.times),
                                        detail::extendedWeights(s.params, s.weights), s.points_covariance);
}

// r^T C^-1 r for the model (params, theta, times) under its own covariance.
double glsChi2(const FitProblem& prob, const std::vector<int>& params, const Eigen::VectorXd& theta,
               const detail::ExtraTimes& times, const Eigen::MatrixXd& C) {
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(prob.y.data(), static_cast<Eigen::Index>(prob.y.size()));
  const Eigen::VectorXd r = params.empty() ? y : Eigen::VectorXd(y - detail::basisMatrix(prob, params, times) * theta);
  const Eigen::VectorXd sd = C.diagonal().cwiseSqrt();
  const Eigen::MatrixXd R = sd.cwiseInverse().asDiagonal() * C * sd.cwiseInverse().asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(R);
  const Eigen::VectorXd rs = r.cwiseQuotient(sd);
  const double chi2 = rs.dot(ldlt.solve(rs));
  return std::isfinite(chi2) ? std::max(chi2, 0.0) : std::numeric_limits<double>::max();
}

// -2 log L of the Gaussian approximation, r^T C^-1 r + log det C, with C the model's own
// covariance: compares nested models whose covariances differ (chi-square alone favours the
// model with the larger variances).
double glsDeviance(const FitProblem& prob, const FitSolution& s) {
  const Eigen::MatrixXd& C = s.points_covariance;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(C);
  double logdet = 0.0;
  for (Eigen::Index i = 0; i < C.rows(); ++i) logdet += std::log(std::max(ldlt.vectorD()(i), std::numeric_limits<double>::min()));
  return glsChi2(prob, s.params, s.theta, s.times, C) + logdet;
}

// The 2.5 % / 97.5 % chi-square quantile (nu > 0; prob is one of the two), without exceptions.
// Wilson & Hilferty (1931) from nu = 30 on (relative error < 1e-3 there, and far cheaper than
// boost's inversion, which a fit calls twice per point) and when boost refuses.
double chi2Quantile(double nu, double prob) {
  auto wilsonHilferty = [&] {
    const double z = prob < 0.5 ? -1.959964 : 1.959964;
    const double a = 2.0 / (9.0 * nu);
    return nu * std::pow(std::max(0.0, 1.0 - a + z * std::sqrt(a)), 3);
  };
  if (nu >= 30.0) return wilsonHilferty();
  try {
    return boost::math::quantile(boost::math::chi_squared(nu), prob);
  } catch (const std::exception&) {
    return wilsonHilferty();
  }
}

// The factor on the parameter covariance when the model does not describe the data:
// chi2 / dof (sigma times sqrt(chi2/dof)) when the p-value is below adequacy_alpha, else 1.
double inflationOf(const FitOptions& o, double chi2, int dof) {
  if (dof <= 0 || chiSquarePValue(chi2, dof) >= o.adequacy_alpha) return 1.0;
  return std::max(1.0, chi2 / dof);
}


std::string formatRatio(double v) { return formatNumber(v, 3); }
std::string formatP(double p) { return p < 1e-4 ? "< 1e-4" : formatNumber(p, 2); }

std::string misfitText(const std::vector<TauRange>& bands) {
  if (bands.empty()) return "";
  std::string out = "; misfit at tau ";
  for (std::size_t k = 0; k < bands.size() && k < 6; ++k) {
    if (k) out += ", ";
    out += formatNumber(bands[k].tau_min, 3);
    if (bands[k].tau_max > bands[k].tau_min) {
      out += '-';
      out += formatNumber(bands[k].tau_max, 3);
    }
    out += " s";
  }
  if (bands.size() > 6) out += ", ...";
  return out;
}

// The points a fit can use (finite, in range), in tau order; `skipped` counts the others.
std::vector<std::size_t> usablePoints(std::span<const DevPoint> curve, int& skipped) {
  std::vector<std::size_t> order;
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
  return order;
}

// The usable points inside the fitted range (in their tau order).
std::vector<std::size_t> inRange(std::span<const DevPoint> curve, const std::vector<std::size_t>& order,
                                 const TauRange& range) {
  std::vector<std::size_t> out;
  for (std::size_t i : order)
    if (range.contains(curve[i].tau)) out.push_back(i);
  return out;
}

// The log length the curve implies, T = max (n + 2m) tau0 (0 without cluster sizes).
double impliedLength(std::span<const DevPoint> curve, const std::vector<std::size_t>& order) {
  double total_time = 0.0;
  for (std::size_t i : order) {
    const auto& p = curve[i];
    if (p.m > 0 && p.n > 0)
      total_time = std::max(total_time, static_cast<double>(p.n + 2 * p.m) * p.tau / static_cast<double>(p.m));
  }
  return total_time;
}

// More points than this make the n x n covariance (and its n^2 x frequencies integrals) too
// slow for a live refit; such grids ("all") are fitted with the diagonal.
constexpr std::size_t kMaxStructurePoints = 600;

// The structure is built for every usable point of the curve (`every`) and the fit uses the rows
// of its points (`order`, a subsequence): one cached structure per curve, whatever the fit range.
std::string setUpCovariance(FitProblem& prob, std::span<const DevPoint> curve, const std::vector<std::size_t>& every,
                            const std::vector<std::size_t>& order, double total_time, std::vector<std::string>& warnings) {
  const std::string diagonal = "diagonal 2 sigma^4/edf per point: correlations across tau ignored";
  std::vector<std::int64_t> m;
  std::vector<double> tau0s;
  std::int64_t samples = 0;
  if (order.empty()) return diagonal;
  for (std::size_t i : every) {
    const auto& p = curve[i];
    if (p.m <= 0 || p.n <= 0) return diagonal + " (the curve has no cluster sizes)";
    m.push_back(p.m);
    tau0s.push_back(p.tau / static_cast<double>(p.m));
    samples = std::max(samples, p.n + 2 * p.m - 1);  // overlapping AVAR: n = N - 2m + 1
  }
  std::vector<double> sorted = tau0s;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double tau0 = sorted[sorted.size() / 2];
  for (double t : tau0s)
    if (!(std::abs(t / tau0 - 1.0) < 1e-6)) return diagonal + " (tau is not m tau0 on every point)";
  const bool exact = prob.options.statistic == Statistic::Oadev;
  if (!exact) samples = static_cast<std::int64_t>(std::llround(total_time / tau0));
  const std::int64_t max_m = *std::max_element(m.begin(), m.end());
  if (samples < 2 * max_m) return diagonal + " (the record is shorter than 2 m tau0)";
  if (every.size() > kMaxStructurePoints) {
    warnings.push_back("more than " + std::to_string(kMaxStructurePoints) +
                       " points: the covariance across tau is not computed and the sigmas are too small; use a "
                       "sparser tau grid");
    return diagonal + " (too many points)";
  }
  prob.structure = AvarCovariance::cached(m, samples, tau0);
  prob.exact_structure = exact;
  prob.structure_rows.clear();
  if (order.size() != every.size()) {
    std::size_t k = 0;
    for (std::size_t e = 0; e < every.size() && k < order.size(); ++e)
      if (every[e] == order[k]) {
        prob.structure_rows.push_back(static_cast<Eigen::Index>(e));
        ++k;
      }
  }
  return exact ? "overlapping Allan variance: asymptotic covariance across tau from the model's spectrum"
               : "variances from each point's edf, correlations of the overlapping Allan variance";
}

Eigen::VectorXd dataOf(const FitProblem& prob) {
  return Eigen::Map<const Eigen::VectorXd>(prob.y.data(), static_cast<Eigen::Index>(prob.y.size()));
}

// The covariance of the points under the fitted model; without a model, the data's own diagonal.
Eigen::MatrixXd finalCovariance(const FitProblem& prob, const FitSolution& sol) {
  if (!sol.params.empty()) return sol.points_covariance.rows() > 0 ? sol.points_covariance
                                                                   : detail::dataCovariance(prob, sol.params, sol.theta, sol.times);
  Eigen::VectorXd v(static_cast<Eigen::Index>(prob.y.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    v(i) = 2.0 * prob.y[static_cast<std::size_t>(i)] * prob.y[static_cast<std::size_t>(i)] / prob.edf[static_cast<std::size_t>(i)];
  return Eigen::MatrixXd(v.asDiagonal());
}

// Where each extra slot of the fit is reported: the identified Gauss-Markov terms in order of
// their correlation time (GM1 the shortest), then the requested ones the data do not determine;
// the sinusoid keeps its slot.
using OutputSlots = std::array<int, kNumExtraTerms>;
OutputSlots outputSlots(const FitSolution& sol, const std::vector<int>& requested) {
  OutputSlots out{};
  out[static_cast<std::size_t>(detail::kSinSlot)] = detail::kSinSlot;
  std::vector<int> fitted, left;
  for (int id : sol.params)
    if (detail::isExtra(id) && detail::extraSlot(id) != detail::kSinSlot) fitted.push_back(detail::extraSlot(id));
  std::stable_sort(fitted.begin(), fitted.end(), [&](int a, int b) {
    return sol.times[static_cast<std::size_t>(a)] < sol.times[static_cast<std::size_t>(b)];
  });
  for (int id : requested)
    if (detail::isExtra(id) && detail::extraSlot(id) != detail::kSinSlot &&
        std::find(fitted.begin(), fitted.end(), detail::extraSlot(id)) == fitted.end())
      left.push_back(detail::extraSlot(id));
  int next = 0;
  for (int slot : fitted) out[static_cast<std::size_t>(slot)] = next++;
  for (int slot : left) out[static_cast<std::size_t>(slot)] = next++;
  return out;
}

// The reported parameter index of fit parameter `id` (a linear id, or a time id = size id + 1).
int outputId(int id, const OutputSlots& slots) {
  if (id < kNumTerms) return id;
  const int slot = (id - kNumTerms) / 2;
  return detail::extraSizeId(slots[static_cast<std::size_t>(slot)]) + (id - kNumTerms) % 2;
}

// Requested but not identified terms: refit with the identified terms plus this one, without
// the sign constraint, under the final model's covariance. The estimate is max(theta_hat, 0),
// the upper bound sqrt(max(theta_hat, 0) + k sigma).
void fillUpperBounds(const FitProblem& prob, const FitSolution& sol, const std::vector<int>& requested,
                     const FitOptions& options, const std::array<std::string, kNumFitParams>& reasons,
                     const OutputSlots& slots, FitResult& result) {
  const Eigen::VectorXd y = dataOf(prob);
  const Eigen::MatrixXd C0 = finalCovariance(prob, sol);
  const int dof0 = static_cast<int>(y.size()) - static_cast<int>(sol.params.size());
  const double infl = inflationOf(options, glsChi2(prob, sol.params, sol.theta, sol.times, C0), dof0);
  const detail::Whitener w(C0);
  const Eigen::VectorXd yw = w.apply(y);
  const bool regions = detail::anyRegion(options);
  for (int id : requested) {
    if (std::find(sol.params.begin(), sol.params.end(), id) != sol.params.end()) continue;
    std::vector<int> with = sol.params;
    with.push_back(id);
    detail::ExtraTimes times = sol.times;
    if (detail::isExtra(id))
      times[static_cast<std::size_t>(detail::extraSlot(id))] =
          prob.clampTime(detail::extraSlot(id), std::sqrt(prob.tau.front() * prob.tau.back()));
    const Eigen::MatrixXd A = detail::basisMatrix(prob, with, times);
    Eigen::MatrixXd mask = detail::regionMask(prob, with);
    const Eigen::Index last = mask.cols() - 1;
    if (mask.col(last).sum() == 0.0) mask.col(last).setOnes();  // empty region: judge on every point
    double theta_hat = 0.0, sd = 0.0;
    bool solved = false;
    if (regions) {
      // As in the fit: each equation sees its term's points, weighted by 1/var; sandwich under C.
      Eigen::MatrixXd W = mask;
      for (Eigen::Index i = 0; i < W.rows(); ++i) W.row(i) /= C0(i, i);
      auto th = detail::solveUnconstrained(A, y, W);
      auto cv = th ? detail::sandwichCovarianceFull(A, W, C0) : std::nullopt;
      if (th && cv) {
        theta_hat = (*th)(last);
        sd = std::sqrt(std::max(0.0, (*cv)(last, last)));
        solved = true;
      }
    }
    const Eigen::MatrixXd Aw = w.apply(A);
    Eigen::VectorXd scale(A.cols());
    for (Eigen::Index j = 0; j < A.cols(); ++j) {
      const double d = Aw.col(j).norm();
      scale(j) = d > 0.0 && std::isfinite(d) ? 1.0 / d : 0.0;
    }
    const Eigen::MatrixXd As = Aw * scale.asDiagonal();
    Eigen::FullPivLU<Eigen::MatrixXd> lu(As.transpose() * As);
    lu.setThreshold(1e-12);
    if (solved) {
    } else if ((scale.array() > 0.0).all() && lu.rank() == A.cols()) {
      const Eigen::MatrixXd Minv = lu.inverse();
      const Eigen::VectorXd x = Minv * (As.transpose() * yw);
      theta_hat = x(last) * scale(last);
      sd = std::sqrt(std::max(0.0, Minv(last, last))) * scale(last);
    } else {
      // Conditional on the others: one column against the residual.
      const Eigen::VectorXd r = sol.params.empty() ? yw : Eigen::VectorXd(yw - Aw.leftCols(last) * sol.theta);
      const Eigen::VectorXd a = Aw.col(last);
      const double info = a.squaredNorm();
      theta_hat = info > 0.0 ? a.dot(r) / info : 0.0;
      sd = info > 0.0 ? 1.0 / std::sqrt(info) : 0.0;
    }
    sd *= std::sqrt(infl);
    if (!std::isfinite(theta_hat) || !std::isfinite(sd)) theta_hat = sd = 0.0;
    const double th = std::max(theta_hat, 0.0) * prob.scale;
    sd *= prob.scale;
    Coefficient& c = result.parameter(outputId(id, slots));
    c.identified = false;
    c.value = 0.0;
    c.sigma = 0.0;
    c.estimate = std::sqrt(th);
    c.upper_bound = std::sqrt(th + options.bound_sigmas * sd);
    c.ci_low = 0.0;
    c.ci_high = std::sqrt(th + options.interval_sigmas * sd);
    c.reason = reasons[static_cast<std::size_t>(id)].empty() ? "not identified" : reasons[static_cast<std::size_t>(id)];
    if (detail::isExtra(id)) {
      Coefficient& t = result.parameter(outputId(id, slots) + 1);
      t.identified = false;
      t.reason = detail::extraSlot(id) == detail::kSinSlot ? "the sinusoid is not identified"
                                                            : "the Gauss-Markov term is not identified";
    }
  }
}

// Chi-square, p-value, residuals and the misfit bands under the final model's covariance.
void fillQuality(const FitProblem& prob, const FitSolution& sol, const FitOptions& options,
                 const std::vector<std::size_t>& order, int nfit, FitResult& result) {
  const Eigen::VectorXd y = dataOf(prob);
  const Eigen::MatrixXd C = finalCovariance(prob, sol);
  const Eigen::VectorXd pm = sol.params.empty() ? Eigen::VectorXd(Eigen::VectorXd::Zero(y.size()))
                                                : Eigen::VectorXd(detail::basisMatrix(prob, sol.params, sol.times) * sol.theta);
  FitQuality& q = result.quality;
  q.chi2 = glsChi2(prob, sol.params, sol.theta, sol.times, C);
  q.deviance = 0.0;
  if (C.rows() > 0) {
    // ln y_i ~ N(ln p_i, C_ij / (p_i p_j)): a chi-square variate of few edf is far closer to
    // log-normal than to normal, and in relative terms the covariance hardly depends on the
    // model's level, so a model is not rewarded for predicting less (the Gaussian -2 ln L's
    // ln det C) or more (chi^2 alone) variance than the data show.
    Eigen::VectorXd z(y.size()), inv(y.size());
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      const double p = std::max(pm(i), 1e-3 * std::abs(y(i)));
      inv(i) = p > 0.0 ? 1.0 / p : 0.0;
      z(i) = y(i) > 0.0 && p > 0.0 ? std::log(y(i) / p) : 0.0;
    }
    const Eigen::MatrixXd rel = inv.asDiagonal() * C * inv.asDiagonal();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(rel);
    double log_det = 0.0;
    for (Eigen::Index i = 0; i < rel.rows(); ++i) log_det += std::log(std::max(ldlt.vectorD()(i), std::numeric_limits<double>::min()));
    q.deviance = z.dot(ldlt.solve(z)) + log_det;
  }
  q.dof = static_cast<int>(y.size()) - nfit;
  q.reduced_chi2 = q.dof > 0 ? q.chi2 / q.dof : 0.0;
  q.p_value = chiSquarePValue(q.chi2, q.dof);
  q.adequate = q.dof <= 0 || q.p_value >= options.adequacy_alpha;
  q.sigma_inflation = std::sqrt(inflationOf(options, q.chi2, q.dof));
  result.chi2 = q.chi2;
  result.dof = q.dof;
  result.reduced_chi2 = q.reduced_chi2;
  int inside = 0;
  std::optional<TauRange> band;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double sd = std::sqrt(C(i, i));
    const double r = std::clamp((y(i) - pm(i)) / sd, -1e100, 1e100);
    result.residuals[order[k]] = std::isfinite(r) ? r : 0.0;
    result.used[order[k]] = true;
    // The model's 95 % interval of this estimate: chi-square with edf 2 p^2 / var.
    bool in = false;
    if (pm(i) > 0.0) {
      const double nu = std::max(2.0 * pm(i) * pm(i) / C(i, i), 0.1);
      const double lo = pm(i) * chi2Quantile(nu, 0.025) / nu;
      const double hi = pm(i) * chi2Quantile(nu, 0.975) / nu;
      in = y(i) >= lo && y(i) <= hi;
    }
    if (in) {
      ++inside;
      if (band) q.misfit_bands.push_back(*band);
      band.reset();
    } else if (band) {
      band->tau_max = prob.tau[k];
    } else {
      band = TauRange{prob.tau[k], prob.tau[k]};
    }
  }
  if (band) q.misfit_bands.push_back(*band);
  result.points_used = static_cast<int>(order.size());
  q.fraction_inside = order.empty() ? 0.0 : static_cast<double>(inside) / static_cast<double>(order.size());
}

// The curve's own minimum over tau <= T/8 with its 95 % chi-square interval.
CurveFloor curveFloor(std::span<const DevPoint> curve, const std::vector<std::size_t>& order, double total_time) {
  CurveFloor f;
  const DevPoint* best = nullptr;
  for (std::size_t i : order) {
    const auto& p = curve[i];
    if (total_time > 0.0 && p.tau > total_time / 8.0) continue;
    if (!best || p.dev < best->dev) best = &p;
  }
  if (!best) return f;
  const double nu = std::isfinite(best->edf) && best->edf > 0.0 ? best->edf
                    : best->n > 0                              ? static_cast<double>(best->n)
                                                               : 1.0;
  f.found = true;
  f.tau = best->tau;
  f.dev = best->dev;
  const DevInterval ci = chiSquareInterval(best->dev, nu, 0.95);
  f.dev_lo = ci.lo;
  f.dev_hi = ci.hi;
  return f;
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

void prepareFit(std::span<const DevPoint> curve, Statistic statistic) {
  int skipped = 0;
  const std::vector<std::size_t> every = usablePoints(curve, skipped);
  FitProblem prob;
  prob.options.statistic = statistic;
  std::vector<std::string> warnings;
  setUpCovariance(prob, curve, every, every, impliedLength(curve, every), warnings);
  if (!prob.structure) return;
  NoiseModel all_terms;  // every term with a spectrum: all pair integrals a fit may need
  all_terms.enabled.fill(true);
  all_terms.coef.fill(1.0);
  (void)prob.structure->covariance(all_terms);
}

Result<FitResult> fitNoiseModel(std::span<const DevPoint> curve, const FitOptions& options, const ProgressFn& progress) {
  auto st = validateOptions(options);
  if (!st.ok()) return st.error();
  FitResult result;
  result.method = options.method;
  result.residuals.assign(curve.size(), 0.0);
  result.used.assign(curve.size(), false);

  // Usable points, sorted by tau.
  int skipped = 0, no_edf = 0;
  const std::vector<std::size_t> every = usablePoints(curve, skipped);
  if (skipped > 0)
    result.warnings.push_back(std::to_string(skipped) + " point(s) with a non-finite, non-positive or out-of-range tau or deviation skipped");
  const std::vector<std::size_t> order = inRange(curve, every, options.range);

  // The log length the curve implies, T = max (n + 2m) tau0. No estimate at tau can have more
  // than ~1.5 T/tau degrees of freedom (white noise, overlapping estimator); larger edf values
  // (e.g. a mis-identified noise type at the last tau) are capped so they cannot dominate.
  const double total_time = impliedLength(curve, every);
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
  {
    // Physical correlation times: at least 3 sample periods and the first fitted tau (a shorter
    // one is white noise over the fitted range, and a sensor's own first-order low-pass is such
    // a process: it would split the white noise between N and GM), at most a fifth of the record.
    double tau0 = std::numeric_limits<double>::infinity();
    for (std::size_t i : every)
      if (curve[i].m > 0) tau0 = std::min(tau0, curve[i].tau / static_cast<double>(curve[i].m));
    if (std::isfinite(tau0)) prob.gm_time_min = 3.0 * tau0;
    if (!prob.tau.empty()) prob.gm_time_min = std::max(prob.gm_time_min, prob.tau.front());
    if (total_time > 0.0) prob.gm_time_max = std::max(prob.gm_time_min, 0.2 * total_time);
    if (!prob.tau.empty()) {
      // A sinusoid's period: above two samples (Nyquist) and the first fitted tau, and its AVAR
      // peak (tau = 0.371 P) no later than the last fitted tau: outside, it is a 1/tau^2 (Q) or
      // a tau^2 (R) shape over the range, not an oscillation.
      prob.sin_period_min = std::max(std::isfinite(tau0) ? 2.0 * tau0 : 0.0, prob.tau.front());
      prob.sin_period_max = std::max(prob.sin_period_min, prob.tau.back() / 0.371);
      if (total_time > 0.0)
        prob.sin_period_max = std::max(prob.sin_period_min, std::min(prob.sin_period_max, 0.2 * total_time));
    }
  }
  {
    // Work in units of the median sigma^2: the covariance (~ sigma^4) of any curve stays in range.
    std::vector<double> ys = prob.y;
    if (!ys.empty()) {
      std::nth_element(ys.begin(), ys.begin() + static_cast<std::ptrdiff_t>(ys.size() / 2), ys.end());
      prob.scale = ys[ys.size() / 2];
      for (double& v : prob.y) v /= prob.scale;
    }
  }
  const std::string covariance_note = setUpCovariance(prob, curve, every, order, total_time, result.warnings);
  if (no_edf > 0 && !prob.exact_structure)
    result.warnings.push_back(std::to_string(no_edf) + " point(s) without edf: their number of terms was used instead");

  std::vector<int> requested;
  for (int j = 0; j < kNumTerms; ++j)
    if (options.terms[static_cast<std::size_t>(j)]) requested.push_back(j);
  for (int j = 0; j < options.gauss_markov; ++j) requested.push_back(detail::extraSizeId(j));
  if (options.sinusoid) requested.push_back(detail::extraSizeId(detail::kSinSlot));
  const int nparams = static_cast<int>(requested.size() + detail::extraIds(requested).size());
  if (static_cast<int>(prob.tau.size()) < nparams + 1)
    return detail::modelError(ErrorCode::TooShort, "the curve has " + std::to_string(prob.tau.size()) +
                                                       " usable point(s); the fit needs at least " +
                                                       std::to_string(nparams + 1));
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
  std::array<std::string, kNumFitParams> reasons{};
  std::optional<double> judge_inflation;
  auto drop = [&](int id, std::string why) {
    reasons[static_cast<std::size_t>(id)] = std::move(why);
    active.erase(std::find(active.begin(), active.end(), id));
  };
  for (int round = 0; round <= kNumFitParams; ++round) {
    if (!reportProgress(progress, 0.1 + 0.8 * round / (kNumFitParams + 1.0)))
      return detail::modelError(ErrorCode::Cancelled, "fit cancelled");
    sol = solve(prob, active);
    total_iterations += sol.iterations;
    if (sol.cancelled) return detail::modelError(ErrorCode::Cancelled, "fit cancelled");
    bool dropped = false;
    for (std::size_t j = 0; j < sol.params.size(); ++j)
      if (!(sol.theta(static_cast<Eigen::Index>(j)) > 0.0)) {
        drop(sol.params[j], "the non-negative fit puts it at 0");
        dropped = true;
      }
    if (dropped) {
      if (active.empty()) break;
      continue;
    }
    cov = thetaCovariance(prob, sol);
    if (cov) {
      // Not adequate: every sigma grows by sqrt(chi2/dof) before terms are judged. The factor
      // is the one of the largest model (the first that solves): dropping a needed term raises
      // chi2, and that must not make the remaining terms look insignificant in turn.
      if (!judge_inflation) {
        const int dof = static_cast<int>(prob.tau.size()) - static_cast<int>(cov->rows());
        judge_inflation = inflationOf(options, glsChi2(prob, sol.params, sol.theta, sol.times, sol.points_covariance), dof);
      }
      *cov *= *judge_inflation;
    }
    if (!cov) {
      // Singular: drop the smallest contribution and try again.
      const Eigen::MatrixXd A = detail::basisMatrix(prob, sol.params, sol.times);
      std::size_t worst = 0;
      double worst_share = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < sol.params.size(); ++j) {
        const double share = (A.col(static_cast<Eigen::Index>(j)) * sol.theta(static_cast<Eigen::Index>(j))).maxCoeff();
        if (share < worst_share) {
          worst_share = share;
          worst = j;
        }
      }
      drop(sol.params[worst], "not separable from the other terms (singular covariance)");
      if (active.empty()) break;
      continue;
    }
    std::size_t worst = 0;
    double worst_ratio = std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd A_kept = detail::basisMatrix(prob, sol.params, sol.times);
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
    if (options.method == FitMethod::Weighted && !detail::anyRegion(options) && worst_ratio > 0.0 && sol.params.size() > 1) {
      // (Without per-term regions: their estimating equations are not a likelihood.)
      // The Wald ratio uses the covariance of the model that contains the term, which grows with
      // the term itself (a rising K widens the long-tau intervals that judge it). The likelihood
      // ratio against the model without it decides as well: a term whose removal raises -2 log L
      // by identify_sigmas^2 or more is kept (Wilks; the one-sided null has the same 2.3 % tail
      // as the Wald test at 2 sigma).
      std::vector<int> without = sol.params;
      without.erase(without.begin() + static_cast<std::ptrdiff_t>(worst));
      const FitSolution reduced = solve(prob, without);
      if (reduced.cancelled) return detail::modelError(ErrorCode::Cancelled, "fit cancelled");
      const double lr = glsDeviance(prob, reduced) - glsDeviance(prob, sol);
      if (lr >= options.identify_sigmas * options.identify_sigmas * *judge_inflation) break;
    }
    drop(sol.params[worst], "not significant: " + formatRatio(worst_ratio) + " sigma < " +
                                formatRatio(options.identify_sigmas) + " sigma");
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
  const std::vector<int> extras = detail::extraIds(sol.params);
  std::vector<int> ids(sol.params.begin(), sol.params.end());
  for (int id : extras) ids.push_back(id + 1);  // the time of each extra term, in params order
  Eigen::VectorXd dcdtheta(static_cast<Eigen::Index>(ids.size()));
  Eigen::VectorXd values(static_cast<Eigen::Index>(ids.size()));
  // The reported sigmas carry the final model's inflation; back to SI, where theta and its
  // covariance scale with prob.scale.
  const Eigen::VectorXd theta_si = sol.theta * prob.scale;
  if (cov && cov->rows() > 0) {
    const int dof = static_cast<int>(prob.tau.size()) - static_cast<int>(cov->rows());
    const double final_inflation =
        inflationOf(options, glsChi2(prob, sol.params, sol.theta, sol.times, finalCovariance(prob, sol)), dof);
    Eigen::VectorXd f = Eigen::VectorXd::Ones(cov->rows());
    f.head(p).setConstant(prob.scale);
    *cov = f.asDiagonal() * (*cov) * f.asDiagonal() * (final_inflation / judge_inflation.value_or(1.0));
  }
  for (Eigen::Index j = 0; j < p; ++j) {
    values(j) = std::sqrt(theta_si(j));
    dcdtheta(j) = 0.5 / values(j);
  }
  for (std::size_t e = 0; e < extras.size(); ++e) {
    // The fitted parameter is log T (GM) or log P (sinusoid, reported as f = 1/P).
    const auto a = p + static_cast<Eigen::Index>(e);
    const bool sin = detail::extraSlot(extras[e]) == detail::kSinSlot;
    const double t = sol.times[static_cast<std::size_t>(detail::extraSlot(extras[e]))];
    values(a) = sin ? 1.0 / t : t;
    dcdtheta(a) = sin ? -values(a) : t;  // d T / d log T, d f / d log P
  }
  const OutputSlots slots = outputSlots(sol, requested);
  Eigen::MatrixXd cov_c = Eigen::MatrixXd::Zero(values.size(), values.size());
  if (cov && cov->rows() == values.size()) cov_c = dcdtheta.asDiagonal() * (*cov) * dcdtheta.asDiagonal();
  for (Eigen::Index a = 0; a < values.size(); ++a)
    for (Eigen::Index b = 0; b < values.size(); ++b) result.covariance(outputId(ids[a], slots), outputId(ids[b], slots)) = cov_c(a, b);
  for (Eigen::Index a = 0; a < values.size(); ++a)
    for (Eigen::Index b = 0; b < values.size(); ++b) {
      const double d = std::sqrt(cov_c(a, a) * cov_c(b, b));
      result.correlation(outputId(ids[a], slots), outputId(ids[b], slots)) = a == b ? 1.0 : (d > 0.0 ? cov_c(a, b) / d : 0.0);
    }

  NoiseModel& model = result.model;
  model.enabled.fill(false);
  model.coef.fill(0.0);
  for (int id = 0; id < kNumFitParams; ++id) result.parameter(id).requested = requestsParameter(options, id);
  for (Eigen::Index a = 0; a < values.size(); ++a) {
    Coefficient& c = result.parameter(outputId(ids[a], slots));
    c.identified = true;
    c.value = values(a);
    c.estimate = values(a);
    c.sigma = std::sqrt(std::max(0.0, cov_c(a, a)));
    const double k = options.interval_sigmas;
    if (detail::isExtra(ids[a]) && (ids[a] - kNumTerms) % 2 == 1) {  // log T (log P) is the fitted parameter
      const double sl = std::sqrt(std::max(0.0, (*cov)(a, a)));
      c.ci_low = c.value * std::exp(-k * sl);
      c.ci_high = c.value * std::exp(k * sl);
    } else {
      const double th = theta_si(a), sth = std::sqrt(std::max(0.0, (*cov)(a, a)));
      c.ci_low = std::sqrt(std::max(0.0, th - k * sth));
      c.ci_high = std::sqrt(th + k * sth);
    }
    if (ids[a] < kNumTerms) {
      model.coef[static_cast<std::size_t>(ids[a])] = values(a);
      model.enabled[static_cast<std::size_t>(ids[a])] = true;
    }
  }
  for (int j = 0; j < kMaxMarkov; ++j) {  // in order of T (the output slots)
    const Coefficient& sigma = result.markov_sigma[static_cast<std::size_t>(j)];
    if (!sigma.identified) continue;
    const GaussMarkov gm{sigma.value, result.markov_time[static_cast<std::size_t>(j)].value};
    if (!model.gauss_markov) model.gauss_markov = gm;
    else model.more_markov.push_back(gm);
  }
  if (result.sin_amplitude.identified) model.sinusoid = Sinusoid{result.sin_amplitude.value, result.sin_frequency.value};

  fillUpperBounds(prob, sol, requested, options, reasons, slots, result);
  fillQuality(prob, sol, options, order, static_cast<int>(values.size()), result);
  result.quality.covariance = covariance_note;
  result.sigma_kind = options.method == FitMethod::Weighted
                          ? "GLS: (J^T C^-1 J)^-1 with C the model's covariance of the estimates"
                          : "paper's estimator; sandwich covariance of its estimating equations under the model's "
                            "covariance of the estimates";
  if (!result.quality.adequate) {
    result.sigma_kind += "; inflated by sqrt(chi2/dof)";
    result.warnings.push_back("the model does not describe the curve (chi2/dof " + formatRatio(result.reduced_chi2) +
                              ", p " + formatP(result.quality.p_value) + "): sigmas inflated by sqrt(chi2/dof) = " +
                              formatRatio(result.quality.sigma_inflation) + misfitText(result.quality.misfit_bands));
  }
  result.floor = curveFloor(curve, every, total_time);
  result.tau_first = prob.tau.front();
  result.tau_last = prob.tau.back();
  result.ieee952 = readOffSlopes(curve);
  if (!reportProgress(progress, 1.0)) return detail::modelError(ErrorCode::Cancelled, "fit cancelled");
  return result;
}

}  // namespace allanite

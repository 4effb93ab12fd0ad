// Internal pieces shared by the two fitting methods (fit_common.cpp, fit_paper.cpp, fit_weighted.cpp).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "allanite/avar_covariance.hpp"
#include "allanite/fit.hpp"

namespace allanite::detail {

// Linear parameters: theta_j = c_j^2 for the five terms (ids 0..4) and each extra term's size^2
// (GM sigma^2 at 5, 7, 9; the sinusoid's A^2 at 11); each extra term's time scale (its GM
// correlation time, the sinusoid's period) is a nonlinear parameter, one per extra slot.
// The extra terms' time scales (s), by slot: GM1..GM3, then the sinusoid's period.
using ExtraTimes = std::array<double, kNumExtraTerms>;
inline constexpr int kSinSlot = kMaxMarkov;
constexpr bool isExtra(int id) { return id >= kNumTerms; }
constexpr int extraSlot(int id) { return (id - kNumTerms) / 2; }
constexpr int extraSizeId(int slot) { return kNumTerms + 2 * slot; }

struct FitProblem {
  std::vector<double> tau, y, edf;  // y = sigma^2 / scale
  double scale = 1.0;                      // U^2 per unit of y (and of theta): keeps C in range
  Eigen::MatrixXd region;                  // n x kNumFitParams: 1 where point i drives linear parameter j
  FitOptions options;
  ProgressFn progress;
  // The covariance structure of the points (cluster sizes, record length); null when the
  // curve carries no cluster sizes (then a diagonal from the edf is used).
  std::shared_ptr<const AvarCovariance> structure;
  bool exact_structure = false;            // the statistic is the overlapping AVAR
  // The structure's rows of the fitted points when the fit range leaves some out (empty: all).
  std::vector<Eigen::Index> structure_rows;
  // A Gauss-Markov correlation time is physical within [gm_time_min, gm_time_max]: at least a few
  // sample periods (shorter is white noise) and at most a fraction of the record (longer is a
  // random walk over it); a sinusoid's period lies in [sin_period_min, sin_period_max], between
  // two samples and the fitted range. Every search and start value stays inside.
  double gm_time_min = 0.0;
  double gm_time_max = std::numeric_limits<double>::infinity();
  double sin_period_min = 0.0;
  double sin_period_max = std::numeric_limits<double>::infinity();
  [[nodiscard]] double clampTime(int slot, double t) const {
    return slot == kSinSlot ? std::clamp(t, sin_period_min, sin_period_max) : std::clamp(t, gm_time_min, gm_time_max);
  }
};

// A solution for one active set of linear parameters.
struct FitSolution {
  std::vector<int> params;       // linear parameter ids, column order
  Eigen::VectorXd theta;         // >= 0, one per param
  ExtraTimes times{};            // s, of the extra terms among params
  Eigen::MatrixXd weights;       // n x params: the per-equation weights W_ij of the final step
  int iterations = 0;
  bool converged = false;
  bool cancelled = false;
  // Covariance of (theta..., log T of each extra term in params order) computed by the solver
  // (GLS); none for the paper's method.
  std::optional<Eigen::MatrixXd> solver_covariance;
  // The points' covariance under this solution's model (dataCovariance of params, theta,
  // times), computed once by solve(); empty without parameters.
  Eigen::MatrixXd points_covariance;
  std::vector<std::string> warnings;
};

// Basis value of linear parameter id at tau. An extra term is the Gauss-Markov process with
// correlation time times[slot] and sigma = 1, or (slot kSinSlot) the sinusoid of period
// times[slot] (f = 1/P) and amplitude 1: in both the nonlinear parameter is a time, searched in log.
double basisValue(int id, double tau, const ExtraTimes& times);
Eigen::MatrixXd basisMatrix(const FitProblem& prob, const std::vector<int>& params, const ExtraTimes& times);
// The extra terms among params (their size ids, in params order).
std::vector<int> extraIds(const std::vector<int>& params);
Eigen::VectorXd modelValues(const Eigen::MatrixXd& A, const Eigen::VectorXd& theta);

// Solves the estimating equations sum_i W_ij A_ij (y_i - A_i theta) = 0 for theta >= 0 by
// enumerating active sets (at most 2^6); exact NNLS when the weights are the same for every
// column. Columns with no weight stay at 0. `wbase` ranks feasible candidates by cost.
Eigen::VectorXd solveNonNegative(const Eigen::MatrixXd& A, const Eigen::VectorXd& y, const Eigen::MatrixXd& W,
                                 const Eigen::VectorXd& wbase);

// Unconstrained solve of the same equations; nullopt when singular.
std::optional<Eigen::VectorXd> solveUnconstrained(const Eigen::MatrixXd& A, const Eigen::VectorXd& y,
                                                  const Eigen::MatrixXd& W);

// d model_i / d log T for the extra term `id` (GM or sinusoid) with size^2 = theta.
Eigen::VectorXd markovTimeDerivative(const FitProblem& prob, int id, double theta, const ExtraTimes& times);

// The region weights for a set of parameters (n x params).
Eigen::MatrixXd regionMask(const FitProblem& prob, const std::vector<int>& params);

// Candidate time scales of an extra slot for a grid search (log-spaced over the curve, widened).
std::vector<double> markovTimeGrid(const FitProblem& prob, int slot);
// Start values of the extra terms' time scales: spread in log over the curve.
ExtraTimes startTimes(const FitProblem& prob, const std::vector<int>& params);
// The Jacobian of the model in (theta..., log T of each extra term) and its region weights.
Eigen::MatrixXd extendedJacobian(const FitProblem& prob, const std::vector<int>& params, const Eigen::VectorXd& theta,
                                 const ExtraTimes& times);
Eigen::MatrixXd extendedWeights(const std::vector<int>& params, const Eigen::MatrixXd& weights);

bool anyRegion(const FitOptions& options);

// max_j |a_j - b_j| / max(|a_j|, |b_j|) over the non-zero entries.
double relativeChange(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

// x -> L^-1 D^-1 x with C = D L L^T D (D the standard deviations): whitened, unit covariance.
// A matrix that is not positive definite gets a growing ridge on its correlation diagonal.
class Whitener {
 public:
  explicit Whitener(const Eigen::MatrixXd& C) {
    const Eigen::Index n = C.rows();
    inv_sd_ = C.diagonal().cwiseMax(std::numeric_limits<double>::min()).cwiseSqrt().cwiseInverse();
    Eigen::MatrixXd R = inv_sd_.asDiagonal() * C * inv_sd_.asDiagonal();
    for (double ridge : {0.0, 1e-12, 1e-9, 1e-6, 1e-3}) {
      R.diagonal() = Eigen::VectorXd::Constant(n, 1.0 + ridge);
      llt_.compute(R);
      if (llt_.info() == Eigen::Success) break;
    }
  }
  [[nodiscard]] Eigen::VectorXd inverseVariances() const { return inv_sd_.cwiseAbs2(); }
  [[nodiscard]] Eigen::MatrixXd apply(const Eigen::MatrixXd& X) const {
    Eigen::MatrixXd Y = inv_sd_.asDiagonal() * X;
    llt_.matrixL().solveInPlace(Y);
    return Y;
  }

 private:
  Eigen::VectorXd inv_sd_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

// The covariance of the points (y = sigma^2) under the model (params, theta, times): from the
// spectrum when prob.structure is set, else diagonal 2 p^2 / edf; variances floored so that it
// stays positive definite where the model vanishes.
Eigen::MatrixXd dataCovariance(const FitProblem& prob, const std::vector<int>& params, const Eigen::VectorXd& theta,
                               const ExtraTimes& times);

// M^-1 S M^-T with M = (W o J)^T J and S = (W o J)^T C (W o J): the covariance of the solution of
// the estimating equations sum_i W_ij J_ij r_i = 0 when the data have covariance C.
std::optional<Eigen::MatrixXd> sandwichCovarianceFull(const Eigen::MatrixXd& J, const Eigen::MatrixXd& W,
                                                      const Eigen::MatrixXd& C);

FitSolution solvePaper(const FitProblem& prob, const std::vector<int>& params);
FitSolution solveWeighted(const FitProblem& prob, const std::vector<int>& params);

}  // namespace allanite::detail

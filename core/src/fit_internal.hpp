// Internal pieces shared by the two fitting methods (fit_common.cpp, fit_paper.cpp, fit_weighted.cpp).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Dense>

#include <optional>
#include <string>
#include <vector>

#include "allanite/fit.hpp"

namespace allanite::detail {

// Linear parameters: theta_j = c_j^2 for the five terms (ids 0..4) and GM sigma^2 (id 5);
// the GM correlation time (id 6) is the one nonlinear parameter.
struct FitProblem {
  std::vector<double> tau, y, edf, kappa;  // y = sigma^2; kappa = points per octave around tau
  Eigen::MatrixXd region;                  // n x 6: 1 where point i drives linear parameter j
  FitOptions options;
  ProgressFn progress;
};

// A solution for one active set of linear parameters.
struct FitSolution {
  std::vector<int> params;       // linear parameter ids, column order
  Eigen::VectorXd theta;         // >= 0, one per param
  double gm_time = 0.0;          // s, when id 5 is active
  Eigen::MatrixXd weights;       // n x params: the per-equation weights W_ij of the final step
  Eigen::VectorXd variance;      // n: var(sigma^2_i) used for the covariance (2 p_i^2 / edf_i)
  int iterations = 0;
  bool converged = false;
  bool cancelled = false;
  // Ceres covariance of (theta..., log T) when the solver produced one.
  std::optional<Eigen::MatrixXd> solver_covariance;
  std::vector<std::string> warnings;
};

// Basis value of linear parameter id at tau (GM uses correlation time gm_time and sigma = 1).
double basisValue(int id, double tau, double gm_time);
Eigen::MatrixXd basisMatrix(const FitProblem& prob, const std::vector<int>& params, double gm_time);
Eigen::VectorXd modelValues(const Eigen::MatrixXd& A, const Eigen::VectorXd& theta);

// Solves the estimating equations sum_i W_ij A_ij (y_i - A_i theta) = 0 for theta >= 0 by
// enumerating active sets (at most 2^6); exact NNLS when the weights are the same for every
// column. Columns with no weight stay at 0. `wbase` ranks feasible candidates by cost.
Eigen::VectorXd solveNonNegative(const Eigen::MatrixXd& A, const Eigen::VectorXd& y, const Eigen::MatrixXd& W,
                                 const Eigen::VectorXd& wbase);

// Unconstrained solve of the same equations; nullopt when singular.
std::optional<Eigen::VectorXd> solveUnconstrained(const Eigen::MatrixXd& A, const Eigen::VectorXd& y,
                                                  const Eigen::MatrixXd& W);

// Sandwich covariance M^-1 S M^-T of the estimating equations with Jacobian J (n x p),
// weights W (n x p) and data variances v (n); nullopt when M is singular.
std::optional<Eigen::MatrixXd> sandwichCovariance(const Eigen::MatrixXd& J, const Eigen::MatrixXd& W,
                                                  const Eigen::VectorXd& v);

// d model_i / d log T for the GM term with sigma^2 = theta_gm.
Eigen::VectorXd markovTimeDerivative(const FitProblem& prob, double theta_gm, double gm_time);

// The region weights for a set of parameters (n x params).
Eigen::MatrixXd regionMask(const FitProblem& prob, const std::vector<int>& params);

// Candidate correlation times for a grid search (log-spaced over the curve, widened).
std::vector<double> markovTimeGrid(const FitProblem& prob);

bool anyRegion(const FitOptions& options);

// max_j |a_j - b_j| / max(|a_j|, |b_j|) over the non-zero entries.
double relativeChange(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

FitSolution solvePaper(const FitProblem& prob, const std::vector<int>& params);
FitSolution solveWeighted(const FitProblem& prob, const std::vector<int>& params);

}  // namespace allanite::detail

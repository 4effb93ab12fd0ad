// Fitting the noise model to an Allan-variance curve: the paper's IWLS and a Ceres weighted fit.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include <array>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/noise_model.hpp"
#include "allanite/progress.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

enum class FitMethod {
  Paper,     // Rudyk: IWLS on sigma^2 with P = 1/sigma^4, then per-term refinement (eq. 13)
  Weighted,  // weights from each point's edf (var sigma^2 = 2 sigma^4/edf), solved with Ceres
};
std::string_view fitMethodName(FitMethod method);                 // "paper", "weighted"
std::optional<FitMethod> parseFitMethod(std::string_view name);

// A closed averaging-time range [tau_min, tau_max] in s.
struct TauRange {
  double tau_min = 0.0;
  double tau_max = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool contains(double tau) const { return tau >= tau_min && tau <= tau_max; }
};

// Parameters in covariance order: the five terms, then Gauss-Markov sigma and correlation time.
inline constexpr int kNumFitParams = 7;
inline constexpr int kParamMarkovSigma = 5;
inline constexpr int kParamMarkovTime = 6;
std::string_view fitParamName(int index);  // "Q" ... "R", "GM_sigma", "GM_T"

struct FitOptions {
  FitMethod method = FitMethod::Weighted;
  std::array<bool, kNumTerms> terms{false, true, true, true, false};  // Q, N, B, K, R
  bool gauss_markov = false;
  // A term with a region is fitted to the points inside it only; terms without a region are
  // fitted to the points outside every region (all points when no region is given).
  std::array<std::optional<TauRange>, kNumTerms> regions{};
  int max_iterations = 100;       // IWLS refinement / reweighting iterations (bounded)
  double tolerance = 1e-9;        // relative change of the squared coefficients that ends the loop
  double identify_sigmas = 2.0;   // identified when the coefficient exceeds this many of its sigmas
  double bound_sigmas = 2.0;      // upper bound of a not-identified term: theta_hat+ + this many sigma
};

// One fitted coefficient, SI units of the term (see noise_model.hpp).
// When !identified the term is left out of FitResult::model: value and sigma are 0 and must be
// shown as "< upper_bound", never as a value.
struct Coefficient {
  bool requested = false;   // the term was asked for
  bool identified = false;  // the data determine it (significant at identify_sigmas)
  double value = 0.0;
  double sigma = 0.0;       // 1-sigma, from the covariance
  double upper_bound = 0.0; // largest value consistent with the data at bound_sigmas (not identified)
};

// IEEE Std 952 graphical read-offs: the tangent lines of the term's slope under the curve,
// read at tau = sqrt(3) (Q), 1 (N), 3 (K), sqrt(2) s (R); B = sigma_min / 0.6643.
// `valid` is false when the curve never has that slope (the value is then only an upper bound).
struct SlopeReadoff {
  double value = 0.0;
  double tau = 0.0;   // where the line touches the curve, s
  bool valid = false;
};
struct SlopeReadoffs {
  std::array<SlopeReadoff, kNumTerms> terms{};
  double dev_min = 0.0;  // smallest deviation on the curve
  double tau_min = 0.0;  // its tau
};
SlopeReadoffs readOffSlopes(std::span<const DevPoint> curve);

struct FitResult {
  FitMethod method = FitMethod::Weighted;
  NoiseModel model;                                   // identified terms only
  std::array<Coefficient, kNumTerms> coefficients{};  // indexed by termIndex()
  Coefficient markov_sigma;                           // Gauss-Markov sigma (U), when requested
  Coefficient markov_time;                            // Gauss-Markov correlation time (s)
  // Covariance of the identified coefficient values (SI), rows/columns in kNumFitParams order;
  // zero for parameters not in the model. correlation has ones on the used diagonal.
  Eigen::Matrix<double, kNumFitParams, kNumFitParams> covariance =
      Eigen::Matrix<double, kNumFitParams, kNumFitParams>::Zero();
  Eigen::Matrix<double, kNumFitParams, kNumFitParams> correlation =
      Eigen::Matrix<double, kNumFitParams, kNumFitParams>::Zero();
  double chi2 = 0.0;            // sum of squared normalised residuals
  int dof = 0;                  // points used - identified parameters
  double reduced_chi2 = 0.0;    // chi2 / dof (0 when dof == 0)
  // Per input point: (sigma^2_i - model_i) / sd_i with sd_i = model_i sqrt(2/edf_i); 0 where
  // the point was not used (see `used`).
  std::vector<double> residuals;
  std::vector<bool> used;
  int points_used = 0;
  int iterations = 0;
  bool converged = false;
  SlopeReadoffs ieee952;
  std::vector<std::string> warnings;

  [[nodiscard]] const Coefficient& coefficient(Term t) const { return coefficients[termIndex(t)]; }
};

// Fits the model to a deviation curve (dev in U, tau in s; as from computeStatistic with an
// Allan-type statistic and ci_level in (0,1), so that every point has its edf). Points with
// non-finite, non-positive or out-of-range tau/dev are skipped (warning); a missing edf is
// replaced by the point's n (warning); every edf is capped at 1.5 T/tau + 2 (T = the log length
// implied by n and m). Fails with Usage (no term, bad options), TooShort (fewer usable points than
// parameters + 1) or Cancelled; never crashes or hangs on any input. Synchronous and thread-safe:
// a fit of ~150 points with N, B, K takes about a millisecond, with the Gauss-Markov term ~10 ms.
Result<FitResult> fitNoiseModel(std::span<const DevPoint> curve, const FitOptions& options = {},
                                const ProgressFn& progress = {});

}  // namespace allanite

// Fitting the noise model to an Allan-variance curve: the paper's IWLS and a generalised least-squares fit with the model's covariance across tau.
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
  Weighted,  // generalised least squares with the model's covariance of the estimates across
             // tau (avar_covariance.hpp), iterated until the covariance matches the model
};
std::string_view fitMethodName(FitMethod method);                 // "paper", "weighted"
std::optional<FitMethod> parseFitMethod(std::string_view name);

// A closed averaging-time range [tau_min, tau_max] in s.
struct TauRange {
  double tau_min = 0.0;
  double tau_max = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool contains(double tau) const { return tau >= tau_min && tau <= tau_max; }
};

// Parameters in covariance order: the five terms, then each extra term's size and time scale,
// two slots per extra term: Gauss-Markov j (0..kMaxMarkov-1) sigma and correlation time at
// 5 + 2j and 6 + 2j, then the sinusoid's amplitude and frequency.
inline constexpr int kNumExtraTerms = kMaxMarkov + 1;  // GM1..GM3, SIN1
inline constexpr int kNumFitParams = kNumTerms + 2 * kNumExtraTerms;
constexpr int markovSigmaParam(int j) { return kNumTerms + 2 * j; }
constexpr int markovTimeParam(int j) { return kNumTerms + 2 * j + 1; }
inline constexpr int kParamMarkovSigma = markovSigmaParam(0);  // GM1
inline constexpr int kParamMarkovTime = markovTimeParam(0);
inline constexpr int kParamSinAmplitude = kNumTerms + 2 * kMaxMarkov;
inline constexpr int kParamSinFrequency = kParamSinAmplitude + 1;
// "Q" ... "R", "GM_sigma", "GM_T", "GM2_sigma", "GM2_T", "GM3_sigma", "GM3_T", "SIN_amplitude",
// "SIN_frequency"; "?" outside.
std::string_view fitParamName(int index);
// The index of a fitParamName name; -1 for any other string.
int fitParamIndex(std::string_view name);
// The display name of an extra term's pair ("GM1", "GM2", "GM3", "SIN1") for a parameter index
// at or above kNumTerms; "" below.
std::string_view extraTermName(int index);

struct FitOptions {
  FitMethod method = FitMethod::Weighted;
  std::array<bool, kNumTerms> terms{false, true, true, true, false};  // Q, N, B, K, R
  // Gauss-Markov terms to fit (0..kMaxMarkov), each with its sigma and correlation time.
  int gauss_markov = 0;
  // A sinusoid A sin(2 pi f t + phi) (an oscillation bump; IEEE 952 annex C): A and f fitted,
  // beside any Gauss-Markov terms.
  bool sinusoid = false;
  // A term with a region is fitted to the points inside it only; terms without a region are
  // fitted to the points outside every region (all points when no region is given).
  std::array<std::optional<TauRange>, kNumTerms> regions{};
  int max_iterations = 100;       // IWLS refinement / reweighting iterations (bounded)
  double tolerance = 1e-9;        // relative change of the squared coefficients that ends the loop
  double identify_sigmas = 2.0;   // identified when the coefficient exceeds this many of its sigmas
  double bound_sigmas = 2.0;      // upper bound of a not-identified term: theta_hat+ + this many sigma
  double interval_sigmas = 2.0;   // width of Coefficient::ci_low/ci_high in sigmas of c^2
  double adequacy_alpha = 0.01;   // the fit is adequate when the GLS chi-square p-value >= this
  // The fitted tau range (s): points outside it are left out of the fit (not of the floor or the
  // IEEE 952 read-offs). The pipeline sets it from detectFitRange (fit_range.hpp) by default.
  TauRange range{};
  // At most this many GLS reweighting steps per solve (0: until converged). The workbench's live
  // refit during a drag takes 1 (one GLS step under the covariance of the start model); the full
  // fit runs on release.
  int reweight_steps = 0;
  // The statistic of the curve: the covariance across tau is exact for Oadev; for the others the
  // variances come from each point's edf and the correlations from the overlapping estimator.
  Statistic statistic = Statistic::Oadev;
};

// Whether the options ask for parameter `index`: a term of `terms`, the first `gauss_markov`
// Gauss-Markov pairs, the sinusoid's pair.
bool requestsParameter(const FitOptions& options, int index);

// One fitted coefficient, SI units of the term (see noise_model.hpp).
// When !identified the term is left out of FitResult::model: value and sigma are 0 and must be
// shown as "< upper_bound", never as a value.
struct Coefficient {
  bool requested = false;   // the term was asked for
  bool identified = false;  // the data determine it (significant at identify_sigmas)
  double value = 0.0;
  double sigma = 0.0;       // 1-sigma, from the covariance (inflated when the fit is not adequate)
  double upper_bound = 0.0; // largest value consistent with the data at bound_sigmas (not identified)
  // The interval sqrt(max(0, c^2 -/+ interval_sigmas sigma(c^2))): c^2 is linear in the data, so
  // this is the profile interval of the GLS cost; never below zero.
  double ci_low = 0.0;
  double ci_high = 0.0;
  // This run's estimate whether identified or not (>= 0): for a term not identified, the value
  // it takes beside the identified terms. What run-to-run means average, without selection.
  double estimate = 0.0;
  std::string reason;       // why the term is not identified ("" when it is)
};

// How well the model describes the curve under the covariance of the estimates.
struct FitQuality {
  double chi2 = 0.0;           // GLS chi-square (r^T C^-1 r)
  // -2 ln L of the estimates taken as log-normal (ln y Gaussian, with the model's covariance
  // transformed to relative terms), up to a constant common to every model of the same points:
  // the criterion model selection compares (see selectionCriterion in pipeline.cpp).
  double deviance = 0.0;
  int dof = 0;                 // points - fitted parameters
  double reduced_chi2 = 0.0;   // chi2 / dof
  double p_value = 1.0;        // P(chi2_dof >= chi2)
  bool adequate = true;        // p_value >= FitOptions::adequacy_alpha
  double sigma_inflation = 1.0;  // factor applied to every sigma: sqrt(reduced_chi2) when not adequate
  // tau bands (s) where the data leave the model's 95 % interval (chi-square marginal with the
  // model's edf), contiguous runs of points; and the share of fitted points inside.
  std::vector<TauRange> misfit_bands;
  double fraction_inside = 1.0;
  std::string covariance;      // how the covariance of the estimates was obtained
};

// The data's own minimum of the curve over tau <= T/8 (model-free), with its 95 % chi-square
// interval from the point's edf: the empirical answer when the model has no minimum there.
struct CurveFloor {
  bool found = false;
  double tau = 0.0;       // s
  double dev = 0.0;       // U
  double dev_lo = 0.0;    // 95 %
  double dev_hi = 0.0;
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
  // Gauss-Markov sigma (U) and correlation time (s) of GM1..GM3 in order of T, when requested.
  std::array<Coefficient, kMaxMarkov> markov_sigma{};
  std::array<Coefficient, kMaxMarkov> markov_time{};
  Coefficient sin_amplitude;                          // sinusoid amplitude A (U), when requested
  Coefficient sin_frequency;                          // sinusoid frequency f (Hz)
  // Covariance of the identified coefficient values (SI), rows/columns in kNumFitParams order;
  // zero for parameters not in the model. correlation has ones on the used diagonal.
  Eigen::Matrix<double, kNumFitParams, kNumFitParams> covariance =
      Eigen::Matrix<double, kNumFitParams, kNumFitParams>::Zero();
  Eigen::Matrix<double, kNumFitParams, kNumFitParams> correlation =
      Eigen::Matrix<double, kNumFitParams, kNumFitParams>::Zero();
  double chi2 = 0.0;            // the GLS chi-square (= quality.chi2)
  int dof = 0;                  // points used - identified parameters
  double reduced_chi2 = 0.0;    // chi2 / dof (0 when dof == 0)
  FitQuality quality;
  std::string sigma_kind;       // what the sigmas are (differs between the methods)
  CurveFloor floor;
  double tau_first = 0.0, tau_last = 0.0;  // the fitted tau range, s
  // Per input point: (sigma^2_i - model_i) / sd_i with sd_i the model's standard deviation of
  // the estimate (sqrt of the covariance diagonal); 0 where the point was not used (see `used`).
  std::vector<double> residuals;
  std::vector<bool> used;
  int points_used = 0;
  int iterations = 0;
  bool converged = false;
  SlopeReadoffs ieee952;
  std::vector<std::string> warnings;

  [[nodiscard]] const Coefficient& coefficient(Term t) const { return coefficients[termIndex(t)]; }
  // Any parameter by its covariance index (0 .. kNumFitParams - 1).
  [[nodiscard]] const Coefficient& parameter(int index) const;
  Coefficient& parameter(int index);
};

// Fits the model to a deviation curve (dev in U, tau in s; as from computeStatistic with an
// Allan-type statistic and ci_level in (0,1), so that every point has its edf). Points with
// non-finite, non-positive or out-of-range tau/dev are skipped (warning); a missing edf is
// replaced by the point's n (warning); every edf is capped at 1.5 T/tau + 2 (T = the log length
// implied by n and m). Fails with Usage (no term, bad options), TooShort (fewer usable points than
// parameters + 1) or Cancelled; never crashes or hangs on any input. Synchronous and thread-safe:
// a fit of ~150 points with N, B, K takes about a millisecond, with the Gauss-Markov term ~10 ms.
// Builds and caches what fitNoiseModel needs for the covariance of this curve's estimates across
// tau (statistic as FitOptions::statistic): called where the curve is computed (a job), so that
// a later fit on the GUI thread (live region refit) does not pay for it; it spans every usable
// point, so a fit over any range or region takes its rows. Never fails.
void prepareFit(std::span<const DevPoint> curve, Statistic statistic);

Result<FitResult> fitNoiseModel(std::span<const DevPoint> curve, const FitOptions& options = {},
                                const ProgressFn& progress = {});

}  // namespace allanite

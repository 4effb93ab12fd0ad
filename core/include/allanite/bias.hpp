// Bias-estimation accuracy from the noise model (Rudyk eq. 10-11, generalised).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/fit.hpp"
#include "allanite/noise_model.hpp"
#include "allanite/progress.hpp"

namespace allanite {

// The optimum of averaging: tau_opt minimises the model sigma^2(tau); sigma^2_min is its value,
// the smallest achievable variance of a bias estimated by averaging (white + random walk noise).
struct BiasAccuracy {
  bool has_minimum = false;  // false: the model keeps falling (no K, R or Markov term identified)
  bool closed_form = false;  // eq. 11: tau_opt = sqrt(3) N/K, sigma^2_min = 2NK/sqrt(3) + (2 ln2/pi) B^2
  double tau_opt = std::numeric_limits<double>::infinity();  // s; infinite without a minimum
  double tau_opt_sigma = 0.0;
  double var_min = 0.0;        // sigma^2_min (U^2); without a minimum: the floor approached as tau grows
  double var_min_sigma = 0.0;
  double sigma_min = 0.0;      // sqrt(var_min), U
  double sigma_min_sigma = 0.0;
  // Without a minimum but with a not-identified K: tau_opt is at least sqrt(3) N / K_upper (0 if unknown).
  double tau_opt_lower_bound = 0.0;
  // Intervals of +/- 2 sigma on the log scale (never below zero); 0 when unknown.
  double tau_opt_lo = 0.0, tau_opt_hi = 0.0;
  double var_min_lo = 0.0, var_min_hi = 0.0;
  double sigma_min_lo = 0.0, sigma_min_hi = 0.0;
  // Why tau_opt or sigma_min has no value ("" when both have one); shown beside every "-".
  std::string reason;
  // From a fit only: the data's own minimum (tau <= T/8, 95 % interval), whether the model's
  // minimum lies within the fitted tau range, and whether sigma_min lies inside the floor's interval.
  CurveFloor floor;
  bool minimum_in_data = false;
  bool agrees_with_floor = false;
  std::string note;  // e.g. "the model has no minimum within the data: ..."
};

// tau_opt and sigma^2_min of a model; 1-sigma uncertainties propagated from `covariance`
// (kNumFitParams order, as in FitResult) when given. Fails (Usage) on negative or non-finite
// coefficients or an empty model.
Result<BiasAccuracy> biasAccuracy(const NoiseModel& model,
                                  const Eigen::Matrix<double, kNumFitParams, kNumFitParams>* covariance = nullptr);
// The same for a fit, with its covariance and, for a not-identified K, the tau_opt lower bound.
Result<BiasAccuracy> biasAccuracy(const FitResult& fit);

// The averaging time for a target bias accuracy epsilon (1 sigma, U).
struct AveragingTime {
  bool reachable = false;
  double tau = 0.0;        // smallest tau with model(tau) <= epsilon^2 (s), when reachable
  double floor_sigma = 0;  // sigma_min: the best accuracy averaging can give
};
// Fails (Usage) when epsilon <= 0 or not finite, or the model is invalid.
Result<AveragingTime> averagingTimeFor(const NoiseModel& model, double epsilon);

// Monte Carlo check of the paper's claim. Each realisation simulates the model's noise from rest
// (the random walk and flicker start at 0 at t = 0, the Gauss-Markov state is stationary, no
// ramp) and estimates the bias by the mean of the first m samples; the bias estimate error is
// that mean minus the true bias. Its empirical variance over the realisations is compared with
// sigma^2_A(tau): they agree for white noise and random walk (the variance of the mean of a walk
// started at 0 is K^2 tau/3, its Allan variance), and part for flicker (~2/pi B^2 vs 2 ln2/pi B^2).
struct MonteCarloOptions {
  int realisations = 400;
  double tau0 = 1.0;           // sample period of the simulated series, s
  std::vector<double> taus;    // averaging times (rounded to m = tau/tau0 >= 1)
  std::uint64_t seed = 1;
};
struct MonteCarloPoint {
  double tau = 0.0;            // m * tau0
  std::int64_t m = 0;
  double variance = 0.0;       // empirical variance of the bias estimate error, U^2
  double variance_sigma = 0.0; // its Monte Carlo standard error
  double model_avar = 0.0;     // the model's sigma^2_A(tau)
};
// Fails (Usage) on bad options (no tau, realisations < 2, more than 2^27 samples per
// realisation), Cancelled on cancel.
Result<std::vector<MonteCarloPoint>> monteCarloBiasVariance(const NoiseModel& model, const MonteCarloOptions& options,
                                                            const ProgressFn& progress = {});

}  // namespace allanite

// Real-sensor structure at the ends of an Allan curve: the band-limited short-tau end (the
// sensor's internal low-pass / decimation filter) and the output's quantisation step (LSB).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <string>

#include "allanite/statistics.hpp"

namespace allanite {

// The tau range a fit uses and why. `automatic` is false when the user set it.
struct FitRange {
  double tau_min = 0.0;                                          // s
  double tau_max = std::numeric_limits<double>::infinity();      // s
  std::string reason;                                            // one sentence for people
  bool automatic = true;
  int points_left_out = 0;                                       // curve points outside the range
};

struct FitRangeOptions {
  // The white plateau is the first decade [tau_a, 10 tau_a] (tau_a <= max_cut_tau0 tau0) over which
  // sigma(tau) sqrt(tau) is flat: its log-log slope within `flat_tolerance` + `sigmas` of its
  // uncertainty. Points below tau_a whose sigma sqrt(tau) lies under that plateau by more than
  // `level_tolerance` + `sigmas` of their own relative sd (from the edf) are band-limited; the fit
  // starts at the first point after the last such one.
  double sigmas = 2.0;
  double flat_tolerance = 0.015;
  double level_tolerance = 0.01;
  double max_cut_tau0 = 100.0;
  std::optional<double> tau_min;  // user override (s); replaces the detection
  std::optional<double> tau_max;  // user override (s)
};

// Finds where the sensor's filter bends the short-tau end of an Allan-type deviation curve
// (tau ascending or not; points need dev > 0 and their edf, as from computeStatistic) and returns
// the range from the first unbent point up. A curve whose short end already has a slope of -1/2
// or steeper (white, quantisation) keeps every point (reason says so). Never fails: a curve too
// short to judge keeps every point.
FitRange detectFitRange(std::span<const DevPoint> curve, const FitRangeOptions& options = {});

// The output's quantisation step, read from the samples themselves: the largest step q such that
// every sample (of the first `max_samples`) is an integer multiple of q up to rounding of the
// printed decimals (relative 1e-6). nullopt when the values are not on a grid (at most 4096
// distinct levels are examined) or when there are fewer than 2 distinct values.
std::optional<double> estimateLsb(std::span<const double> samples, std::size_t max_samples = 200000);

// Quantisation seen in a fit: the white noise that rounding to `lsb` adds at the sample level
// (lsb^2/12 per sample, an N-like term N_q = lsb sqrt(tau0/12)) and the quantisation (Q) coefficient
// it would give if the steps were in the integral of the rate (Q_lsb = lsb tau0 / sqrt(12)).
struct QuantisationCheck {
  double lsb = 0.0;          // U
  double n_floor = 0.0;      // N_q, U sqrt(s): the white level cannot be below it
  double q_seed = 0.0;       // Q_lsb, U s: start value and scale for a Q term
  double noise_lsb = 0.0;    // the sample SD at tau0 in LSB (sigma(tau0) sqrt(2)/... see .cpp)
  bool coarse = false;       // the noise spans fewer than ~2 LSB: the rounding error is not white
  std::string note;          // what the check found, for people (empty when nothing to say)
};

// Compares the curve's shortest-tau deviation with the quantisation step. `fitted_n` / `fitted_q`
// (0 when not in the model) are checked: N below N_q, or a Q far above Q_lsb, is noted.
QuantisationCheck checkQuantisation(double lsb, double tau0, std::span<const DevPoint> curve, double fitted_n = 0.0,
                                    double fitted_q = 0.0);

}  // namespace allanite

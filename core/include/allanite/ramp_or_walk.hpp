// A rate random walk (K) or a ramp (R)? The evidence the Allan variance cannot give.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "allanite/noise_model.hpp"

namespace allanite {

// Over the last decade of a record, K and R both explain the rise of the Allan variance: a
// random walk's realisation carries a ramp of ~K / sqrt(T), and the few, strongly correlated
// long-tau estimates cannot tell the two apart (every likelihood of them prefers the ramp, also
// when the truth is the walk). The record itself can: a random walk wanders about the straight
// line, a ramp does not. rampOrWalk compares the two Gaussian likelihoods of the record's block
// means, each model with its own rising coefficient at its maximum.

// The rate averaged over `count` consecutive blocks of `length` samples, from a phase record as
// buildPhase gives it (x[0] = 0, increments tau0 * rate): mean i = (x[(i+1) L] - x[i L]) / (L tau0).
// The phase's removed mean increment is a constant in every mean, which the test does not read.
struct BlockMeans {
  std::int64_t length = 0;  // samples per block (0: none)
  double tau0 = 0.0;        // s
  std::vector<double> means;
};
inline constexpr int kRampOrWalkBlocks = 64;
BlockMeans blockMeans(std::span<const double> phase, double tau0, int count = kRampOrWalkBlocks);

// The phase structure function D(s) = Var(x(t + s) - x(t)) of a model's terms other than K and R
// (up to a multiple of s^2, which no difference of block means sees): N^2 s for white rate noise,
// 2 Q^2 for white phase (s > 0), -(B^2 / pi) s^2 ln s for flicker (AVAR (2 ln 2 / pi) B^2),
// 2 sigma^2 T^2 (s/T - 1 + e^{-s/T}) per Gauss-Markov term, A^2 (1 - cos 2 pi f s) / (2 pi f)^2 for
// the sinusoid. The variogram of block means of length tau, V(k) = Var(mean_k - mean_0), is
// [2 D(tau) + 2 D(k tau) - D((k+1) tau) - D((k-1) tau)] / tau^2 (V(1) = 2 AVAR(tau)); the random
// walk adds K^2 tau (k - 1/3).
double stationaryPhaseStructure(const NoiseModel& model, double s);

// The verdict between a model with K (`walk`) and the same terms with R in its place (`ramp`),
// on the differences of consecutive block means: under the walk they are Gaussian with mean 0 and
// the covariance of the walk model's variogram, K at its maximum likelihood; under the ramp their
// mean is R tau_block, R at its maximum likelihood, and the covariance that of the ramp model's
// other terms. Both hypotheses have one free coefficient.
struct RampOrWalk {
  double deviance_difference = 0.0;  // -2 ln L(walk) - (-2 ln L(ramp)): > 0 favours the ramp
  double walk_k = 0.0;               // K at the walk's maximum (U / sqrt(s))
  double ramp_r = 0.0;               // R at the ramp's maximum (U / s)
  int blocks = 0;
  double block_tau = 0.0;            // s
};
// nullopt with fewer than 8 blocks or a covariance that is not positive definite.
std::optional<RampOrWalk> rampOrWalk(const BlockMeans& blocks, const NoiseModel& walk, const NoiseModel& ramp);

}  // namespace allanite

// The covariance across tau of overlapping Allan-variance estimates, from the noise model's
// spectrum (asymptotic, Gaussian data): what a fit needs to weigh strongly correlated points.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "allanite/noise_model.hpp"

namespace allanite {

// Cov(s2(m_i), s2(m_j)) ~ (2 / max(M_i, M_j)) * Integral S(u)^2 |G_i(u)|^2 |G_j(u)|^2 du over
// |u| <= 1/2 (u in cycles per sample, S the two-sided PSD of the rate samples per unit u),
// |G_m(u)|^2 = 2 sin^4(pi m u) / (m^2 sin^2(pi u)), M = N - 2m + 1 overlapping terms
// (the same argument as Percival 1995, Biometrika 82(3), for the wavelet variance:
// var ~ 2A/M with A = Integral S_j(f)^2 df; Percival & Walden 2000, ch. 8).
// The power-law part of the spectrum is a sum of five fixed basis spectra times c_k^2, so the
// integrals of every pair of bases are computed once per (m grid, N) and a covariance for new
// coefficients costs O(n^2); other terms (Gauss-Markov) cost one n x F product per call.
//
// The deterministic ramp R t has no variance of its own, but it shifts every Allan difference by
// R tau, so the estimate is R^2 tau^2 / 2 + R tau e_i + (the noise's own), with e_i the mean of
// the noise's overlapping differences. That mean telescopes to the difference of two triangular
// averages of 2m - 1 samples at the ends of the record, divided by M; its spectral filter is
// h_m(u) = 2 sin(pi u M) sin^2(pi m u) / (M m sin^2(pi u)) up to a phase common to every m, so
// Cov(R tau_i e_i, R tau_j e_j) = R^2 tau_i tau_j Integral S h_i h_j du, exact (not asymptotic).
// Where R dominates, that cross term is the estimate's whole uncertainty: on a 3 h white-noise
// record at the last octave it is ~10^4 times the noise's own variance.
class AvarCovariance {
 public:
  // Cluster sizes m (>= 1, any order) of the estimates and the record length in samples
  // (N >= 2 max m). tau0 (s) converts the coefficients to per-sample spectra.
  AvarCovariance(std::span<const std::int64_t> m, std::int64_t samples, double tau0);

  [[nodiscard]] Eigen::Index size() const { return static_cast<Eigen::Index>(m_.size()); }
  [[nodiscard]] std::int64_t samples() const { return samples_; }
  [[nodiscard]] double tau0() const { return tau0_; }
  [[nodiscard]] const std::vector<std::int64_t>& clusterSizes() const { return m_; }

  // The covariance matrix (U^4) of the overlapping AVAR estimates under `model`.
  [[nodiscard]] Eigen::MatrixXd covariance(const NoiseModel& model) const;
  // The model's AVAR by the same spectral integral (checks the spectra against termBasis).
  [[nodiscard]] Eigen::VectorXd avar(const NoiseModel& model) const;

  // A shared instance for (m, N, tau0): fits of several runs and live refits reuse it.
  static std::shared_ptr<const AvarCovariance> cached(std::span<const std::int64_t> m, std::int64_t samples,
                                                      double tau0);

 private:
  std::vector<std::int64_t> m_;
  std::int64_t samples_ = 0;
  double tau0_ = 0.0;
  Eigen::VectorXd u_, du_, lo_;  // frequency cells: centres, widths and lower ends (cycles per sample)
  Eigen::MatrixXd gain_;         // F x n: cell average of |G_m(u)|^2
  Eigen::MatrixXd gain2_;        // F x n: cell average of |G_m(u)|^4 (the diagonal)
  Eigen::MatrixXd inv_m_;        // n x n: 1 / max(M_i, M_j)
  std::array<Eigen::VectorXd, kNumTerms> basis_;  // per-sample spectrum of each term, c = 1
  // Pair integrals of basis spectra k <= l: n x n (the diagonal from gain2_), built on first use.
  mutable std::array<Eigen::MatrixXd, kNumTerms*(kNumTerms + 1) / 2> pair_;
  mutable std::array<std::once_flag, kNumTerms*(kNumTerms + 1) / 2> pair_once_;
  [[nodiscard]] const Eigen::MatrixXd& pair(int k, int l) const;
  [[nodiscard]] Eigen::VectorXd extraSpectrum(const NoiseModel& model) const;
  [[nodiscard]] Eigen::MatrixXd integrate(const Eigen::VectorXd& weight) const;
  // The ramp's cross term: per cell the averages of sin^2(pi u (N+1)), cos^2 and sin cos
  // (ramp_a_, ramp_b_, ramp_g_) and per cell and point the averages of h's two slow factors
  // (ramp_p_, ramp_q_: sin(pi u M_i) sin(pi u M_j) = a p p + b q q - g (p q + q p) with the
  // 2 sin^2(pi m u) / (M m sin^2(pi u)) envelope folded into p and q), built on first use.
  mutable Eigen::VectorXd ramp_a_, ramp_b_, ramp_g_;
  mutable Eigen::MatrixXd ramp_p_, ramp_q_;
  mutable std::once_flag ramp_once_;
  mutable std::array<Eigen::MatrixXd, kNumTerms> ramp_pair_;  // Integral basis_k h_i h_j, k < R
  mutable std::array<std::once_flag, kNumTerms> ramp_pair_once_;
  void buildRampFilters() const;
  [[nodiscard]] Eigen::MatrixXd integrateRamp(const Eigen::VectorXd& weight) const;
  [[nodiscard]] const Eigen::MatrixXd& rampPair(int k) const;
  [[nodiscard]] Eigen::VectorXd rampFilterAt(double u) const;  // h_i(u) at one frequency
};

}  // namespace allanite

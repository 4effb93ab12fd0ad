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
  Eigen::VectorXd u_, du_;       // frequency cells: centres and widths (cycles per sample)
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
};

}  // namespace allanite

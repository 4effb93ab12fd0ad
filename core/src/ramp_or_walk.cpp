// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/ramp_or_walk.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace allanite {

BlockMeans blockMeans(std::span<const double> phase, double tau0, int count) {
  BlockMeans out;
  const auto n = static_cast<std::int64_t>(phase.size()) - 1;  // increments
  if (count < 1 || !(tau0 > 0.0) || n < count) return out;
  out.length = n / count;
  out.tau0 = tau0;
  out.means.resize(static_cast<std::size_t>(count));
  const double scale = 1.0 / (static_cast<double>(out.length) * tau0);
  for (int i = 0; i < count; ++i) {
    const std::int64_t a = i * out.length;
    out.means[static_cast<std::size_t>(i)] = (phase[static_cast<std::size_t>(a + out.length)] - phase[static_cast<std::size_t>(a)]) * scale;
  }
  return out;
}

double stationaryPhaseStructure(const NoiseModel& model, double s) {
  if (!(s > 0.0)) return 0.0;
  const auto coef = [&](Term t) { return model.isEnabled(t) ? model.coefficient(t) : 0.0; };
  const double q = coef(Term::Q), n = coef(Term::N), b = coef(Term::B);
  double d = 2.0 * q * q + n * n * s - b * b / std::numbers::pi * s * s * std::log(s);
  for (const auto& g : model.markovTerms()) {
    if (!(g.sigma > 0.0) || !(g.correlation > 0.0)) continue;
    const double x = s / g.correlation;
    d += 2.0 * g.sigma * g.sigma * g.correlation * g.correlation * (x + std::expm1(-x));
  }
  if (model.sinusoid && model.sinusoid->frequency > 0.0) {
    const double w = 2.0 * std::numbers::pi * model.sinusoid->frequency;
    const double h = std::sin(0.5 * w * s);
    d += 2.0 * model.sinusoid->amplitude * model.sinusoid->amplitude * h * h / (w * w);
  }
  return d;
}

namespace {

// Covariance of the differences of consecutive block means from a variogram V(0..n):
// Cov(d_i, d_j) = (V(|l+1|) + V(|l-1|) - 2 V(|l|)) / 2, l = i - j.
Eigen::MatrixXd differenceCovariance(const Eigen::VectorXd& v, int n) {
  const auto at = [&](int k) { return v(std::abs(k)); };
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int l = i - j;
      c(i, j) = 0.5 * (at(l + 1) + at(l - 1) - 2.0 * at(l));
    }
  return c;
}

// The variogram of block means of length tau from the stationary terms of `model`.
Eigen::VectorXd stationaryVariogram(const NoiseModel& model, double tau, int n) {
  Eigen::VectorXd d(n + 2);  // D(k tau), k = 0 .. n + 1
  for (int k = 0; k <= n + 1; ++k) d(k) = stationaryPhaseStructure(model, k * tau);
  Eigen::VectorXd v(n + 1);
  v(0) = 0.0;
  for (int k = 1; k <= n; ++k) v(k) = (2.0 * d(1) + 2.0 * d(k) - d(k + 1) - d(k - 1)) / (tau * tau);
  return v;
}

// -2 ln L of d ~ N(mu, c) up to the constant n ln 2 pi; NaN when c is not positive definite.
double deviance(const Eigen::VectorXd& d, const Eigen::VectorXd& mu, const Eigen::MatrixXd& c) {
  Eigen::LLT<Eigen::MatrixXd> llt(c);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd r = d - mu;
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return r.dot(llt.solve(r)) + log_det;
}

}  // namespace

std::optional<RampOrWalk> rampOrWalk(const BlockMeans& blocks, const NoiseModel& walk, const NoiseModel& ramp) {
  const int count = static_cast<int>(blocks.means.size());
  if (count < 8 || blocks.length < 1 || !(blocks.tau0 > 0.0)) return std::nullopt;
  const int n = count - 1;
  const double tau = static_cast<double>(blocks.length) * blocks.tau0;
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = blocks.means[static_cast<std::size_t>(i + 1)] - blocks.means[static_cast<std::size_t>(i)];

  // The walk: its other terms' covariance plus K^2 times the unit walk's, K^2 by golden section on
  // ln K^2 around the Allan fit's value (and K = 0 as a candidate).
  const Eigen::MatrixXd c_other = differenceCovariance(stationaryVariogram(walk, tau, n), n);
  Eigen::VectorXd unit(n + 1);
  unit(0) = 0.0;
  for (int k = 1; k <= n; ++k) unit(k) = tau * (k - 1.0 / 3.0);
  const Eigen::MatrixXd c_walk = differenceCovariance(unit, n);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  // Not positive definite (e.g. a walk model with no stationary term at K -> 0) reads as worst.
  const auto walkDeviance = [&](double k2) {
    const double v = deviance(d, zero, c_other + k2 * c_walk);
    return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  };
  const double k_fit = walk.isEnabled(Term::K) ? walk.coefficient(Term::K) : 0.0;
  // The scale of K^2 the record can see: the variance of the differences over the walk's unit.
  const double k2_scale = k_fit > 0.0 ? k_fit * k_fit : d.squaredNorm() / (n * tau);
  double lo = std::log(k2_scale) - 14.0, hi = std::log(k2_scale) + 7.0;
  constexpr double kGolden = 0.6180339887498949;
  double a = hi - kGolden * (hi - lo), b = lo + kGolden * (hi - lo);
  double fa = walkDeviance(std::exp(a)), fb = walkDeviance(std::exp(b));
  for (int it = 0; it < 60 && hi - lo > 1e-4; ++it) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - kGolden * (hi - lo);
      fa = walkDeviance(std::exp(a));
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + kGolden * (hi - lo);
      fb = walkDeviance(std::exp(b));
    }
  }
  double k2 = std::exp(0.5 * (lo + hi));
  double best_walk = walkDeviance(k2);
  if (const double none = walkDeviance(0.0); none < best_walk || !std::isfinite(best_walk)) {
    best_walk = none;
    k2 = 0.0;
  }

  // The ramp: mean R tau in every difference, R by generalised least squares.
  const Eigen::MatrixXd c_ramp = differenceCovariance(stationaryVariogram(ramp, tau, n), n);
  Eigen::LLT<Eigen::MatrixXd> llt(c_ramp);
  if (llt.info() != Eigen::Success || !std::isfinite(best_walk)) return std::nullopt;
  const Eigen::VectorXd ones = Eigen::VectorXd::Constant(n, tau);
  const Eigen::VectorXd w = llt.solve(ones);
  const double r = w.dot(d) / w.dot(ones);
  const double best_ramp = deviance(d, r * ones, c_ramp);
  if (!std::isfinite(best_ramp)) return std::nullopt;

  RampOrWalk out;
  out.deviance_difference = best_walk - best_ramp;
  out.walk_k = std::sqrt(k2);
  out.ramp_r = r;
  out.blocks = count;
  out.block_tau = tau;
  return out;
}

}  // namespace allanite

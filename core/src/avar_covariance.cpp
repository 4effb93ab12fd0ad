// SPDX-License-Identifier: GPL-3.0-or-later
// Asymptotic covariance of overlapping Allan variances across tau (see avar_covariance.hpp).
#include "allanite/avar_covariance.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>

namespace allanite {
namespace {

constexpr double kPi = std::numbers::pi;
// Log step of the frequency cells. Inside a cell the sin^4(pi m u) factor is averaged exactly,
// the envelope 1/sin^2(pi u) and the spectrum are taken at the cell centre; a product of two
// cell averages equals the average of the product while at least one of the two factors is
// resolved (the first ~1/(4 kStep) lobes of each filter), which holds where the integrals of
// every power-law term but white phase get their weight.
constexpr double kStep = 0.006;

// Exact mean of cos(k x) (sin(k x)) over x in [xa, xb], stable when the interval is short.
double meanCos(double k, double xa, double xb) {
  const double h = 0.5 * k * (xb - xa);
  if (h < 1e-8) return std::cos(0.5 * k * (xa + xb));
  return std::cos(0.5 * k * (xa + xb)) * std::sin(h) / h;
}
double meanSin(double k, double xa, double xb) {
  const double h = 0.5 * k * (xb - xa);
  if (h < 1e-8) return std::sin(0.5 * k * (xa + xb));
  return std::sin(0.5 * k * (xa + xb)) * std::sin(h) / h;
}

int pairIndex(int k, int l) {
  if (k > l) std::swap(k, l);
  return k * kNumTerms - k * (k - 1) / 2 + (l - k);
}

// Per-sample two-sided spectrum (variance per cycle per sample) of each term with unit
// coefficient, the discrete-time forms whose overlapping AVAR is the IEEE 952 basis:
// Q white phase differenced (3/tau^2), N white (1/tau), B flicker, K random walk (tau/3),
// R is the deterministic ramp R t (as simulated and in IEEE 952's tau^2/2): its estimate has no
// variance of its own, so it has no spectrum here.
double basisSpectrum(int term, double u, double tau0) {
  const double s = std::sin(kPi * u);
  switch (term) {
    case 0: return 4.0 * s * s / (tau0 * tau0);
    case 1: return 1.0 / tau0;
    case 2: return 1.0 / (2.0 * s);
    case 3: return tau0 / (4.0 * s * s);
    default: return 0.0;
  }
}

}  // namespace

AvarCovariance::AvarCovariance(std::span<const std::int64_t> m, std::int64_t samples, double tau0)
    : m_(m.begin(), m.end()), samples_(samples), tau0_(tau0) {
  const auto n = static_cast<Eigen::Index>(m_.size());
  const double u_lo = 1.0 / (16.0 * static_cast<double>(std::max<std::int64_t>(samples, 2)));
  const auto cells = static_cast<Eigen::Index>(std::ceil(std::log(0.5 / u_lo) / kStep)) + 1;
  u_.resize(cells);
  du_.resize(cells);
  Eigen::VectorXd lo(cells), hi(cells);
  // One cell [0, u_lo], then log-spaced cells up to 1/2.
  lo(0) = 0.0;
  hi(0) = u_lo;
  for (Eigen::Index c = 1; c < cells; ++c) {
    lo(c) = u_lo * std::pow(0.5 / u_lo, static_cast<double>(c - 1) / static_cast<double>(cells - 1));
    hi(c) = u_lo * std::pow(0.5 / u_lo, static_cast<double>(c) / static_cast<double>(cells - 1));
  }
  for (Eigen::Index c = 0; c < cells; ++c) {
    u_(c) = c == 0 ? 0.5 * u_lo : std::sqrt(lo(c) * hi(c));
    du_(c) = hi(c) - lo(c);
  }
  lo_ = lo;
  gain_.resize(cells, n);
  gain2_.resize(cells, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double mi = static_cast<double>(std::max<std::int64_t>(m_[static_cast<std::size_t>(i)], 1));
    for (Eigen::Index c = 0; c < cells; ++c) {
      const double xa = kPi * mi * lo(c), xb = kPi * mi * hi(c);
      double s4, s8;
      if (xb - xa < 0.05) {
        // Resolved: the value at the centre (the cosine expansion below would cancel to noise
        // for small x).
        const double sx = std::sin(kPi * mi * u_(c));
        s4 = std::pow(sx, 4);
        s8 = s4 * s4;
      } else {
        // sin^4 x = (3 - 4 cos 2x + cos 4x) / 8;
        // sin^8 x = (35 - 56 cos 2x + 28 cos 4x - 8 cos 6x + cos 8x) / 128, averaged exactly.
        s4 = (3.0 - 4.0 * meanCos(2, xa, xb) + meanCos(4, xa, xb)) / 8.0;
        s8 = (35.0 - 56.0 * meanCos(2, xa, xb) + 28.0 * meanCos(4, xa, xb) - 8.0 * meanCos(6, xa, xb) +
              meanCos(8, xa, xb)) / 128.0;
      }
      const double sp = std::sin(kPi * u_(c));
      const double env = 2.0 / (mi * mi * sp * sp);
      gain_(c, i) = env * std::max(s4, 0.0);
      gain2_(c, i) = env * env * std::max(s8, 0.0);
    }
  }
  inv_m_.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      // Of the M_i x M_j products only min(M) lag sums are complete: 1/max(M) (and a min-kernel,
      // so the Schur product with the integrals stays positive definite).
      const auto M = std::max<std::int64_t>(1, samples - 2 * std::min(m_[static_cast<std::size_t>(i)],
                                                                       m_[static_cast<std::size_t>(j)]) + 1);
      inv_m_(i, j) = 1.0 / static_cast<double>(M);
    }
  for (int k = 0; k < kNumTerms; ++k) {
    basis_[static_cast<std::size_t>(k)].resize(cells);
    for (Eigen::Index c = 0; c < cells; ++c) basis_[static_cast<std::size_t>(k)](c) = basisSpectrum(k, u_(c), tau0);
  }
}

const Eigen::MatrixXd& AvarCovariance::pair(int k, int l) const {
  // Built on first use (thread-safe): a fit of N, B, K needs 6 of the 15 pair integrals, and
  // each costs F n^2 / 2 multiply-adds (~15 ms for 100 points of a 3 h log at 100 Hz).
  const auto idx = static_cast<std::size_t>(pairIndex(k, l));
  std::call_once(pair_once_[idx], [&] {
    const Eigen::VectorXd w = (2.0 * du_.array() * basis_[static_cast<std::size_t>(std::min(k, l))].array() *
                               basis_[static_cast<std::size_t>(std::max(k, l))].array()).matrix();
    pair_[idx] = integrate(w);
  });
  return pair_[idx];
}

Eigen::MatrixXd AvarCovariance::integrate(const Eigen::VectorXd& weight) const {
  // The F x n weighted gains (a few MB for a long record) in a buffer of this thread, reused:
  // a fresh one per call costs its page faults (every GLS step of a Gauss-Markov fit calls this).
  thread_local Eigen::MatrixXd gw;
  gw.resize(gain_.rows(), gain_.cols());
  gw.noalias() = weight.cwiseMax(0.0).cwiseSqrt().asDiagonal() * gain_;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(size(), size());
  P.selfadjointView<Eigen::Lower>().rankUpdate(gw.transpose());
  Eigen::MatrixXd full = P.selfadjointView<Eigen::Lower>();
  full.diagonal() = gain2_.transpose() * weight.cwiseMax(0.0);
  return full;
}

Eigen::VectorXd AvarCovariance::extraSpectrum(const NoiseModel& model) const {
  // Every Gauss-Markov term (GM1..GM3), each a first-order AR process of the samples with
  // phi = exp(-tau0/T). A sinusoid is a line, not a density: covariance() adds its cross term.
  Eigen::VectorXd s = Eigen::VectorXd::Zero(u_.size());
  for (const GaussMarkov& gm : model.markovTerms()) {
    if (!(gm.sigma > 0.0 && gm.correlation > 0.0)) continue;
    const double sig2 = gm.sigma * gm.sigma;
    const double phi = std::exp(-tau0_ / gm.correlation);
    for (Eigen::Index c = 0; c < u_.size(); ++c)
      s(c) += sig2 * (1.0 - phi * phi) / (1.0 - 2.0 * phi * std::cos(2.0 * kPi * u_(c)) + phi * phi);
  }
  return s;
}

Eigen::MatrixXd AvarCovariance::covariance(const NoiseModel& model) const {
  std::array<double, kNumTerms> c2{};
  for (int k = 0; k < kNumTerms; ++k)
    if (model.isEnabled(static_cast<Term>(k))) c2[static_cast<std::size_t>(k)] = model.coefficient(static_cast<Term>(k)) *
                                                                                  model.coefficient(static_cast<Term>(k));
  Eigen::MatrixXd I = Eigen::MatrixXd::Zero(size(), size());
  for (int k = 0; k < kNumTerms; ++k)
    for (int l = k; l < kNumTerms; ++l) {
      const double f = c2[static_cast<std::size_t>(k)] * c2[static_cast<std::size_t>(l)] * (k == l ? 1.0 : 2.0);
      // R (a deterministic ramp) has no spectrum: its pairs are zero.
      if (f > 0.0 && k != termIndex(Term::R) && l != termIndex(Term::R)) I += f * pair(k, l);
    }
  const Eigen::VectorXd extra = extraSpectrum(model);
  if (extra.any()) {
    Eigen::VectorXd pl = Eigen::VectorXd::Zero(u_.size());
    for (int k = 0; k < kNumTerms; ++k) pl += c2[static_cast<std::size_t>(k)] * basis_[static_cast<std::size_t>(k)];
    I += integrate((2.0 * du_.array() * extra.array() * (2.0 * pl.array() + extra.array())).matrix());
  }
  if (model.sinusoid && model.sinusoid->amplitude > 0.0 && model.sinusoid->frequency > 0.0) {
    // A line of power A^2/2 at u0 = f tau0: S = S_c + (A^2/4)(delta(u - u0) + delta(u + u0)). The
    // square of the line is its own deterministic AVAR (no variance); the cross term with the
    // continuous spectrum S_c, 2 S_c S_line, integrates to A^2 S_c(u0) G_i(u0) G_j(u0): rank one.
    const double u0 = model.sinusoid->frequency * tau0_;
    if (u0 > 0.0 && u0 < 0.5) {
      const double sp = std::sin(kPi * u0);
      double sc = 0.0;
      for (int k = 0; k < kNumTerms; ++k) sc += c2[static_cast<std::size_t>(k)] * basisSpectrum(k, u0, tau0_);
      for (const GaussMarkov& gm : model.markovTerms()) {
        if (!(gm.sigma > 0.0 && gm.correlation > 0.0)) continue;
        const double phi = std::exp(-tau0_ / gm.correlation);
        sc += gm.sigma * gm.sigma * (1.0 - phi * phi) / (1.0 - 2.0 * phi * std::cos(2.0 * kPi * u0) + phi * phi);
      }
      Eigen::VectorXd g(size());
      for (Eigen::Index i = 0; i < size(); ++i) {
        const double mi = static_cast<double>(std::max<std::int64_t>(m_[static_cast<std::size_t>(i)], 1));
        g(i) = 2.0 * std::pow(std::sin(kPi * mi * u0), 4) / (mi * mi * sp * sp);
      }
      const double a2 = model.sinusoid->amplitude * model.sinusoid->amplitude;
      I.noalias() += (a2 * sc) * g * g.transpose();
    }
  }
  Eigen::MatrixXd C = (2.0 * I.array() * inv_m_.array()).matrix();
  const double R = model.isEnabled(Term::R) ? model.coefficient(Term::R) : 0.0;
  if (R != 0.0) {
    // The ramp's cross term R^2 tau_i tau_j Cov(e_i, e_j) (the class comment): the noise's
    // spectrum through the filters h_i h_j, the power-law part from cached integrals.
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(size(), size());
    for (int k = 0; k < kNumTerms; ++k)
      if (k != termIndex(Term::R) && c2[static_cast<std::size_t>(k)] > 0.0) E += c2[static_cast<std::size_t>(k)] * rampPair(k);
    if (extra.any()) E += integrateRamp((2.0 * du_.array() * extra.array()).matrix());
    if (model.sinusoid && model.sinusoid->amplitude > 0.0 && model.sinusoid->frequency * tau0_ < 0.5) {
      // The line A^2/4 at +-u0: (A^2/2) h_i(u0) h_j(u0).
      const Eigen::VectorXd h = rampFilterAt(model.sinusoid->frequency * tau0_);
      E.noalias() += 0.5 * model.sinusoid->amplitude * model.sinusoid->amplitude * h * h.transpose();
    }
    Eigen::VectorXd tau(size());
    for (Eigen::Index i = 0; i < size(); ++i) tau(i) = tau0_ * static_cast<double>(std::max<std::int64_t>(m_[static_cast<std::size_t>(i)], 1));
    C.noalias() += (R * R) * (tau.asDiagonal() * E * tau.asDiagonal());
  }
  return C;
}

void AvarCovariance::buildRampFilters() const {
  std::call_once(ramp_once_, [&] {
    const Eigen::Index cells = u_.size(), n = size();
    const double span = kPi * static_cast<double>(samples_ + 1);  // A = pi u (N + 1)
    ramp_a_.resize(cells);
    ramp_b_.resize(cells);
    ramp_g_.resize(cells);
    for (Eigen::Index c = 0; c < cells; ++c) {
      const double xa = span * lo_(c), xb = span * (lo_(c) + du_(c));
      // The first cell [0, u_lo] is linear, not logarithmic: there a red spectrum (K: 1/u^2)
      // and sin^2 A (~ A^2) vary together, so both are taken at the centre (their product is
      // nearly constant), not one averaged and the other at the centre (+33 % in that cell).
      if (c == 0 || xb - xa < 0.05) {
        const double s = std::sin(span * u_(c)), co = std::cos(span * u_(c));
        ramp_a_(c) = s * s;
        ramp_b_(c) = co * co;
        ramp_g_(c) = s * co;
      } else {  // sin^2 A = (1 - cos 2A) / 2, cos^2 A = (1 + cos 2A) / 2, sin A cos A = sin 2A / 2
        const double c2a = meanCos(2, xa, xb);
        ramp_a_(c) = 0.5 * (1.0 - c2a);
        ramp_b_(c) = 0.5 * (1.0 + c2a);
        ramp_g_(c) = 0.5 * meanSin(2, xa, xb);
      }
    }
    ramp_p_.resize(cells, n);
    ramp_q_.resize(cells, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double mi = static_cast<double>(std::max<std::int64_t>(m_[static_cast<std::size_t>(i)], 1));
      const double Mi = static_cast<double>(std::max<std::int64_t>(1, samples_ - 2 * m_[static_cast<std::size_t>(i)] + 1));
      for (Eigen::Index c = 0; c < cells; ++c) {
        const double xa = kPi * mi * lo_(c), xb = kPi * mi * (lo_(c) + du_(c));
        double p, q;  // averages of sin^2 x cos 2x and sin^2 x sin 2x, x = pi m u
        if (xb - xa < 0.05) {
          const double x = kPi * mi * u_(c), s = std::sin(x);
          p = s * s * std::cos(2.0 * x);
          q = s * s * std::sin(2.0 * x);
        } else {  // sin^2 x cos 2x = cos 2x / 2 - 1/4 - cos 4x / 4; sin^2 x sin 2x = sin 2x / 2 - sin 4x / 4
          p = 0.5 * meanCos(2, xa, xb) - 0.25 - 0.25 * meanCos(4, xa, xb);
          q = 0.5 * meanSin(2, xa, xb) - 0.25 * meanSin(4, xa, xb);
        }
        const double sp = std::sin(kPi * u_(c));
        const double env = 2.0 / (Mi * mi * sp * sp);
        ramp_p_(c, i) = env * p;
        ramp_q_(c, i) = env * q;
      }
    }
  });
}

Eigen::MatrixXd AvarCovariance::integrateRamp(const Eigen::VectorXd& weight) const {
  buildRampFilters();
  // Integral S h_i h_j = sum over cells of w (a p_i p_j + b q_i q_j - g (p_i q_j + q_i p_j)).
  // One F x n buffer of this thread for the weighted filters, reused (as in integrate(): a GM
  // model with R calls this every GLS step, and a fresh buffer costs its page faults).
  const Eigen::VectorXd w = weight.cwiseMax(0.0);
  thread_local Eigen::MatrixXd weighted;
  weighted.resize(ramp_p_.rows(), ramp_p_.cols());
  weighted.noalias() = (w.array() * ramp_a_.array()).matrix().asDiagonal() * ramp_p_;
  Eigen::MatrixXd E = ramp_p_.transpose() * weighted;
  weighted.noalias() = (w.array() * ramp_b_.array()).matrix().asDiagonal() * ramp_q_;
  E.noalias() += ramp_q_.transpose() * weighted;
  weighted.noalias() = (w.array() * ramp_g_.array()).matrix().asDiagonal() * ramp_p_;
  const Eigen::MatrixXd cross = ramp_q_.transpose() * weighted;
  E -= cross + cross.transpose();
  return E;
}

const Eigen::MatrixXd& AvarCovariance::rampPair(int k) const {
  const auto idx = static_cast<std::size_t>(k);
  std::call_once(ramp_pair_once_[idx], [&] {
    ramp_pair_[idx] = integrateRamp((2.0 * du_.array() * basis_[idx].array()).matrix());
  });
  return ramp_pair_[idx];
}

Eigen::VectorXd AvarCovariance::rampFilterAt(double u) const {
  Eigen::VectorXd h(size());
  const double sp = std::sin(kPi * u);
  for (Eigen::Index i = 0; i < size(); ++i) {
    const double mi = static_cast<double>(std::max<std::int64_t>(m_[static_cast<std::size_t>(i)], 1));
    const double Mi = static_cast<double>(std::max<std::int64_t>(1, samples_ - 2 * m_[static_cast<std::size_t>(i)] + 1));
    const double s = std::sin(kPi * mi * u);
    h(i) = 2.0 * std::sin(kPi * u * Mi) * s * s / (Mi * mi * sp * sp);
  }
  return h;
}

Eigen::VectorXd AvarCovariance::avar(const NoiseModel& model) const {
  Eigen::VectorXd s = extraSpectrum(model);
  for (int k = 0; k < kNumTerms; ++k)
    if (model.isEnabled(static_cast<Term>(k)))
      s += model.coefficient(static_cast<Term>(k)) * model.coefficient(static_cast<Term>(k)) *
           basis_[static_cast<std::size_t>(k)];
  return gain_.transpose() * (2.0 * du_.array() * s.array()).matrix();
}

std::shared_ptr<const AvarCovariance> AvarCovariance::cached(std::span<const std::int64_t> m, std::int64_t samples,
                                                             double tau0) {
  struct Entry {
    std::vector<std::int64_t> m;
    std::int64_t samples;
    double tau0;
    std::shared_ptr<const AvarCovariance> value;
  };
  static std::mutex mutex;
  static std::vector<Entry> entries;  // most recent last
  constexpr std::size_t kKeep = 6;
  {
    std::lock_guard lock(mutex);
    for (auto it = entries.begin(); it != entries.end(); ++it)
      if (it->samples == samples && it->tau0 == tau0 && std::equal(it->m.begin(), it->m.end(), m.begin(), m.end())) {
        Entry e = *it;
        entries.erase(it);
        entries.push_back(e);
        return e.value;
      }
  }
  // Built outside the lock: two threads may build the same structure once each, never block.
  auto value = std::make_shared<const AvarCovariance>(m, samples, tau0);
  std::lock_guard lock(mutex);
  entries.push_back({std::vector<std::int64_t>(m.begin(), m.end()), samples, tau0, value});
  if (entries.size() > kKeep) entries.erase(entries.begin());
  return value;
}

}  // namespace allanite

// The asymptotic covariance of overlapping Allan variances against Monte Carlo and the IEEE 952
// basis functions.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "allanite/avar_covariance.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"

namespace allanite {
namespace {

// The spectral integral reproduces each noise term's Allan variance (3/tau^2, 1/tau, 2 ln2/pi,
// tau/3) away from the shortest tau, where the discrete filters differ from the continuous ones.
// The ramp R is deterministic: no spectrum, no variance of its own.
TEST(AvarCovariance, SpectraGiveTheIeeeBasis) {
  const std::vector<std::int64_t> m{4, 16, 64, 256, 1024};
  const double tau0 = 0.01;
  const AvarCovariance cov(m, 1 << 20, tau0);
  for (Term t : {Term::Q, Term::N, Term::B, Term::K}) {
    NoiseModel model = makeNoiseModel(0, 0, 0, 0, 0);
    model.set(t, 1.0);
    const Eigen::VectorXd a = cov.avar(model);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double tau = static_cast<double>(m[i]) * tau0;
      // White phase and flicker converge slowly in m (log terms); the rest within 2 %.
      const double tol = t == Term::B ? 0.06 : (t == Term::K && m[i] < 16 ? 0.04 : 0.01);
      EXPECT_NEAR(a(static_cast<Eigen::Index>(i)) / termBasis(t, tau), 1.0, tol) << termName(t) << " m " << m[i];
    }
  }
  NoiseModel ramp = makeNoiseModel(0, 0, 0, 0, 1.0);
  EXPECT_EQ(cov.covariance(ramp).norm(), 0.0);
}

struct MonteCarlo {
  Eigen::MatrixXd cov;
  Eigen::VectorXd mean;
};

// Sample covariance of the overlapping AVAR over `records` simulated series (alpha 0 white,
// 2 random walk, 1 flicker; unit-variance innovations, tau0 = 1).
// OADEV at the cluster sizes m (tau0 = 1), without intervals, on one thread.
StatOptions oadevAt(const std::vector<std::int64_t>& m) {
  StatOptions so;
  so.stat = Statistic::Oadev;
  so.grid.kind = TauGridKind::Explicit;
  for (auto k : m) so.grid.taus.push_back(static_cast<double>(k));
  so.ci_level = 0.0;
  so.threads = 1;
  return so;
}

// Sample mean and covariance of the overlapping AVAR over `records` series of unit white noise
// from `gen`, each shaped in place by `shape(series, record)` (a filter, a deterministic signal).
MonteCarlo monteCarlo(const std::vector<std::int64_t>& m, std::int64_t samples, int records, NormalGenerator gen,
                      const std::function<void(std::vector<double>&, int)>& shape) {
  const auto n = static_cast<Eigen::Index>(m.size());
  Eigen::MatrixXd x(records, n);
  const StatOptions so = oadevAt(m);
  Axis axis;
  axis.tau0 = 1.0;
  axis.data.resize(static_cast<std::size_t>(samples));
  for (int r = 0; r < records; ++r) {
    gen.fill(axis.data);
    shape(axis.data, r);
    auto c = computeStatistic(axis, so);
    EXPECT_TRUE(c.ok());
    EXPECT_EQ(c->size(), m.size());
    for (Eigen::Index i = 0; i < n; ++i) x(r, i) = (*c)[static_cast<std::size_t>(i)].dev * (*c)[static_cast<std::size_t>(i)].dev;
  }
  MonteCarlo out;
  out.mean = x.colwise().mean();
  const Eigen::MatrixXd d = x.rowwise() - out.mean.transpose();
  out.cov = d.transpose() * d / (records - 1.0);
  return out;
}

// Kasdin noise: alpha 0 white, 1 flicker, 2 random walk.
MonteCarlo simulate(double alpha, const std::vector<std::int64_t>& m, std::int64_t samples, int records) {
  return monteCarlo(m, samples, records, NormalGenerator(4242, static_cast<std::uint64_t>(alpha * 10)),
                    [alpha](std::vector<double>& v, int) {
                      if (alpha > 0.0) kasdinFilter(alpha, v);
                    });
}

void compare(double alpha, Term term, double coef) {
  const std::vector<std::int64_t> m{1, 4, 8, 10, 32, 100};
  const std::int64_t samples = 20000;
  const int records = 600;
  const MonteCarlo mc = simulate(alpha, m, samples, records);
  NoiseModel model = makeNoiseModel(0, 0, 0, 0, 0);
  model.set(term, coef);
  const AvarCovariance ac(m, samples, 1.0);
  const Eigen::MatrixXd C = ac.covariance(model);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto a = static_cast<Eigen::Index>(i);
    // The sample variance of a variance over 600 records is known to ~ sqrt(2/600) ~ 6 %
    // (heavier tails at the longest tau: 25 %).
    EXPECT_NEAR(C(a, a) / mc.cov(a, a), 1.0, m[i] >= 100 ? 0.25 : 0.15) << termName(term) << " var m " << m[i];
    for (std::size_t j = i + 1; j < m.size(); ++j) {
      const auto b = static_cast<Eigen::Index>(j);
      const double rho = C(a, b) / std::sqrt(C(a, a) * C(b, b));
      const double rho_mc = mc.cov(a, b) / std::sqrt(mc.cov(a, a) * mc.cov(b, b));
      EXPECT_NEAR(rho, rho_mc, 0.08) << termName(term) << " corr m " << m[i] << "," << m[j];
    }
  }
}

TEST(AvarCovariance, WhiteNoiseMatchesMonteCarlo) { compare(0.0, Term::N, 1.0); }
// A random walk with unit innovations has K^2 tau0 = 1.
TEST(AvarCovariance, RandomWalkMatchesMonteCarlo) { compare(2.0, Term::K, 1.0); }
// Kasdin flicker with unit innovations: two-sided PSD 1/(2 sin(pi u)) = B^2/(2 sin(pi u)), B = 1.
TEST(AvarCovariance, FlickerMatchesMonteCarlo) { compare(1.0, Term::B, 1.0); }

TEST(AvarCovariance, NeighboursOfADenseGridAreStronglyCorrelated) {
  // fit-uncertainty.md: white noise, m = 8 and 10 correlate at 0.920.
  const std::vector<std::int64_t> m{8, 10};
  const AvarCovariance ac(m, 20000, 1.0);
  const Eigen::MatrixXd C = ac.covariance(makeNoiseModel(0, 1, 0, 0, 0));
  EXPECT_NEAR(C(0, 1) / std::sqrt(C(0, 0) * C(1, 1)), 0.920, 0.01);
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

// The covariance sees every Gauss-Markov term: GM2 and GM3 (more_markov) add to it as GM1 does, and
// a model with GM1 and GM2 equals the one with the same two processes in the other order.
TEST(AvarCovariance, EveryGaussMarkovTermAddsToTheCovariance) {
  const std::vector<std::int64_t> m{1, 4, 16, 64};
  const AvarCovariance ac(m, 20000, 0.01);
  const NoiseModel white = makeNoiseModel(0, 1e-3, 0, 0, 0);
  NoiseModel gm1 = white, gm2 = white, both = white, swapped = white;
  // A Gauss-Markov term as strong as the white noise per sample (sigma^2 = N^2 / tau0).
  gm1.gauss_markov = GaussMarkov{1e-2, 0.1};
  gm2.more_markov = {GaussMarkov{1e-2, 0.1}};
  both.gauss_markov = GaussMarkov{1e-2, 0.1};
  both.more_markov = {GaussMarkov{1e-3, 2.0}};
  swapped.gauss_markov = GaussMarkov{1e-3, 2.0};
  swapped.more_markov = {GaussMarkov{1e-2, 0.1}};
  const Eigen::MatrixXd c0 = ac.covariance(white), c1 = ac.covariance(gm1), c2 = ac.covariance(gm2);
  EXPECT_GT((c2 - c0).norm(), 0.5 * c0.norm()) << "GM2 left out of the covariance";
  // The discrete AR(1) spectrum against the continuous-time formula: a few % apart at m = 1.
  const Eigen::VectorXd a2 = ac.avar(gm2);
  for (std::size_t i = 0; i < m.size(); ++i)
    EXPECT_NEAR(a2(static_cast<Eigen::Index>(i)), gm2.avar(0.01 * static_cast<double>(m[i])),
                0.05 * gm2.avar(0.01 * static_cast<double>(m[i])))
        << "m=" << m[i];
  EXPECT_LT((c2 - c1).norm(), 1e-12 * c1.norm());
  EXPECT_LT((ac.covariance(both) - ac.covariance(swapped)).norm(), 1e-12 * ac.covariance(both).norm());
}

// A sinusoid in white noise: the line's cross term with the white spectrum dominates the variance
// of the estimates near the AVAR peak (tau = 0.371/f), many times the white noise's own; Monte
// Carlo with a random phase per record.
TEST(AvarCovariance, ASinusoidInWhiteNoiseMatchesMonteCarlo) {
  const std::vector<std::int64_t> m{2, 4, 8, 12, 16, 32};
  const std::int64_t samples = 20000;
  const int records = 600;
  const double amplitude = 2.0, frequency = 0.03;  // tau0 = 1: a period of 33 samples
  const MonteCarlo mcs = monteCarlo(m, samples, records, NormalGenerator(777, 3), [&](std::vector<double>& v, int r) {
    const double phase = 2.0 * std::numbers::pi * (r + 0.5) / records;
    for (std::size_t k = 0; k < v.size(); ++k) v[k] += amplitude * std::sin(2.0 * std::numbers::pi * frequency * static_cast<double>(k) + phase);
  });
  const auto n = static_cast<Eigen::Index>(m.size());
  const Eigen::VectorXd& mean = mcs.mean;
  const Eigen::MatrixXd& mc = mcs.cov;
  NoiseModel model = makeNoiseModel(0, 1.0, 0, 0, 0);
  const AvarCovariance ac(m, samples, 1.0);
  const Eigen::MatrixXd white = ac.covariance(model);
  model.sinusoid = Sinusoid{amplitude, frequency};
  const Eigen::MatrixXd C = ac.covariance(model);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tau = static_cast<double>(m[static_cast<std::size_t>(i)]);
    EXPECT_NEAR(mean(i) / model.avar(tau), 1.0, 0.05) << "mean m " << tau;
    EXPECT_NEAR(C(i, i) / mc(i, i), 1.0, 0.2) << "var m " << tau;
  }
  // At the peak the white noise alone would say a few % of the variance.
  EXPECT_GT(C(3, 3), 10.0 * white(3, 3));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      EXPECT_NEAR(C(i, j) / std::sqrt(C(i, i) * C(j, j)), mc(i, j) / std::sqrt(mc(i, i) * mc(j, j)), 0.1)
          << "corr m " << m[static_cast<std::size_t>(i)] << "," << m[static_cast<std::size_t>(j)];
}

// The weights of e_m, the mean of the overlapping differences (ybar_{j+m} - ybar_j) / M of a
// series of N samples, by the definition (a difference array per cluster).
std::vector<double> meanDifferenceWeights(std::int64_t m, std::int64_t samples) {
  const std::int64_t M = samples - 2 * m + 1;
  std::vector<double> d(static_cast<std::size_t>(samples + 1), 0.0);
  const double w = 1.0 / (static_cast<double>(m) * static_cast<double>(M));
  for (std::int64_t j = 0; j < M; ++j) {
    d[static_cast<std::size_t>(j + m)] += w;  // + on [j + m, j + 2m - 1]
    d[static_cast<std::size_t>(j + 2 * m)] -= w;
    d[static_cast<std::size_t>(j)] -= w;  // - on [j, j + m - 1]
    d[static_cast<std::size_t>(j + m)] += w;
  }
  std::vector<double> out(static_cast<std::size_t>(samples));
  double run = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = run += d[k];
  return out;
}

// The ramp's cross term against the exact covariance of the noise's mean differences: a ramp
// adds R tau_i e_i to each estimate, so Cov = R^2 tau_i tau_j Cov(e_i, e_j), which for white
// noise is sum_k w_i(k) w_j(k) and for a random walk (unit innovations) the same sum over the
// weights' tail sums. Up to the longest cluster whose two end windows still do not overlap.
TEST(AvarCovariance, ARampsCrossTermIsExactForWhiteNoiseAndARandomWalk) {
  const std::int64_t samples = 20000;
  const std::vector<std::int64_t> m{1, 3, 10, 40, 200, 1000, 2500, 4000, 5000};
  const AvarCovariance ac(m, samples, 1.0);
  std::vector<std::vector<double>> w, tail;
  for (auto k : m) {
    w.push_back(meanDifferenceWeights(k, samples));
    std::vector<double> t(w.back().size());
    double run = 0.0;
    for (std::size_t l = t.size(); l-- > 0;) t[l] = run += w.back()[l];
    tail.push_back(std::move(t));
  }
  for (Term noise : {Term::N, Term::K}) {
    NoiseModel without = makeNoiseModel(0, 0, 0, 0, 0), with = without;
    without.set(noise, 1.0);
    with.set(noise, 1.0);
    with.set(Term::R, 1.0);
    const Eigen::MatrixXd cross = ac.covariance(with) - ac.covariance(without);
    const auto& v = noise == Term::N ? w : tail;
    for (std::size_t i = 0; i < m.size(); ++i)
      for (std::size_t j = i; j < m.size(); ++j) {
        double exact = 0.0;
        for (std::size_t k = 0; k < v[i].size(); ++k) exact += v[i][k] * v[j][k];
        exact *= static_cast<double>(m[i] * m[j]);  // tau_i tau_j with tau0 = 1, R = 1
        const double scale = std::sqrt(std::abs(cross(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) *
                                                cross(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j))));
        EXPECT_NEAR(cross(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)), exact, 0.01 * scale)
            << termName(noise) << " m " << m[i] << "," << m[j];
      }
  }
}

// A ramp in white noise, Monte Carlo: at long tau the cross term is the estimates' variance,
// and the model without it would call the points almost exact.
TEST(AvarCovariance, ARampInWhiteNoiseMatchesMonteCarlo) {
  const std::vector<std::int64_t> m{10, 100, 1000, 2000, 4000};
  const std::int64_t samples = 20000;
  const int records = 600;
  const double slope = 2e-4;  // per sample: R tau = 0.8 at m = 4000, the noise's sd 1
  const MonteCarlo mcs = monteCarlo(m, samples, records, NormalGenerator(99, 5), [&](std::vector<double>& v, int) {
    for (std::size_t k = 0; k < v.size(); ++k) v[k] += slope * static_cast<double>(k);
  });
  const auto n = static_cast<Eigen::Index>(m.size());
  const Eigen::VectorXd& mean = mcs.mean;
  const Eigen::MatrixXd& mc = mcs.cov;
  const AvarCovariance ac(m, samples, 1.0);
  const NoiseModel model = makeNoiseModel(0, 1.0, 0, 0, slope);
  const Eigen::MatrixXd C = ac.covariance(model), white = ac.covariance(makeNoiseModel(0, 1.0, 0, 0, 0));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tau = static_cast<double>(m[static_cast<std::size_t>(i)]);
    EXPECT_NEAR(mean(i) / model.avar(tau), 1.0, 0.05) << "mean m " << tau;
    EXPECT_NEAR(C(i, i) / mc(i, i), 1.0, 0.2) << "var m " << tau;
  }
  EXPECT_GT(C(n - 1, n - 1), 10.0 * white(n - 1, n - 1));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      EXPECT_NEAR(C(i, j) / std::sqrt(C(i, i) * C(j, j)), mc(i, j) / std::sqrt(mc(i, i) * mc(j, j)), 0.1)
          << "corr m " << m[static_cast<std::size_t>(i)] << "," << m[static_cast<std::size_t>(j)];
}

TEST(AvarCovariance, CachedInstancesAreShared) {
  const std::vector<std::int64_t> m{1, 2, 4};
  auto a = AvarCovariance::cached(m, 1000, 0.1);
  auto b = AvarCovariance::cached(m, 1000, 0.1);
  auto c = AvarCovariance::cached(m, 1001, 0.1);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
}

}  // namespace
}  // namespace allanite

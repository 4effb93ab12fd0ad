// SPDX-License-Identifier: GPL-3.0-or-later
// Bias-estimation accuracy: eq. 11, numeric minimum, propagation, averaging time, and the
// Monte Carlo check of "Allan variance = variance of the averaging error".
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "allanite/bias.hpp"
#include "allanite/text_format.hpp"

using namespace allanite;

namespace {
NoiseModel nbk(double N, double B, double K) {
  NoiseModel m;
  m.enabled.fill(false);
  m.set(Term::N, N);
  m.set(Term::B, B);
  m.set(Term::K, K);
  return m;
}
constexpr double kFlicker = 2.0 * std::numbers::ln2 / std::numbers::pi;
}  // namespace

TEST(Bias, ClosedFormAgreesWithTheNumericMinimum) {
  const NoiseModel m = nbk(1e-3, 4e-4, 6e-6);
  auto a = biasAccuracy(m);
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(a->closed_form);
  EXPECT_NEAR(a->tau_opt, std::sqrt(3.0) * 1e-3 / 6e-6, 1e-9);
  EXPECT_NEAR(a->var_min, 2 * 1e-3 * 6e-6 / std::sqrt(3.0) + kFlicker * 16e-8, 1e-20);
  EXPECT_NEAR(a->sigma_min, std::sqrt(a->var_min), 1e-15);
  // The same model with an explicit zero R term goes the numeric way and must agree.
  NoiseModel m2 = m;
  m2.set(Term::R, 0.0);
  m2.set(Term::Q, 1e-12);
  auto b = biasAccuracy(m2);
  ASSERT_TRUE(b.ok());
  EXPECT_FALSE(b->closed_form);
  EXPECT_TRUE(b->has_minimum);
  EXPECT_NEAR(b->tau_opt / a->tau_opt, 1.0, 1e-6);
  EXPECT_NEAR(b->var_min / a->var_min, 1.0, 1e-9);
}

TEST(Bias, FiveTermMinimumIsAMinimum) {
  const NoiseModel m = makeNoiseModel(1e-4, 1e-3, 1e-4, 1e-5, 1e-7);
  auto a = biasAccuracy(m);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(a->has_minimum);
  EXPECT_LE(a->var_min, m.avar(a->tau_opt * 1.01));
  EXPECT_LE(a->var_min, m.avar(a->tau_opt / 1.01));
  EXPECT_NEAR(a->var_min, m.avar(a->tau_opt), 1e-12 * a->var_min);
}

TEST(Bias, NoRisingTermMeansNoMinimum) {
  NoiseModel m;
  m.enabled.fill(false);
  m.set(Term::N, 1e-3);
  m.set(Term::B, 2e-4);
  auto a = biasAccuracy(m);
  ASSERT_TRUE(a.ok());
  EXPECT_FALSE(a->has_minimum);
  EXPECT_TRUE(std::isinf(a->tau_opt));
  EXPECT_NEAR(a->var_min, kFlicker * 4e-8, 1e-20);  // the floor approached
  NoiseModel bad = m;
  bad.coef[termIndex(Term::N)] = -1.0;
  EXPECT_FALSE(biasAccuracy(bad).ok());
}

TEST(Bias, UncertaintiesPropagateFromTheCovariance) {
  const double N = 1e-3, B = 4e-4, K = 6e-6;
  const NoiseModel m = nbk(N, B, K);
  Eigen::Matrix<double, kNumFitParams, kNumFitParams> C = Eigen::Matrix<double, kNumFitParams, kNumFitParams>::Zero();
  const double sN = 1e-5, sB = 2e-5, sK = 5e-7;
  C(1, 1) = sN * sN;
  C(2, 2) = sB * sB;
  C(3, 3) = sK * sK;
  C(1, 3) = C(3, 1) = 0.3 * sN * sK;
  auto a = biasAccuracy(m, &C);
  ASSERT_TRUE(a.ok());
  // d tau/dN = sqrt3/K, d tau/dK = -sqrt3 N/K^2.
  const double gN = std::sqrt(3.0) / K, gK = -std::sqrt(3.0) * N / (K * K);
  const double var_tau = gN * gN * sN * sN + gK * gK * sK * sK + 2 * gN * gK * 0.3 * sN * sK;
  EXPECT_NEAR(a->tau_opt_sigma, std::sqrt(var_tau), 1e-9 * std::sqrt(var_tau));
  const double hN = 2 * K / std::sqrt(3.0), hK = 2 * N / std::sqrt(3.0), hB = 2 * kFlicker * B;
  const double var_v = hN * hN * sN * sN + hK * hK * sK * sK + hB * hB * sB * sB + 2 * hN * hK * 0.3 * sN * sK;
  EXPECT_NEAR(a->var_min_sigma, std::sqrt(var_v), 1e-9 * std::sqrt(var_v));
  EXPECT_NEAR(a->sigma_min_sigma, a->var_min_sigma / (2 * a->sigma_min), 1e-18);
  // The numeric path (with a negligible Q term) gives the same propagated sigma.
  NoiseModel m2 = m;
  m2.set(Term::Q, 1e-15);
  auto b = biasAccuracy(m2, &C);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b->tau_opt_sigma / a->tau_opt_sigma, 1.0, 1e-3);
  EXPECT_NEAR(b->var_min_sigma / a->var_min_sigma, 1.0, 1e-3);
}

TEST(Bias, AveragingTimeForATargetAccuracy) {
  const NoiseModel m = nbk(1e-3, 4e-4, 6e-6);
  auto a = biasAccuracy(m);
  // Reachable: the smallest tau with model(tau) <= eps^2.
  const double eps = 1.2 * a->sigma_min;
  auto t = averagingTimeFor(m, eps);
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE(t->reachable);
  EXPECT_NEAR(m.avar(t->tau), eps * eps, 1e-9 * eps * eps);
  EXPECT_LT(t->tau, a->tau_opt);
  EXPECT_GT(m.avar(t->tau * 0.999), eps * eps);
  // Unreachable below the floor.
  auto u = averagingTimeFor(m, 0.9 * a->sigma_min);
  ASSERT_TRUE(u.ok());
  EXPECT_FALSE(u->reachable);
  EXPECT_NEAR(u->floor_sigma, a->sigma_min, 1e-15);
  // White noise only: eps = N / sqrt(tau).
  NoiseModel w;
  w.enabled.fill(false);
  w.set(Term::N, 1e-3);
  auto tw = averagingTimeFor(w, 1e-5);
  ASSERT_TRUE(tw.ok() && tw->reachable);
  EXPECT_NEAR(tw->tau, 1e4, 1e-6);
  EXPECT_FALSE(averagingTimeFor(m, 0.0).ok());
  EXPECT_FALSE(averagingTimeFor(m, NAN).ok());
}

TEST(Bias, FitLowerBoundWhenKIsNotIdentified) {
  FitResult f;
  f.model = nbk(1e-3, 4e-4, 0.0);
  f.model.enabled[termIndex(Term::K)] = false;
  f.coefficients[termIndex(Term::K)].requested = true;
  f.coefficients[termIndex(Term::K)].upper_bound = 6e-6;
  auto a = biasAccuracy(f);
  ASSERT_TRUE(a.ok());
  EXPECT_FALSE(a->has_minimum);
  EXPECT_NEAR(a->tau_opt_lower_bound, std::sqrt(3.0) * 1e-3 / 6e-6, 1e-3);
}

// A sinusoid in the model is left out of tau_opt and sigma_min, and the note says so with its
// envelope at tau_opt: (A / (pi f tau_opt))^2 against sigma^2_min.
TEST(Bias, ASinusoidIsNamedWithItsBoundAtTauOpt) {
  FitResult f;
  f.model = nbk(1e-3, 4e-4, 2e-5);
  auto plain = biasAccuracy(f);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->note.find("sinusoid"), std::string::npos) << plain->note;
  f.model.sinusoid = Sinusoid{3e-3, 0.5};
  auto a = biasAccuracy(f);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(a->has_minimum);
  EXPECT_DOUBLE_EQ(a->tau_opt, plain->tau_opt);  // the noise's optimum
  EXPECT_DOUBLE_EQ(a->var_min, plain->var_min);
  const double env = 3e-3 / (std::numbers::pi * 0.5 * a->tau_opt);
  EXPECT_NE(a->note.find("sinusoid"), std::string::npos) << a->note;
  EXPECT_NE(a->note.find(formatNumber(env * env, 3)), std::string::npos) << a->note;
  EXPECT_NE(a->note.find(formatNumber(100.0 * env * env / a->var_min, 2) + " %"), std::string::npos) << a->note;
  // Without a minimum: where its variance starts to fall.
  FitResult g;
  g.model = nbk(1e-3, 4e-4, 0.0);
  g.model.enabled[termIndex(Term::K)] = false;
  g.model.sinusoid = Sinusoid{3e-3, 0.5};
  auto b = biasAccuracy(g);
  ASSERT_TRUE(b.ok());
  EXPECT_FALSE(b->has_minimum);
  EXPECT_NE(b->note.find("beyond tau = 1/f = 2 s"), std::string::npos) << b->note;
}

// The paper's claim: for white noise plus a random walk, the Allan variance equals the variance
// of the bias estimate error (window mean minus the true bias, the walk starting at 0 at the
// window's start). Checked at 4 MC sigma plus the walk's discrete-time term (1.5/m).
TEST(Bias, MonteCarloAgreesForWhitePlusRandomWalk) {
  const NoiseModel m = nbk(1.0, 0.0, 0.05);  // tau_opt = sqrt3 * 20 = 34.6 s at tau0 = 1 s
  MonteCarloOptions o;
  o.realisations = 3000;
  o.tau0 = 1.0;
  o.taus = {10.0, 35.0, 100.0, 300.0, 1000.0};
  o.seed = 5;
  auto r = monteCarloBiasVariance(m, o);
  ASSERT_TRUE(r.ok());
  for (const auto& p : *r) {
    const double allowance = 4.0 * p.variance_sigma + 1.5 / static_cast<double>(p.m) * p.model_avar;
    EXPECT_NEAR(p.variance, p.model_avar, allowance) << "tau " << p.tau;
    std::printf("white+RW tau %6.0f  MC var %.4e +- %.1e  AVAR %.4e  ratio %.3f\n", p.tau, p.variance, p.variance_sigma,
                p.model_avar, p.variance / p.model_avar);
  }
}

// Flicker noise: the variance of the window mean is ~2/pi B^2, the Allan floor 2 ln2/pi B^2
// (ratio 1/ln2 = 1.44): the Allan variance understates the bias error there.
TEST(Bias, MonteCarloPartsForFlicker) {
  NoiseModel m;
  m.enabled.fill(false);
  m.set(Term::B, 1.0);
  MonteCarloOptions o;
  o.realisations = 1500;
  o.tau0 = 1.0;
  o.taus = {64.0, 512.0, 2048.0};
  o.seed = 9;
  auto r = monteCarloBiasVariance(m, o);
  ASSERT_TRUE(r.ok());
  for (const auto& p : *r) {
    std::printf("flicker tau %6.0f  MC var %.4f +- %.4f  AVAR %.4f  ratio %.3f\n", p.tau, p.variance, p.variance_sigma,
                p.model_avar, p.variance / p.model_avar);
    EXPECT_GT(p.variance - p.model_avar, 5.0 * p.variance_sigma) << "tau " << p.tau;
    EXPECT_NEAR(p.variance / p.model_avar, 1.0 / std::numbers::ln2, 0.15) << "tau " << p.tau;
  }
}

TEST(Bias, MonteCarloRefusesBadOptionsAndCancels) {
  const NoiseModel m = nbk(1.0, 0.0, 0.05);
  MonteCarloOptions o;
  EXPECT_FALSE(monteCarloBiasVariance(m, o).ok());  // no tau
  o.taus = {10.0};
  o.realisations = 1;
  EXPECT_FALSE(monteCarloBiasVariance(m, o).ok());
  o.realisations = 10;
  o.tau0 = 0.0;
  EXPECT_FALSE(monteCarloBiasVariance(m, o).ok());
  o.tau0 = 1.0;
  o.taus = {-1.0};
  EXPECT_FALSE(monteCarloBiasVariance(m, o).ok());
  o.taus = {10.0};
  EXPECT_EQ(monteCarloBiasVariance(m, o, [](double) { return false; }).error().code, ErrorCode::Cancelled);
}

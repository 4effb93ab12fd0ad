// SPDX-License-Identifier: GPL-3.0-or-later
// The noise-model fit on analytic curves (exact model values with realistic edf), its
// validation, regions, identification, covariance and the IEEE 952 read-offs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Dense>

#include "axis_noise.hpp"
#include "allanite/avar_covariance.hpp"
#include "allanite/bias.hpp"
#include "allanite/fit.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"

using namespace allanite;

namespace {

// An OADEV-like grid over a 3 h log at 100 Hz: ~20 points per decade, edf ~ 1.5 T/tau.
std::vector<DevPoint> analyticCurve(const NoiseModel& m, double per_decade = 20.0, double edf_scale = 1.0) {
  std::vector<DevPoint> c;
  const double tau0 = 0.01, T = 10800.0;
  const std::int64_t total = 1080000;
  std::int64_t last = 0;
  for (double k = 0;; k += 1.0) {
    const auto mm = static_cast<std::int64_t>(std::llround(std::pow(10.0, k / per_decade)));
    if (mm == last) continue;
    if (mm > total / 4) break;
    last = mm;
    DevPoint p;
    p.m = mm;
    p.tau = static_cast<double>(mm) * tau0;
    p.n = static_cast<std::int64_t>(static_cast<double>(total - 2 * mm + 1) * edf_scale);  // a longer log
    p.dev = m.adev(p.tau);
    p.edf = std::max(1.0, 1.5 * T / p.tau - 2.0) * edf_scale;
    p.dev_lo = p.dev_hi = p.dev;
    c.push_back(p);
  }
  return c;
}

NoiseModel nbk(double N, double B, double K) {
  NoiseModel m;
  m.enabled.fill(false);
  m.set(Term::N, N);
  m.set(Term::B, B);
  m.set(Term::K, K);
  return m;
}

FitOptions allTerms(FitMethod method) {
  FitOptions o;
  o.method = method;
  o.terms = {true, true, true, true, true};
  return o;
}

}  // namespace

class FitBothMethods : public ::testing::TestWithParam<FitMethod> {};

// A 300 h log (edf and n x 100): with honest sigmas the paper's estimator, which weighs every
// point alike, needs more data than 3 h to claim K at 2 sigma.
TEST_P(FitBothMethods, RecoversAnExactCurve) {
  const NoiseModel truth = nbk(1e-3, 1e-4, 1e-5);
  const auto curve = analyticCurve(truth, 20.0, 100.0);
  FitOptions o;
  o.method = GetParam();
  auto f = fitNoiseModel(curve, o);
  ASSERT_TRUE(f.ok()) << f.error().message;
  for (Term t : {Term::N, Term::B, Term::K}) {
    const auto& c = f->coefficient(t);
    EXPECT_TRUE(c.identified) << termName(t);
    EXPECT_NEAR(c.value / truth.coefficient(t), 1.0, 1e-6) << termName(t);
    EXPECT_GT(c.sigma, 0.0);
    EXPECT_LT(c.sigma, c.value);
  }
  EXPECT_LT(f->reduced_chi2, 1e-8);
  EXPECT_TRUE(f->converged);
  EXPECT_EQ(f->points_used, static_cast<int>(curve.size()));
  EXPECT_EQ(f->residuals.size(), curve.size());
}

TEST_P(FitBothMethods, AbsentTermsAreNotIdentifiedButBounded) {
  const NoiseModel truth = nbk(1e-3, 1e-4, 1e-5);
  const auto curve = analyticCurve(truth, 20.0, 100.0);
  auto f = fitNoiseModel(curve, allTerms(GetParam()));
  ASSERT_TRUE(f.ok());
  for (Term t : {Term::Q, Term::R}) {
    const auto& c = f->coefficient(t);
    EXPECT_TRUE(c.requested);
    EXPECT_FALSE(c.identified) << termName(t);
    EXPECT_EQ(c.value, 0.0);
    EXPECT_TRUE(std::isfinite(c.upper_bound));
    EXPECT_GT(c.upper_bound, 0.0) << termName(t);
    // The bound is consistent: that much of the term would be visible on some point at ~2 sigma.
  }
  for (Term t : {Term::N, Term::B, Term::K}) EXPECT_NEAR(f->coefficient(t).value / truth.coefficient(t), 1.0, 1e-4);
  EXPECT_FALSE(f->model.isEnabled(Term::Q));
}

TEST_P(FitBothMethods, AllFiveTermsAndTheirComponents) {
  // Five terms need far more data than 3 h to be told apart: exact values, edf x 1e6.
  NoiseModel truth = makeNoiseModel(2e-4, 1e-3, 1e-4, 1e-5, 1e-7);
  const auto curve = analyticCurve(truth, 20.0, 1e6);
  auto f = fitNoiseModel(curve, allTerms(GetParam()));
  ASSERT_TRUE(f.ok());
  for (Term t : kAllTerms) {
    EXPECT_TRUE(f->coefficient(t).identified) << termName(t);
    EXPECT_NEAR(f->coefficient(t).value / truth.coefficient(t), 1.0, 1e-4) << termName(t);
  }
  // Correlations are in [-1, 1] with a unit diagonal for the used parameters.
  for (int a = 0; a < kNumTerms; ++a) {
    EXPECT_DOUBLE_EQ(f->correlation(a, a), 1.0);
    for (int b = 0; b < kNumTerms; ++b) EXPECT_LE(std::abs(f->correlation(a, b)), 1.0 + 1e-12);
  }
  EXPECT_EQ(f->covariance(kParamMarkovSigma, kParamMarkovSigma), 0.0);
}

TEST_P(FitBothMethods, RegionsRestrictTheirTerm) {
  // White noise everywhere plus a K that only shows at long tau. If K is told to use only
  // short taus (where it is invisible) it cannot be identified; with the long region it is.
  const NoiseModel truth = nbk(1e-3, 1e-4, 1e-5);
  const auto curve = analyticCurve(truth);
  FitOptions o;
  o.method = GetParam();
  o.regions[termIndex(Term::K)] = TauRange{200.0, 1e9};
  o.regions[termIndex(Term::N)] = TauRange{0.0, 1.0};
  auto good = fitNoiseModel(curve, o);
  ASSERT_TRUE(good.ok());
  EXPECT_NEAR(good->coefficient(Term::K).value / 1e-5, 1.0, 1e-5);
  EXPECT_NEAR(good->coefficient(Term::N).value / 1e-3, 1.0, 1e-5);
  EXPECT_NEAR(good->coefficient(Term::B).value / 1e-4, 1.0, 1e-5);
  // Distorted data outside K's region must not move K: add a bump at short tau.
  auto bumped = curve;
  for (auto& p : bumped)
    if (p.tau > 0.05 && p.tau < 0.5) p.dev *= 1.3;  // inside N's region only
  auto f = fitNoiseModel(bumped, o);
  ASSERT_TRUE(f.ok());
  // only through N^2/tau at long tau; the bump makes the fit inadequate (sigmas inflated, so K
  // may fall below 2 sigma): its estimate is what must not move, and the bump is named.
  EXPECT_NEAR(f->coefficient(Term::K).estimate / 1e-5, 1.0, 0.15);
  EXPECT_FALSE(f->quality.adequate);
  ASSERT_FALSE(f->quality.misfit_bands.empty());
  bool named = false;
  for (const auto& b : f->quality.misfit_bands) named = named || (b.tau_min <= 0.1 && b.tau_max >= 0.3);
  EXPECT_TRUE(named);
  FitOptions bad = o;
  bad.regions[termIndex(Term::K)] = TauRange{0.01, 0.1};
  auto g = fitNoiseModel(curve, bad);
  ASSERT_TRUE(g.ok());
  EXPECT_FALSE(g->coefficient(Term::K).identified);
}

INSTANTIATE_TEST_SUITE_P(Methods, FitBothMethods, ::testing::Values(FitMethod::Paper, FitMethod::Weighted),
                         [](const auto& info) { return std::string(fitMethodName(info.param)); });

// The exact curve plus noise drawn from the model's own covariance across tau (what an
// overlapping estimator gives): the GLS fit recovers the truth within its sigmas and calls itself
// adequate; the paper's fit stays close.
TEST(Fit, GlsOnCorrelatedNoiseIsAccurateAndAdequate) {
  const NoiseModel truth = nbk(1e-3, 1e-4, 1e-5);
  const auto exact = analyticCurve(truth, 10.0);
  std::vector<std::int64_t> m;
  for (const auto& p : exact) m.push_back(p.m);
  const AvarCovariance ac(m, 1080000, 0.01);
  const Eigen::MatrixXd C = ac.covariance(truth);
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  ASSERT_EQ(llt.info(), Eigen::Success);
  std::mt19937_64 rng(77);
  std::normal_distribution<double> z;
  int adequate = 0;
  for (int rep = 0; rep < 5; ++rep) {
    Eigen::VectorXd e(static_cast<Eigen::Index>(m.size()));
    for (auto& v : e) v = z(rng);
    const Eigen::VectorXd d = llt.matrixL() * e;
    auto curve = exact;
    for (std::size_t i = 0; i < curve.size(); ++i)
      curve[i].dev = std::sqrt(std::max(1e-30, truth.avar(curve[i].tau) + d(static_cast<Eigen::Index>(i))));
    auto f = fitNoiseModel(curve, FitOptions{});
    auto p = fitNoiseModel(curve, FitOptions{FitMethod::Paper});
    ASSERT_TRUE(f.ok() && p.ok());
    for (Term t : {Term::N, Term::B, Term::K}) {
      if (!f->coefficient(t).identified) {  // then the truth lies below the bound
        EXPECT_LE(truth.coefficient(t), f->coefficient(t).upper_bound) << termName(t);
        continue;
      }
      EXPECT_NEAR(f->coefficient(t).value, truth.coefficient(t), 4 * f->coefficient(t).sigma) << termName(t);
      // The paper's sigmas are those of its own (less efficient) estimator.
      if (p->coefficient(t).identified) {
        EXPECT_NEAR(p->coefficient(t).value, truth.coefficient(t), 4 * p->coefficient(t).sigma) << termName(t);
      }
      EXPECT_LE(f->coefficient(t).ci_low, f->coefficient(t).value);
      EXPECT_GE(f->coefficient(t).ci_high, f->coefficient(t).value);
      EXPECT_GE(f->coefficient(t).ci_low, 0.0);
    }
    EXPECT_GT(f->dof, 0);
    adequate += f->quality.adequate ? 1 : 0;
    for (int a = 1; a <= 3; ++a) {
      EXPECT_GT(f->covariance(a, a), 0.0);
      for (int b = 1; b <= 3; ++b) EXPECT_DOUBLE_EQ(f->covariance(a, b), f->covariance(b, a));
    }
  }
  EXPECT_GE(adequate, 4);
}

TEST(Fit, GaussMarkovHump) {
  NoiseModel truth = nbk(1e-3, 0.0, 0.0);
  truth.enabled[termIndex(Term::B)] = truth.enabled[termIndex(Term::K)] = false;
  truth.gauss_markov = GaussMarkov{2e-4, 30.0};
  const auto curve = analyticCurve(truth);
  for (FitMethod m : {FitMethod::Weighted, FitMethod::Paper}) {
    FitOptions o;
    o.method = m;
    o.terms = {false, true, false, false, false};
    o.gauss_markov = true;
    auto f = fitNoiseModel(curve, o);
    ASSERT_TRUE(f.ok()) << f.error().message;
    EXPECT_TRUE(f->markov_sigma[0].identified) << fitMethodName(m);
    EXPECT_NEAR(f->markov_sigma[0].value / 2e-4, 1.0, 1e-3) << fitMethodName(m);
    EXPECT_NEAR(f->markov_time[0].value / 30.0, 1.0, 1e-3) << fitMethodName(m);
    EXPECT_NEAR(f->coefficient(Term::N).value / 1e-3, 1.0, 1e-4);
    ASSERT_TRUE(f->model.gauss_markov);
    EXPECT_NEAR(f->model.avar(50.0) / truth.avar(50.0), 1.0, 1e-4);
  }
}

// Two and three Gauss-Markov processes on white noise (exact curves): every sigma and correlation
// time comes back, reported in order of T (GM1 the shortest) with its name, whatever order the
// searches found them in; the model holds them all.
TEST(Fit, SeveralGaussMarkovHumps) {
  const std::vector<std::vector<GaussMarkov>> cases = {
      {GaussMarkov{1e-3, 2.0}, GaussMarkov{3e-4, 200.0}},
      {GaussMarkov{1e-3, 0.3}, GaussMarkov{5e-4, 8.0}, GaussMarkov{2e-4, 300.0}},
  };
  for (const auto& gms : cases) {
    NoiseModel truth = nbk(1e-3, 0.0, 0.0);
    truth.enabled[termIndex(Term::B)] = truth.enabled[termIndex(Term::K)] = false;
    truth.gauss_markov = gms.front();
    truth.more_markov.assign(gms.begin() + 1, gms.end());
    const auto curve = analyticCurve(truth);
    for (FitMethod m : {FitMethod::Weighted, FitMethod::Paper}) {
      FitOptions o;
      o.method = m;
      o.terms = {false, true, false, false, false};
      o.gauss_markov = static_cast<int>(gms.size());
      auto f = fitNoiseModel(curve, o);
      ASSERT_TRUE(f.ok()) << f.error().message;
      for (std::size_t j = 0; j < gms.size(); ++j) {
        const auto id = static_cast<int>(j);
        SCOPED_TRACE(std::string(fitMethodName(m)) + " " + std::string(extraTermName(markovSigmaParam(id))));
        ASSERT_TRUE(f->markov_sigma[j].identified && f->markov_time[j].identified);
        EXPECT_NEAR(f->markov_sigma[j].value / gms[j].sigma, 1.0, 2e-3);
        EXPECT_NEAR(f->markov_time[j].value / gms[j].correlation, 1.0, 2e-3);
        EXPECT_GT(f->markov_time[j].sigma, 0.0);
        EXPECT_GT(f->covariance(markovTimeParam(id), markovTimeParam(id)), 0.0);
        EXPECT_EQ(&f->parameter(markovSigmaParam(id)), &f->markov_sigma[j]);
      }
      EXPECT_NEAR(f->coefficient(Term::N).value / 1e-3, 1.0, 1e-3);
      EXPECT_EQ(f->model.markovTerms().size(), gms.size());
      for (double tau : {0.1, 1.0, 10.0, 100.0, 1000.0}) EXPECT_NEAR(f->model.avar(tau) / truth.avar(tau), 1.0, 1e-3) << tau;
    }
  }
  EXPECT_EQ(fitParamName(markovSigmaParam(2)), "GM3_sigma");
  EXPECT_EQ(fitParamName(kParamSinFrequency), "SIN_frequency");
  EXPECT_EQ(extraTermName(kParamSinAmplitude), "SIN1");
  FitOptions two;
  two.gauss_markov = 2;
  EXPECT_TRUE(requestsParameter(two, markovTimeParam(1)));
  EXPECT_FALSE(requestsParameter(two, markovSigmaParam(2)));
  EXPECT_FALSE(requestsParameter(two, kParamSinFrequency));
  EXPECT_TRUE(requestsParameter(two, termIndex(Term::K)));
  FitOptions four;
  four.gauss_markov = kMaxMarkov + 1;
  EXPECT_EQ(fitNoiseModel(analyticCurve(nbk(1e-3, 1e-4, 1e-5)), four).error().code, ErrorCode::Usage);
}

// A Gauss-Markov hump and a sinusoid in one fit (each has its own slot).
TEST(Fit, GaussMarkovBesideASinusoid) {
  NoiseModel truth = nbk(1e-3, 0.0, 0.0);
  truth.enabled[termIndex(Term::B)] = truth.enabled[termIndex(Term::K)] = false;
  truth.gauss_markov = GaussMarkov{3e-4, 100.0};
  truth.sinusoid = Sinusoid{3e-3, 0.5};
  const auto curve = analyticCurve(truth, 40.0);
  FitOptions o;
  o.terms = {false, true, false, false, false};
  o.gauss_markov = 1;
  o.sinusoid = true;
  auto f = fitNoiseModel(curve, o);
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_TRUE(f->markov_sigma[0].identified && f->sin_amplitude.identified);
  EXPECT_NEAR(f->markov_time[0].value / 100.0, 1.0, 2e-3);
  EXPECT_NEAR(f->markov_sigma[0].value / 3e-4, 1.0, 2e-3);
  EXPECT_NEAR(f->sin_frequency.value / 0.5, 1.0, 1e-3);
  EXPECT_NEAR(f->sin_amplitude.value / 3e-3, 1.0, 2e-3);
  ASSERT_TRUE(f->model.gauss_markov && f->model.sinusoid);
  EXPECT_GT(f->covariance(kParamSinFrequency, kParamSinFrequency), 0.0);
  EXPECT_GT(f->covariance(kParamMarkovTime, kParamMarkovTime), 0.0);
}

TEST(Fit, BadInputNeverCrashes) {
  const auto curve = analyticCurve(nbk(1e-3, 1e-4, 1e-5));
  EXPECT_EQ(fitNoiseModel({}, FitOptions{}).error().code, ErrorCode::TooShort);
  std::vector<DevPoint> two(curve.begin(), curve.begin() + 3);
  EXPECT_EQ(fitNoiseModel(two, FitOptions{}).error().code, ErrorCode::TooShort);
  FitOptions none;
  none.terms.fill(false);
  EXPECT_EQ(fitNoiseModel(curve, none).error().code, ErrorCode::Usage);
  FitOptions badregion;
  badregion.regions[1] = TauRange{10.0, 1.0};
  EXPECT_EQ(fitNoiseModel(curve, badregion).error().code, ErrorCode::Usage);
  badregion.regions[1] = TauRange{NAN, 1.0};
  EXPECT_EQ(fitNoiseModel(curve, badregion).error().code, ErrorCode::Usage);
  // Garbage points are skipped with a warning; all-garbage is too short.
  auto dirty = curve;
  dirty[3].dev = NAN;
  dirty[4].tau = -1.0;
  dirty[5].dev = 0.0;
  dirty[6].edf = NAN;
  dirty[7].dev = INFINITY;
  auto f = fitNoiseModel(dirty, FitOptions{});
  ASSERT_TRUE(f.ok());
  EXPECT_FALSE(f->warnings.empty());
  EXPECT_FALSE(f->used[3]);
  EXPECT_TRUE(f->used[6]);
  std::vector<DevPoint> junk(20);
  for (auto& p : junk) p.dev = NAN;
  EXPECT_EQ(fitNoiseModel(junk, FitOptions{}).error().code, ErrorCode::TooShort);
  // Constant deviation at every tau: only B, N and K cannot be identified; no NaN anywhere.
  auto flat = curve;
  for (auto& p : flat) p.dev = 1e-3;
  for (FitMethod m : {FitMethod::Paper, FitMethod::Weighted}) {
    auto g = fitNoiseModel(flat, allTerms(m));
    ASSERT_TRUE(g.ok());
    EXPECT_TRUE(g->coefficient(Term::B).identified);
    for (const auto& c : g->coefficients) {
      EXPECT_TRUE(std::isfinite(c.value) && c.value >= 0.0);
      EXPECT_TRUE(std::isfinite(c.sigma) && std::isfinite(c.upper_bound));
    }
  }
  // Wildly scaled values.
  auto tiny = curve;
  for (auto& p : tiny) p.dev *= 1e-120;
  EXPECT_TRUE(fitNoiseModel(tiny, FitOptions{}).ok());
  EXPECT_EQ(fitNoiseModel(curve, FitOptions{}, [](double) { return false; }).error().code, ErrorCode::Cancelled);
}

TEST(Fit, LiveRefitWithOneGlsStepStaysNearTheFullFit) {
  // The workbench's live refit (during a drag) takes one GLS step per solve (reweight_steps = 1);
  // its speed is bench_fit's. Here: it fits, and lands within a few sigma of the iterated fit.
  const auto curve = analyticCurve(makeNoiseModel(1e-4, 1e-3, 1e-4, 1e-5, 1e-8));
  ASSERT_GE(curve.size(), 95u);
  prepareFit(curve, Statistic::Oadev);
  FitOptions full = allTerms(FitMethod::Weighted);
  FitOptions live = full;
  live.reweight_steps = 1;
  const auto a = fitNoiseModel(curve, full);
  const auto b = fitNoiseModel(curve, live);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_GE(a->iterations, b->iterations);
  for (Term t : {Term::N, Term::K}) {
    const Coefficient& ca = a->coefficient(t);
    const Coefficient& cb = b->coefficient(t);
    ASSERT_TRUE(ca.identified && cb.identified) << termName(t);
    EXPECT_LT(std::abs(cb.value - ca.value), 3.0 * ca.sigma + 1e-3 * ca.value) << termName(t);
  }
}

TEST(Fit, Ieee952ReadOffs) {
  // Pure power laws: each read-off returns its coefficient exactly.
  const double v[kNumTerms] = {3e-4, 2e-3, 5e-5, 4e-6, 1e-8};
  for (Term t : kAllTerms) {
    NoiseModel m;
    m.enabled.fill(false);
    m.set(t, v[termIndex(t)]);
    const auto r = readOffSlopes(analyticCurve(m));
    EXPECT_NEAR(r.terms[termIndex(t)].value / v[termIndex(t)], 1.0, 1e-9) << termName(t);
    EXPECT_TRUE(r.terms[termIndex(t)].valid) << termName(t);
  }
  // On N + B + K the N line at 1 s and K line at 3 s bound the truth from above.
  const auto r = readOffSlopes(analyticCurve(nbk(1e-3, 1e-4, 1e-5)));
  EXPECT_GE(r.terms[termIndex(Term::N)].value, 1e-3 * (1 - 1e-12));
  EXPECT_NEAR(r.terms[termIndex(Term::N)].value / 1e-3, 1.0, 0.01);
  EXPECT_GE(r.terms[termIndex(Term::K)].value, 1e-5 * (1 - 1e-12));
  EXPECT_TRUE(r.terms[termIndex(Term::N)].valid);
  EXPECT_FALSE(r.terms[termIndex(Term::Q)].valid);
  EXPECT_NEAR(r.terms[termIndex(Term::B)].value, r.dev_min / 0.6643, 1e-4 * r.dev_min);
}

// Random garbage curves (fixed seed): every fit either fails cleanly or returns finite,
// non-negative coefficients, bounds and chi2, and biasAccuracy accepts its model.
TEST(Fit, RandomCurvesNeverCrashOrProduceNaN) {
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> wide(-300, 300), unit(-1, 1);
  int ok = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::vector<DevPoint> c(1 + g() % 40);
    for (auto& p : c) {
      const int mode = static_cast<int>(g() % 6);
      p.tau = mode == 0 ? std::pow(10.0, wide(g)) : std::pow(10.0, 3 * unit(g));
      p.dev = mode == 1 ? std::pow(10.0, wide(g)) : std::pow(10.0, -3 + unit(g));
      p.edf = mode == 2 ? std::pow(10.0, wide(g)) : (mode == 3 ? NAN : 10 * std::abs(unit(g)));
      p.n = static_cast<std::int64_t>(g() % 1000);
      p.m = 1 + static_cast<std::int64_t>(g() % 100);
      if (g() % 7 == 0) p.tau = c[0].tau;
      if (g() % 11 == 0) p.dev = -1.0;
    }
    FitOptions o;
    o.method = trial % 2 ? FitMethod::Paper : FitMethod::Weighted;
    for (auto& t : o.terms) t = g() % 2;
    o.gauss_markov = g() % 4 == 0;
    if (g() % 3 == 0) o.regions[g() % 5] = TauRange{std::pow(10.0, 2 * unit(g)), 1e9};
    auto f = fitNoiseModel(c, o);
    if (!f) continue;
    ++ok;
    for (const auto& k : f->coefficients) {
      ASSERT_TRUE(std::isfinite(k.value) && k.value >= 0.0) << trial;
      ASSERT_TRUE(std::isfinite(k.sigma) && std::isfinite(k.upper_bound) && k.upper_bound >= 0.0) << trial;
    }
    ASSERT_TRUE(std::isfinite(f->reduced_chi2)) << trial;
    auto b = biasAccuracy(*f);
    ASSERT_TRUE(b.ok()) << trial;
    ASSERT_TRUE(std::isfinite(b->var_min) && !std::isnan(b->tau_opt)) << trial;
  }
  EXPECT_GT(ok, 300);
}

// Regression: a short log (300 s, 100 Hz) where the weighted fit drove K to the boundary of its
// parametrisation (K = 5e-131 with sigma 0) and called it identified, giving tau_opt = 3e127 s.
// A term with a negligible share of the curve must come back not identified, with a bound.
TEST(Fit, NegligibleTermIsNeverIdentified) {
  SimulationSpec spec;
  spec.rate_hz = 100.0;
  spec.duration_s = 300.0;
  spec.axes = {"x", "y", "z"};
  spec.noise = {allanite::test::axisNoise(0.0, 1e-3, 1e-4, 2e-5)};
  spec.seed = 3;
  auto run = simulateRun(spec);
  ASSERT_TRUE(run.ok()) << run.error().message;
  StatOptions so;
  so.grid.kind = TauGridKind::Many;
  for (const Axis& axis : run->axes) {
    auto curve = computeStatistic(axis, so);
    ASSERT_TRUE(curve.ok());
    for (FitMethod method : {FitMethod::Weighted, FitMethod::Paper}) {
      FitOptions fo;
      fo.method = method;
      auto fit = fitNoiseModel(*curve, fo);
      ASSERT_TRUE(fit.ok()) << fit.error().message;
      for (const Coefficient& c : fit->coefficients) {
        if (!c.identified) continue;
        EXPECT_GT(c.sigma, 0.0) << axis.name;
        EXPECT_GT(c.value, 1e-12) << axis.name;
      }
      auto bias = biasAccuracy(*fit);
      ASSERT_TRUE(bias.ok());
      if (bias->has_minimum) {
        EXPECT_LT(bias->tau_opt, 1e7) << axis.name;
      }
    }
  }
}

// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "allanite/noise_model.hpp"

using namespace allanite;

TEST(NoiseModel, FiveTermsFollowEquation7) {
  const NoiseModel m = makeNoiseModel(2.0, 3.0, 5.0, 7.0, 11.0);
  for (double tau : {0.01, 1.0, 37.0, 1e4}) {
    const double expect = 3 * 4.0 / (tau * tau) + 9.0 / tau + 2 * std::log(2.0) / std::numbers::pi * 25.0 +
                          49.0 * tau / 3 + 121.0 * tau * tau / 2;
    EXPECT_NEAR(m.avar(tau), expect, 1e-12 * expect);
    EXPECT_NEAR(m.adev(tau), std::sqrt(expect), 1e-12 * std::sqrt(expect));
  }
}

TEST(NoiseModel, SwitchedOffTermContributesNothing) {
  NoiseModel m = makeNoiseModel(1.0, 1.0, 1.0, 1.0, 1.0);
  m.enabled[termIndex(Term::R)] = false;
  EXPECT_EQ(m.termAvar(Term::R, 10.0), 0.0);
  EXPECT_NEAR(m.avar(10.0), m.termAvar(Term::Q, 10) + m.termAvar(Term::N, 10) + m.termAvar(Term::B, 10) +
                                m.termAvar(Term::K, 10), 1e-15);
}

TEST(NoiseModel, SlopesOfTheComponents) {
  for (Term t : kAllTerms) {
    const double a = std::sqrt(termBasis(t, 10.0)), b = std::sqrt(termBasis(t, 1000.0));
    EXPECT_NEAR(std::log(b / a) / std::log(100.0), termSlope(t), 1e-12) << termName(t);
  }
}

TEST(NoiseModel, GaussMarkovLimitsAreRandomWalkAndWhite) {
  const double s = 0.3, T = 50.0;
  // tau << T: random walk with K^2 = 2 sigma^2 / T, i.e. 2 sigma^2 tau / (3T).
  EXPECT_NEAR(gaussMarkovAvar(s, T, 1e-3), 2 * s * s * 1e-3 / (3 * T), 1e-3 * 2 * s * s * 1e-3 / (3 * T));
  // tau >> T: white with N^2 = 2 sigma^2 T.
  EXPECT_NEAR(gaussMarkovAvar(s, T, 1e6), 2 * s * s * T / 1e6, 1e-3 * 2 * s * s * T / 1e6);
  // The small-tau series agrees with the closed form evaluated in long double.
  for (double x : {0.9e-3, 0.5e-3, 1e-4}) {
    const long double lx = x;
    const long double closed = 2.0L * s * s / lx * (1.0L - (3.0L - 4.0L * std::exp(-lx) + std::exp(-2.0L * lx)) / (2.0L * lx));
    EXPECT_NEAR(gaussMarkovAvar(s, T, x * T), static_cast<double>(closed), 1e-7 * static_cast<double>(closed));
  }
  EXPECT_EQ(gaussMarkovAvar(0.0, T, 1.0), 0.0);
  EXPECT_EQ(gaussMarkovAvar(s, 0.0, 1.0), 0.0);
}

TEST(NoiseModel, TermNames) {
  for (Term t : kAllTerms) EXPECT_EQ(parseTerm(termName(t)), t);
  EXPECT_EQ(parseTerm("k"), Term::K);
  EXPECT_FALSE(parseTerm("X"));
  EXPECT_FALSE(parseTerm("NN"));
}

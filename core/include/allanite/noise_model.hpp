// The IEEE Std 952 / 1293 noise model of an inertial sensor's Allan variance.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace allanite {

// The five power-law terms (Rudyk eq. 7). The coefficient units for rate data in unit U:
// Q in U*s, N in U*sqrt(s), B in U, K in U/sqrt(s), R in U/s.
enum class Term { Q = 0, N = 1, B = 2, K = 3, R = 4 };
inline constexpr int kNumTerms = 5;
inline constexpr std::array<Term, kNumTerms> kAllTerms = {Term::Q, Term::N, Term::B, Term::K, Term::R};

std::string_view termName(Term term);                 // "Q", "N", "B", "K", "R"
std::optional<Term> parseTerm(std::string_view name);  // case-sensitive; also accepts lower case
inline constexpr int termIndex(Term term) { return static_cast<int>(term); }

// The basis function of a term: sigma^2 contribution per unit squared coefficient,
// 3/tau^2, 1/tau, 2 ln2/pi, tau/3, tau^2/2 (tau in s).
double termBasis(Term term, double tau);
// The log-log slope of a term's Allan *deviation*: -1, -1/2, 0, +1/2, +1.
double termSlope(Term term);

// First-order Gauss-Markov noise x' = -x/T + w with stationary standard deviation sigma.
struct GaussMarkov {
  double sigma = 0.0;        // U
  double correlation = 0.0;  // T, s
};
// Allan variance of a first-order Markov process (IEEE Std 952-1997, annex C):
// 2 sigma^2 T/tau * (1 - T/(2 tau) (3 - 4 e^{-tau/T} + e^{-2 tau/T})).
// For tau << T it tends to the random walk 2 sigma^2 tau/(3T), for tau >> T to white 2 sigma^2 T/tau.
double gaussMarkovAvar(double sigma, double correlation, double tau);

// A sinusoidal disturbance A sin(2 pi f t + phi) (a mechanical oscillation, a pump, a fan).
struct Sinusoid {
  double amplitude = 0.0;  // A, U
  double frequency = 0.0;  // f, Hz
};
// Allan variance of a sinusoid (IEEE Std 952-1997, annex C): A^2 sin^4(pi f tau) / (pi f tau)^2.
// It peaks near tau = 0.371/f (value 0.525 A^2) and falls as 1/tau^2 beyond.
double sinusoidAvar(double amplitude, double frequency, double tau);

// Extra terms beyond the five power laws: up to kMaxMarkov Gauss-Markov processes and one sinusoid.
inline constexpr int kMaxMarkov = 3;

// A noise model: non-negative coefficients and which terms are on. A switched-off term or one
// with a zero coefficient contributes nothing.
struct NoiseModel {
  std::array<double, kNumTerms> coef{};                            // SI units above
  std::array<bool, kNumTerms> enabled{false, true, true, true, false};
  std::optional<GaussMarkov> gauss_markov;                         // the optional hump term (GM1)
  std::vector<GaussMarkov> more_markov;                            // GM2, GM3 (at most kMaxMarkov - 1)
  std::optional<Sinusoid> sinusoid;                                // SIN1

  [[nodiscard]] double coefficient(Term t) const { return coef[static_cast<int>(t)]; }
  [[nodiscard]] bool isEnabled(Term t) const { return enabled[static_cast<int>(t)]; }
  void set(Term t, double value) {
    coef[static_cast<int>(t)] = value;
    enabled[static_cast<int>(t)] = true;
  }

  // The contribution of one term to sigma^2(tau) (0 when the term is off).
  [[nodiscard]] double termAvar(Term t, double tau) const;
  // The Gauss-Markov contribution (0 without the term), all GM terms summed.
  [[nodiscard]] double gaussMarkovAvar(double tau) const;
  // The sinusoid's contribution (0 without the term).
  [[nodiscard]] double sinusoidAvar(double tau) const;
  // Every Gauss-Markov term in order GM1, GM2, GM3 (those present).
  [[nodiscard]] std::vector<GaussMarkov> markovTerms() const;
  // sigma^2(tau) = 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2 [+ GM...] [+ SIN].
  [[nodiscard]] double avar(double tau) const;
  // sqrt(avar(tau)).
  [[nodiscard]] double adev(double tau) const;
};

// The model with all five terms switched on (coefficients as given).
NoiseModel makeNoiseModel(double Q, double N, double B, double K, double R);

}  // namespace allanite

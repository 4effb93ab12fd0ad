// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/noise_model.hpp"

#include <cmath>
#include <numbers>

namespace allanite {

std::string_view termName(Term term) {
  switch (term) {
    case Term::Q: return "Q";
    case Term::N: return "N";
    case Term::B: return "B";
    case Term::K: return "K";
    case Term::R: return "R";
  }
  return "?";
}

std::optional<Term> parseTerm(std::string_view name) {
  if (name.size() != 1) return std::nullopt;
  switch (name[0]) {
    case 'Q': case 'q': return Term::Q;
    case 'N': case 'n': return Term::N;
    case 'B': case 'b': return Term::B;
    case 'K': case 'k': return Term::K;
    case 'R': case 'r': return Term::R;
    default: return std::nullopt;
  }
}

double termBasis(Term term, double tau) {
  switch (term) {
    case Term::Q: return 3.0 / (tau * tau);
    case Term::N: return 1.0 / tau;
    case Term::B: return 2.0 * std::numbers::ln2 / std::numbers::pi;
    case Term::K: return tau / 3.0;
    case Term::R: return tau * tau / 2.0;
  }
  return 0.0;
}

double termSlope(Term term) {
  switch (term) {
    case Term::Q: return -1.0;
    case Term::N: return -0.5;
    case Term::B: return 0.0;
    case Term::K: return 0.5;
    case Term::R: return 1.0;
  }
  return 0.0;
}

double gaussMarkovAvar(double sigma, double correlation, double tau) {
  if (!(sigma > 0.0) || !(correlation > 0.0) || !(tau > 0.0)) return 0.0;
  const double x = tau / correlation;
  const double s2 = sigma * sigma;
  if (x < 1e-3) {
    // Series of the bracket to avoid cancellation: x^2/3 - x^3/4 + 7 x^4/60.
    return 2.0 * s2 / x * (x * x / 3.0 - x * x * x / 4.0 + 7.0 * x * x * x * x / 60.0);
  }
  const double bracket = 1.0 - (3.0 - 4.0 * std::exp(-x) + std::exp(-2.0 * x)) / (2.0 * x);
  return 2.0 * s2 / x * bracket;
}

double sinusoidAvar(double amplitude, double frequency, double tau) {
  if (!(amplitude > 0.0) || !(frequency > 0.0) || !(tau > 0.0)) return 0.0;
  const double x = std::numbers::pi * frequency * tau;
  const double s = std::sin(x);
  return amplitude * amplitude * s * s * s * s / (x * x);
}

double NoiseModel::termAvar(Term t, double tau) const {
  const int i = static_cast<int>(t);
  if (!enabled[i]) return 0.0;
  return coef[i] * coef[i] * termBasis(t, tau);
}

double NoiseModel::gaussMarkovAvar(double tau) const {
  double s = 0.0;
  if (gauss_markov) s += allanite::gaussMarkovAvar(gauss_markov->sigma, gauss_markov->correlation, tau);
  for (const auto& g : more_markov) s += allanite::gaussMarkovAvar(g.sigma, g.correlation, tau);
  return s;
}

double NoiseModel::sinusoidAvar(double tau) const {
  return sinusoid ? allanite::sinusoidAvar(sinusoid->amplitude, sinusoid->frequency, tau) : 0.0;
}

std::vector<GaussMarkov> NoiseModel::markovTerms() const {
  std::vector<GaussMarkov> out;
  if (gauss_markov) out.push_back(*gauss_markov);
  out.insert(out.end(), more_markov.begin(), more_markov.end());
  return out;
}

double NoiseModel::avar(double tau) const {
  double s = 0.0;
  for (Term t : kAllTerms) s += termAvar(t, tau);
  return s + gaussMarkovAvar(tau) + sinusoidAvar(tau);
}

double NoiseModel::adev(double tau) const { return std::sqrt(avar(tau)); }

NoiseModel makeNoiseModel(double Q, double N, double B, double K, double R) {
  NoiseModel m;
  m.coef = {Q, N, B, K, R};
  m.enabled = {true, true, true, true, true};
  return m;
}

}  // namespace allanite

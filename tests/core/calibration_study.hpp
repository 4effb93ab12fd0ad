// The calibration study of the default analysis (the pipeline: fit range detection + GLS fit):
// simulated 3 h logs at 100 Hz with known truth, flicker generated as a sum of Gauss-Markov
// processes (not the fit's own B term). For every term it counts how often the term is identified,
// how often the truth lies inside the reported 2 sigma when identified, and how often a term the
// truth does not have is claimed. Used by test_calibration (a few seeds, default suite) and
// test_soak_calibration (50 seeds per case, ctest label soak).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "allanite/pipeline.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"

namespace allanite::test {

struct CalibrationCase {
  std::string name;
  AxisNoise truth;
};

// The five cases of the study (SI units: m/s^2 data, Rudyk Table 2 X axis for N, B, K).
inline std::vector<CalibrationCase> calibrationCases() {
  std::vector<CalibrationCase> c;
  AxisNoise paper;
  paper.N = 1.0540e-3;
  paper.B = 4.4749e-4;
  paper.K = 6.5381e-6;
  paper.flicker = FlickerGenerator::MarkovSum;
  c.push_back({"N+B+K (paper)", paper});
  AxisNoise qnr;
  qnr.Q = 1.8e-4;   // dominates up to ~0.1 s
  qnr.N = 1e-3;
  qnr.R = 4.5e-8;   // dominates beyond ~1000 s
  c.push_back({"Q+N+R", qnr});
  AxisNoise white;
  white.N = 1e-3;
  c.push_back({"white only", white});
  AxisNoise gm;
  gm.N = 1e-3;
  gm.B = 1e-4;
  gm.K = 1e-5;
  gm.flicker = FlickerGenerator::MarkovSum;
  gm.gauss_markov = GaussMarkov{4e-4, 20.0};
  c.push_back({"N+B+K+GM", gm});
  AxisNoise sin = paper;
  sin.sinusoid = Sinusoid{3e-3, 0.5};  // a mechanical mode: a bump twice the white level near 0.7 s
  c.push_back({"N+B+K+SIN", sin});
  return c;
}

struct TermTally {
  int identified = 0;  // runs where the term was identified
  int inside = 0;      // ... and the truth was inside value +- 2 sigma
  double z2 = 0.0;     // sum of squared (value - truth) / sigma over identified runs
  double estimate_sum = 0.0;  // sum of estimate / truth over every run (identified or not)
  int estimates = 0;
  int bounded = 0;      // runs where the term was not identified and an upper bound was given
  int bound_holds = 0;  // ... and the truth was below it
};

struct CaseTally {
  int runs = 0;
  std::map<std::string, TermTally> terms;  // "Q".."R" and the extra terms' fitParamName names
  std::map<std::string, int> chosen;       // model_terms -> count
  int adequate = 0;                        // runs whose fit was adequate
  int ramp_or_walk = 0;                    // runs whose fit says K and R are not told apart
};

inline void tallyTerm(CaseTally& t, const std::string& name, bool identified, double value, double sigma, double truth) {
  TermTally& x = t.terms[name];
  if (!identified) return;
  ++x.identified;
  if (truth > 0.0) {
    x.inside += std::abs(value - truth) <= 2.0 * sigma ? 1 : 0;
    if (sigma > 0.0) x.z2 += std::pow((value - truth) / sigma, 2);
  }
}

// One seed of a case through the default analysis: the pipeline's analyze() with default settings
// (OADEV on the many grid, fit range detection, GLS fit, bias accuracy), exactly as the CLI and
// the workbench run it.
inline void runSeed(const CalibrationCase& c, int s, CaseTally& t) {
  SimulationSpec spec;
  spec.rate_hz = 100.0;
  spec.duration_s = 3 * 3600.0;
  spec.noise = {c.truth};
  spec.seed = 4200 + static_cast<std::uint64_t>(s);
  const SimulationSpec specs[] = {spec};
  auto session = simulateSession("calibration", specs);
  ASSERT_TRUE(session.ok()) << session.error().message;
  auto rec = analyze(*session, AnalysisSettings{});
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  ASSERT_EQ(rec->axes.size(), 1u);
  const AxisRecord& a = rec->axes.front();
  ASSERT_TRUE(a.has_fit) << a.fit_error;
  ++t.runs;
  ++t.chosen[a.model_terms];
  t.adequate += a.fit_quality.adequate ? 1 : 0;
  t.ramp_or_walk += std::any_of(a.fit_warnings.begin(), a.fit_warnings.end(), [](const std::string& w) {
    return w.find("the rise at long tau fits") != std::string::npos;
  }) ? 1 : 0;
  const double truth[kNumTerms] = {c.truth.Q, c.truth.N, c.truth.B, c.truth.K, c.truth.R};
  for (Term term : kAllTerms) {
    const double tv = truth[termIndex(term)];
    const auto it = std::find_if(a.terms.begin(), a.terms.end(), [&](const TermRecord& r) { return r.term == term; });
    if (it == a.terms.end()) {
      t.terms[std::string(termName(term))];  // asked for nowhere: counted as not identified
      continue;
    }
    tallyTerm(t, std::string(termName(term)), it->determined, it->coefficient.value, it->sigma, tv);
    // ALLANITE_CALIBRATION_VERBOSE: every identified term outside its 2 sigma, with the run's model.
    if (std::getenv("ALLANITE_CALIBRATION_VERBOSE") && it->determined && tv > 0.0 && std::abs(it->coefficient.value - tv) > 2.0 * it->sigma)
      std::printf("  seed %d %s: %s = %.4g +- %.2g (truth %.4g, z %.1f)%s%s\n", 4200 + s, a.model_terms.c_str(), std::string(termName(term)).c_str(),
                  it->coefficient.value, it->sigma, tv, (it->coefficient.value - tv) / it->sigma,
                  std::abs(it->coefficient.value - tv) > 5.0 * it->sigma ? "\n    " : "",
                  std::abs(it->coefficient.value - tv) > 5.0 * it->sigma ? a.model_selection.c_str() : "");
    TermTally& x = t.terms[std::string(termName(term))];
    if (tv > 0.0 && std::isfinite(it->estimate)) {
      x.estimate_sum += it->estimate / tv;
      ++x.estimates;
      if (!it->determined && std::isfinite(it->upper_bound)) {
        ++x.bounded;
        x.bound_holds += tv <= it->upper_bound ? 1 : 0;
      }
    }
  }
  // The Gauss-Markov terms (GM1..GM3 in order of T) and the sinusoid, when the fit has them
  // (model selection adds them where the data ask).
  std::vector<std::pair<std::string, double>> extras;
  const std::vector<GaussMarkov> gms = c.truth.model().markovTerms();
  for (int j = 0; j < kMaxMarkov; ++j) {
    const bool here = j < static_cast<int>(gms.size());
    extras.emplace_back(std::string(fitParamName(markovSigmaParam(j))), here ? gms[static_cast<std::size_t>(j)].sigma : 0.0);
    extras.emplace_back(std::string(fitParamName(markovTimeParam(j))), here ? gms[static_cast<std::size_t>(j)].correlation : 0.0);
  }
  extras.emplace_back(std::string(fitParamName(kParamSinAmplitude)), c.truth.sinusoid ? c.truth.sinusoid->amplitude : 0.0);
  extras.emplace_back(std::string(fitParamName(kParamSinFrequency)), c.truth.sinusoid ? c.truth.sinusoid->frequency : 0.0);
  for (const auto& [name, truth] : extras) {
    const auto p = std::find_if(a.params.begin(), a.params.end(), [&](const ParamRecord& x) { return x.name == name; });
    const bool id = p != a.params.end() && p->determined;
    tallyTerm(t, name, id, id ? p->value.value : 0.0, id ? p->sigma : 0.0, truth);
    if (std::getenv("ALLANITE_CALIBRATION_VERBOSE") && id && truth > 0.0 && std::abs(p->value.value - truth) > 2.0 * p->sigma)
      std::printf("  seed %d %s: %s = %.4g +- %.2g (truth %.4g, z %.1f)\n", 4200 + s, a.model_terms.c_str(), name.c_str(), p->value.value,
                  p->sigma, truth, (p->value.value - truth) / p->sigma);
  }
}

inline void runCase(const CalibrationCase& c, int seeds, CaseTally& t) {
  for (int s = 0; s < seeds; ++s) runSeed(c, s, t);
}

inline bool present(const CalibrationCase& c, const std::string& term) {
  if (const int id = fitParamIndex(term); id >= kNumTerms) {
    if (id >= kParamSinAmplitude) return c.truth.sinusoid.has_value();
    return (id - kNumTerms) / 2 < static_cast<int>(c.truth.model().markovTerms().size());
  }
  const double truth[kNumTerms] = {c.truth.Q, c.truth.N, c.truth.B, c.truth.K, c.truth.R};
  return truth[termIndex(*parseTerm(term))] > 0.0;
}

// Prints one block of the study's table.
inline void printCase(const CalibrationCase& c, const CaseTally& t) {
  std::printf("case %s: %d runs, %d adequate; fitted models:", c.name.c_str(), t.runs, t.adequate);
  for (const auto& [k, v] : t.chosen) std::printf(" %s x%d", k.c_str(), v);
  std::printf("; K or R not told apart (said) in %d/%d", t.ramp_or_walk, t.runs);
  std::printf("\n  %-9s %-8s %-11s %-14s %-6s %-10s %s\n", "term", "truth", "identified", "inside 2sigma", "rms z",
              "mean/truth", "bound holds");
  for (const auto& [name, x] : t.terms) {
    if (present(c, name))
      std::printf("  %-9s %-8s %3d/%-7d %3d/%-3d %5.1f%%  %-6.2f %-10.3f %d/%d\n", name.c_str(), "present", x.identified,
                  t.runs, x.inside, x.identified, x.identified ? 100.0 * x.inside / x.identified : 0.0,
                  x.identified ? std::sqrt(x.z2 / x.identified) : 0.0,
                  x.estimates ? x.estimate_sum / x.estimates : 0.0, x.bound_holds, x.bounded);
    else
      std::printf("  %-9s %-8s %3d/%-7d (claimed %.1f%%)\n", name.c_str(), "absent", x.identified, t.runs,
                  100.0 * x.identified / std::max(1, t.runs));
  }
  std::fflush(stdout);
}

}  // namespace allanite::test

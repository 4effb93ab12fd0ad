// SPDX-License-Identifier: GPL-3.0-or-later
// Where each term of a noise model dominates (region proposal) and the model's term names (see
// model_select.hpp). The choice of terms itself is the pipeline's (pipeline.cpp, fitAxis).
#include "allanite/model_select.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace allanite {

namespace {

// The named components of a model, each with its sigma^2 contribution at tau.
struct Component {
  std::string name;
  std::function<double(double)> avar;
};

std::vector<Component> components(const NoiseModel& m) {
  std::vector<Component> c;
  for (Term t : kAllTerms)
    if (m.isEnabled(t) && m.coefficient(t) > 0.0)
      c.push_back({std::string(termName(t)), [m, t](double tau) { return m.termAvar(t, tau); }});
  const auto gms = m.markovTerms();
  for (std::size_t k = 0; k < gms.size(); ++k)
    if (gms[k].sigma > 0.0)
      c.push_back({"GM" + std::to_string(k + 1),
                   [g = gms[k]](double tau) { return gaussMarkovAvar(g.sigma, g.correlation, tau); }});
  if (m.sinusoid && m.sinusoid->amplitude > 0.0)
    c.push_back({"SIN1", [s = *m.sinusoid](double tau) { return sinusoidAvar(s.amplitude, s.frequency, tau); }});
  return c;
}

}  // namespace

std::vector<TermBand> proposeRegions(const NoiseModel& model, std::span<const double> taus) {
  std::vector<double> t(taus.begin(), taus.end());
  t.erase(std::remove_if(t.begin(), t.end(), [](double x) { return !(std::isfinite(x) && x > 0.0); }), t.end());
  std::sort(t.begin(), t.end());
  const auto comps = components(model);
  std::vector<TermBand> bands;
  if (comps.empty()) return bands;
  for (double tau : t) {
    std::size_t best = 0;
    double best_v = -1.0;
    for (std::size_t c = 0; c < comps.size(); ++c) {
      const double v = comps[c].avar(tau);
      if (v > best_v) {
        best_v = v;
        best = c;
      }
    }
    if (!bands.empty() && bands.back().term == comps[best].name) bands.back().tau_hi = tau;
    else bands.push_back({comps[best].name, tau, tau});
  }
  return bands;
}

std::vector<std::string> modelTermNames(const NoiseModel& model) {
  std::vector<std::string> names;
  for (const auto& c : components(model)) names.push_back(c.name);
  return names;
}

}  // namespace allanite

// Where each fitted term of a noise model dominates (region proposal) and the model's term names.
// The choice of terms is the pipeline's: AnalysisSettings::select_terms (pipeline.cpp).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <span>
#include <string>
#include <vector>

#include "allanite/noise_model.hpp"

namespace allanite {

// Where one term of a model dominates (its share of sigma^2 is the largest of all terms).
struct TermBand {
  std::string term;         // "N", "GM1", "SIN1", ...
  double tau_lo = 0.0;      // s
  double tau_hi = 0.0;      // s
};

// The tau bands where each term of `model` dominates, over the given taus (ascending or not);
// adjacent taus with the same dominant term form one band. A term that never dominates has no band.
std::vector<TermBand> proposeRegions(const NoiseModel& model, std::span<const double> taus);

// The names of the model's terms: power laws in Q..R order, "GM1".., "SIN1".
std::vector<std::string> modelTermNames(const NoiseModel& model);

}  // namespace allanite

// Choosing the noise model: candidate term sets (the five power laws, up to three Gauss-Markov
// terms with physical correlation times, a sinusoid), scored by an information criterion, the
// smallest adequate set by default; and where each fitted term dominates (region proposal).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/fit.hpp"
#include "allanite/fit_range.hpp"
#include "allanite/noise_model.hpp"
#include "allanite/progress.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

// A term set: which power laws, how many Gauss-Markov terms, whether a sinusoid.
struct ModelTerms {
  std::array<bool, kNumTerms> power{false, true, true, true, false};
  int markov = 0;          // 0..kMaxMarkov
  bool sinusoid = false;

  // "N,B,K", "N,K,GM1,GM2", "Q,N,SIN1" (power laws in Q..R order, then GMs, then SIN1).
  [[nodiscard]] std::string name() const;
  // Free parameters: one per power law, two per GM (sigma, T), two for the sinusoid (A, f).
  [[nodiscard]] int parameters() const;
  friend bool operator==(const ModelTerms&, const ModelTerms&) = default;
};
// Parses "N,B,K,GM2,SIN" style lists (names as in name(); "GM" = one more GM, "GMk" = k of them,
// "SIN"/"SIN1"); nullopt on an unknown or repeated name, more than kMaxMarkov GMs, or an empty list.
std::optional<ModelTerms> parseModelTerms(std::string_view text);

// A fitted Gauss-Markov term and sinusoid with 1-sigma uncertainties.
struct MarkovFit {
  Coefficient sigma;        // U
  Coefficient correlation;  // T, s
};
struct SinusoidFit {
  Coefficient amplitude;    // U
  Coefficient frequency;    // Hz
};

// One candidate of the selection.
struct CandidateScore {
  ModelTerms terms;         // as fitted (terms that came out zero are dropped)
  double chi2 = 0.0;        // sum of squared residuals (y - model) / (model sqrt(2/edf))
  int dof = 0;
  double p_value = 0.0;     // of chi2 / kappa against chi-square(dof / kappa); kappa = mean points/octave
  bool adequate = false;    // p_value >= SelectionOptions::adequacy_p
  double criterion = 0.0;   // chi2 / kappa + parameters * ln(points / kappa) (BIC on effective points)
};

// Where one term of a model dominates (its share of sigma^2 is the largest of all terms).
struct TermBand {
  std::string term;         // "N", "GM1", "SIN1", ...
  double tau_lo = 0.0;      // s
  double tau_hi = 0.0;      // s
};

struct SelectionOptions {
  FitOptions fit;                          // method and identification settings (fit.terms unused)
  std::optional<ModelTerms> forced;        // fit exactly this set (the CLI's --terms), no selection
  FitRangeOptions range;                   // band-limit detection / user range
  bool detect_range = true;                // false: every point (unless range.tau_min/max are set)
  int max_markov = kMaxMarkov;             // GM terms the selection may add (0..3)
  bool allow_sinusoid = true;
  double adequacy_p = 0.01;                // a set is adequate when its p-value reaches this
  std::optional<double> lsb;               // the output's quantisation step (U), when known
  // Gauss-Markov correlation times are kept within [markov_min_tau0 tau0, markov_max_fraction T]
  // (T the record length): shorter is white noise, longer is a random walk over the record.
  double markov_min_tau0 = 3.0;
  double markov_max_fraction = 0.2;
};

struct ModelSelection {
  FitResult fit;                           // the chosen set's fit; residuals/used index the input curve
  ModelTerms terms;                        // the chosen set (model_terms in JSON)
  std::vector<MarkovFit> markov;           // GM1.. in the chosen model
  std::optional<SinusoidFit> sinusoid;     // SIN1 when in the chosen model
  FitRange range;                          // the tau range that was fitted
  std::optional<QuantisationCheck> quantisation;  // when the LSB is known
  std::vector<CandidateScore> candidates;  // every set tried, in the order tried
  bool selected = false;                   // false when the set was forced
  bool adequate = false;                   // the chosen set passed the adequacy test
  std::vector<TermBand> regions;           // proposeRegions() of the chosen model over the range
  std::vector<std::string> warnings;
};

// Fits the curve (an Allan-type deviation with edf, as for fitNoiseModel) with the smallest adequate
// term set, or the one with the lowest criterion when none is adequate; with options.forced, that
// set only. Power-law sets are fitted by fitNoiseModel; sets with GM or SIN terms by a weighted
// least-squares search with the same weights (var sigma^2 = 2 model^2 / edf, sd scaled by the
// points per octave), correlation times and frequencies bounded as in SelectionOptions.
// Fails like fitNoiseModel (Usage, TooShort, Cancelled).
Result<ModelSelection> selectNoiseModel(std::span<const DevPoint> curve, const SelectionOptions& options = {},
                                        const ProgressFn& progress = {});

// The tau bands where each term of `model` dominates, over the given taus (ascending or not);
// adjacent taus with the same dominant term form one band. A term that never dominates has no band.
std::vector<TermBand> proposeRegions(const NoiseModel& model, std::span<const double> taus);

// The names of the model's terms in name() order: power laws, "GM1".., "SIN1".
std::vector<std::string> modelTermNames(const NoiseModel& model);

}  // namespace allanite

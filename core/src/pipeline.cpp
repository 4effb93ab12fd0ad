// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/pipeline.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "allanite/bias.hpp"
#include "allanite/confidence.hpp"
#include "allanite/fit.hpp"
#include "allanite/fit_range.hpp"
#include "allanite/model_select.hpp"
#include "allanite/ramp_or_walk.hpp"
#include "allanite/record_builder.hpp"
#include "allanite/robust_allan.hpp"
#include "allanite/text_format.hpp"
#include "fit_internal.hpp"
#include "stat_engine.hpp"

namespace allanite {
namespace {

// The tau range a curve is fitted over: the user's, or the detected one (the band-limited short
// end left out).
FitRange fitRangeOf(std::span<const DevPoint> curve, const AnalysisSettings& settings) {
  FitRangeOptions o;
  if (settings.fit_range) {
    if (settings.fit_range->tau_min > 0.0) o.tau_min = settings.fit_range->tau_min;
    if (std::isfinite(settings.fit_range->tau_max)) o.tau_max = settings.fit_range->tau_max;
    if (!o.tau_min && !o.tau_max) {
      FitRange every;
      every.automatic = false;
      every.reason = "every point (set by the user)";
      return every;
    }
  }
  return detectFitRange(curve, o);
}

// The fit's options for one curve of `axis`: the regions of its quantity or axis, the estimator
// (the covariance across tau depends on it) and the tau range, also returned in *range.
FitOptions curveFitOptions(std::span<const DevPoint> curve, const std::string& axis, const std::string& unit,
                           const AnalysisSettings& s, FitRange* range) {
  FitOptions fo = s.fitOptionsFor(axis, unit);
  fo.statistic = s.curves.stat;
  *range = fitRangeOf(curve, s);
  fo.range = TauRange{range->tau_min, range->tau_max};
  return fo;
}

// A GLS fit can land away from the data: with a strongly correlated covariance the cheapest
// residual vector may be a model that runs parallel to the curve, above or below all of it (a
// misspecified model, e.g. a hump the terms cannot follow). Then fewer than half the fitted
// points lie inside the model's 95 % band. The paper's relative weights (1/sigma^4, no
// correlations) follow the curve's shape instead; their fit is kept when it puts more points
// inside the band. Either way the axis says so. Returns true when the fit was replaced.
bool guardFit(std::span<const DevPoint> curve, const FitOptions& options, FitResult& fit) {
  constexpr double kMinInside = 0.5;
  if (options.method != FitMethod::Weighted || fit.quality.fraction_inside >= kMinInside) return false;
  const std::string gls_inside = formatNumber(100.0 * fit.quality.fraction_inside, 2);
  FitOptions paper = options;
  paper.method = FitMethod::Paper;
  auto alt = fitNoiseModel(curve, paper);
  if (alt && alt->quality.fraction_inside > fit.quality.fraction_inside) {
    const std::string alt_inside = formatNumber(100.0 * alt->quality.fraction_inside, 2);
    fit = std::move(*alt);
    fit.warnings.push_back("the GLS fit left " + gls_inside + " % of the fitted points inside the model's 95 % band: "
                           "refitted with the paper's relative weights (" + alt_inside +
                           " % inside); its sigmas are the paper estimator's");
    return true;
  }
  fit.warnings.push_back("the fit lands outside the data: only " + gls_inside +
                         " % of the fitted points lie inside the model's 95 % band");
  return false;
}

std::string joined(const std::vector<std::string>& names);

// One axis's fit: the requested terms, with the detected range (every point when that range
// leaves too few), the paper's weights when the GLS fit leaves the data (guardFit), and, with
// AnalysisSettings::select_terms, the best extension by Q, R and one Gauss-Markov term.
struct AxisFit {
  FitResult fit;
  FitOptions options;       // as fitted (the chosen terms)
  bool fallback = false;    // guardFit replaced the GLS fit
  bool range_dropped = false;  // the detected range left too few points: every point was used
  std::string selection;    // how the terms were chosen ("" without selection)
};

Result<AxisFit> fitTerms(std::span<const DevPoint> curve, FitOptions fo, const FitRange& range) {
  AxisFit out;
  auto fit = fitNoiseModel(curve, fo);
  if (!fit && fit.error().code == ErrorCode::TooShort && range.tau_min > 0.0 && range.automatic) {
    fo.range = TauRange{};  // the detected range leaves too few points: fit them all
    out.range_dropped = true;
    fit = fitNoiseModel(curve, fo);
  }
  if (!fit) return fit.error();
  out.fallback = guardFit(curve, fo, *fit);
  out.fit = std::move(*fit);
  out.options = fo;
  return out;
}

// Parameters the fit determined (a Gauss-Markov term counts sigma and T, a sinusoid A and f).
int identifiedParameters(const FitResult& f) {
  int k = 0;
  for (int j = 0; j < kNumFitParams; ++j) k += f.parameter(j).identified ? 1 : 0;
  return k;
}

// BIC of a GLS fit: chi^2 under the model's own covariance + k ln(points). A deviance (-2 ln L:
// the Gaussian chi^2 + ln det C, or FitQuality::deviance, the estimates as log-normal) is the
// textbook criterion, and the 20-seed calibration study shows what it changes: on Q+N+R logs it
// picks R where chi^2 picks K (R 20/20 against K 20/20), but on N+B+K+GM logs it claims R, absent,
// in 45-50 % of the runs (chi^2: none), and B's coverage falls from 90 % to 50-58 %. Over the last
// decade of a 3 h record a rate random walk and a ramp are not told apart: a random walk's
// realisation carries a ramp of ~K / sqrt(T), and both models explain the few, strongly correlated
// long-tau estimates. So chi^2 stays the criterion of the Allan curve, and K or R is decided by
// the record's block means (rampOrWalk, below in fitAxisTerms), where a walk's wander about its
// trend shows and a ramp's absence of it.
//
// A sinusoid pays for its frequency search as well (the look-elsewhere effect): its frequency is
// the best of a dense search, and the best of N independent trials clears a chi-square threshold
// about N times as often as one. The AVAR of a sinusoid has one main lobe about an octave wide in
// tau, so the trials are the octaves of periods a selection accepts ([tau_first, tau_last / 2]):
// 2 ln(octaves) more, the Bonferroni step in -2 ln L (about 5 for a 3 h log at 100 Hz).
double sinusoidSearchPenalty(const FitResult& f) {
  if (!f.sin_amplitude.identified || !(f.tau_first > 0.0)) return 0.0;
  return 2.0 * std::log(std::max(1.0, std::log2(f.tau_last / (2.0 * f.tau_first))));
}

// BIC's complexity term: k ln(points).
double complexityPenalty(const FitResult& f) { return identifiedParameters(f) * std::log(std::max(2, f.points_used)); }

double selectionCriterion(const FitResult& f) { return f.quality.chi2 + complexityPenalty(f) + sinusoidSearchPenalty(f); }

double devianceCriterion(const FitResult& f) { return f.quality.deviance + complexityPenalty(f); }

std::string candidateLine(const AxisFit& c) {
  const std::string name = joined(modelTermNames(c.fit.model));
  return (name.empty() ? std::string("(no term)") : name) + " (χ²/dof " + formatNumber(c.fit.quality.reduced_chi2, 3) + ", BIC " +
         formatNumber(selectionCriterion(c.fit), 4) + (c.fit.quality.adequate ? ", adequate)" : ", not adequate)");
}

// Whether candidate a is preferred to b: adequate before not adequate, then a BIC lower by more
// than `margin`. Between candidates the margin is 0; a move away from the current set needs strong
// evidence (Kass & Raftery 1995: a BIC difference above 6). With a margin of 0 the 50-seed
// calibration study claimed R in 8 % of the logs without it and B in 6 % of white noise, on
// BIC gains below 1.
constexpr double kMoveMargin = 6.0;
bool preferred(const FitResult& a, const FitResult& b, double margin = 0.0) {
  if (a.quality.adequate != b.quality.adequate) return a.quality.adequate;
  return selectionCriterion(a) < selectionCriterion(b) - margin;
}

// Adds `extra` (over the fit's parameters) to the coefficients' covariance and refreshes their
// sigmas, intervals (sqrt(max(0, c^2 -/+ k sigma(c^2)))) and correlations.
void addCoefficientCovariance(FitResult& fit, const Eigen::MatrixXd& extra, double interval_sigmas) {
  fit.covariance += extra;
  for (int j = 0; j < kNumTerms; ++j) {
    if (extra(j, j) == 0.0) continue;
    Coefficient& c = fit.coefficients[static_cast<std::size_t>(j)];
    c.sigma = std::sqrt(fit.covariance(j, j));
    const double th = c.value * c.value, sth = 2.0 * c.value * c.sigma;
    c.ci_low = std::sqrt(std::max(0.0, th - interval_sigmas * sth));
    c.ci_high = std::sqrt(th + interval_sigmas * sth);
  }
  for (int a = 0; a < kNumFitParams; ++a)
    for (int b = 0; b < kNumFitParams; ++b) {
      const double n = std::sqrt(fit.covariance(a, a) * fit.covariance(b, b));
      fit.correlation(a, b) = a == b ? (fit.covariance(a, a) > 0.0 ? 1.0 : 0.0) : (n > 0.0 ? fit.covariance(a, b) / n : 0.0);
    }
}

// Model-selection uncertainty. A stepwise selection keeps the current set unless a candidate
// beats it by kMoveMargin, so a candidate with a BIC as low or lower can be left out; the chosen
// model's sigmas then say nothing of what that choice does to its coefficients (on a simulated
// N+B+K+GM log the selection kept N,B against N,B,GM1 at a BIC 5.7 lower, and B came out 2.3
// times the truth at 19 of its sigmas). So the candidates' spread about the chosen coefficients
// is added to their covariance with the BIC weights w = exp(-BIC/2) normalised over the chosen
// set and the candidates (Burnham & Anderson 2002, sec. 4.3: the unconditional variance, taken
// about the chosen value instead of the average). Only adequate candidates count when the chosen
// set is adequate. The five power-law coefficients of the chosen set are spread, a term a
// candidate does not identify counting at 0.
void addModelChoiceSpread(const std::vector<const FitResult*>& candidates, FitResult& fit, double interval_sigmas) {
  const double own = selectionCriterion(fit);
  double total = 1.0;  // the chosen set's weight (exp(0))
  Eigen::MatrixXd extra = Eigen::MatrixXd::Zero(kNumFitParams, kNumFitParams);
  std::string lead;
  double lead_weight = 0.0;
  for (const FitResult* c : candidates) {
    if (fit.quality.adequate && !c->quality.adequate) continue;
    // A candidate more than kMoveMargin below would have been chosen (screened and full fits
    // differ a little): its weight is capped there.
    const double w = std::exp(-0.5 * std::max(-kMoveMargin, selectionCriterion(*c) - own));
    if (!(w > 1e-6) || !std::isfinite(w)) continue;
    total += w;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(kNumFitParams);
    for (int j = 0; j < kNumTerms; ++j) {
      const Coefficient& mine = fit.coefficients[static_cast<std::size_t>(j)];
      if (!mine.identified) continue;
      const Coefficient& theirs = c->coefficients[static_cast<std::size_t>(j)];
      d(j) = (theirs.identified ? theirs.value : 0.0) - mine.value;
    }
    extra += w * d * d.transpose();
    if (w > lead_weight) {
      lead_weight = w;
      lead = joined(modelTermNames(c->model));
    }
  }
  extra /= total;
  std::string moved;
  for (int j = 0; j < kNumTerms; ++j) {
    const Coefficient& c = fit.coefficients[static_cast<std::size_t>(j)];
    // Spreads below a third of the sigma change it by under 5 %: left out (and not worth a word).
    if (!c.identified || !(extra(j, j) > 0.1025 * c.sigma * c.sigma)) {
      extra.row(j).setZero();
      extra.col(j).setZero();
      continue;
    }
    moved += std::string(moved.empty() ? "" : ", ") + std::string(termName(static_cast<Term>(j))) + " ×" +
             formatNumber(std::sqrt(1.0 + extra(j, j) / (c.sigma * c.sigma)), 3);
  }
  if (moved.empty()) return;
  addCoefficientCovariance(fit, extra, interval_sigmas);
  fit.sigma_kind += "; plus the spread of the candidate models near the chosen one (BIC weights)";
  const double delta = -2.0 * std::log(lead_weight);
  fit.warnings.push_back("model choice: candidates near the chosen set (the closest " + lead + ", BIC " +
                         (delta < 0.0 ? "lower by " : "higher by ") + formatNumber(std::abs(delta), 3) +
                         ") move the coefficients; their spread is added to the uncertainty: sigma of " + moved);
}

// The block means of the records a curve came from (AxisRecord::blocks, one per run for a pooled
// curve).
using BlockData = std::vector<const BlockMeans*>;

// rampOrWalk over independent records: the deviances add; nullopt when no record has one.
std::optional<RampOrWalk> rampOrWalkOver(const BlockData& records, const NoiseModel& walk, const NoiseModel& ramp) {
  std::optional<RampOrWalk> sum;
  for (const BlockMeans* b : records) {
    auto e = rampOrWalk(*b, walk, ramp);
    if (!e) continue;
    if (!sum) {
      sum = e;
      continue;
    }
    sum->deviance_difference += e->deviance_difference;
    sum->blocks += e->blocks;
  }
  return sum;
}

Result<AxisFit> fitAxisTerms(std::span<const DevPoint> curve, const FitOptions& fo, const FitRange& range, bool select,
                             const BlockData& blocks) {
  auto base = fitTerms(curve, fo, range);
  if (!base) return base;
  const bool regions = detail::anyRegion(fo);
  if (!select || fo.method != FitMethod::Weighted || regions) return base;
  // Stepwise selection from the requested terms. Each round tries every move on the current set:
  // add Q, R, a Gauss-Markov term (up to kMaxMarkov) or the sinusoid, or swap the rising term (K for R or R for K: over the
  // few long-tau points of a record the two can stand in for each other), and keeps the
  // preferred candidate when it beats the current set (adequate where the set is not, or a BIC
  // lower by more than kMoveMargin). A move counts only when the data
  // determine the term it brings in. Candidates are screened with a few GLS reweighting steps per
  // solve; the chosen set is refitted in full.
  constexpr int kGm = kNumTerms;       // index of the Gauss-Markov toggle
  constexpr int kSin = kNumTerms + 1;  // index of the sinusoid toggle
  auto has = [](const FitOptions& o, int t) {
    return t == kGm ? o.gauss_markov > 0 : t == kSin ? o.sinusoid : o.terms[static_cast<std::size_t>(t)];
  };
  auto set = [](FitOptions& o, int t, bool on) {  // a Gauss-Markov move adds or removes one term
    if (t == kGm) o.gauss_markov = std::clamp(o.gauss_markov + (on ? 1 : -1), 0, kMaxMarkov);
    else if (t == kSin) o.sinusoid = on;
    else o.terms[static_cast<std::size_t>(t)] = on;
  };
  // A Gauss-Markov term counts only as a hump inside the fitted taus: its Allan variance peaks
  // near 1.9 T, so T within [2 tau_first, tau_last / 2]. One at the edge of the range describes
  // the curve's end (a sensor's low-pass tail at the short end, the drift at the long end), where
  // it would take a share of N or K.
  // A sinusoid counts when its first null (tau = 1/f, after the peak at 0.371/f) lies inside
  // [tau_first, tau_last / 2]: the fitted range then shows its shape (null and second lobe), which
  // no power law has. (Its peak may lie before the range: a sensor's filter or the bump itself
  // can move the fitted range's start past it, as on a real accelerometer's 0.56 Hz mode.)
  // And the grid must resolve that shape: at least 6 fitted points from the peak to the second
  // lobe (0.371/f to 2/f, 2.4 octaves). On a sparse grid (octave) the lobes fall between the
  // points, and a sinusoid of any of many aliased frequencies fits the same few values.
  auto identified = [&curve](const FitResult& f, int t) {
    if (t == kSin) {
      if (!f.sin_amplitude.identified || !(f.sin_frequency.value > 0.0)) return false;
      const double null = 1.0 / f.sin_frequency.value;
      int resolved = 0;
      for (std::size_t i = 0; i < curve.size() && i < f.used.size(); ++i)
        resolved += f.used[i] && curve[i].tau >= 0.371 * null && curve[i].tau <= 2.0 * null ? 1 : 0;
      return null >= f.tau_first && null <= 0.5 * f.tau_last && resolved >= 6;
    }
    if (t != kGm) return f.coefficients[static_cast<std::size_t>(t)].identified;
    // Every Gauss-Markov term of the set (the one brought in among them) is a hump in the range.
    bool all = true;
    for (std::size_t j = 0; j < f.markov_sigma.size(); ++j) {
      if (!f.markov_sigma[j].requested) continue;
      const double T = f.markov_time[j].value;
      all = all && f.markov_sigma[j].identified && T >= 2.0 * f.tau_first && T <= 0.5 * f.tau_last;
    }
    return all;
  };
  const int q = termIndex(Term::Q), k = termIndex(Term::K), r = termIndex(Term::R);
  constexpr int kScreenSteps = 3;
  // Every set fitted (the base first), with its line for model_selection.
  struct Tried {
    FitOptions set;
    std::string line;
    std::optional<FitResult> fit;  // the candidate's (screened) fit when it brought its term in
  };
  auto sameSet = [](const FitOptions& a, const FitOptions& b) {
    return a.terms == b.terms && a.gauss_markov == b.gauss_markov && a.sinusoid == b.sinusoid;
  };
  std::vector<Tried> tried{{fo, "requested: " + candidateLine(*base), base->fit}};
  auto wasTried = [&](const FitOptions& o) {
    return std::any_of(tried.begin(), tried.end(), [&](const Tried& t) { return sameSet(t.set, o); });
  };
  AxisFit current = std::move(*base);
  FitOptions current_set = fo;
  bool changed = false;
  for (int round = 0; round < 3 + kMaxMarkov; ++round) {
    std::vector<std::pair<int, int>> moves;  // (term brought in, term taken out or -1)
    for (int t : {q, r})
      if (!has(current_set, t)) moves.emplace_back(t, -1);
    if (current_set.gauss_markov < kMaxMarkov) moves.emplace_back(kGm, -1);
    if (!current_set.sinusoid) moves.emplace_back(kSin, -1);
    if (has(current_set, k) && !has(current_set, r)) moves.emplace_back(r, k);
    if (has(current_set, r) && !has(current_set, k)) moves.emplace_back(k, r);
    std::optional<AxisFit> best;
    FitOptions best_set;
    for (const auto& [in, out] : moves) {
      FitOptions c = current_set;
      set(c, in, true);
      if (out >= 0) set(c, out, false);
      if (wasTried(c)) continue;
      if (c.reweight_steps == 0) c.reweight_steps = kScreenSteps;
      auto fit = fitTerms(curve, c, range);
      if (!fit) {
        if (fit.error().code == ErrorCode::Cancelled) return fit.error();
        continue;  // e.g. too few points for the larger set
      }
      const bool brought = identified(fit->fit, in);
      const auto name = [&c](int t) {
        return t == kGm ? "GM" + std::to_string(c.gauss_markov) : t == kSin ? std::string("SIN1") : std::string(termName(static_cast<Term>(t)));
      };
      const std::string move = out >= 0 ? name(out) + "→" + name(in) : "+" + name(in);
      tried.push_back({c, move + (brought ? ": " + candidateLine(*fit) : ": " + name(in) + " not identified"),
                       brought ? std::optional<FitResult>(fit->fit) : std::nullopt});
      if (!brought) continue;
      if (!best || preferred(fit->fit, best->fit)) {
        best = std::move(*fit);
        best_set = c;
      }
    }
    if (!best || !preferred(best->fit, current.fit, kMoveMargin)) break;
    current = std::move(*best);
    current_set = best_set;
    changed = true;
  }
  if (changed) {
    // The chosen set, fitted in full (every reweighting step).
    current_set.reweight_steps = fo.reweight_steps;
    auto full = fitTerms(curve, current_set, range);
    if (!full) return full.error();
    current = std::move(*full);
  }
  // K or R: the chosen rising term against the other one in its place. The Allan curve cannot
  // decide (see selectionCriterion); the record itself can: a random walk wanders about its trend, a ramp does not (rampOrWalk).
  // Where it favours the other term by more than kMoveMargin, that term is chosen; where it does
  // not decide and the deviance prefers the swap, the fit says the two are not told apart.
  const bool has_k = current.fit.coefficients[static_cast<std::size_t>(k)].identified;
  const bool has_r = current.fit.coefficients[static_cast<std::size_t>(r)].identified;
  std::string evidence_line;
  bool kr_decided = false;  // the block means favour one rising term by more than kMoveMargin
  if (has_k != has_r) {
    FitOptions swapped = current_set;
    set(swapped, has_k ? k : r, false);
    set(swapped, has_k ? r : k, true);
    std::optional<FitResult> alt;
    for (const Tried& t : tried)
      if (t.fit && sameSet(t.set, swapped)) alt = t.fit;
    if (!alt && !wasTried(swapped)) {
      swapped.reweight_steps = kScreenSteps;
      auto fit = fitTerms(curve, swapped, range);
      if (!fit && fit.error().code == ErrorCode::Cancelled) return fit.error();
      if (fit && identified(fit->fit, has_k ? r : k)) alt = std::move(fit->fit);
    }
    std::optional<RampOrWalk> evidence;
    if (alt)
      evidence = rampOrWalkOver(blocks, has_k ? current.fit.model : alt->model, has_k ? alt->model : current.fit.model);
    // > 0: the block means favour the other term.
    const double for_other = evidence ? (has_k ? 1.0 : -1.0) * evidence->deviance_difference : 0.0;
    const auto said = [&] {
      return "the record's " + std::to_string(evidence->blocks) + " block means of " + formatNumber(evidence->block_tau, 3) +
             " s favour " + (evidence->deviance_difference > 0.0 ? "the ramp" : "the random walk") + " by −2 ln L " +
             formatNumber(std::abs(evidence->deviance_difference), 3);
    };
    if (evidence) evidence_line = "; " + said();
    kr_decided = evidence && std::abs(evidence->deviance_difference) > kMoveMargin;
    if (alt && for_other > kMoveMargin && (alt->quality.adequate || !current.fit.quality.adequate)) {
      swapped.reweight_steps = fo.reweight_steps;
      auto full = fitTerms(curve, swapped, range);
      if (!full && full.error().code == ErrorCode::Cancelled) return full.error();
      if (full && identified(full->fit, has_k ? r : k)) {
        current = std::move(*full);
        current_set = swapped;
        current.fit.warnings.push_back(std::string(has_k ? "a ramp R in place of K: " : "a rate random walk K in place of R: ") +
                                       said() + (has_k ? " (it does not wander about its trend as a random walk would)" : " (it wanders about its trend as a random walk does)"));
      }
    } else if (alt && alt->quality.adequate && devianceCriterion(*alt) < devianceCriterion(current.fit) &&
               !(for_other < -kMoveMargin)) {
      const Coefficient& other = alt->coefficients[static_cast<std::size_t>(has_k ? r : k)];
      // No figure of merit from the deviance in the text: on simulated logs it prefers the ramp by
      // tens of units whether the truth is a ramp or a random walk.
      current.fit.warnings.push_back(std::string("the rise at long tau fits ") + (has_k ? "a ramp R = " : "a rate random walk K = ") +
                                     formatNumber(other.value, 4) + (has_k ? " in place of K" : " in place of R") +
                                     " too: the Allan curve does not tell a rate random walk from a ramp over the last decade of "
                                     "this record" +
                                     (evidence ? ", and " + said() + ", not enough to decide" : std::string()) +
                                     " (check the temperature for a drift); " + (has_k ? "K is reported" : "R is reported"));
    }
  }
  // The other candidates near the chosen one: their coefficients' spread is the selection's own
  // uncertainty (see addModelChoiceSpread). Where the block means decided K or R, a candidate with
  // the other rising term is not a reading of the data.
  std::vector<const FitResult*> near;
  for (const Tried& t : tried) {
    if (!t.fit || sameSet(t.set, current_set)) continue;
    if (kr_decided && has(t.set, k) != has(current_set, k)) continue;
    near.push_back(&*t.fit);
  }
  addModelChoiceSpread(near, current.fit, fo.interval_sigmas);
  std::string others;
  for (const Tried& t : tried)
    if (!sameSet(t.set, current_set)) others += (others.empty() ? "" : "; ") + t.line;
  current.selection = "model " + candidateLine(current) + " chosen by stepwise selection (adequate first, then a BIC = χ² + k ln n (+ 2 ln of the octaves searched for a sinusoid) lower by more than 6" +
                      (evidence_line.empty() ? std::string() : "; K or R by the likelihood of the block means, by more than 6") + ")" + evidence_line +
                      (others.empty() ? std::string() : "; also tried: " + others);
  return current;
}

// Model-form uncertainty from the fitted range. A GLS sigma says how well the data determine a
// coefficient if the model is right; on a real sensor the short-tau end of the range is where a
// misspecification (the filter's tail, a hump) pulls hardest, because those points have the most
// edf. So the chosen set is refitted without the first octave of the range. Under the model
// both fits are consistent and the full one efficient, so the shift d = c_sub - c_full has
// variance sigma_sub^2 - sigma_full^2 (Hausman 1978); a shift beyond 2 of its sigmas is the
// model's, not the noise's, and it is added to the coefficients' covariance (d d^T over the
// terms that moved), with a warning naming it. The derived figures (tau_opt, sigma_min) take it
// through the covariance. The variance of d is floored at 1 % of sigma_full^2: a coefficient the
// dropped points hardly inform (K, R) moves little either way.
void addRangeShift(std::span<const DevPoint> curve, const FitOptions& fo, FitResult& fit) {
  const bool regions = detail::anyRegion(fo);
  if (fo.method != FitMethod::Weighted || regions || !(fit.tau_first > 0.0)) return;
  FitOptions sub = fo;
  sub.range.tau_min = 2.0 * fit.tau_first;
  int left = 0;
  for (std::size_t i = 0; i < curve.size() && i < fit.used.size(); ++i) left += fit.used[i] && curve[i].tau >= sub.range.tau_min ? 1 : 0;
  const int params = identifiedParameters(fit);
  if (params == 0 || left < params + 4) return;
  auto alt = fitNoiseModel(curve, sub);
  if (!alt) return;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(kNumFitParams);
  std::string moved;
  for (int j = 0; j < kNumTerms; ++j) {
    const Coefficient& a = fit.coefficients[static_cast<std::size_t>(j)];
    const Coefficient& b = alt->coefficients[static_cast<std::size_t>(j)];
    if (!a.identified || !b.identified || !(a.value > 0.0)) continue;
    const double shift = b.value - a.value;
    const double var = std::max(b.sigma * b.sigma - a.sigma * a.sigma, 0.01 * a.sigma * a.sigma);
    if (!(shift * shift > 4.0 * var)) continue;
    d(j) = shift;
    moved += std::string(moved.empty() ? "" : ", ") + std::string(termName(static_cast<Term>(j))) + " by " +
             formatNumber(100.0 * shift / a.value, 2) + " % (" + formatNumber(std::abs(shift) / std::sqrt(var), 2) + "σ)";
  }
  if (moved.empty()) return;
  addCoefficientCovariance(fit, d * d.transpose(), fo.interval_sigmas);
  fit.sigma_kind += "; plus the shift when the first octave of the fitted range is left out";
  fit.warnings.push_back("model form: without the first octave of the fitted range (tau < " + formatNumber(sub.range.tau_min, 3) +
                         " s) " + moved + " move beyond their sigmas; that shift is added to their uncertainty");
}

Result<AxisFit> fitAxis(std::span<const DevPoint> curve, const FitOptions& fo, const FitRange& range, bool select,
                        const BlockData& blocks) {
  auto chosen = fitAxisTerms(curve, fo, range, select, blocks);
  if (chosen) addRangeShift(curve, chosen->options, chosen->fit);
  return chosen;
}

// The runs' curves averaged point by point (the same m on every run): sigma^2 weighted by each
// point's number of terms, n and edf summed, so that the fit's covariance is that of the mean.
std::optional<std::vector<DevPoint>> pooledCurve(const std::vector<const AxisRecord*>& runs, std::string& why) {
  const auto& first = runs.front()->curve;
  for (const AxisRecord* a : runs) {
    bool same = a->curve.size() == first.size() && a->tau0 == runs.front()->tau0;
    for (std::size_t i = 0; same && i < first.size(); ++i) same = a->curve[i].m == first[i].m;
    if (!same) {
      why = "the runs' tau grids differ";
      return std::nullopt;
    }
  }
  std::vector<DevPoint> out = first;
  for (std::size_t i = 0; i < out.size(); ++i) {
    double sum = 0.0, edf = 0.0;
    std::int64_t n = 0;
    for (const AxisRecord* a : runs) {
      const DevPoint& q = a->curve[i];
      sum += static_cast<double>(q.n) * q.dev * q.dev;
      n += q.n;
      edf += q.edf;
    }
    out[i].n = n;
    out[i].dev = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : kNaN;
    out[i].edf = edf;
    out[i].dev_lo = out[i].dev_hi = kNaN;
  }
  return out;
}

// Wald homogeneity test of the runs' coefficients against the pooled ones (see PooledRecord).
void homogeneityTest(const std::vector<const FitResult*>& fits, const FitResult& pooled, PooledRecord& out) {
  std::vector<int> ids;
  for (int j = 0; j < kNumTerms; ++j) {
    bool every = pooled.coefficients[static_cast<std::size_t>(j)].identified;
    for (const FitResult* f : fits) every = every && f->coefficients[static_cast<std::size_t>(j)].identified;
    if (every) ids.push_back(j);
  }
  if (ids.empty()) {
    out.test = "no term is identified in the pooled fit and in every run: no test";
    return;
  }
  const auto p = static_cast<Eigen::Index>(ids.size());
  double chi2 = 0.0;
  int used = 0;
  for (const FitResult* f : fits) {
    Eigen::MatrixXd c(p, p);
    Eigen::VectorXd d(p);
    for (Eigen::Index a = 0; a < p; ++a) {
      d(a) = f->coefficients[static_cast<std::size_t>(ids[a])].value - pooled.coefficients[static_cast<std::size_t>(ids[a])].value;
      for (Eigen::Index b = 0; b < p; ++b) c(a, b) = f->covariance(ids[a], ids[b]);
    }
    Eigen::LDLT<Eigen::MatrixXd> ldlt(c);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) continue;
    chi2 += d.dot(ldlt.solve(d));
    ++used;
  }
  std::string names;
  for (int j : ids) {
    if (!names.empty()) names += ',';
    names += termName(static_cast<Term>(j));
  }
  if (used < 2) {
    out.test = "the runs' covariances of " + names + " are singular: no test";
    return;
  }
  out.chi2 = chi2;
  out.dof = (used - 1) * static_cast<int>(p);
  out.p_value = chiSquarePValue(chi2, out.dof);
  out.test = "Wald test that the " + std::to_string(used) + " runs share " + names +
             " (each run's covariance, inflated where its fit is not adequate)";
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

namespace {

bool forEachParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& job,
                     const std::function<bool(std::size_t)>& progress);  // below, with the fits

// Axes of at most this many samples are computed side by side, one per worker with its own
// workspace (phase and identification buffers, ~16 bytes a sample in flight per worker); longer
// ones one after another, each on all the workers and in one reused workspace, so that a long
// log needs its samples' memory and one axis's buffers. Either way every axis gets the same
// StatOptions::threads: its curve is the same bit for bit.
constexpr std::size_t kSideBySideSamples = std::size_t{1} << 21;

// One axis's curve: the statistic and the non-Gaussian flags from the phase it was built from,
// or the robust estimator.
Result<std::vector<DevPoint>> axisCurve(const Axis& axis, const AnalysisSettings& settings, const StatOptions& stat,
                                        StatWorkspace& ws, const ProgressFn& progress) {
  if (settings.robust) {
    auto robust = computeRobustAllan(axis.data, axis.kind, axis.tau0, stat, {}, progress);
    if (!robust) return robust.error();
    return std::move(robust->points);
  }
  auto curve = computeStatistic(axis, stat, progress, &ws);
  if (curve) flagNonGaussianPointsOfPhase(ws.phase(), stat.stat, *curve, stat.threads);
  return curve;
}

// The block means of the phase the curve was built from (after axisCurve; none for the robust
// estimator, which builds no phase here).
BlockMeans axisBlocks(const Axis& axis, const AnalysisSettings& settings, const StatWorkspace& ws) {
  if (settings.robust) return {};
  return blockMeans(ws.phase(), axis.tau0);
}

}  // namespace

Result<AnalysisRecord> computeCurves(const Session& session, const AnalysisSettings& settings,
                                     AnalysisProvenance provenance, const ProgressFn& progress) {
  if (auto ok = settings.validate(); !ok) return ok.error();
  AnalysisRecord rec;
  rec.session = session.name;
  rec.created_utc = utcNowIso8601();
  rec.sources = std::move(provenance.sources);
  rec.import = std::move(provenance.import);
  rec.settings = settings;
  const StatOptions stat = settings.statOptionsForFit();
  const bool blank_intervals = !settings.showsIntervals();
  std::vector<std::pair<const Run*, const Axis*>> axes;
  std::size_t longest = 0;
  for (const auto& run : session.runs)
    for (const auto& axis : run.axes) {
      axes.emplace_back(&run, &axis);
      longest = std::max(longest, axis.data.size());
    }
  const double span = 1.0 / static_cast<double>(std::max<std::size_t>(1, axes.size()));
  std::vector<Result<std::vector<DevPoint>>> curves(axes.size(), Error::cancelled());
  // The records without their curves (the samples' LSB is a sort of 2e5 of them) with the curves.
  std::vector<AxisRecord> records(axes.size());
  auto compute = [&](std::size_t i, StatWorkspace& ws, const ProgressFn& sub) {
    curves[i] = axisCurve(*axes[i].second, settings, stat, ws, sub);
    if (curves[i]) {
      records[i] = makeAxisRecord(*axes[i].first, *axes[i].second, {});
      records[i].blocks = axisBlocks(*axes[i].second, settings, ws);
    }
  };
  if (longest <= kSideBySideSamples && axes.size() > 1) {
    // Short axes: too little work each to keep both cores busy inside one. The progress callback
    // is called from this thread only: the axes it computes itself report through it, the
    // workers' axes see its cancel through `stop`.
    const std::thread::id caller = std::this_thread::get_id();
    std::atomic<bool> failed{false}, stop{false};
    std::atomic<std::size_t> axes_done{0};
    const bool finished = forEachParallel(
        axes.size(), stat.threads,
        [&](std::size_t i) {
          StatWorkspace ws;
          compute(i, ws, [&](double f) {
            if (std::this_thread::get_id() == caller &&
                !reportProgress(progress, std::min(1.0, (static_cast<double>(axes_done.load()) + f) * span)))
              stop = true;
            return !stop.load();
          });
          if (!curves[i]) failed = true;
          ++axes_done;
        },
        [&](std::size_t done) { return !failed && !stop && reportProgress(progress, static_cast<double>(done) * span); });
    if (stop || (!failed && (!finished || !reportProgress(progress, 1.0)))) return Error::cancelled();
  } else {
    StatWorkspace ws;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const double base = static_cast<double>(i) * span;
      compute(i, ws, [&](double f) { return reportProgress(progress, base + span * f); });
      if (!curves[i]) break;
      if (!reportProgress(progress, static_cast<double>(i + 1) * span)) return Error::cancelled();
    }
  }
  // In axis order: the first axis that failed is the one named (every axis before it has run).
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const Run& run = *axes[i].first;
    const Axis& axis = *axes[i].second;
    Result<std::vector<DevPoint>>& curve = curves[i];
    if (!curve) {
      Error e = curve.error();
      if (e.path.empty()) e.path = run.source_path;
      if (e.message.find(axis.name) == std::string::npos) e.message = run.name + " / " + axis.name + ": " + e.message;
      return e;
    }
    // The fit's covariance structure is built here, with the curves (fitRecord runs live), one
    // axis after another: axes of one length and grid share one cached structure. It spans the
    // whole curve, so any fit range or region takes its rows.
    if (settings.do_fit && settings.fits()) prepareFit(*curve, stat.stat);
    if (blank_intervals)
      for (auto& p : *curve) p.dev_lo = p.dev_hi = kNaN;
    records[i].curve = std::move(*curve);
    rec.axes.push_back(std::move(records[i]));
  }
  return rec;
}

namespace {

// Runs job(i) for every i < count on up to `threads` threads, this one included (0: the
// hardware's, at most 8; 1: this thread only). The axes' fits are independent and each is a
// few to a few hundred milliseconds (model selection). `progress(done)` is called from this
// thread only, after each job it ran; when it returns false no further job starts and the
// result is false. An exception of a job is rethrown here after every thread has stopped.
bool forEachParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& job,
                     const std::function<bool(std::size_t)>& progress) {
  // As the statistics' workers (a fit is worth a thread whatever its length).
  const auto workers = std::min(static_cast<std::size_t>(detail::workerCount(threads, 1e9)), std::max<std::size_t>(1, count));
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto take = [&]() -> bool {
    const std::size_t i = next.fetch_add(1);
    if (i >= count || stop) return false;
    try {
      job(i);
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
    done.fetch_add(1);
    return true;
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w)
    pool.emplace_back([&] {
      while (take()) {
      }
    });
  bool ok = true;
  while (take())
    if (progress && !progress(done.load())) {
      ok = false;
      stop = true;
    }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return ok;
}

// The pooled fit of one axis over its runs (two or more with a fit), into sm.pooled.
void pooledFit(const AnalysisRecord& rec, const std::vector<std::optional<FitResult>>& fits, const AnalysisSettings& s,
               AxisSummary& sm) {
  std::vector<const AxisRecord*> runs;
  std::vector<const FitResult*> run_fits;
  for (std::size_t i = 0; i < rec.axes.size(); ++i)
    if (rec.axes[i].axis == sm.axis && fits[i]) {
      runs.push_back(&rec.axes[i]);
      run_fits.push_back(&*fits[i]);
    }
  PooledRecord& out = sm.pooled;
  out = PooledRecord{};
  out.runs = static_cast<int>(runs.size());
  if (runs.size() < 2) {
    out.reason = "fewer than two runs with a fit";
    return;
  }
  auto curve = pooledCurve(runs, out.reason);
  if (!curve) return;
  FitRange range;
  const FitOptions fo = curveFitOptions(*curve, sm.axis, runs.front()->unit, s, &range);
  BlockData blocks;
  for (const AxisRecord* a : runs) blocks.push_back(&a->blocks);
  auto chosen = fitAxis(*curve, fo, range, s.select_terms, blocks);
  if (!chosen) {
    out.reason = "the pooled fit failed: " + chosen.error().message;
    return;
  }
  const FitResult* fit = &chosen->fit;
  auto bias = biasAccuracy(*fit);
  AxisRecord tmp;
  tmp.curve = *curve;
  setAxisFit(tmp, *fit, bias ? &*bias : nullptr, chosen->options);
  out.found = true;
  out.terms = std::move(tmp.terms);
  out.quality = tmp.fit_quality;
  out.bias = tmp.bias;
  out.model_terms = joined(modelTermNames(fit->model));
  homogeneityTest(run_fits, *fit, out);
}

}  // namespace

Status fitRecord(AnalysisRecord& rec, const AnalysisSettings& settings, const ProgressFn& progress) {
  AnalysisSettings s = settings;
  s.curves = rec.settings.curves;  // the curves were computed with these
  if (auto ok = s.validate(); !ok) return ok;
  rec.settings = s;
  rec.notes.clear();
  rec.summary.clear();
  rec.tables.clear();
  const std::size_t total = std::max<std::size_t>(1, rec.axes.size());
  std::vector<std::optional<FitResult>> fits(rec.axes.size());  // for the pooled fits' test
  for (AxisRecord& a : rec.axes) {
    clearAxisFit(a);
    if (!s.fits() && s.do_fit) a.fit_error = "the noise model needs ADEV, OADEV or TOTDEV";
  }
  // The axes' fits on the worker threads, then filled in in axis order.
  std::vector<FitRange> ranges(rec.axes.size());
  std::vector<std::optional<Result<AxisFit>>> results(rec.axes.size());
  if (s.fits()) {
    const bool finished = forEachParallel(
        rec.axes.size(), s.curves.threads,
        [&](std::size_t i) {
          const AxisRecord& a = rec.axes[i];
          const FitOptions fo = curveFitOptions(a.curve, a.axis, a.unit, s, &ranges[i]);
          results[i] = fitAxis(a.curve, fo, ranges[i], s.select_terms, BlockData{&a.blocks});
        },
        [&](std::size_t done) { return reportProgress(progress, 0.9 * static_cast<double>(done) / static_cast<double>(total)); });
    if (!finished) return Error::cancelled();
  }
  for (std::size_t i = 0; i < rec.axes.size() && s.fits(); ++i) {
    AxisRecord& a = rec.axes[i];
    const std::string who = a.run + " / " + a.axis + ": ";
    const FitRange& range = ranges[i];
    Result<AxisFit>& chosen = *results[i];
    if (!chosen) {
      if (chosen.error().code == ErrorCode::Cancelled) return chosen.error();
      a.fit_error = chosen.error().message;
      rec.notes.push_back(who + "fit failed: " + chosen.error().message);
      continue;
    }
    const FitResult& fit = chosen->fit;
    auto bias = biasAccuracy(fit);
    if (!bias) rec.notes.push_back(who + "bias accuracy: " + bias.error().message);
    setAxisFit(a, fit, bias ? &*bias : nullptr, chosen->options);
    a.fit_range = range;
    if (chosen->range_dropped) {
      a.fit_range = FitRange{};
      a.fit_range.reason = "the detected range left too few points: every point is used";
    }
    a.model_terms = joined(modelTermNames(fit.model));
    a.model_selection = chosen->selection;
    if (std::isfinite(a.lsb)) {
      // The output's LSB against the fit: white noise below what the rounding alone adds, a Q far
      // above it, or noise spanning too few steps to be white.
      const auto value = [&](Term t) {
        const Coefficient& c = fit.coefficient(t);
        return c.identified ? c.value : 0.0;
      };
      const QuantisationCheck q = checkQuantisation(a.lsb, a.tau0, a.curve, value(Term::N), value(Term::Q));
      if (!q.note.empty()) {
        a.fit_warnings.push_back("quantisation: " + q.note);
        rec.notes.push_back(who + "quantisation: " + q.note);
      }
    }
    a.fit_fallback = chosen->fallback;
    fits[i] = std::move(chosen->fit);
    for (const auto& w : fits[i]->warnings) rec.notes.push_back(who + w);
  }
  if (!s.fits()) {
    if (s.do_fit) rec.notes.push_back("no noise-model fit: the noise model needs ADEV, OADEV or TOTDEV");
    return Ok{};
  }
  rec.summary = runToRunSummary(rec.axes, s.fit, s.alpha);
  if (!forEachParallel(
          rec.summary.size(), s.curves.threads, [&](std::size_t k) { pooledFit(rec, fits, s, rec.summary[k]); },
          [&](std::size_t done) {
            return reportProgress(progress, 0.9 + 0.1 * static_cast<double>(done) / static_cast<double>(rec.summary.size()));
          }))
    return Error::cancelled();
  // One run-to-run table per quantity: gyro and accel axes never share a row's unit.
  std::vector<std::string> units;
  for (const auto& sm : rec.summary)
    if (std::find(units.begin(), units.end(), sm.unit) == units.end()) units.push_back(sm.unit);
  for (const std::string& unit : units) {
    std::vector<AxisSummary> part;
    for (const auto& sm : rec.summary)
      if (sm.unit == unit) part.push_back(sm);
    StatsTable t = runToRunTable(rec.axes, part);
    if (t.rows.empty()) continue;
    if (units.size() > 1) t.title += " — " + unit;
    rec.tables.push_back(std::move(t));
  }
  return Ok{};
}

Result<AnalysisRecord> analyze(const Session& session, const AnalysisSettings& settings, AnalysisProvenance provenance,
                               const ProgressFn& progress) {
  // Curves take nearly all the time; the fits the last few percent.
  auto rec = computeCurves(session, settings, std::move(provenance),
                           [&](double f) { return reportProgress(progress, 0.95 * f); });
  if (!rec) return rec;
  if (auto st = fitRecord(*rec, settings, [&](double f) { return reportProgress(progress, 0.95 + 0.05 * f); }); !st)
    return st.error();
  return rec;
}

}  // namespace allanite

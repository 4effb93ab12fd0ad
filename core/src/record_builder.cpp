// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/record_builder.hpp"

#include "allanite/fit_range.hpp"

#include <algorithm>
#include <cmath>

#include "allanite/multirun.hpp"
#include "allanite/text_format.hpp"

namespace allanite {
namespace {

Estimate plusMinus(double value, double sigma) {
  if (!std::isfinite(value)) return Estimate{};
  if (!(std::isfinite(sigma) && sigma > 0.0)) return Estimate{value, kNaN, kNaN};
  return Estimate{value, value - sigma, value + sigma};
}

ParamRecord paramRecord(std::string name, const Coefficient& c) {
  ParamRecord p;
  p.name = std::move(name);
  p.determined = c.identified;
  if (c.identified) {
    p.value = plusMinus(c.value, c.sigma);
    p.sigma = c.sigma;
  } else {
    p.upper_bound = c.upper_bound > 0.0 ? c.upper_bound : kNaN;
    p.value = Estimate{kNaN, 0.0, p.upper_bound};
  }
  return p;
}

// The paper's tau_opt and sigma^2_min of an axis summary: from the model of the mean
// coefficients (summarizeRuns), uncertainty propagated from the covariance of the mean.
void fillMeanModel(const std::vector<AxisRecord>& axes, AxisSummary& s, double alpha) {
  std::vector<FitResult> fits;
  for (const auto& a : axes) {
    if (!a.has_fit || a.axis != s.axis) continue;
    FitResult f;
    for (const auto& t : a.terms) {
      Coefficient& c = f.coefficients[static_cast<std::size_t>(termIndex(t.term))];
      c.requested = true;
      c.identified = t.determined;
      c.value = t.determined ? t.coefficient.value : 0.0;
      c.estimate = std::isfinite(t.estimate) ? t.estimate : c.value;
      // One run: the fit's own (diagonal) covariance of the coefficients.
      const auto j = termIndex(t.term);
      f.covariance(j, j) = std::isfinite(t.sigma) ? t.sigma * t.sigma : 0.0;
    }
    fits.push_back(std::move(f));
  }
  if (fits.empty()) return;
  std::vector<const FitResult*> ptrs;
  for (const auto& f : fits) ptrs.push_back(&f);
  auto summary = summarizeRuns(ptrs, alpha);
  if (!summary) return;
  const std::pair<const char*, const SummaryValue*> values[] = {
      {"tau_opt", &summary->tau_opt}, {"bias_var_min", &summary->var_min}, {"bias_sigma_min", &summary->sigma_min}};
  for (auto& st : s.stats)
    for (const auto& [name, v] : values) {
      if (st.quantity != name) continue;
      st.reason = v->reason;
      if (!v->known) continue;
      st.model_value = v->value;
      st.model_sigma = v->sigma;
      if (v->lo > 0.0 && v->hi > v->lo) {
        st.model_lo = v->lo;
        st.model_hi = v->hi;
      }
    }
}

}  // namespace

AxisRecord makeAxisRecord(const Run& run, const Axis& axis, std::vector<DevPoint> curve) {
  AxisRecord a;
  a.run = run.name;
  a.file = run.source_path.empty() ? "demo:" + run.name : run.source_path;
  a.axis = axis.name;
  a.unit = axis.unit;
  a.kind = std::string(dataKindName(axis.kind));
  a.tau0 = axis.tau0;
  a.samples = axis.size();
  if (axis.kind == DataKind::Rate)
    if (const auto q = estimateLsb(axis.data)) a.lsb = *q;
  a.curve = std::move(curve);
  return a;
}

void clearAxisFit(AxisRecord& a) {
  a.has_fit = false;
  a.fit_method.clear();
  a.fit_error.clear();
  a.terms.clear();
  a.gauss_markov.reset();
  a.more_markov.clear();
  a.sinusoid.reset();
  a.params.clear();
  a.fit_chi2 = kNaN;
  a.fit_quality = FitQuality{};
  a.fit_range = FitRange{};
  a.model_terms.clear();
  a.model_selection.clear();
  a.fit_fallback = false;
  a.sigma_kind.clear();
  a.fit_points = 0;
  a.ieee952 = SlopeReadoffs{};
  a.fit_warnings.clear();
  a.bias = BiasAccuracyRecord{};
}

void setAxisFit(AxisRecord& a, const FitResult& fit, const BiasAccuracy* bias, const FitOptions& fit_options) {
  clearAxisFit(a);
  a.has_fit = true;
  a.fit_method = std::string(fitMethodName(fit.method));
  a.fit_chi2 = fit.dof > 0 ? fit.reduced_chi2 : kNaN;
  a.fit_points = fit.points_used;
  a.fit_quality = fit.quality;
  a.sigma_kind = fit.sigma_kind;
  a.ieee952 = fit.ieee952;
  a.fit_warnings = fit.warnings;
  for (Term t : kAllTerms) {
    const Coefficient& c = fit.coefficient(t);
    if (!c.requested) continue;
    TermRecord tr;
    tr.term = t;
    tr.determined = c.identified && c.value > 0.0;
    if (tr.determined) {
      tr.coefficient = plusMinus(c.value, c.sigma);
      tr.sigma = c.sigma;
    } else {
      tr.upper_bound = c.upper_bound > 0.0 ? c.upper_bound : kNaN;
      tr.coefficient = Estimate{kNaN, 0.0, tr.upper_bound};
    }
    tr.estimate = c.estimate;
    tr.ci_low = c.ci_low;
    tr.ci_high = c.ci_high;
    tr.reason = tr.determined ? std::string() : (c.reason.empty() ? std::string("not identified") : c.reason);
    if (const auto& reg = fit_options.regions[static_cast<std::size_t>(termIndex(t))]; reg)
      tr.region = std::make_pair(reg->tau_min, reg->tau_max);
    a.terms.push_back(tr);
  }
  // The extra terms asked for (GM1..GM3 in order of T, SIN1), by their fitParamName.
  for (int id = kNumTerms; id < kNumFitParams; ++id)
    if (fit.parameter(id).requested) a.params.push_back(paramRecord(std::string(fitParamName(id)), fit.parameter(id)));
  a.gauss_markov = fit.model.gauss_markov;  // the model holds the identified ones only
  a.more_markov = fit.model.more_markov;
  a.sinusoid = fit.model.sinusoid;
  if (!bias) return;
  a.bias.closed_form = bias->closed_form;
  a.bias.found = bias->has_minimum && std::isfinite(bias->tau_opt);
  a.bias.reason = bias->reason;
  a.bias.floor = bias->floor;
  a.bias.minimum_in_data = bias->minimum_in_data;
  a.bias.agrees_with_floor = bias->agrees_with_floor;
  if (a.bias.found) {
    // Positive quantities: the log-scale intervals of biasAccuracy (never below zero).
    auto logInterval = [](double v, double lo, double hi) {
      return lo > 0.0 && hi > lo ? Estimate{v, lo, hi} : Estimate{v, kNaN, kNaN};
    };
    a.bias.tau_opt = logInterval(bias->tau_opt, bias->tau_opt_lo, bias->tau_opt_hi);
    a.bias.avar_min = logInterval(bias->var_min, bias->var_min_lo, bias->var_min_hi);
    a.bias.sigma_min = logInterval(bias->sigma_min, bias->sigma_min_lo, bias->sigma_min_hi);
    a.bias.tau_opt_sigma = bias->tau_opt_sigma;
    a.bias.avar_min_sigma = bias->var_min_sigma;
    a.bias.sigma_min_sigma = bias->sigma_min_sigma;
    if (!a.curve.empty() && bias->tau_opt > a.curve.back().tau)
      a.bias.note = "tau_opt lies beyond the longest measured tau (" + formatNumber(a.curve.back().tau, 4) +
                    " s): extrapolated from the model";
  } else {
    // Without a minimum the model's floor is only a lower bound of sigma_min (the terms the data
    // could not determine can only add to it): kept as the value, never shown as one.
    // A floor of 0 bounds nothing: unknown (NaN), as the results JSON writes it (null).
    a.bias.sigma_min = Estimate{bias->sigma_min > 0.0 ? bias->sigma_min : kNaN, kNaN, kNaN};
    a.bias.avar_min = Estimate{bias->var_min > 0.0 ? bias->var_min : kNaN, kNaN, kNaN};
    if (bias->tau_opt_lower_bound > 0.0) a.bias.tau_opt_lower_bound = bias->tau_opt_lower_bound;
    a.bias.note = bias->tau_opt_lower_bound > 0.0
                      ? "no minimum: the rate random walk is not resolved; tau_opt >= " +
                            formatNumber(bias->tau_opt_lower_bound, 4) + " s"
                      : "no minimum: the model keeps falling over the measured range";
  }
  if (!bias->note.empty()) a.bias.note += (a.bias.note.empty() ? "" : "; ") + bias->note;
}

SourceRecord makeSourceRecord(const ImportSummary& summary) {
  SourceRecord s;
  s.path = summary.path;
  s.bytes = summary.bytes;
  s.rows = summary.rows_read;
  s.rate_hz = summary.rate_hz;
  s.duration_s = summary.duration;
  for (const auto& w : summary.warnings)
    s.warnings.push_back((w.line > 0 ? "line " + std::to_string(w.line) + ": " : std::string()) + w.message);
  if (summary.warnings_dropped > 0) s.warnings.push_back(std::to_string(summary.warnings_dropped) + " more warnings");
  s.signal_shape = summary.signal_shape;
  for (const auto& c : summary.spike_changes)  // --spikes remove|split: every touched sample
    s.warnings.push_back("line " + std::to_string(c.line) + ": axis '" + c.axis + "' spike " +
                         formatNumber(c.old_value, 8) +
                         (std::isnan(c.new_value) ? " dropped" : " replaced by " + formatNumber(c.new_value, 8)));
  return s;
}

std::vector<AxisSummary> runToRunSummary(const std::vector<AxisRecord>& axes, const FitOptions& fit, double alpha) {
  // An axis's quantities: the requested terms and those model selection added on any of its runs
  // (Q..R order, then GM1..GM3, then SIN), then the bias figures.
  auto quantitiesOf = [&](const std::string& axis) {
    std::vector<std::string> q;
    for (Term t : kAllTerms) {
      bool used = fit.terms[static_cast<std::size_t>(termIndex(t))];
      for (const auto& a : axes)
        if (a.axis == axis)
          for (const auto& tr : a.terms) used = used || tr.term == t;
      if (used) q.emplace_back(termName(t));
    }
    for (int id = kNumTerms; id < kNumFitParams; ++id) {  // an extra term is two parameters
      const std::string name(fitParamName(id));
      bool used = requestsParameter(fit, id);
      for (const auto& a : axes)
        if (a.axis == axis)
          for (const auto& p : a.params) used = used || p.name == name;
      if (used) q.push_back(name);
    }
    for (const char* b : {"tau_opt", "bias_var_min", "bias_sigma_min"}) q.emplace_back(b);
    return q;
  };

  auto valueOf = [](const AxisRecord& a, const std::string& q) -> std::optional<double> {
    if (q == "tau_opt") return a.bias.found ? std::optional<double>(a.bias.tau_opt.value) : std::nullopt;
    if (q == "bias_var_min") return a.bias.found ? std::optional<double>(a.bias.avar_min.value) : std::nullopt;
    if (q == "bias_sigma_min") return a.bias.found ? std::optional<double>(a.bias.sigma_min.value) : std::nullopt;
    for (const auto& p : a.params)
      if (p.name == q) return p.determined ? std::optional<double>(p.value.value) : std::nullopt;
    // Table 2 without selection: every run's estimate of a term, identified or not.
    for (const auto& t : a.terms)
      if (termName(t.term) == q)
        return std::isfinite(t.estimate) ? std::optional<double>(t.estimate)
                                         : (t.determined ? std::optional<double>(t.coefficient.value) : std::nullopt);
    return std::nullopt;
  };
  auto termOf = [](const AxisRecord& a, const std::string& q) -> const TermRecord* {
    for (const auto& t : a.terms)
      if (termName(t.term) == q) return &t;
    return nullptr;
  };

  std::vector<AxisSummary> out;
  for (const auto& a : axes) {
    if (!a.has_fit) continue;
    bool seen = false;
    for (const auto& s : out) seen = seen || s.axis == a.axis;
    if (!seen) out.push_back(AxisSummary{a.axis, a.unit, {}, {}});
  }
  for (auto& s : out) {
    for (const auto& q : quantitiesOf(s.axis)) {
      RunToRunStat st;
      st.quantity = q;
      bool is_term = false;
      for (const auto& a : axes) {
        if (!a.has_fit || a.axis != s.axis) continue;
        st.values.push_back(valueOf(a, q));
        if (const TermRecord* t = termOf(a, q)) {
          is_term = true;
          st.identified.push_back(t->determined);
        }
      }
      if (is_term) st.n_identified = static_cast<int>(std::count(st.identified.begin(), st.identified.end(), true));
      auto r = runStatistics(std::span<const std::optional<double>>(st.values), alpha);
      if (r) {
        st.n = r->n;
        st.mean = r->mean;
        if (r->has_interval) {
          // Every quantity here is non-negative: the clamped interval keeps its coverage.
          st.ci_low = std::max(0.0, r->ci_low);
          st.ci_high = r->ci_high;
        }
        if (r->n >= 2) st.sd = r->sd;
      }
      s.stats.push_back(std::move(st));
    }
    fillMeanModel(axes, s, alpha);
  }
  return out;
}

StatsTable runToRunTable(const std::vector<AxisRecord>& axes, const std::vector<AxisSummary>& summary) {
  std::vector<std::string> runs;
  for (const auto& a : axes) {
    bool seen = false;
    for (const auto& r : runs) seen = seen || r == a.run;
    if (!seen) runs.push_back(a.run);
  }
  if (runs.size() < 2 || summary.empty()) return StatsTable{};
  StatsTable t;
  t.title = "Run-to-run statistics over " + std::to_string(runs.size()) + " runs (mean ± SD)";
  for (const auto& s : summary) t.columns.push_back(s.axis);
  const std::string unit = summary.front().unit;
  const std::vector<std::array<std::string, 3>> rows = {{"N", "N (white noise)", termUnit(Term::N, unit)},
                                                        {"B", "B (bias instability)", termUnit(Term::B, unit)},
                                                        {"K", "K (rate random walk)", termUnit(Term::K, unit)},
                                                        {"tau_opt", "tau_opt", "s"},
                                                        {"bias_sigma_min", "sigma_min", unit}};
  for (const auto& [key, label, row_unit] : rows) {
    StatsTableRow row;
    row.quantity = label;
    row.unit = row_unit;
    for (const auto& s : summary) {
      const RunToRunStat* st = s.find(key);
      if (!st || st->n == 0) {
        row.cells.push_back(Estimate{});
        continue;
      }
      const bool sd = std::isfinite(st->sd);
      row.cells.push_back(Estimate{st->mean, sd ? st->mean - st->sd : kNaN, sd ? st->mean + st->sd : kNaN});
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

Result<std::vector<KalibrAxisNoise>> kalibrNoise(const AnalysisRecord& record, const std::vector<std::string>& axes) {
  std::vector<KalibrAxisNoise> out;
  bool multi_run = false;
  for (const auto& a : record.axes) multi_run = multi_run || a.run != record.axes.front().run;
  for (const auto& name : axes) {
    bool found = false;
    for (const auto& a : record.axes) {
      if (a.axis != name) continue;
      found = true;
      KalibrAxisNoise k;
      k.axis = multi_run ? a.run + "/" + a.axis : a.axis;
      k.unit = a.unit;
      for (const auto& t : a.terms) {
        if (t.term == Term::N && t.determined) k.noise_density = t.coefficient.value;
        if (t.term == Term::K && t.determined) k.random_walk = t.coefficient.value;
      }
      out.push_back(std::move(k));
    }
    if (!found) {
      std::string have;
      for (const auto& a : record.axes) {
        if (have.find(a.axis) == std::string::npos) have += (have.empty() ? "" : ", ") + a.axis;
      }
      return Error::usage("no axis '" + name + "' in the data (have: " + have + ")");
    }
  }
  return out;
}

std::vector<std::string> compareRecords(const AnalysisRecord& a, const AnalysisRecord& b, int limit) {
  std::vector<std::string> out;
  auto diff = [&](std::string what) {
    if (static_cast<int>(out.size()) < limit) out.push_back(std::move(what));
  };
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.axes.size() != b.axes.size()) {
    diff(std::to_string(a.axes.size()) + " axis records stored, " + std::to_string(b.axes.size()) + " computed");
    return out;
  }
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    const AxisRecord& x = a.axes[i];
    const AxisRecord& y = b.axes[i];
    const std::string name = x.run + "/" + x.axis;
    if (x.axis != y.axis || x.run != y.run) diff(name + ": axis order differs");
    if (x.curve.size() != y.curve.size()) {
      diff(name + ": " + std::to_string(x.curve.size()) + " curve points stored, " + std::to_string(y.curve.size()) + " computed");
      continue;
    }
    for (std::size_t k = 0; k < x.curve.size(); ++k) {
      const auto& p = x.curve[k];
      const auto& q = y.curve[k];
      if (!same(p.tau, q.tau) || !same(p.dev, q.dev) || !same(p.dev_lo, q.dev_lo) || !same(p.dev_hi, q.dev_hi) ||
          !same(p.edf, q.edf) || !same(p.alpha, q.alpha))
        diff(name + ": curve point " + std::to_string(k) + " (tau " + formatNumber(p.tau, 6) + " s) differs");
    }
    // Results written before the block means have none: nothing to compare.
    if (!x.blocks.means.empty() && (x.blocks.length != y.blocks.length || !same(x.blocks.tau0, y.blocks.tau0) ||
                                    x.blocks.means.size() != y.blocks.means.size() ||
                                    !std::equal(x.blocks.means.begin(), x.blocks.means.end(), y.blocks.means.begin(), same)))
      diff(name + ": block means differ");
    if (x.terms.size() != y.terms.size() || x.params.size() != y.params.size()) {
      diff(name + ": fitted terms differ");
      continue;
    }
    for (std::size_t k = 0; k < x.terms.size(); ++k) {
      const auto& s = x.terms[k];
      const auto& t = y.terms[k];
      if (s.term != t.term || s.determined != t.determined || !same(s.coefficient.value, t.coefficient.value) ||
          !same(s.coefficient.lo, t.coefficient.lo) || !same(s.coefficient.hi, t.coefficient.hi))
        diff(name + ": coefficient " + std::string(termName(s.term)) + " differs");
    }
    for (std::size_t k = 0; k < x.params.size(); ++k)
      if (x.params[k].name != y.params[k].name || !same(x.params[k].value.value, y.params[k].value.value))
        diff(name + ": " + x.params[k].name + " differs");
    {
      const NoiseModel mx = x.model(), my = y.model();
      const auto gx = mx.markovTerms(), gy = my.markovTerms();
      bool extras = gx.size() == gy.size() && mx.sinusoid.has_value() == my.sinusoid.has_value();
      for (std::size_t k = 0; extras && k < gx.size(); ++k)
        extras = same(gx[k].sigma, gy[k].sigma) && same(gx[k].correlation, gy[k].correlation);
      if (extras && mx.sinusoid)
        extras = same(mx.sinusoid->amplitude, my.sinusoid->amplitude) && same(mx.sinusoid->frequency, my.sinusoid->frequency);
      if (!extras) diff(name + ": the Gauss-Markov or sinusoid terms of the model differ");
    }
    if (x.bias.found != y.bias.found || !same(x.bias.tau_opt.value, y.bias.tau_opt.value) ||
        !same(x.bias.avar_min.value, y.bias.avar_min.value))
      diff(name + ": bias accuracy differs (found " + std::to_string(x.bias.found) + "/" + std::to_string(y.bias.found) +
           ", tau_opt " + formatExact(x.bias.tau_opt.value) + "/" + formatExact(y.bias.tau_opt.value) + ", avar_min " +
           formatExact(x.bias.avar_min.value) + "/" + formatExact(y.bias.avar_min.value) + ")");
  }
  if (a.summary.size() != b.summary.size()) {
    diff("the run-to-run summaries differ");
    return out;
  }
  for (std::size_t i = 0; i < a.summary.size(); ++i) {
    const auto& x = a.summary[i];
    const auto& y = b.summary[i];
    bool equal = x.axis == y.axis && x.stats.size() == y.stats.size();
    for (std::size_t k = 0; equal && k < x.stats.size(); ++k)
      equal = x.stats[k].quantity == y.stats[k].quantity && x.stats[k].n == y.stats[k].n && same(x.stats[k].mean, y.stats[k].mean) &&
              same(x.stats[k].sd, y.stats[k].sd) && same(x.stats[k].ci_low, y.stats[k].ci_low);
    if (!equal) diff(x.axis + ": run-to-run summary differs");
  }
  return out;
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/record_json.hpp"

#include <cmath>
#include <limits>

namespace allanite {
namespace {

using json::child;
using json::Reader;
using json::Value;

constexpr double kInf = std::numeric_limits<double>::infinity();

Value strings(const std::vector<std::string>& v) {
  Value a = Value::array();
  for (const auto& s : v) a.push(s);
  return a;
}

Value interval(const Estimate& e) { return Value(Value::Array{e.lo, e.hi}); }

// [lo, hi] or null; NaN bounds as null.
void readInterval(Reader& r, const Value& o, std::string_view key, const std::string& path, Estimate& e) {
  const Value* v = o.find(key);
  if (!v) return;
  if (!v->isArray() || v->items().size() != 2) {
    r.fail(child(path, key), "expected [lo, hi]");
    return;
  }
  auto bound = [&](const Value& b) { return b.isNumber() ? b.asNumber() : kNaN; };
  e.lo = bound(v->items()[0]);
  e.hi = bound(v->items()[1]);
}

// ---- settings ---------------------------------------------------------------------------------

Value regionBound(double v, bool lower) {
  if (lower && v <= 0.0) return Value("start");
  if (!lower && std::isinf(v) && v > 0) return Value("end");
  return Value(v);
}

}  // namespace

Value settingsToJson(const AnalysisSettings& s) {
  Value o = Value::object();
  o.set("statistic", statisticName(s.curves.stat));
  o.set("tau_grid", formatTauGrid(s.curves.grid));
  o.set("ci_level", s.curves.ci_level);
  o.set("robust", s.robust);
  Value terms = Value::array();
  for (Term t : kAllTerms)
    if (s.fit.terms[static_cast<std::size_t>(termIndex(t))]) terms.push(termName(t));
  o.set("terms", std::move(terms));
  // A boolean for none or one term (as before several were possible), else their number.
  if (s.fit.gauss_markov <= 1) o.set("gauss_markov", s.fit.gauss_markov == 1);
  else o.set("gauss_markov", s.fit.gauss_markov);
  o.set("sinusoid", s.fit.sinusoid);
  o.set("select_terms", s.select_terms);
  o.set("method", fitMethodName(s.fit.method));
  Value regions = Value::object();
  for (Term t : kAllTerms) {
    if (const auto& r = s.fit.regions[static_cast<std::size_t>(termIndex(t))])
      regions.set(termName(t), Value(Value::Array{regionBound(r->tau_min, true), regionBound(r->tau_max, false)}));
  }
  o.set("regions", std::move(regions));
  if (!s.scoped_regions.empty()) {
    Value scoped = Value::object();
    for (const auto& [key, set] : s.scoped_regions) {
      Value one = Value::object();
      for (Term t : kAllTerms)
        if (const auto& r = set[static_cast<std::size_t>(termIndex(t))])
          one.set(termName(t), Value(Value::Array{regionBound(r->tau_min, true), regionBound(r->tau_max, false)}));
      scoped.set(key, std::move(one));
    }
    o.set("scoped_regions", std::move(scoped));
  }
  if (s.fit_range)
    o.set("fit_range", Value(Value::Array{regionBound(s.fit_range->tau_min, true), regionBound(s.fit_range->tau_max, false)}));
  else
    o.set("fit_range", "auto");
  o.set("fit", s.do_fit);
  o.set("alpha", s.alpha);
  o.set("fit_options", Value::object()
                           .set("max_iterations", s.fit.max_iterations)
                           .set("tolerance", s.fit.tolerance)
                           .set("identify_sigmas", s.fit.identify_sigmas)
                           .set("bound_sigmas", s.fit.bound_sigmas));
  Value units = Value::object();
  for (const auto& [k, v] : s.display_units) units.set(k, v);
  o.set("display_units", std::move(units));
  return o;
}

// {"K": [200, "end"], ...} into `out`; the first malformed entry fails `r` at its path.
static void readRegions(Reader& r, const Value& regions, const std::string& path, RegionSet& out) {
  for (const auto& m : regions.members()) {
    const std::string rp = child(path, m.key);
    auto term = parseTerm(m.key);
    const Value& v = m.value;
    auto bound = [&](const Value& b, bool lower, double& x) {
      if (b.isNumber()) x = b.asNumber();
      else if (b.isString() && b.asString() == (lower ? "start" : "end")) x = lower ? 0.0 : kInf;
      else return false;
      return true;
    };
    TauRange range;
    if (!term || !v.isArray() || v.items().size() != 2 || !bound(v.items()[0], true, range.tau_min) ||
        !bound(v.items()[1], false, range.tau_max) || !(range.tau_min >= 0.0 && range.tau_max > range.tau_min)) {
      r.fail(rp, "expected a term with [tau_min, tau_max], 0 <= tau_min < tau_max ('start' / 'end' for open bounds)");
      return;
    }
    out[static_cast<std::size_t>(termIndex(*term))] = range;
  }
}

AnalysisSettings settingsFromJson(Reader& r, const Value& o, const std::string& p) {
  AnalysisSettings s;
  const std::string stat = r.string(o, "statistic", p);
  if (!r.failed()) {
    if (auto st = parseStatistic(stat)) s.curves.stat = *st;
    else r.fail(child(p, "statistic"), "unknown statistic '" + stat + "'");
  }
  const std::string grid = r.string(o, "tau_grid", p);
  if (!r.failed()) {
    if (auto g = parseTauGrid(grid)) s.curves.grid = *g;
    else r.fail(child(p, "tau_grid"), "unknown tau grid '" + grid + "'");
  }
  s.curves.ci_level = r.number(o, "ci_level", p);
  s.robust = r.boolean(o, "robust", p, true);
  // Projects written before model selection fitted exactly their terms.
  s.select_terms = r.boolean(o, "select_terms", p, true, false);
  s.fit.terms.fill(false);
  for (const auto& t : r.strings(o, "terms", p)) {
    auto term = parseTerm(t);
    if (!term) {
      r.fail(child(p, "terms"), "unknown term '" + t + "'");
      break;
    }
    s.fit.terms[static_cast<std::size_t>(termIndex(*term))] = true;
  }
  if (const Value* g = o.find("gauss_markov"); g && g->isNumber())
    s.fit.gauss_markov = static_cast<int>(r.integer(o, "gauss_markov", p));
  else
    s.fit.gauss_markov = r.boolean(o, "gauss_markov", p, true) ? 1 : 0;
  s.fit.sinusoid = r.boolean(o, "sinusoid", p, true);
  if (o.find("method")) {
    const std::string m = r.string(o, "method", p);
    if (auto fm = parseFitMethod(m)) s.fit.method = *fm;
    else if (!r.failed()) r.fail(child(p, "method"), "unknown fit method '" + m + "'");
  } else {
    // Schema 1 projects.
    s.fit.method = r.boolean(o, "weighted_fit", p, true, true) ? FitMethod::Weighted : FitMethod::Paper;
  }
  readRegions(r, r.object(o, "regions", p, true), child(p, "regions"), s.fit.regions);
  const Value& scoped = r.object(o, "scoped_regions", p, true);
  for (const auto& g : scoped.members()) {
    const std::string gp = child(child(p, "scoped_regions"), g.key);
    if (!g.value.isObject()) {
      r.fail(gp, "expected an object of term regions");
      break;
    }
    readRegions(r, g.value, gp, s.scoped_regions[g.key]);
  }
  if (const Value* fr = o.find("fit_range"); fr && !(fr->isString() && fr->asString() == "auto")) {
    const bool ok = fr->isArray() && fr->items().size() == 2;
    TauRange range;
    auto bound = [&](const Value& b, bool lower, double& out) {
      if (b.isNumber()) out = b.asNumber();
      else if (b.isString() && b.asString() == (lower ? "start" : "end")) out = lower ? 0.0 : kInf;
      else return false;
      return true;
    };
    if (!ok || !bound(fr->items()[0], true, range.tau_min) || !bound(fr->items()[1], false, range.tau_max) ||
        !(range.tau_min >= 0.0 && range.tau_max > range.tau_min))
      r.fail(child(p, "fit_range"), "expected \"auto\" or [tau_min, tau_max], 0 <= tau_min < tau_max");
    else
      s.fit_range = range;
  }
  s.do_fit = r.boolean(o, "fit", p, true, true);
  s.alpha = r.number(o, "alpha", p, true, AnalysisSettings{}.alpha);
  const Value& fo = r.object(o, "fit_options", p, true);
  const std::string fp = child(p, "fit_options");
  const FitOptions defaults;
  s.fit.max_iterations = static_cast<int>(r.integer(fo, "max_iterations", fp, true, defaults.max_iterations));
  s.fit.tolerance = r.number(fo, "tolerance", fp, true, defaults.tolerance);
  s.fit.identify_sigmas = r.number(fo, "identify_sigmas", fp, true, defaults.identify_sigmas);
  s.fit.bound_sigmas = r.number(fo, "bound_sigmas", fp, true, defaults.bound_sigmas);
  const Value& units = r.object(o, "display_units", p, true);
  for (const auto& m : units.members()) {
    if (!m.value.isString()) {
      r.fail(child(child(p, "display_units"), m.key), "expected a string");
      break;
    }
    s.display_units[m.key] = m.value.asString();
  }
  if (!r.failed())
    if (auto ok = s.validate(); !ok) r.fail(p, ok.error().message);
  return s;
}

// ---- import options ---------------------------------------------------------------------------

Value importToJson(const ImportOptions& o) {
  Value j = Value::object();
  if (o.delimiter) j.set("delimiter", std::string(1, *o.delimiter));
  j.set("decimal_comma", o.decimal_comma);
  if (o.rate_hz) j.set("rate_hz", *o.rate_hz);
  if (o.time_column) j.set("time_column", *o.time_column);
  j.set("no_time_column", o.no_time_column);
  if (o.time_unit) j.set("time_unit", timeUnitName(*o.time_unit));
  j.set("columns", strings(o.columns));
  Value scales = Value::array();
  for (double x : o.scales) scales.push(x);
  j.set("scales", std::move(scales));
  j.set("units", strings(o.units));
  j.set("kind", dataKindName(o.kind));
  j.set("gaps", gapPolicyName(o.gaps));
  j.set("static_only", o.static_only);
  if (o.raw) j.set("raw", rawFormatName(*o.raw));
  j.set("spikes", spikePolicyName(o.spikes.policy));
  j.set("spike_k", o.spikes.k);
  return j;
}

ImportOptions importFromJson(Reader& r, const Value& j, const std::string& p) {
  ImportOptions o;
  if (j.find("delimiter")) {
    const std::string d = r.string(j, "delimiter", p);
    if (d.size() != 1 || static_cast<unsigned char>(d[0]) > 127) r.fail(child(p, "delimiter"), "expected one ASCII character");
    else o.delimiter = d[0];
  }
  o.decimal_comma = r.boolean(j, "decimal_comma", p, true);
  if (j.find("rate_hz")) o.rate_hz = r.number(j, "rate_hz", p);
  if (j.find("time_column")) o.time_column = r.string(j, "time_column", p);
  o.no_time_column = r.boolean(j, "no_time_column", p, true);
  if (j.find("time_unit")) {
    const std::string u = r.string(j, "time_unit", p);
    auto tu = parseTimeUnit(u);
    if (!r.failed() && !tu) r.fail(child(p, "time_unit"), "unknown time unit '" + u + "'");
    o.time_unit = tu;
  }
  o.columns = r.strings(j, "columns", p, true);
  o.scales = r.numbers(j, "scales", p, true);
  o.units = r.strings(j, "units", p, true);
  const std::string kind = r.string(j, "kind", p, true);
  if (!kind.empty()) {
    if (auto k = parseDataKind(kind)) o.kind = *k;
    else r.fail(child(p, "kind"), "unknown data kind '" + kind + "'");
  }
  const std::string gaps = r.string(j, "gaps", p, true);
  if (!gaps.empty()) {
    if (auto g = parseGapPolicy(gaps)) o.gaps = *g;
    else r.fail(child(p, "gaps"), "unknown gap policy '" + gaps + "'");
  }
  o.static_only = r.boolean(j, "static_only", p, true);
  if (j.find("raw")) {
    const std::string raw = r.string(j, "raw", p);
    o.raw = parseRawFormat(raw);
    if (!r.failed() && !o.raw) r.fail(child(p, "raw"), "unknown raw format '" + raw + "'");
  }
  const std::string spikes = r.string(j, "spikes", p, true);
  if (!spikes.empty()) {
    if (auto sp = parseSpikePolicy(spikes)) o.spikes.policy = *sp;
    else r.fail(child(p, "spikes"), "unknown spike policy '" + spikes + "'");
  }
  if (j.find("spike_k")) {
    o.spikes.k = r.number(j, "spike_k", p);
    if (!r.failed() && !o.spikes.validate().empty()) r.fail(child(p, "spike_k"), "the spike threshold must be at least 3");
  }
  return o;
}

namespace {

// ---- sources ----------------------------------------------------------------------------------

Value sourceToJson(const SourceRecord& s) {
  Value shapes = Value::array();
  for (const AxisSignalShape& a : s.signal_shape) {
    Value lines = Value::array();
    for (std::int64_t l : a.spike_lines) lines.push(Value(l));
    shapes.push(Value::object()
                    .set("axis", a.axis)
                    .set("spikes", a.spikes)
                    .set("spike_lines", std::move(lines))
                    .set("robust_sd", a.robust_sd)
                    .set("excess_kurtosis", a.excess_kurtosis)
                    .set("tail_fraction", a.tail_fraction)
                    .set("non_gaussian", a.non_gaussian));
  }
  return Value::object()
      .set("path", s.path)
      .set("sha256", s.sha256)
      .set("bytes", s.bytes)
      .set("rows", s.rows)
      .set("rate_hz", s.rate_hz)
      .set("duration_s", s.duration_s)
      .set("warnings", strings(s.warnings))
      .set("signal_shape", std::move(shapes));
}

SourceRecord sourceFromJson(Reader& r, const Value& o, const std::string& p) {
  SourceRecord s;
  s.path = r.string(o, "path", p);
  s.sha256 = r.string(o, "sha256", p);
  s.bytes = r.integer(o, "bytes", p);
  s.rows = r.integer(o, "rows", p);
  s.rate_hz = r.number(o, "rate_hz", p);
  s.duration_s = r.number(o, "duration_s", p);
  s.warnings = r.strings(o, "warnings", p, true);
  // Results written before it have none.
  const Value& shapes = r.array(o, "signal_shape", p, true);
  for (std::size_t i = 0; i < shapes.items().size() && !r.failed(); ++i) {
    const Value& v = shapes.items()[i];
    const std::string ip = child(child(p, "signal_shape"), i);
    AxisSignalShape a;
    a.axis = r.string(v, "axis", ip);
    a.spikes = r.integer(v, "spikes", ip);
    for (double l : r.numbers(v, "spike_lines", ip, true)) a.spike_lines.push_back(static_cast<std::int64_t>(l));
    a.robust_sd = r.number(v, "robust_sd", ip, true);
    a.excess_kurtosis = r.number(v, "excess_kurtosis", ip, true, kNaN);
    a.tail_fraction = r.number(v, "tail_fraction", ip, true);
    a.non_gaussian = r.boolean(v, "non_gaussian", ip, true);
    s.signal_shape.push_back(std::move(a));
  }
  return s;
}

// ---- one axis: curve ----------------------------------------------------------------------------

// non_gaussian: 1 where the differences feeding the point are far from Gaussian (its interval is
// unreliable); results written before it have 8 columns and read as 0.
constexpr const char* kCurveColumns[] = {"tau", "m", "n", "dev", "dev_lo", "dev_hi", "alpha", "edf", "non_gaussian"};

void curveToJson(const AxisRecord& a, Value& ax) {
  Value columns = Value::array();
  for (const char* c : kCurveColumns) columns.push(c);
  ax.set("curve_columns", std::move(columns));
  Value curve = Value::array();
  for (const auto& p : a.curve)
    curve.push(Value(Value::Array{p.tau, p.m, p.n, p.dev, p.dev_lo, p.dev_hi, p.alpha, p.edf, p.non_gaussian ? 1 : 0}));
  ax.set("curve", std::move(curve));
  if (a.blocks.means.empty()) return;
  Value means = Value::array();
  for (double v : a.blocks.means) means.push(v);
  ax.set("block_means", Value::object().set("samples", a.blocks.length).set("tau0", a.blocks.tau0).set("means", std::move(means)));
}

void curveFromJson(Reader& r, const Value& ao, const std::string& ap, AxisRecord& a) {
  const Value& curve = r.array(ao, "curve", ap);
  a.curve.reserve(curve.items().size());
  for (std::size_t k = 0; k < curve.items().size() && !r.failed(); ++k) {
    const Value& c = curve.items()[k];
    const std::size_t columns = c.isArray() ? c.items().size() : 0;
    bool ok = columns == 8 || columns == 9;
    for (std::size_t j = 0; ok && j < columns; ++j)
      ok = c.items()[j].isNumber() || (c.items()[j].isNull() && j != 1 && j != 2 && j != 8);
    if (!ok) {
      r.fail(child(child(ap, "curve"), k), "expected [tau, m, n, dev, dev_lo, dev_hi, alpha, edf, non_gaussian]");
      break;
    }
    auto d = [&](std::size_t j) { return c.items()[j].isNull() ? kNaN : c.items()[j].asNumber(); };
    a.curve.push_back(DevPoint{d(0), static_cast<std::int64_t>(d(1)), static_cast<std::int64_t>(d(2)), d(3), d(4), d(5),
                               d(6), d(7), columns == 9 && d(8) != 0.0});
  }
  // block_means{samples, tau0, means}: absent in results written before them.
  if (const Value* bm = ao.find("block_means"); bm && !bm->isNull()) {
    const std::string bp = child(ap, "block_means");
    a.blocks.length = r.integer(*bm, "samples", bp);
    a.blocks.tau0 = r.number(*bm, "tau0", bp);
    a.blocks.means = r.numbers(*bm, "means", bp);
    if (!r.failed() && (a.blocks.length < 1 || !(a.blocks.tau0 > 0.0)))
      r.fail(bp, "expected samples >= 1 and tau0 > 0");
  }
}

// ---- one axis: fit ------------------------------------------------------------------------------

// fit_quality{reduced_chi2, dof, p_value, adequate, sigma_inflation, fraction_inside,
// misfit_bands: [[tau_lo, tau_hi], ...], covariance}.
Value qualityToJson(const FitQuality& q) {
  Value bands = Value::array();
  for (const auto& b : q.misfit_bands) bands.push(Value(Value::Array{b.tau_min, b.tau_max}));
  return Value::object()
      .set("chi2", q.chi2)
      .set("dof", q.dof)
      .set("reduced_chi2", q.reduced_chi2)
      .set("p_value", q.p_value)
      .set("adequate", q.adequate)
      .set("sigma_inflation", q.sigma_inflation)
      .set("fraction_inside", q.fraction_inside)
      .set("misfit_bands", std::move(bands))
      .set("covariance", q.covariance);
}

FitQuality qualityFromJson(Reader& r, const Value& o, const std::string& p) {
  FitQuality q;
  if (!o.isObject()) {
    r.fail(p, "expected an object");
    return q;
  }
  q.chi2 = r.number(o, "chi2", p, true, kNaN);
  q.dof = static_cast<int>(r.integer(o, "dof", p, true));
  q.reduced_chi2 = r.number(o, "reduced_chi2", p, true, kNaN);
  q.p_value = r.number(o, "p_value", p, true, kNaN);
  q.adequate = r.boolean(o, "adequate", p, true, true);
  q.sigma_inflation = r.number(o, "sigma_inflation", p, true, 1.0);
  q.fraction_inside = r.number(o, "fraction_inside", p, true, kNaN);
  const Value& bands = r.array(o, "misfit_bands", p, true);
  for (std::size_t k = 0; k < bands.items().size() && !r.failed(); ++k) {
    const Value& b = bands.items()[k];
    if (!b.isArray() || b.items().size() != 2 || !b.items()[0].isNumber() || !b.items()[1].isNumber()) {
      r.fail(child(child(p, "misfit_bands"), k), "expected [tau_lo, tau_hi]");
      break;
    }
    q.misfit_bands.push_back(TauRange{b.items()[0].asNumber(), b.items()[1].asNumber()});
  }
  q.covariance = r.string(o, "covariance", p, true);
  return q;
}

Value coefficientToJson(const Estimate& e, double sigma, bool determined, double upper_bound) {
  Value c = Value::object().set("value", e.value).set("sigma", sigma).set("identified", determined);
  if (!determined) c.set("upper_bound", upper_bound);
  c.set("lo", e.lo).set("hi", e.hi);
  return c;
}

void coefficientFromJson(Reader& r, const Value& c, const std::string& p, Estimate& e, double& sigma, bool& determined,
                         double& upper_bound) {
  e.value = r.number(c, "value", p);
  sigma = r.number(c, "sigma", p, true, kNaN);
  determined = r.boolean(c, "identified", p);
  upper_bound = r.number(c, "upper_bound", p, true, kNaN);
  e.lo = r.number(c, "lo", p, true, kNaN);
  e.hi = r.number(c, "hi", p, true, kNaN);
}

void fitToJson(const AxisRecord& a, Value& ax) {
  ax.set("has_fit", a.has_fit);
  ax.set("fit_method", a.fit_method);
  if (!a.fit_error.empty()) ax.set("fit_error", a.fit_error);
  Value coefs = Value::object();
  for (const auto& t : a.terms) {
    Value c = coefficientToJson(t.coefficient, t.sigma, t.determined, t.upper_bound);
    c.set("estimate", t.estimate).set("ci_low", t.ci_low).set("ci_high", t.ci_high);
    if (!t.determined) c.set("reason", t.reason);
    if (t.region) c.set("region", Value(Value::Array{regionBound(t.region->first, true), regionBound(t.region->second, false)}));
    coefs.set(termName(t.term), std::move(c));
  }
  for (const auto& p : a.params) coefs.set(p.name, coefficientToJson(p.value, p.sigma, p.determined, p.upper_bound));
  ax.set("coefficients", std::move(coefs));
  if (a.gauss_markov) {
    ax.set("gauss_markov", Value::object().set("sigma", a.gauss_markov->sigma).set("correlation", a.gauss_markov->correlation));
    ax.set("GM1", Value::object().set("sigma", a.gauss_markov->sigma).set("T", a.gauss_markov->correlation));  // issue 10 item 7
  }
  for (std::size_t j = 0; j < a.more_markov.size(); ++j)
    ax.set("GM" + std::to_string(j + 2),
           Value::object().set("sigma", a.more_markov[j].sigma).set("T", a.more_markov[j].correlation));
  if (a.sinusoid)
    ax.set("SIN1", Value::object().set("amplitude", a.sinusoid->amplitude).set("frequency", a.sinusoid->frequency));
  ax.set("reduced_chi2", a.fit_chi2);
  if (a.has_fit) {
    ax.set("fit_quality", qualityToJson(a.fit_quality));
    const FitRange& fr = a.fit_range;
    ax.set("fit_range", Value::object()
                            .set("tau_min", fr.tau_min)
                            .set("tau_max", std::isfinite(fr.tau_max) ? Value(fr.tau_max) : Value())
                            .set("reason", fr.reason)
                            .set("automatic", fr.automatic)
                            .set("points_left_out", fr.points_left_out));
    ax.set("model_terms", a.model_terms);
    ax.set("model_selection", a.model_selection);
    ax.set("fit_fallback", a.fit_fallback);
  }
  ax.set("sigma_kind", a.sigma_kind);
  ax.set("points", a.fit_points);
  Value ieee = Value::object();
  for (Term t : kAllTerms) {
    const auto& ro = a.ieee952.terms[static_cast<std::size_t>(termIndex(t))];
    ieee.set(termName(t), Value::object().set("value", ro.value).set("tau", ro.tau).set("valid", ro.valid));
  }
  ieee.set("dev_min", a.ieee952.dev_min).set("tau_min", a.ieee952.tau_min);
  ax.set("ieee952", std::move(ieee));
  ax.set("warnings", strings(a.fit_warnings));
}

void fitFromJson(Reader& r, const Value& ao, const std::string& ap, AxisRecord& a) {
  a.has_fit = r.boolean(ao, "has_fit", ap);
  a.fit_method = r.string(ao, "fit_method", ap, true);
  a.fit_error = r.string(ao, "fit_error", ap, true);
  const Value& coefs = r.object(ao, "coefficients", ap);
  const std::string cp = child(ap, "coefficients");
  for (const auto& m : coefs.members()) {
    if (r.failed()) break;
    const std::string p = child(cp, m.key);
    if (!m.value.isObject()) {
      r.fail(p, "expected an object");
      break;
    }
    if (auto term = parseTerm(m.key)) {
      TermRecord t;
      t.term = *term;
      coefficientFromJson(r, m.value, p, t.coefficient, t.sigma, t.determined, t.upper_bound);
      t.estimate = r.number(m.value, "estimate", p, true, kNaN);
      t.ci_low = r.number(m.value, "ci_low", p, true, kNaN);
      t.ci_high = r.number(m.value, "ci_high", p, true, kNaN);
      t.reason = r.string(m.value, "reason", p, true);
      if (const Value* reg = m.value.find("region")) {
        const bool ok = reg->isArray() && reg->items().size() == 2;
        double lo = 0.0, hi = kInf;
        if (ok && reg->items()[0].isNumber()) lo = reg->items()[0].asNumber();
        if (ok && reg->items()[1].isNumber()) hi = reg->items()[1].asNumber();
        if (!ok) r.fail(child(p, "region"), "expected [tau_min, tau_max]");
        else t.region = std::make_pair(lo, hi);
      }
      a.terms.push_back(t);
    } else {
      ParamRecord q;
      q.name = m.key;
      coefficientFromJson(r, m.value, p, q.value, q.sigma, q.determined, q.upper_bound);
      a.params.push_back(q);
    }
  }
  if (ao.find("gauss_markov")) {
    const Value& g = r.object(ao, "gauss_markov", ap);
    const std::string gp = child(ap, "gauss_markov");
    a.gauss_markov = GaussMarkov{r.number(g, "sigma", gp), r.number(g, "correlation", gp)};
  }
  for (int j = 2; j <= kMaxMarkov; ++j) {
    const std::string key = "GM" + std::to_string(j);
    if (!ao.find(key)) break;
    const Value& g = r.object(ao, key, ap);
    const std::string gp = child(ap, key);
    a.more_markov.push_back(GaussMarkov{r.number(g, "sigma", gp), r.number(g, "T", gp)});
  }
  if (ao.find("SIN1")) {
    const Value& g = r.object(ao, "SIN1", ap);
    const std::string gp = child(ap, "SIN1");
    a.sinusoid = Sinusoid{r.number(g, "amplitude", gp), r.number(g, "frequency", gp)};
  }
  a.fit_chi2 = r.number(ao, "reduced_chi2", ap, true, kNaN);
  if (const Value* q = ao.find("fit_quality"); q && !q->isNull()) a.fit_quality = qualityFromJson(r, *q, child(ap, "fit_quality"));
  if (const Value* fr = ao.find("fit_range"); fr && !fr->isNull()) {
    const std::string fp = child(ap, "fit_range");
    const Value& o = r.object(ao, "fit_range", ap);
    a.fit_range.tau_min = r.number(o, "tau_min", fp);
    a.fit_range.tau_max = r.number(o, "tau_max", fp, true, kInf);
    if (std::isnan(a.fit_range.tau_max)) a.fit_range.tau_max = kInf;  // written as null
    a.fit_range.reason = r.string(o, "reason", fp, true);
    a.fit_range.automatic = r.boolean(o, "automatic", fp, true, true);
    a.fit_range.points_left_out = static_cast<int>(r.integer(o, "points_left_out", fp, true));
  }
  a.model_terms = r.string(ao, "model_terms", ap, true);
  a.model_selection = r.string(ao, "model_selection", ap, true);
  a.fit_fallback = r.boolean(ao, "fit_fallback", ap, true);
  a.sigma_kind = r.string(ao, "sigma_kind", ap, true);
  a.fit_points = static_cast<int>(r.integer(ao, "points", ap, true));
  const Value& ieee = r.object(ao, "ieee952", ap, true);
  const std::string ip = child(ap, "ieee952");
  for (Term t : kAllTerms) {
    if (!ieee.find(termName(t))) continue;
    const Value& ro = r.object(ieee, termName(t), ip);
    auto& out = a.ieee952.terms[static_cast<std::size_t>(termIndex(t))];
    const std::string rp = child(ip, termName(t));
    out.value = r.number(ro, "value", rp);
    out.tau = r.number(ro, "tau", rp, true);
    out.valid = r.boolean(ro, "valid", rp);
  }
  a.ieee952.dev_min = r.number(ieee, "dev_min", ip, true);
  a.ieee952.tau_min = r.number(ieee, "tau_min", ip, true);
  a.fit_warnings = r.strings(ao, "warnings", ap, true);
}

// ---- one axis: bias accuracy (the flat field names of the first analyze --json) ----------------

void biasToJson(const BiasAccuracyRecord& b, Value& ax) {
  const bool f = b.found;
  ax.set("bias_found", f);
  ax.set("tau_opt", f ? Value(b.tau_opt.value) : Value());
  ax.set("tau_opt_sigma", f ? Value(b.tau_opt_sigma) : Value());
  ax.set("tau_opt_interval", interval(b.tau_opt));
  ax.set("tau_opt_lower_bound", f ? Value() : Value(b.tau_opt_lower_bound));
  ax.set("bias_var_min", f ? Value(b.avar_min.value) : Value());
  ax.set("bias_var_min_sigma", f ? Value(b.avar_min_sigma) : Value());
  ax.set("bias_var_min_interval", interval(b.avar_min));
  ax.set("bias_var_min_lower_bound", f || !(b.avar_min.value > 0) ? Value() : Value(b.avar_min.value));
  ax.set("bias_sigma_min", f ? Value(b.sigma_min.value) : Value());
  ax.set("bias_sigma_min_sigma", f ? Value(b.sigma_min_sigma) : Value());
  ax.set("bias_sigma_min_interval", interval(b.sigma_min));
  ax.set("bias_sigma_min_lower_bound", f || !(b.sigma_min.value > 0) ? Value() : Value(b.sigma_min.value));
  ax.set("closed_form", b.closed_form);
  ax.set("bias_note", b.note);
  ax.set("bias_reason", b.reason);
  ax.set("floor", b.floor.found ? Value::object()
                                      .set("tau", b.floor.tau)
                                      .set("sigma", b.floor.dev)
                                      .set("lo", b.floor.dev_lo)
                                      .set("hi", b.floor.dev_hi)
                                : Value());
  ax.set("minimum_in_data", b.minimum_in_data);
  ax.set("agrees_with_floor", b.agrees_with_floor);
}

void biasFromJson(Reader& r, const Value& ao, const std::string& ap, BiasAccuracyRecord& b) {
  b.found = r.boolean(ao, "bias_found", ap);
  const char* value_key[3] = {"tau_opt", "bias_var_min", "bias_sigma_min"};
  Estimate* est[3] = {&b.tau_opt, &b.avar_min, &b.sigma_min};
  double* sig[3] = {&b.tau_opt_sigma, &b.avar_min_sigma, &b.sigma_min_sigma};
  for (int i = 0; i < 3; ++i) {
    const std::string k = value_key[i];
    est[i]->value = b.found || i == 0 ? r.number(ao, k, ap) : r.number(ao, k + "_lower_bound", ap, true, kNaN);
    *sig[i] = r.number(ao, k + "_sigma", ap, true, kNaN);
    readInterval(r, ao, k + "_interval", ap, *est[i]);
  }
  b.tau_opt_lower_bound = r.number(ao, "tau_opt_lower_bound", ap, true, kNaN);
  b.closed_form = r.boolean(ao, "closed_form", ap, true);
  b.note = r.string(ao, "bias_note", ap, true);
  b.reason = r.string(ao, "bias_reason", ap, true);
  if (const Value* f = ao.find("floor"); f && !f->isNull()) {
    const std::string fp = child(ap, "floor");
    const Value& fo = r.object(ao, "floor", ap);
    b.floor.found = true;
    b.floor.tau = r.number(fo, "tau", fp);
    b.floor.dev = r.number(fo, "sigma", fp);
    b.floor.dev_lo = r.number(fo, "lo", fp);
    b.floor.dev_hi = r.number(fo, "hi", fp);
  }
  b.minimum_in_data = r.boolean(ao, "minimum_in_data", ap, true);
  b.agrees_with_floor = r.boolean(ao, "agrees_with_floor", ap, true);
}

// ---- one axis -------------------------------------------------------------------------------------

Value axisToJson(const AxisRecord& a) {
  Value ax = Value::object();
  ax.set("axis", a.axis).set("unit", a.unit).set("kind", a.kind).set("tau0", a.tau0).set("samples", a.samples);
  ax.set("lsb", a.lsb);
  fitToJson(a, ax);
  biasToJson(a.bias, ax);
  curveToJson(a, ax);
  return ax;
}

AxisRecord axisFromJson(Reader& r, const Value& ao, const std::string& ap) {
  AxisRecord a;
  a.axis = r.string(ao, "axis", ap);
  a.unit = r.string(ao, "unit", ap);
  a.kind = r.string(ao, "kind", ap, true);
  if (a.kind.empty()) a.kind = "rate";
  a.tau0 = r.number(ao, "tau0", ap);
  a.samples = r.integer(ao, "samples", ap);
  a.lsb = r.number(ao, "lsb", ap, true, kNaN);  // null (not on a grid) reads as NaN
  curveFromJson(r, ao, ap, a);
  fitFromJson(r, ao, ap, a);
  biasFromJson(r, ao, ap, a.bias);
  return a;
}

// ---- summary (run-to-run statistics per axis) -----------------------------------------------------

// pooled{found, runs, model_terms, coefficients{N{value, sigma, identified, ...}}, fit_quality,
// tau_opt{value, sigma}, bias_sigma_min{value, sigma}, chi2, dof, p_value, test, reason}.
Value pooledToJson(const PooledRecord& pr) {
  Value o = Value::object().set("found", pr.found).set("runs", pr.runs);
  if (!pr.found) return o.set("reason", pr.reason);
  Value coefs = Value::object();
  for (const auto& t : pr.terms) {
    Value c = coefficientToJson(t.coefficient, t.sigma, t.determined, t.upper_bound);
    c.set("estimate", t.estimate).set("ci_low", t.ci_low).set("ci_high", t.ci_high);
    if (!t.determined) c.set("reason", t.reason);
    coefs.set(termName(t.term), std::move(c));
  }
  const BiasAccuracyRecord& b = pr.bias;
  o.set("model_terms", pr.model_terms)
      .set("coefficients", std::move(coefs))
      .set("fit_quality", qualityToJson(pr.quality))
      .set("tau_opt", Value::object().set("value", b.found ? Value(b.tau_opt.value) : Value()).set("sigma", b.tau_opt_sigma))
      .set("bias_sigma_min",
           Value::object().set("value", b.found ? Value(b.sigma_min.value) : Value()).set("sigma", b.sigma_min_sigma))
      .set("chi2", pr.chi2)
      .set("dof", pr.dof)
      .set("p_value", pr.p_value)
      .set("test", pr.test);
  return o;
}

PooledRecord pooledFromJson(Reader& r, const Value& o, const std::string& p) {
  PooledRecord pr;
  pr.found = r.boolean(o, "found", p);
  pr.runs = static_cast<int>(r.integer(o, "runs", p, true));
  pr.reason = r.string(o, "reason", p, true);
  if (!pr.found) return pr;
  pr.model_terms = r.string(o, "model_terms", p, true);
  const Value& coefs = r.object(o, "coefficients", p);
  for (const auto& m : coefs.members()) {
    auto term = parseTerm(m.key);
    if (!term || !m.value.isObject()) {
      r.fail(child(child(p, "coefficients"), m.key), "expected a term's object");
      break;
    }
    TermRecord t;
    t.term = *term;
    const std::string cp = child(child(p, "coefficients"), m.key);
    coefficientFromJson(r, m.value, cp, t.coefficient, t.sigma, t.determined, t.upper_bound);
    t.estimate = r.number(m.value, "estimate", cp, true, kNaN);
    t.ci_low = r.number(m.value, "ci_low", cp, true, kNaN);
    t.ci_high = r.number(m.value, "ci_high", cp, true, kNaN);
    t.reason = r.string(m.value, "reason", cp, true);
    pr.terms.push_back(t);
  }
  if (const Value* q = o.find("fit_quality"); q && !q->isNull()) pr.quality = qualityFromJson(r, *q, child(p, "fit_quality"));
  const Value& to = r.object(o, "tau_opt", p, true);
  pr.bias.tau_opt.value = r.number(to, "value", child(p, "tau_opt"), true, kNaN);
  pr.bias.tau_opt_sigma = r.number(to, "sigma", child(p, "tau_opt"), true, kNaN);
  const Value& sm = r.object(o, "bias_sigma_min", p, true);
  pr.bias.sigma_min.value = r.number(sm, "value", child(p, "bias_sigma_min"), true, kNaN);
  pr.bias.sigma_min_sigma = r.number(sm, "sigma", child(p, "bias_sigma_min"), true, kNaN);
  pr.bias.found = std::isfinite(pr.bias.tau_opt.value);
  pr.chi2 = r.number(o, "chi2", p, true, kNaN);
  pr.dof = static_cast<int>(r.integer(o, "dof", p, true));
  pr.p_value = r.number(o, "p_value", p, true, kNaN);
  pr.test = r.string(o, "test", p, true);
  return pr;
}

Value summaryToJson(const AxisSummary& s) {
  Value o = Value::object().set("axis", s.axis).set("unit", s.unit);
  for (const auto& st : s.stats) {
    Value values = Value::array();
    for (const auto& v : st.values) values.push(v ? Value(*v) : Value());
    Value q = Value::object()
                  .set("n", st.n)
                  .set("mean", st.n > 0 ? Value(st.mean) : Value())
                  .set("ci_low", st.ci_low)
                  .set("ci_high", st.ci_high)
                  .set("sd", st.sd)
                  .set("values", std::move(values));
    if (st.n_identified >= 0) {
      Value flags = Value::array();
      for (bool f : st.identified) flags.push(f);
      q.set("n_identified", st.n_identified).set("identified", std::move(flags));
    }
    if (std::isfinite(st.model_value) || !st.reason.empty()) {
      // The paper's value: from the model of the mean coefficients.
      q.set("value", st.model_value).set("sigma", st.model_sigma).set("lo", st.model_lo).set("hi", st.model_hi);
      if (!st.reason.empty()) q.set("reason", st.reason);
    }
    o.set(st.quantity, std::move(q));
  }
  o.set("pooled", pooledToJson(s.pooled));
  return o;
}

AxisSummary summaryFromJson(Reader& r, const Value& o, const std::string& p) {
  AxisSummary s;
  s.axis = r.string(o, "axis", p);
  s.unit = r.string(o, "unit", p, true);
  for (const auto& m : o.members()) {
    if (m.key == "axis" || m.key == "unit" || r.failed()) continue;
    if (m.key == "pooled") {
      if (m.value.isObject()) s.pooled = pooledFromJson(r, m.value, child(p, "pooled"));
      else r.fail(child(p, "pooled"), "expected an object");
      continue;
    }
    const std::string q = child(p, m.key);
    if (!m.value.isObject()) {
      r.fail(q, "expected an object");
      break;
    }
    RunToRunStat st;
    st.quantity = m.key;
    st.n = static_cast<int>(r.integer(m.value, "n", q));
    st.mean = r.number(m.value, "mean", q);
    st.ci_low = r.number(m.value, "ci_low", q);
    st.ci_high = r.number(m.value, "ci_high", q);
    st.sd = r.number(m.value, "sd", q);
    const Value& values = r.array(m.value, "values", q, true);
    for (const auto& v : values.items()) st.values.push_back(v.isNumber() ? std::optional<double>(v.asNumber()) : std::nullopt);
    if (m.value.find("n_identified")) {
      st.n_identified = static_cast<int>(r.integer(m.value, "n_identified", q));
      const Value& flags = r.array(m.value, "identified", q, true);
      for (const auto& f : flags.items()) st.identified.push_back(f.isBool() && f.asBool());
    }
    st.model_value = r.number(m.value, "value", q, true, kNaN);
    st.model_sigma = r.number(m.value, "sigma", q, true, kNaN);
    st.model_lo = r.number(m.value, "lo", q, true, kNaN);
    st.model_hi = r.number(m.value, "hi", q, true, kNaN);
    st.reason = r.string(m.value, "reason", q, true);
    s.stats.push_back(std::move(st));
  }
  return s;
}

// ---- tables (the report's Table 2) --------------------------------------------------------------

Value estimateToJson(const Estimate& e) { return Value::object().set("value", e.value).set("lo", e.lo).set("hi", e.hi); }

Value tableToJson(const StatsTable& t) {
  Value rows = Value::array();
  for (const auto& row : t.rows) {
    Value cells = Value::array();
    for (const auto& c : row.cells) cells.push(estimateToJson(c));
    rows.push(Value::object().set("quantity", row.quantity).set("unit", row.unit).set("cells", std::move(cells)));
  }
  return Value::object().set("title", t.title).set("columns", strings(t.columns)).set("rows", std::move(rows));
}

StatsTable tableFromJson(Reader& r, const Value& to, const std::string& tp) {
  StatsTable t;
  t.title = r.string(to, "title", tp);
  t.columns = r.strings(to, "columns", tp);
  const Value& rows = r.array(to, "rows", tp);
  for (std::size_t k = 0; k < rows.items().size() && !r.failed(); ++k) {
    const std::string rp = child(child(tp, "rows"), k);
    const Value& ro = rows.items()[k];
    StatsTableRow row;
    row.quantity = r.string(ro, "quantity", rp);
    row.unit = r.string(ro, "unit", rp);
    const Value& cells = r.array(ro, "cells", rp);
    for (std::size_t c = 0; c < cells.items().size() && !r.failed(); ++c) {
      const std::string cp = child(child(rp, "cells"), c);
      const Value& co = cells.items()[c];
      row.cells.push_back(Estimate{r.number(co, "value", cp), r.number(co, "lo", cp), r.number(co, "hi", cp)});
    }
    if (!r.failed() && row.cells.size() != t.columns.size())
      r.fail(child(rp, "cells"), std::to_string(row.cells.size()) + " cells for " + std::to_string(t.columns.size()) + " columns");
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

// ---- the document -------------------------------------------------------------------------------

Value recordToJson(const AnalysisRecord& rec) {
  Value o = Value::object();
  o.set("format", kResultsFormat);
  o.set("schema_version", kResultsSchemaVersion);
  o.set("software", rec.software);
  o.set("created_utc", rec.created_utc);
  o.set("title", rec.title);
  o.set("session", rec.session);
  // The first analyze --json had these at the top.
  o.set("stat", statisticName(rec.settings.curves.stat));
  o.set("method", fitMethodName(rec.settings.fit.method));
  o.set("alpha", rec.settings.alpha);
  o.set("settings", settingsToJson(rec.settings));
  o.set("import", rec.import ? importToJson(*rec.import) : Value());
  Value sources = Value::array();
  for (const auto& s : rec.sources) sources.push(sourceToJson(s));
  o.set("sources", std::move(sources));
  // Axes grouped by run, in record order.
  Value runs = Value::array();
  for (std::size_t i = 0; i < rec.axes.size();) {
    const AxisRecord& first = rec.axes[i];
    Value axes = Value::array();
    for (; i < rec.axes.size() && rec.axes[i].run == first.run && rec.axes[i].file == first.file; ++i)
      axes.push(axisToJson(rec.axes[i]));
    runs.push(Value::object().set("file", first.file).set("run", first.run).set("axes", std::move(axes)));
  }
  o.set("runs", std::move(runs));
  Value summary = Value::array();
  for (const auto& s : rec.summary) summary.push(summaryToJson(s));
  o.set("summary", std::move(summary));
  Value tables = Value::array();
  for (const auto& t : rec.tables) tables.push(tableToJson(t));
  o.set("tables", std::move(tables));
  o.set("notes", strings(rec.notes));
  return o;
}

Result<AnalysisRecord> recordFromJson(const Value& o, const std::string& p) {
  if (!o.isObject()) return Error::format(p + ": expected an object");
  Reader r;
  const std::int64_t version = r.integer(o, "schema_version", p);
  if (r.failed()) return Error::format(r.error());
  if (version > kResultsSchemaVersion)
    return Error::format(p + ": results of a newer Allanite (schema " + std::to_string(version) + "); this version reads schema " +
                         std::to_string(kResultsSchemaVersion) + " and older");
  if (version < kResultsSchemaVersion)
    return Error::format(p + ": results schema " + std::to_string(version) + " is no longer read (recompute them)");
  AnalysisRecord rec;
  rec.title = r.string(o, "title", p);
  rec.session = r.string(o, "session", p, true);
  rec.created_utc = r.string(o, "created_utc", p, true);
  rec.software = r.string(o, "software", p, true);
  rec.settings = settingsFromJson(r, r.object(o, "settings", p), child(p, "settings"));
  if (const Value* imp = o.find("import"); imp && !imp->isNull()) rec.import = importFromJson(r, r.object(o, "import", p), child(p, "import"));
  const Value& sources = r.array(o, "sources", p);
  for (std::size_t i = 0; i < sources.items().size() && !r.failed(); ++i)
    rec.sources.push_back(sourceFromJson(r, sources.items()[i], child(child(p, "sources"), i)));
  const Value& runs = r.array(o, "runs", p);
  for (std::size_t i = 0; i < runs.items().size() && !r.failed(); ++i) {
    const std::string rp = child(child(p, "runs"), i);
    const Value& ro = runs.items()[i];
    if (!ro.isObject()) {
      r.fail(rp, "expected an object");
      break;
    }
    const std::string file = r.string(ro, "file", rp);
    const std::string run = r.string(ro, "run", rp);
    const Value& axes = r.array(ro, "axes", rp);
    for (std::size_t k = 0; k < axes.items().size() && !r.failed(); ++k) {
      const std::string ap = child(child(rp, "axes"), k);
      if (!axes.items()[k].isObject()) {
        r.fail(ap, "expected an object");
        break;
      }
      AxisRecord a = axisFromJson(r, axes.items()[k], ap);
      a.run = run;
      a.file = file;
      rec.axes.push_back(std::move(a));
    }
  }
  const Value& summary = r.array(o, "summary", p, true);
  for (std::size_t i = 0; i < summary.items().size() && !r.failed(); ++i)
    rec.summary.push_back(summaryFromJson(r, summary.items()[i], child(child(p, "summary"), i)));
  const Value& tables = r.array(o, "tables", p, true);
  for (std::size_t i = 0; i < tables.items().size() && !r.failed(); ++i)
    rec.tables.push_back(tableFromJson(r, tables.items()[i], child(child(p, "tables"), i)));
  rec.notes = r.strings(o, "notes", p, true);
  if (r.failed()) return Error::format(r.error());
  return rec;
}

std::string resultsJson(const AnalysisRecord& record) { return json::write(recordToJson(record)); }

Result<AnalysisRecord> parseResultsJson(std::string_view text, const std::string& path) {
  auto v = json::parse(text, path);
  if (!v) return v.error();
  auto rec = recordFromJson(*v);
  if (!rec) {
    Error e = rec.error();
    e.path = path;
    return e;
  }
  return rec;
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/analysis_record.hpp"

#include <chrono>
#include <cmath>
#include <ctime>

#include "allanite/text_format.hpp"

namespace allanite {

NoiseModel AxisRecord::model() const {
  NoiseModel m;
  m.enabled.fill(false);
  for (const auto& t : terms) {
    if (!t.determined || !std::isfinite(t.coefficient.value)) continue;
    m.set(t.term, t.coefficient.value);
  }
  m.gauss_markov = gauss_markov;
  m.more_markov = more_markov;
  m.sinusoid = sinusoid;
  return m;
}

std::vector<double> AxisRecord::residuals() const {
  std::vector<double> r;
  r.reserve(curve.size());
  const NoiseModel m = model();
  for (const auto& p : curve) {
    const double model_dev = m.adev(p.tau);
    r.push_back(model_dev > 0.0 && std::isfinite(model_dev) ? (p.dev - model_dev) / model_dev : kNaN);
  }
  return r;
}

std::string termUnit(Term term, const std::string& unit) {
  const std::string u = unit.empty() ? std::string("U") : unit;
  switch (term) {
    case Term::Q: return u + "*s";
    case Term::N: return u + "*sqrt(s)";
    case Term::B: return u;
    case Term::K: return u + "/sqrt(s)";
    case Term::R: return u + "/s";
  }
  return u;
}

std::vector<CurveExport> curveExports(const AnalysisRecord& record) {
  std::vector<CurveExport> out;
  out.reserve(record.axes.size());
  for (const auto& a : record.axes) {
    CurveExport c;
    c.run = a.run;
    c.axis = a.axis;
    c.unit = record.settings.curves.stat == Statistic::Tdev ? a.unit + "*s" : a.unit;
    c.stat = record.settings.curves.stat;
    c.ci_level = record.settings.curves.ci_level;
    c.points = a.curve;
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<CoefficientExport> coefficientExports(const AnalysisRecord& record) {
  std::vector<CoefficientExport> out;
  for (const auto& a : record.axes) {
    if (!a.has_fit) continue;
    for (const auto& t : a.terms) {
      out.push_back({a.run, a.axis, std::string(termName(t.term)), t.coefficient.value, t.coefficient.lo,
                     t.coefficient.hi, termUnit(t.term, a.unit), t.determined});
    }
    const std::vector<GaussMarkov> gms = a.model().markovTerms();
    for (std::size_t j = 0; j < gms.size(); ++j) {
      out.push_back({a.run, a.axis, std::string(fitParamName(markovSigmaParam(static_cast<int>(j)))), gms[j].sigma, kNaN, kNaN,
                     a.unit, true});
      out.push_back({a.run, a.axis, std::string(fitParamName(markovTimeParam(static_cast<int>(j)))), gms[j].correlation, kNaN,
                     kNaN, "s", true});
    }
    if (a.sinusoid) {
      out.push_back({a.run, a.axis, std::string(fitParamName(kParamSinAmplitude)), a.sinusoid->amplitude, kNaN, kNaN, a.unit, true});
      out.push_back({a.run, a.axis, std::string(fitParamName(kParamSinFrequency)), a.sinusoid->frequency, kNaN, kNaN, "Hz", true});
    }
  }
  return out;
}

const RunToRunStat* AxisSummary::find(std::string_view quantity) const {
  for (const auto& s : stats)
    if (s.quantity == quantity) return &s;
  return nullptr;
}

std::vector<std::pair<std::string, std::string>> describeImport(const std::optional<ImportOptions>& import) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!import) {
    out.emplace_back("data", "built-in demo session (simulated, fixed seeds)");
    return out;
  }
  const ImportOptions& o = *import;
  auto join = [](const std::vector<std::string>& v) {
    std::string r;
    for (const auto& x : v) {
      if (!r.empty()) r += ',';
      r += x;
    }
    return r;
  };
  if (o.rate_hz) out.emplace_back("rate", formatNumber(*o.rate_hz, 10) + " Hz");
  if (o.time_column) out.emplace_back("time column", *o.time_column);
  if (o.time_unit) out.emplace_back("time unit", std::string(timeUnitName(*o.time_unit)));
  if (!o.columns.empty()) out.emplace_back("columns", join(o.columns));
  if (!o.units.empty()) out.emplace_back("units", join(o.units));
  if (!o.scales.empty()) {
    std::string sc;
    for (double x : o.scales) {
      if (!sc.empty()) sc += ',';
      sc += formatNumber(x, 10);
    }
    out.emplace_back("scales", sc);
  }
  out.emplace_back("input", std::string(dataKindName(o.kind)));
  out.emplace_back("gaps", std::string(gapPolicyName(o.gaps)));
  if (o.decimal_comma) out.emplace_back("decimal comma", "yes");
  if (o.raw) out.emplace_back("raw", rawFormatName(*o.raw));
  if (o.static_only) out.emplace_back("static only", "yes");
  out.emplace_back("spikes", std::string(spikePolicyName(o.spikes.policy)) + " (k " + formatNumber(o.spikes.k, 6) + ")");
  return out;
}

std::string utcNowIso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace allanite

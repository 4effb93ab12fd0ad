// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/analysis_settings.hpp"

#include <charconv>
#include <cmath>

#include "allanite/text_format.hpp"
#include "allanite/units.hpp"

namespace allanite {
namespace {

std::optional<double> parseNumber(std::string_view s) {
  double v = 0.0;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool sameRange(const std::optional<TauRange>& a, const std::optional<TauRange>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->tau_min == b->tau_min && a->tau_max == b->tau_max);
}

}  // namespace

bool statisticIsFittable(Statistic stat) {
  return stat == Statistic::Adev || stat == Statistic::Oadev || stat == Statistic::Totdev;
}

bool AnalysisSettings::fits() const { return do_fit && statisticIsFittable(curves.stat); }

StatOptions AnalysisSettings::statOptionsForFit() const {
  StatOptions o = curves;
  // The weighted fit needs each point's edf, which the engine computes only with intervals.
  if (fits() && !showsIntervals()) o.ci_level = 0.683;
  return o;
}

Status AnalysisSettings::validate() const {
  const TauGrid& g = curves.grid;
  if (g.kind == TauGridKind::Many && (g.per_decade < 1 || g.per_decade > 1000))
    return Error::usage("the many tau grid needs 1 to 1000 points per decade (got " + std::to_string(g.per_decade) + ")");
  if (g.kind == TauGridKind::Explicit) {
    if (g.taus.empty()) return Error::usage("an explicit tau grid needs at least one tau");
    for (double t : g.taus)
      if (!(std::isfinite(t) && t > 0.0)) return Error::usage("every tau of the grid must be positive and finite (got " + formatExact(t) + ")");
  }
  if (!(curves.ci_level >= 0.0 && curves.ci_level < 1.0))
    return Error::usage("the confidence level must lie in (0, 1), or 0 for none (got " + formatExact(curves.ci_level) + ")");
  if (robust && curves.stat != Statistic::Adev && curves.stat != Statistic::Oadev)
    return Error::usage("the robust Allan variance is defined for adev and oadev (got " +
                        std::string(statisticName(curves.stat)) + ")");
  if (!(alpha > 0.0 && alpha < 1.0)) return Error::usage("alpha must lie in (0, 1) (got " + formatExact(alpha) + ")");
  if (!do_fit) return Ok{};
  bool any = fit.gauss_markov > 0 || fit.sinusoid;
  for (bool t : fit.terms) any = any || t;
  if (!any) return Error::usage("no noise term to fit (enable one of Q, N, B, K, R, Gauss-Markov or a sinusoid)");
  if (fit.gauss_markov < 0 || fit.gauss_markov > kMaxMarkov)
    return Error::usage("the fit takes 0 to " + std::to_string(kMaxMarkov) + " Gauss-Markov terms (got " +
                        std::to_string(fit.gauss_markov) + ")");
  const auto checkRegions = [&](const RegionSet& regions, const std::string& scope) -> Status {
    for (Term t : kAllTerms) {
      const auto& r = regions[static_cast<std::size_t>(termIndex(t))];
      if (!r) continue;
      if (!fit.terms[static_cast<std::size_t>(termIndex(t))])
        return Error::usage("a region" + scope + " is given for term " + std::string(termName(t)) + ", which is not fitted");
      if (!(r->tau_min >= 0.0 && r->tau_max > r->tau_min) || std::isnan(r->tau_max))
        return Error::usage("the region" + scope + " of term " + std::string(termName(t)) +
                            " needs 0 <= tau_min < tau_max (got " + formatRegionSpec(t, *r) + ")");
    }
    return Ok{};
  };
  if (auto st = checkRegions(fit.regions, ""); !st) return st;
  for (const auto& [key, regions] : scoped_regions) {
    if (key.empty()) return Error::usage("a scoped region set needs a quantity or axis key");
    if (auto st = checkRegions(regions, " for '" + key + "'"); !st) return st;
  }
  if (fit_range && (!(fit_range->tau_min >= 0.0 && fit_range->tau_max > fit_range->tau_min) || std::isnan(fit_range->tau_max)))
    return Error::usage("the fit range needs 0 <= tau_min < tau_max (got " + formatExact(fit_range->tau_min) + ":" +
                        formatExact(fit_range->tau_max) + ")");
  if (fit.max_iterations < 1) return Error::usage("the fit needs at least one iteration");
  if (!(fit.tolerance > 0.0 && std::isfinite(fit.tolerance))) return Error::usage("the fit tolerance must be positive");
  if (!(fit.identify_sigmas > 0.0 && std::isfinite(fit.identify_sigmas)) || !(fit.bound_sigmas > 0.0 && std::isfinite(fit.bound_sigmas)))
    return Error::usage("the identification and bound sigmas must be positive");
  return Ok{};
}

FitOptions AnalysisSettings::fitOptionsFor(const std::string& axis, const std::string& unit) const {
  FitOptions o = fit;
  for (Term t : kAllTerms) {
    const auto i = static_cast<std::size_t>(termIndex(t));
    if (const auto scope = regionScopeFor(axis, unit, t); scope && !scope->empty()) o.regions[i] = scoped_regions.at(*scope)[i];
  }
  return o;
}

std::optional<std::string> AnalysisSettings::regionScopeFor(const std::string& axis, const std::string& unit, Term term) const {
  const auto i = static_cast<std::size_t>(termIndex(term));
  // The narrowest scope first: the axis's own, then its quantity's, then every curve's.
  for (const std::string& key : {axisRegionKey(axis), quantityKey(unit)}) {
    const auto it = scoped_regions.find(key);
    if (it != scoped_regions.end() && it->second[i]) return key;
  }
  if (fit.regions[i]) return std::string();
  return std::nullopt;
}

std::string quantityKey(const std::string& si_unit) {
  switch (sensorKindForUnit(si_unit)) {
    case SensorKind::Gyro: return "gyro";
    case SensorKind::Accelerometer: return "accel";
    case SensorKind::Generic: break;
  }
  return "unit:" + si_unit;
}

std::string axisRegionKey(const std::string& axis) { return "axis:" + axis; }

bool AnalysisSettings::operator==(const AnalysisSettings& o) const {
  const auto& a = curves;
  const auto& b = o.curves;
  if (a.stat != b.stat || a.grid.kind != b.grid.kind || a.grid.per_decade != b.grid.per_decade ||
      a.grid.taus != b.grid.taus || a.ci_level != b.ci_level)
    return false;
  for (int i = 0; i < kNumTerms; ++i)
    if (!sameRange(fit.regions[static_cast<std::size_t>(i)], o.fit.regions[static_cast<std::size_t>(i)])) return false;
  if (scoped_regions.size() != o.scoped_regions.size()) return false;
  for (const auto& [key, regions] : scoped_regions) {
    const auto it = o.scoped_regions.find(key);
    if (it == o.scoped_regions.end()) return false;
    for (int i = 0; i < kNumTerms; ++i)
      if (!sameRange(regions[static_cast<std::size_t>(i)], it->second[static_cast<std::size_t>(i)])) return false;
  }
  if (!sameRange(fit_range, o.fit_range)) return false;
  return fit.method == o.fit.method && fit.terms == o.fit.terms && fit.gauss_markov == o.fit.gauss_markov && fit.sinusoid == o.fit.sinusoid &&
         fit.max_iterations == o.fit.max_iterations && fit.tolerance == o.fit.tolerance &&
         fit.identify_sigmas == o.fit.identify_sigmas && fit.bound_sigmas == o.fit.bound_sigmas &&
         select_terms == o.select_terms && robust == o.robust && do_fit == o.do_fit && alpha == o.alpha && display_units == o.display_units;
}

std::string formatTauGrid(const TauGrid& grid) {
  switch (grid.kind) {
    case TauGridKind::Octave: return "octave";
    case TauGridKind::Decade: return "decade";
    case TauGridKind::Decade125: return "decade125";
    case TauGridKind::Many: return grid.per_decade == TauGrid{}.per_decade ? "many" : "many:" + std::to_string(grid.per_decade);
    case TauGridKind::All: return "all";
    case TauGridKind::Explicit: break;
  }
  std::string s;
  for (double t : grid.taus) {
    if (!s.empty()) s += ',';
    s += formatExact(t);
  }
  return s;
}

std::optional<std::pair<Term, TauRange>> parseRegionSpec(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) return std::nullopt;
  const auto colon = text.find(':', eq);
  if (colon == std::string_view::npos) return std::nullopt;
  auto term = parseTerm(text.substr(0, eq));
  if (!term) return std::nullopt;
  const std::string_view lo = text.substr(eq + 1, colon - eq - 1), hi = text.substr(colon + 1);
  TauRange r;
  if (lo != "start" && !lo.empty()) {
    auto v = parseNumber(lo);
    if (!v || *v < 0.0) return std::nullopt;
    r.tau_min = *v;
  }
  if (hi != "end" && hi != "inf" && !hi.empty()) {
    auto v = parseNumber(hi);
    if (!v) return std::nullopt;
    r.tau_max = *v;
  }
  if (!(r.tau_max > r.tau_min)) return std::nullopt;
  return std::make_pair(*term, r);
}

std::string formatRegionSpec(Term term, const TauRange& range) {
  const std::string lo = range.tau_min > 0.0 ? formatExact(range.tau_min) : "start";
  const std::string hi = std::isinf(range.tau_max) && range.tau_max > 0 ? "end" : formatExact(range.tau_max);
  return std::string(termName(term)) + "=" + lo + ":" + hi;
}

std::vector<std::string> enabledTermNames(const FitOptions& fit) {
  std::vector<std::string> out;
  for (Term t : kAllTerms)
    if (fit.terms[static_cast<std::size_t>(termIndex(t))]) out.emplace_back(termName(t));
  if (fit.gauss_markov == 1) out.emplace_back("GM");
  for (int j = 1; fit.gauss_markov > 1 && j <= fit.gauss_markov; ++j) out.push_back("GM" + std::to_string(j));
  if (fit.sinusoid) out.emplace_back("SIN");
  return out;
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/analysis_settings.hpp"

#include <algorithm>
#include <vector>

namespace allanite::ui {
namespace {

std::size_t slot(Term term) { return static_cast<std::size_t>(termIndex(term)); }

}  // namespace

std::optional<BandKey> parseBandKey(const QString& key) {
  const QString term = key.section(QLatin1Char('@'), 0, 0);
  const auto t = parseTerm(term.toStdString());
  if (!t || term.isEmpty()) return std::nullopt;
  BandKey out;
  out.term = *t;
  out.axis = key.section(QLatin1Char('@'), 1);
  if (key.contains(QLatin1Char('@')) && out.axis.isEmpty()) return std::nullopt;
  return out;
}

QString bandKeyText(Term term, const QString& axis) {
  return axis.isEmpty() ? termText(term) : termText(term) + QLatin1Char('@') + axis;
}

QString termText(Term term) {
  const std::string_view name = termName(term);
  return QString::fromLatin1(name.data(), static_cast<qsizetype>(name.size()));
}

RegionSet& regionsOf(AnalysisSettings& s, const QString& scope) {
  return scope.isEmpty() ? s.fit.regions : s.scoped_regions[scope.toStdString()];
}

const RegionSet* regionsOf(const AnalysisSettings& s, const QString& scope) {
  if (scope.isEmpty()) return &s.fit.regions;
  const auto it = s.scoped_regions.find(scope.toStdString());
  return it == s.scoped_regions.end() ? nullptr : &it->second;
}

std::optional<TauRange> bandOf(const AnalysisSettings& s, const QString& scope, Term term) {
  const RegionSet* set = regionsOf(s, scope);
  return set ? (*set)[slot(term)] : std::nullopt;
}

void setBand(AnalysisSettings& s, const QString& scope, Term term, const TauRange& range) {
  regionsOf(s, scope)[slot(term)] = range;
  s.fit.terms[slot(term)] = true;
}

void removeBand(AnalysisSettings& s, const QString& scope, Term term) {
  if (scope.isEmpty()) {
    s.fit.regions[slot(term)].reset();
    return;
  }
  const auto it = s.scoped_regions.find(scope.toStdString());
  if (it == s.scoped_regions.end()) return;
  it->second[slot(term)].reset();
  if (std::none_of(it->second.begin(), it->second.end(), [](const auto& r) { return r.has_value(); }))
    s.scoped_regions.erase(it);
}

void removeTermBands(AnalysisSettings& s, Term term) {
  removeBand(s, QString(), term);
  std::vector<QString> scopes;
  for (const auto& kv : s.scoped_regions) scopes.push_back(QString::fromStdString(kv.first));
  for (const QString& scope : scopes) removeBand(s, scope, term);
}

bool hasRegions(const AnalysisSettings& s) {
  const auto any = [](const RegionSet& set) { return std::any_of(set.begin(), set.end(), [](const auto& r) { return r.has_value(); }); };
  return any(s.fit.regions) || std::any_of(s.scoped_regions.begin(), s.scoped_regions.end(), [&](const auto& kv) { return any(kv.second); });
}

void clearRegions(AnalysisSettings& s) {
  for (auto& r : s.fit.regions) r.reset();
  s.scoped_regions.clear();
}

}  // namespace allanite::ui

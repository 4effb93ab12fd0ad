// The workbench edits the core settings (allanite::AnalysisSettings, analysis_settings.hpp)
// directly: one settings type for the GUI, the CLI and projects. What is here is the workbench's
// view of the regions in them: a band is (scope, term), with the scope "" for every curve's
// (fit.regions), a quantity key ("gyro", "accel", "unit:V") or an axis key ("axis:gx") of
// scoped_regions; and a pane's region editor names its bands "N" (the pane's quantity's or every
// curve's) or "N@gx" (one axis of the pane, every run).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QMap>
#include <QPair>
#include <QString>
#include <optional>

#include "allanite/analysis_settings.hpp"
#include "allanite/statistics.hpp"

namespace allanite::ui {

// The bands of one pane's region editor: key ("N" or "N@gx") -> [τ_min, τ_max], s.
using RegionMap = QMap<QString, QPair<double, double>>;

// A region editor key: the term, and the axis of an axis's own band ("" for the pane's).
struct BandKey {
  Term term = Term::N;
  QString axis;
};
// "N" -> {N, ""}, "N@gx" -> {N, "gx"}; nullopt for anything else.
std::optional<BandKey> parseBandKey(const QString& key);
// The inverse of parseBandKey.
QString bandKeyText(Term term, const QString& axis = {});
// "Q", "N", ... as a QString.
QString termText(Term term);

// The region set of a scope ("" = fit.regions); the non-const one creates a missing scope.
RegionSet& regionsOf(AnalysisSettings& s, const QString& scope);
// nullptr when the settings have no such scope.
const RegionSet* regionsOf(const AnalysisSettings& s, const QString& scope);
// The band (scope, term), or nullopt.
std::optional<TauRange> bandOf(const AnalysisSettings& s, const QString& scope, Term term);
// Sets the band and fits its term (a band for a term that is not fitted is invalid settings; a band
// for R that model selection found asks for R).
void setBand(AnalysisSettings& s, const QString& scope, Term term, const TauRange& range);
// Removes the band; a scope left without bands goes too.
void removeBand(AnalysisSettings& s, const QString& scope, Term term);
// Removes the term's band in every scope (the term is no longer fitted).
void removeTermBands(AnalysisSettings& s, Term term);
// Every band of every scope.
void clearRegions(AnalysisSettings& s);
// Whether any scope has a band.
bool hasRegions(const AnalysisSettings& s);

}  // namespace allanite::ui

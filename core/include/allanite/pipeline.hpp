// The analysis pipeline: statistics -> noise-model fit per run x axis -> bias accuracy ->
// run-to-run summary (Table 2), chained here and nowhere else. Every door (allanite-cli
// analyze, export, export-kalibr, report, run, project replay and the workbench) calls it and
// renders or serialises (record_json.hpp) the AnalysisRecord it returns.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/analysis_settings.hpp"
#include "allanite/import.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"

namespace allanite {

// Where the data came from, copied into the record.
struct AnalysisProvenance {
  std::vector<SourceRecord> sources;    // one per input file (sha256 filled by the caller)
  std::optional<ImportOptions> import;  // nullopt: built-in demo / simulated data
};

// The whole analysis of a session: settings.validate(), computeCurves, fitRecord. A fit that
// fails on one axis does not fail the record: the axis keeps its curve and the failure becomes
// its fit_error and a note. Fails on invalid settings (Usage), when a statistic cannot be
// computed (e.g. TooShort, naming run, axis and file) or on cancel.
Result<AnalysisRecord> analyze(const Session& session, const AnalysisSettings& settings,
                               AnalysisProvenance provenance = {}, const ProgressFn& progress = {});

// Step 1: the curves of every run x axis with settings.curves (intervals and edf computed even
// when none are shown, so that the weighted fit has its weights; then blanked), no fit.
Result<AnalysisRecord> computeCurves(const Session& session, const AnalysisSettings& settings,
                                     AnalysisProvenance provenance = {}, const ProgressFn& progress = {});

// Steps 2-4 on the record's curves: fit every axis, bias accuracy, run-to-run summary and table
// (previous fits replaced). Takes every setting but the curves' (record.settings.curves stays:
// changing the statistic, grid or CI level needs computeCurves). About 1 ms per axis: the
// workbench's live region refit calls this on the GUI thread. Fails only on invalid settings
// (Usage) or cancel.
Status fitRecord(AnalysisRecord& record, const AnalysisSettings& settings, const ProgressFn& progress = {});

}  // namespace allanite

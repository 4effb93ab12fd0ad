// Builds an AnalysisRecord from computed curves and fits, or runs the whole pipeline on a session
// (statistic -> fit -> bias accuracy for every run x axis). The CLI report/run commands and the
// GUI's exports all go through here, so the same inputs give the same document.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/bias.hpp"
#include "allanite/fit.hpp"
#include "allanite/import.hpp"
#include "allanite/kalibr.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

// One axis record from a curve and, optionally, its fit and bias accuracy. Coefficient
// intervals are value ± 1 sigma; a term the fit did not identify is recorded with value NaN,
// determined = false and hi = its upper bound.
AxisRecord makeAxisRecord(const Run& run, const Axis& axis, std::vector<DevPoint> curve, const FitResult* fit,
                          const BiasAccuracy* bias, const FitOptions& fit_options);

// The record settings block for the given options (terms, grid text, fit method).
RecordSettings makeRecordSettings(const StatOptions& stat, const std::string& tau_grid_text, const FitOptions& fit,
                                  const ImportOptions* import_options);

// A source record from an import summary (warnings as "line N: message"); sha256 must be filled
// by the caller (sha256File) when wanted.
SourceRecord makeSourceRecord(const ImportSummary& summary);

// The run-to-run table: for every axis the mean ± standard deviation over runs of the identified
// N, B, K, tau_opt and sigma_min (at least two runs; empty table otherwise).
StatsTable runToRunTable(const std::vector<AxisRecord>& axes);

// The Kalibr inputs of the named axes (every run of a multi-run record: entries "run/axis").
// Fails (Usage) naming an axis the record does not have.
Result<std::vector<KalibrAxisNoise>> kalibrNoise(const AnalysisRecord& record, const std::vector<std::string>& axes);

struct PipelineOptions {
  StatOptions stat{};
  std::string tau_grid_text = "octave";  // for display and replay (what parseTauGrid read)
  FitOptions fit{};
  bool do_fit = true;                     // false: curves only
};

// Runs the statistic, the fit and the bias accuracy on every run x axis. A fit that fails on
// one axis does not fail the record: the axis keeps its curve and the failure becomes a note.
// Fails only when a statistic cannot be computed (e.g. TooShort) or on cancel.
Result<AnalysisRecord> analyzeSession(const Session& session, const PipelineOptions& options,
                                      std::vector<SourceRecord> sources, const ProgressFn& progress = {});

}  // namespace allanite

// The parts of an AnalysisRecord built from core results: an axis record from a curve, its fit
// and bias accuracy; source records from import summaries; the run-to-run summary and Table 2;
// the Kalibr inputs of a record. The pipeline (pipeline.hpp) chains them; nothing else should.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/bias.hpp"
#include "allanite/fit.hpp"
#include "allanite/import.hpp"
#include "allanite/kalibr.hpp"
#include "allanite/series.hpp"

namespace allanite {

// One axis record from a curve (no fit yet).
AxisRecord makeAxisRecord(const Run& run, const Axis& axis, std::vector<DevPoint> curve);

// Fills the fit part of an axis record from a fit and, optionally, its bias accuracy.
// Coefficient intervals are value ± 1 sigma; a term the fit did not identify is recorded with
// value NaN, determined = false and hi = upper_bound = its upper bound.
void setAxisFit(AxisRecord& axis, const FitResult& fit, const BiasAccuracy* bias, const FitOptions& fit_options);
// Clears the fit part (curve kept).
void clearAxisFit(AxisRecord& axis);

// A source record from an import summary (warnings as "line N: message"); sha256 must be filled
// by the caller (sha256File) when wanted.
SourceRecord makeSourceRecord(const ImportSummary& summary);

// Per axis over the runs: the enabled terms, GM_sigma and GM_T (with the Gauss-Markov term),
// tau_opt, bias_var_min and bias_sigma_min, with the Student-t interval at 1 - alpha.
std::vector<AxisSummary> runToRunSummary(const std::vector<AxisRecord>& axes, const FitOptions& fit, double alpha);

// The report's run-to-run table from a summary: for every axis the mean ± SD over runs of
// N, B, K, tau_opt and sigma_min (at least two runs; empty table otherwise).
StatsTable runToRunTable(const std::vector<AxisRecord>& axes, const std::vector<AxisSummary>& summary);

// The Kalibr inputs of the named axes (every run of a multi-run record: entries "run/axis").
// Fails (Usage) naming an axis the record does not have.
Result<std::vector<KalibrAxisNoise>> kalibrNoise(const AnalysisRecord& record, const std::vector<std::string>& axes);

// Differences between two records' numbers (curves, coefficients, bias accuracy, run-to-run
// summary), one line each (at most `limit`); empty when every number is identical (NaN == NaN).
std::vector<std::string> compareRecords(const AnalysisRecord& stored, const AnalysisRecord& fresh, int limit = 10);

}  // namespace allanite

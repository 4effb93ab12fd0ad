// The results of one analysis as they leave Allanite: what reports render, projects store and
// exports write. Plain data, filled by the pipeline (pipeline.hpp) and written / read by one
// serializer (record_json.hpp), so the GUI, every CLI command and a replayed project give the
// same document.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "allanite/ramp_or_walk.hpp"
#include "allanite/analysis_settings.hpp"
#include "allanite/export.hpp"
#include "allanite/fit.hpp"
#include "allanite/fit_range.hpp"
#include "allanite/import.hpp"
#include "allanite/noise_model.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One input file and what the importer made of it.
struct SourceRecord {
  std::string path;                   // as given (absolute in projects)
  std::string sha256;                 // 64 hex characters; "" for simulated data
  std::int64_t bytes = 0;
  std::int64_t rows = 0;
  double rate_hz = 0.0;
  double duration_s = 0.0;
  std::vector<std::string> warnings;  // import warnings, one line each ("line 12: gap of 0.5 s")
  // Per axis: spikes, excess kurtosis, tail fraction (ImportSummary::signal_shape), whatever the
  // warning list kept: the reports' spike and tail QA table.
  std::vector<AxisSignalShape> signal_shape;
};

// A value with its confidence interval (NaN bounds: unknown).
struct Estimate {
  double value = kNaN;
  double lo = kNaN;
  double hi = kNaN;
  [[nodiscard]] bool known() const { return value == value; }
};

// Rudyk's bias-accuracy optimum for one axis: the averaging time whose Allan variance is
// smallest and that minimum (variance and deviation).
struct BiasAccuracyRecord {
  bool found = false;               // false: no minimum inside the τ range
  Estimate tau_opt;                 // s
  Estimate avar_min;                // unit²
  Estimate sigma_min;               // unit; without a minimum: value = the model's floor (a lower bound)
  std::string note;                 // e.g. "minimum at the last τ: longer record needed"
  bool closed_form = false;         // Rudyk eq. 11 (N, B, K only)
  double tau_opt_sigma = kNaN;      // 1 sigma of tau_opt, s
  double avar_min_sigma = kNaN;
  double sigma_min_sigma = kNaN;
  double tau_opt_lower_bound = kNaN;  // no minimum, K not identified: tau_opt >= this, s
  // The intervals of tau_opt, avar_min and sigma_min are +/- 2 sigma on the log scale (never
  // below zero). Why tau_opt / sigma_min have no value ("" when they have one).
  std::string reason;
  CurveFloor floor;                 // the data's own minimum (tau <= T/8) with its 95 % interval
  bool minimum_in_data = false;     // the model's minimum lies within the fitted tau range
  bool agrees_with_floor = false;   // sigma_min (or its bound) inside the floor's interval
};

// One fitted term of the noise model.
struct TermRecord {
  Term term = Term::N;
  Estimate coefficient;             // SI units of noise_model.hpp
  bool determined = false;          // false: not resolved by the data (0 or an upper bound)
  std::optional<std::pair<double, double>> region;  // τ band used for this term, s (max inf: "end")
  double sigma = kNaN;              // 1 sigma (determined terms)
  double upper_bound = kNaN;        // largest value consistent with the data (not determined)
  double estimate = kNaN;           // this run's estimate, determined or not (>= 0): Table 2's input
  double ci_low = kNaN;             // profile interval of c^2 at FitOptions::interval_sigmas, >= 0
  double ci_high = kNaN;
  std::string reason;               // why it is not determined ("" when it is)
};

// A fitted parameter that is not one of the five terms (the Gauss-Markov sigma and time).
struct ParamRecord {
  std::string name;                 // "GM_sigma", "GM_T"
  Estimate value;                   // value ± 1 sigma
  double sigma = kNaN;
  bool determined = false;
  double upper_bound = kNaN;
};

// One axis of one run.
struct AxisRecord {
  std::string run;
  std::string file;                 // the run's source file ("demo:run 1" for simulated data)
  std::string axis;
  std::string unit;                 // SI unit of the rate data ("m/s^2", "rad/s")
  std::string kind = "rate";        // dataKindName of the input
  double tau0 = 0.0;                // s
  std::int64_t samples = 0;
  // The output's quantisation step seen in the rate samples (estimateLsb), NaN when they are not
  // on a grid; the fit is checked against it (checkQuantisation: a note in fit_warnings).
  double lsb = kNaN;
  std::vector<DevPoint> curve;      // the statistic of AnalysisRecord::settings.curves
  // The rate's block means (blockMeans, ramp_or_walk.hpp): what tells a rate random walk from a
  // ramp when the fit's rising term could be either (none for the robust estimator and in
  // results written before them).
  BlockMeans blocks;
  bool has_fit = false;
  std::string fit_error;            // why there is no fit ("" when fitted or not asked for)
  std::string fit_method;           // e.g. "weighted least squares on log σ"
  std::vector<TermRecord> terms;    // the enabled terms
  std::optional<GaussMarkov> gauss_markov;  // the identified Gauss-Markov term of the model (GM1)
  std::vector<GaussMarkov> more_markov;     // GM2, GM3 when identified (in order of T)
  std::optional<Sinusoid> sinusoid;         // the identified sinusoid of the model (SIN1)
  // GM_sigma, GM_T (GM2_sigma, GM2_T, ...) when the term was asked for; SIN_amplitude,
  // SIN_frequency likewise (fitParamName's names).
  std::vector<ParamRecord> params;
  double fit_chi2 = kNaN;           // reduced χ², NaN when not computed
  FitQuality fit_quality;           // GLS χ², p-value, adequate, misfit bands (meaningful with has_fit)
  FitRange fit_range;               // the τ range fitted and why (detected or the user's)
  std::string model_terms;          // the terms of the fitted model, "N,B,K" ("" without a fit)
  // How the terms were chosen (AnalysisSettings::select_terms): the chosen set and the other
  // candidates with their chi^2/dof, BIC and adequacy ("" when the terms were given).
  std::string model_selection;
  // The fit first landed outside the data (most points outside the model's band, the model far
  // from the curve's floor) and was redone with the paper's relative weights: said in fit_warnings.
  bool fit_fallback = false;
  std::string sigma_kind;           // what the coefficient sigmas are
  int fit_points = 0;               // curve points the fit used
  SlopeReadoffs ieee952;            // the IEEE Std 952 graphical read-offs of the curve
  std::vector<std::string> fit_warnings;
  BiasAccuracyRecord bias;

  // The model built from the terms (only the determined ones contribute).
  [[nodiscard]] NoiseModel model() const;
  // Fit residuals at the curve points: (dev - model) / model, NaN where the model is 0.
  [[nodiscard]] std::vector<double> residuals() const;
};

// A run-to-run statistics table (Rudyk's Table 2 style): one row per quantity, one column per axis.
struct StatsTableRow {
  std::string quantity;             // e.g. "N (VRW)", "bias B", "τ_opt"
  std::string unit;                 // display unit of the values
  std::vector<Estimate> cells;      // parallel to StatsTable::columns
};
struct StatsTable {
  std::string title;
  std::vector<std::string> columns; // axis names
  std::vector<StatsTableRow> rows;
};

// One quantity over the runs of an axis (the paper's Table 2): runStatistics with the settings' alpha.
struct RunToRunStat {
  std::string quantity;             // "N", ..., "GM_sigma", "GM_T", "tau_opt", "bias_var_min", "bias_sigma_min"
  std::vector<std::optional<double>> values;  // per run (nullopt: no value in that run)
  int n = 0;                        // runs with a value
  double mean = kNaN;
  double ci_low = kNaN;             // Student-t interval of the mean (n >= 2)
  double ci_high = kNaN;
  double sd = kNaN;                 // run-to-run SD (n >= 2)
  // Terms (Table 2 without selection): values hold every run's estimate; which runs identified it.
  std::vector<bool> identified;
  int n_identified = -1;            // -1: not a term
  // tau_opt, bias_var_min, bias_sigma_min: the paper's value, from the model of the mean
  // coefficients, with the propagated 1 sigma and a +/- 2 sigma log-scale interval.
  double model_value = kNaN;
  double model_sigma = kNaN;
  double model_lo = kNaN;
  double model_hi = kNaN;
  std::string reason;               // why model_value is unknown
};
// One fit of common coefficients to every run of an axis (the runs' curves averaged on their
// shared tau grid: independent runs, so the covariance of the mean is the runs' over R), and a
// test of whether the runs agree with it.
struct PooledRecord {
  bool found = false;               // false: reason says why there is no pooled fit
  int runs = 0;
  std::vector<TermRecord> terms;    // as AxisRecord::terms
  std::string model_terms;          // "N,B,K"
  FitQuality quality;               // of the pooled fit on the averaged curve
  BiasAccuracyRecord bias;          // tau_opt and sigma_min of the pooled model
  // Wald test of homogeneity: sum over runs of (c_r - c_pooled)^T Cov_r^-1 (c_r - c_pooled) over
  // the terms identified in the pooled fit and in every run, against chi-square((R - 1) p).
  // A small p-value: the runs do not share these coefficients (or their sigmas are too small).
  double chi2 = kNaN;
  int dof = 0;
  double p_value = kNaN;
  std::string test;                 // what was tested, for people
  std::string reason;
};

struct AxisSummary {
  std::string axis;
  std::string unit;
  std::vector<RunToRunStat> stats;
  PooledRecord pooled;
  [[nodiscard]] const RunToRunStat* find(std::string_view quantity) const;
};

struct AnalysisRecord {
  std::string title = "Allan-variance analysis";
  std::string session;              // session name
  std::string created_utc;          // ISO 8601, e.g. "2026-12-12T05:10:00Z"
  std::string software = "Allanite " ALLANITE_VERSION;
  std::vector<SourceRecord> sources;
  AnalysisSettings settings;        // what the results were computed with (every setting)
  std::optional<ImportOptions> import;  // nullopt: built-in demo / simulated data
  std::vector<AxisRecord> axes;     // run-major: every axis of run 1, then run 2, ...
  std::vector<AxisSummary> summary; // per axis over the runs (with a fit)
  std::vector<StatsTable> tables;   // Table-2 style run-to-run statistics (mean ± SD, two runs or more)
  std::vector<std::string> notes;   // free remarks shown at the end of a report
};

// The curves of a record for curvesCsv()/curvesJson().
std::vector<CurveExport> curveExports(const AnalysisRecord& record);
// The fitted coefficients of a record for coefficientsCsv()/coefficientsJson() (unit names from
// the axis unit: N in unit*sqrt(s), etc.).
std::vector<CoefficientExport> coefficientExports(const AnalysisRecord& record);
// The SI unit of a term's coefficient for rate data in `unit`: Q "unit*s", N "unit*sqrt(s)",
// B "unit", K "unit/sqrt(s)", R "unit/s".
std::string termUnit(Term term, const std::string& unit);
// Name/value lines of the import options for a report's settings block (nullopt: the demo line).
std::vector<std::pair<std::string, std::string>> describeImport(const std::optional<ImportOptions>& import);
// Current UTC time as ISO 8601 ("YYYY-MM-DDThh:mm:ssZ").
std::string utcNowIso8601();

}  // namespace allanite

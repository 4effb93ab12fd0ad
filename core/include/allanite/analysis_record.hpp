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

#include "allanite/analysis_settings.hpp"
#include "allanite/export.hpp"
#include "allanite/fit.hpp"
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
};

// One fitted term of the noise model.
struct TermRecord {
  Term term = Term::N;
  Estimate coefficient;             // SI units of noise_model.hpp
  bool determined = false;          // false: not resolved by the data (0 or an upper bound)
  std::optional<std::pair<double, double>> region;  // τ band used for this term, s (max inf: "end")
  double sigma = kNaN;              // 1 sigma (determined terms)
  double upper_bound = kNaN;        // largest value consistent with the data (not determined)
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
  std::vector<DevPoint> curve;      // the statistic of AnalysisRecord::settings.curves
  bool has_fit = false;
  std::string fit_error;            // why there is no fit ("" when fitted or not asked for)
  std::string fit_method;           // e.g. "weighted least squares on log σ"
  std::vector<TermRecord> terms;    // the enabled terms
  std::optional<GaussMarkov> gauss_markov;  // the identified Gauss-Markov term of the model
  std::vector<ParamRecord> params;  // GM_sigma, GM_T when the term was asked for
  double fit_chi2 = kNaN;           // reduced χ², NaN when not computed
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
};
struct AxisSummary {
  std::string axis;
  std::string unit;
  std::vector<RunToRunStat> stats;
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

// The results of one analysis as they leave Allanite: what reports render, projects store and
// exports write. Plain data, filled by the analysis (CLI or GUI) and read by every writer, so the
// GUI, the CLI and a replayed project give the same document.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "allanite/export.hpp"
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
  Estimate sigma_min;               // unit
  std::string note;                 // e.g. "minimum at the last τ: longer record needed"
};

// One fitted term of the noise model.
struct TermRecord {
  Term term = Term::N;
  Estimate coefficient;             // SI units of noise_model.hpp
  bool determined = false;          // false: not resolved by the data (0 or an upper bound)
  std::optional<std::pair<double, double>> region;  // τ band used for this term, s
};

// One axis of one run.
struct AxisRecord {
  std::string run;
  std::string axis;
  std::string unit;                 // SI unit of the rate data ("m/s^2", "rad/s")
  std::string kind = "rate";        // dataKindName of the input
  double tau0 = 0.0;                // s
  std::int64_t samples = 0;
  std::vector<DevPoint> curve;      // the statistic of RecordSettings
  bool has_fit = false;
  std::string fit_method;           // e.g. "weighted least squares on log σ"
  std::vector<TermRecord> terms;    // the enabled terms
  std::optional<GaussMarkov> gauss_markov;
  double fit_chi2 = kNaN;           // reduced χ², NaN when not computed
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

// The settings the results were computed with (for the report's "Settings" block and replay).
struct RecordSettings {
  Statistic stat = Statistic::Oadev;
  std::string tau_grid = "octave";  // the text parseTauGrid accepts
  double ci_level = 0.683;
  std::string fit_method = "wls";
  std::vector<std::string> terms{"N", "B", "K"};   // enabled terms
  std::vector<std::pair<std::string, std::string>> import;  // import settings as name/value, for display
};

struct AnalysisRecord {
  std::string title = "Allan-variance analysis";
  std::string session;              // session name
  std::string created_utc;          // ISO 8601, e.g. "2026-12-12T05:10:00Z"
  std::string software = "Allanite " ALLANITE_VERSION;
  std::vector<SourceRecord> sources;
  RecordSettings settings;
  std::vector<AxisRecord> axes;
  std::vector<StatsTable> tables;   // Table-2 style run-to-run statistics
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
// Current UTC time as ISO 8601 ("YYYY-MM-DDThh:mm:ssZ").
std::string utcNowIso8601();

}  // namespace allanite

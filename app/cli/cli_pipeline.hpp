// The analysis options of `report`, `export-kalibr` and `run`, and loading + analysing their input
// into an AnalysisRecord (files or the demo session).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/import.hpp"
#include "allanite/record_builder.hpp"
#include "cli_common.hpp"

namespace allanite::cli {

// Takes the analyze options (takeAnalyzeOptions: --stat, --taus, --ci, --terms, --gauss-markov, --method,
// --region, --alpha) plus --no-fit out of args. Bad values: ErrorCode::Usage.
Result<PipelineOptions> takePipelineOptions(Args& args);

// One line per option, for --help.
const char* pipelineOptionsHelp();

// The text of a τ grid for display and replay: "octave", ... or the explicit list in s.
std::string tauGridText(const TauGrid& grid);

// Imports `files` (or simulates the demo session when demo is set), hashes every file (SHA-256) and
// runs analyzeSession. Prints errors in the house format; returns the exit code (0 on success).
int analyzeInputs(const std::vector<std::string>& files, bool demo, const ImportOptions& import,
                  const PipelineOptions& pipeline, AnalysisRecord& out);

// Takes the import and analysis options; on a bad value prints the usage error and returns false.
bool takeAnalysisOptions(Args& args, ImportOptions& import, PipelineOptions& pipeline);

// After every option was taken: the positional files, exactly one of them present or --demo.
// Prints the usage error (missing value, unknown option, no input, files with --demo) and
// returns nullopt on a problem.
std::optional<std::vector<std::string>> takeInputFiles(Args& args, bool demo);

// Writes the record's curves and/or coefficients (CSV or JSON by the suffix; "-" is stdout as CSV).
// Empty paths are skipped. Returns the exit code.
int writeDataExports(const AnalysisRecord& record, const std::string& curves_path, const std::string& coefficients_path);

}  // namespace allanite::cli

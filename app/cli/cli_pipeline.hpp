// Loading the input of a pipeline subcommand (files or the demo session) and running the core
// pipeline on it (pipeline.hpp): analyze, export, export-kalibr and report share this.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/analysis_settings.hpp"
#include "allanite/import.hpp"
#include "cli_common.hpp"

namespace allanite::cli {

// Imports `files` (or simulates the demo session when demo is set), hashes every file (SHA-256)
// and runs the pipeline. Prints errors in the house format; returns the exit code (0 on success).
int analyzeInputs(const std::vector<std::string>& files, bool demo, const ImportOptions& import,
                  const AnalysisSettings& settings, AnalysisRecord& out);

// Takes the import and analysis options (takeAnalysisSettings); on a bad value prints the usage
// error and returns false.
bool takeAnalysisOptions(Args& args, ImportOptions& import, AnalysisSettings& settings, bool allow_no_fit = true);

// After every option was taken: the positional files, exactly one of them present or --demo.
// Prints the usage error (missing value, unknown option, no input, files with --demo) and
// returns nullopt on a problem.
std::optional<std::vector<std::string>> takeInputFiles(Args& args, bool demo);

// Writes the record's curves and/or coefficients (CSV or JSON by the suffix; "-" is stdout as CSV).
// Empty paths are skipped. Returns the exit code.
int writeDataExports(const AnalysisRecord& record, const std::string& curves_path, const std::string& coefficients_path);

// Writes the results JSON (record_json.hpp) to path ("-": stdout). Returns the exit code.
int writeResultsJson(const AnalysisRecord& record, const std::string& path);

}  // namespace allanite::cli

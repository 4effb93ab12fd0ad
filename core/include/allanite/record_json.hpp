// The one JSON serializer of analysis results, Qt-free, writing and reading: `allanite-cli
// analyze --json`, `report --json`, `run --json` and a project's stored results are this
// document. Versioned ("schema_version"); the field names of the first `analyze --json`
// (session, stat, method, alpha, runs[].file/run/axes[].coefficients/tau_opt/..., summary[])
// are kept. Organised per record part (settings, import, sources, axis curve / fit / bias,
// summary, tables, notes): a new field goes into its part's writer and reader.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

#include "allanite/analysis_record.hpp"
#include "allanite/analysis_settings.hpp"
#include "allanite/import.hpp"
#include "allanite/json.hpp"

namespace allanite {

inline constexpr char kResultsFormat[] = "allanite-results";
// 1: the results block of the first project files (axes[], no runs); 2: this schema.
inline constexpr int kResultsSchemaVersion = 2;

// Every analysis setting. Regions are [tau_min, tau_max] with "start" / "end" for open bounds.
json::Value settingsToJson(const AnalysisSettings& settings);
// Strict: problems are recorded in `reader` with their JSON path (e.g. "project.analysis.regions.K").
// Also reads the schema-1 project shape ("weighted_fit", grid names). The result is validated.
AnalysisSettings settingsFromJson(json::Reader& reader, const json::Value& object, const std::string& path);

json::Value importToJson(const ImportOptions& options);
ImportOptions importFromJson(json::Reader& reader, const json::Value& object, const std::string& path);

// The results document as a JSON object (NaN and infinities as null; every other double exact).
json::Value recordToJson(const AnalysisRecord& record);
// Strict: a missing or ill-typed field fails with ErrorCode::Format naming its JSON path
// (`where` is the path of the object, e.g. "results" or "project.results"). Fails on a newer
// schema_version than this build writes.
Result<AnalysisRecord> recordFromJson(const json::Value& object, const std::string& where = "results");

// recordToJson as text (4-space indentation, a final newline).
std::string resultsJson(const AnalysisRecord& record);
// Parses results text (as resultsJson writes); Format errors name `path`, line and column.
Result<AnalysisRecord> parseResultsJson(std::string_view text, const std::string& path = {});

}  // namespace allanite

// Outputs shared by the Qt subcommands: reports and plot images (the results JSON is
// cli_pipeline.hpp's writeResultsJson, the core serializer).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "allanite/analysis_record.hpp"
#include "cli_common.hpp"
#include "export/report_writer.hpp"

namespace allanite::cli {

// Takes --page a4|letter into options; prints the usage error and returns false on a bad value.
bool takePageOption(Args& args, ui::ReportOptions& options);

// Each writer prints its error in the house format and returns the exit code (0 ok).
int writeReportFile(const AnalysisRecord& record, const std::string& path, const ui::ReportOptions& options);
// PNG, SVG or PDF by the suffix (every axis in one plot).
int writePlotFile(const AnalysisRecord& record, const std::string& path);

}  // namespace allanite::cli

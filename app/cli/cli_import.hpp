// The import options shared by every allanite-cli subcommand that reads logs.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "allanite/import.hpp"
#include "allanite/series.hpp"
#include "cli_common.hpp"

namespace allanite::cli {

// Takes --rate, --time-column, --time-unit, --columns, --delimiter, --decimal-comma, --input,
// --scale, --unit, --gaps, --topic, --dataset (and --no-time-column) out of args. Bad values: ErrorCode::Usage.
Result<ImportOptions> takeImportOptions(Args& args);

// One line per option, for a subcommand's --help.
const char* importOptionsHelp();

// Imports files into `out` (summaries optional). Prints any error in the house format and
// returns the exit code: 0 ok, 1 usage, 2 input error, 4 cancelled.
int loadSessionOrReport(const std::vector<std::string>& files, const ImportOptions& options, Session& out,
                        std::vector<ImportSummary>* summaries);

}  // namespace allanite::cli

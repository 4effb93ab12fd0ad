// The analysis options of every subcommand that runs the pipeline (analyze, export,
// export-kalibr, report): parsed straight into the one settings type, validated by it.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "allanite/analysis_settings.hpp"
#include "cli_common.hpp"

namespace allanite::cli {

// Takes --stat, --taus, --ci LEVEL|none, --terms, --gauss-markov, --method, --region
// TERM=TAU_MIN:TAU_MAX (repeatable; TAU_MIN may be 'start', TAU_MAX 'end'), --alpha and, with
// allow_no_fit, --no-fit out of args into AnalysisSettings (defaults: oadev, many, 0.683, N,B,K,
// weighted), then AnalysisSettings::validate(). Bad values: ErrorCode::Usage.
Result<AnalysisSettings> takeAnalysisSettings(Args& args, bool allow_no_fit);

// One line per option, for --help.
const char* analyzeOptionsHelp(bool with_no_fit);

}  // namespace allanite::cli

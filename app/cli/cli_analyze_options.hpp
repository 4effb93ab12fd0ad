// The analysis options of `analyze` (and of any subcommand that fits the noise model).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "allanite/fit.hpp"
#include "allanite/statistics.hpp"
#include "cli_common.hpp"

namespace allanite::cli {

struct AnalyzeOptions {
  StatOptions stat;   // --stat (default oadev), --taus (default many), --ci (default 0.683)
  FitOptions fit;     // --terms (default N,B,K), --gauss-markov, --method (default weighted), --region...
  double alpha = 0.05;  // --alpha: run-to-run CI level 1 - alpha
};

// Takes --stat, --taus, --ci LEVEL|none, --terms, --gauss-markov, --method, --region TERM=TAU_MIN:TAU_MAX (repeatable;
// TAU_MIN may be 'start', TAU_MAX 'end') and --alpha out of args. Bad values: ErrorCode::Usage.
Result<AnalyzeOptions> takeAnalyzeOptions(Args& args);

// One line per option, for --help.
const char* analyzeOptionsHelp();

}  // namespace allanite::cli

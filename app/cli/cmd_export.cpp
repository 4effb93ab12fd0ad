// allanite-cli export: curves (every point with CI, alpha, edf) and fitted coefficients as CSV or JSON.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>

#include "cli_common.hpp"
#include "cli_import.hpp"
#include "cli_analyze_options.hpp"
#include "cli_pipeline.hpp"

namespace allanite::cli {
namespace {

void help() {
  std::cout << "usage: allanite-cli export [import options] [analysis options] [--curves FILE] [--coefficients FILE]\n"
               "         FILE...|--demo\n\n"
               "Writes the stability curves (run, axis, tau, m, n, dev, CI, alpha, edf) and the fitted noise\n"
               "coefficients with their 1-sigma intervals. The format follows the suffix: .json, else CSV;\n"
               "'-' writes CSV to stdout. Numbers are exact (shortest round trip), NaN is empty / null.\n\n"
            << importOptionsHelp() << analyzeOptionsHelp(true);
}

int run(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    help();
    return kExitOk;
  }
  ImportOptions import;
  AnalysisSettings settings;
  if (!takeAnalysisOptions(args, import, settings)) return kExitUsage;
  const std::string curves = args.value("--curves").value_or("");
  const std::string coefs = args.value("--coefficients").value_or("");
  const bool demo = args.flag("--demo");
  auto files = takeInputFiles(args, demo);
  if (!files) return kExitUsage;
  if (curves.empty() && coefs.empty()) {
    printUsageError("export needs --curves FILE and/or --coefficients FILE");
    return kExitUsage;
  }
  AnalysisRecord rec;
  if (int rc = analyzeInputs(*files, demo, import, settings, rec); rc != kExitOk) return rc;
  return writeDataExports(rec, curves, coefs);
}

const Command kCommand("export", "curves and fitted coefficients as CSV or JSON", run);

}  // namespace
}  // namespace allanite::cli

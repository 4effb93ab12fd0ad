// allanite-cli run: replays a project headless (same numbers as the workbench) and writes outputs.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>

#include "cli_common.hpp"
#include "cli_pipeline.hpp"
#include "project/project_file.hpp"
#include "project/project_replay.hpp"
#include "qt/qt_app.hpp"
#include "qt/qt_outputs.hpp"

namespace allanite::cli {
namespace {

void help() {
  std::cout << "usage: allanite-cli run PROJECT.allanite [--report FILE.pdf|.html] [--json FILE]\n"
               "         [--plot FILE.png|.svg|.pdf] [--curves FILE] [--coefficients FILE] [--page a4|letter]\n"
               "         [--stored]\n\n"
               "Re-imports the project's data with its import settings, recomputes every result with its\n"
               "analysis settings and writes the outputs. A data file that is missing or changed since the\n"
               "project was saved (SHA-256) is an error (exit 2). The recomputed numbers are compared with\n"
               "the stored results; differences are listed on stderr. --stored writes the stored results\n"
               "without recomputing (no data needed).\n";
}

int run(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    help();
    return kExitOk;
  }
  const std::string report = args.value("--report").value_or("");
  const std::string json = args.value("--json").value_or("");
  const std::string plot = args.value("--plot").value_or("");
  const std::string curves = args.value("--curves").value_or("");
  const std::string coefs = args.value("--coefficients").value_or("");
  const bool stored = args.flag("--stored");
  ui::ReportOptions ro;
  if (!takePageOption(args, ro)) return kExitUsage;
  auto files = args.operands();
  if (!files) {
    printUsageError(files.error().message);
    return kExitUsage;
  }
  if (files->size() != 1) {
    printUsageError("run takes exactly one project file");
    return kExitUsage;
  }
  const QString path = QString::fromStdString(files->front());

  QtCommandApp app;
  auto project = ui::loadProject(path);
  if (!project) {
    printError(project.error());
    return exitCodeFor(project.error());
  }
  AnalysisRecord rec;
  if (stored) {
    if (!project->results) {
      printError(Error::format("the project has no stored results", files->front()));
      return kExitInput;
    }
    rec = *project->results;
  } else {
    auto fresh = ui::replayProject(*project, path);
    if (!fresh) {
      Error e = fresh.error();
      if (e.code == ErrorCode::Io || e.code == ErrorCode::Format)
        e.message += " (relink the data in the workbench, or use --stored for the stored results)";
      printError(e);
      return exitCodeFor(e);
    }
    rec = std::move(*fresh);
    if (project->results) {
      const QStringList diffs = ui::compareRecords(*project->results, rec);
      if (diffs.isEmpty()) {
        std::cerr << "allanite: the recomputed results are identical to the stored ones\n";
      } else {
        std::cerr << "allanite: warning: the recomputed results differ from the stored ones:\n";
        for (const auto& d : diffs) std::cerr << "  " << d.toStdString() << '\n';
      }
    }
  }
  int rc = kExitOk;
  if (!report.empty()) rc = writeReportFile(rec, report, ro);
  if (!plot.empty() && rc == kExitOk) rc = writePlotFile(rec, plot);
  if (!json.empty() && rc == kExitOk) rc = writeResultsJson(rec, json);
  if (rc == kExitOk) rc = writeDataExports(rec, curves, coefs);
  return rc;
}

const Command kCommand("run", "replay a project headless and write its report, plot and results", run);

}  // namespace
}  // namespace allanite::cli

// allanite-cli report: PDF/HTML report, plot image, results JSON and project file of an analysis.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <iostream>

#include "cli_common.hpp"
#include "cli_import.hpp"
#include "cli_analyze_options.hpp"
#include "cli_pipeline.hpp"
#include "project/project_file.hpp"
#include "qt/qt_app.hpp"
#include "qt/qt_outputs.hpp"

namespace allanite::cli {
namespace {

void help() {
  std::cout << "usage: allanite-cli report [import options] [analysis options] [--pdf FILE] [--html FILE]\n"
               "         [--plot FILE.png|.svg|.pdf] [--json FILE] [--curves FILE] [--coefficients FILE]\n"
               "         [--project FILE.allanite] [--page a4|letter] [--title TEXT] FILE...|--demo\n\n"
               "Analyses the logs (statistic, noise fit, bias accuracy) and writes a report with the data\n"
               "provenance (SHA-256), settings, per-axis plots, Table-2 coefficients, bias accuracy and fit\n"
               "residuals. --project saves a project that 'allanite-cli run' and the workbench replay.\n\n"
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
  const std::string pdf = args.value("--pdf").value_or("");
  const std::string html = args.value("--html").value_or("");
  const std::string plot = args.value("--plot").value_or("");
  const std::string json = args.value("--json").value_or("");
  const std::string curves = args.value("--curves").value_or("");
  const std::string coefs = args.value("--coefficients").value_or("");
  const std::string project = args.value("--project").value_or("");
  const auto title = args.value("--title");
  ui::ReportOptions ro;
  if (!takePageOption(args, ro)) return kExitUsage;
  const bool demo = args.flag("--demo");
  auto files = takeInputFiles(args, demo);
  if (!files) return kExitUsage;
  if (pdf.empty() && html.empty() && plot.empty() && json.empty() && curves.empty() && coefs.empty() && project.empty()) {
    printUsageError("report needs at least one output: --pdf, --html, --plot, --json, --curves, --coefficients or --project");
    return kExitUsage;
  }
  QtCommandApp app;
  AnalysisRecord rec;
  if (int rc = analyzeInputs(*files, demo, import, settings, rec); rc != kExitOk) return rc;
  if (title) rec.title = *title;
  if (demo && rec.session.empty()) rec.session = "demo";
  int rc = kExitOk;
  if (!pdf.empty() && rc == kExitOk) rc = writeReportFile(rec, pdf, ro);
  if (!html.empty() && rc == kExitOk) rc = writeReportFile(rec, html, ro);
  if (!plot.empty() && rc == kExitOk) rc = writePlotFile(rec, plot);
  if (!json.empty() && rc == kExitOk) rc = writeResultsJson(rec, json);
  if (rc == kExitOk) rc = writeDataExports(rec, curves, coefs);
  if (!project.empty() && rc == kExitOk) {
    ui::Project p;
    p.name = QString::fromStdString(rec.session);
    p.demo = demo;
    for (const auto& f : *files) {
      auto ref = ui::makeDataRef(QString::fromStdString(f));
      if (!ref) {
        printError(ref.error());
        return exitCodeFor(ref.error());
      }
      p.data.push_back(*ref);
    }
    p.import = import;
    p.analysis = settings;  // every setting: a project replays exactly what was computed
    p.results = rec;
    auto st = ui::saveProject(p, QString::fromStdString(project));
    if (!st) {
      printError(st.error());
      rc = exitCodeFor(st.error());
    }
  }
  return rc;
}

const Command kCommand("report", "PDF/HTML report, plot, results JSON and project of an analysis", run);

}  // namespace
}  // namespace allanite::cli

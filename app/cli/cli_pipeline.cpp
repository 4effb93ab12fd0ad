// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_pipeline.hpp"

#include "allanite/demo.hpp"
#include "allanite/export.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"
#include "allanite/record_json.hpp"
#include "allanite/sha256.hpp"
#include "cli_analyze_options.hpp"
#include "cli_import.hpp"

namespace allanite::cli {

int analyzeInputs(const std::vector<std::string>& files, bool demo, const ImportOptions& import,
                  const AnalysisSettings& settings, AnalysisRecord& out) {
  Session session;
  AnalysisProvenance provenance;
  if (demo) {
    auto s = makeDemoSession();
    if (!s) {
      printError(s.error());
      return exitCodeFor(s.error());
    }
    session = std::move(*s);
  } else {
    std::vector<ImportSummary> summaries;
    if (int rc = loadSessionOrReport(files, import, session, &summaries); rc != kExitOk) return rc;
    for (const auto& s : summaries) {
      SourceRecord src = makeSourceRecord(s);
      auto h = sha256File(s.path);
      if (!h) {
        printError(h.error());
        return exitCodeFor(h.error());
      }
      src.sha256 = *h;
      provenance.sources.push_back(std::move(src));
    }
    provenance.import = import;
  }
  auto rec = analyze(session, settings, std::move(provenance));
  if (!rec) {
    printError(rec.error());
    return exitCodeFor(rec.error());
  }
  out = std::move(*rec);
  return kExitOk;
}

bool takeAnalysisOptions(Args& args, ImportOptions& import, AnalysisSettings& settings, bool allow_no_fit) {
  auto i = takeImportOptions(args);
  if (!i) {
    printUsageError(i.error().message);
    return false;
  }
  auto s = takeAnalysisSettings(args, allow_no_fit);
  if (!s) {
    printUsageError(s.error().message);
    return false;
  }
  import = std::move(*i);
  settings = std::move(*s);
  if (settings.curves.threads > 0) import.threads = settings.curves.threads;  // no thread beyond --threads
  return true;
}

std::optional<std::vector<std::string>> takeInputFiles(Args& args, bool demo) {
  auto files = args.operands();
  if (!files) {
    printUsageError(files.error().message);
    return std::nullopt;
  }
  if (files->empty() == !demo) {
    printUsageError(demo ? "--demo takes no input files" : "no input files (or --demo)");
    return std::nullopt;
  }
  return std::move(files).value();
}

int writeDataExports(const AnalysisRecord& record, const std::string& curves_path, const std::string& coefficients_path) {
  auto isJson = [](const std::string& p) { return p.size() > 5 && p.compare(p.size() - 5, 5, ".json") == 0; };
  if (!curves_path.empty()) {
    const auto curves = curveExports(record);
    if (!writeOutput(curves_path, isJson(curves_path) ? curvesJson(curves) : curvesCsv(curves))) return kExitInput;
  }
  if (!coefficients_path.empty()) {
    const auto coefs = coefficientExports(record);
    if (!writeOutput(coefficients_path, isJson(coefficients_path) ? coefficientsJson(coefs) : coefficientsCsv(coefs)))
      return kExitInput;
  }
  return kExitOk;
}

int writeResultsJson(const AnalysisRecord& record, const std::string& path) {
  return writeOutput(path, resultsJson(record)) ? kExitOk : kExitInput;
}

}  // namespace allanite::cli

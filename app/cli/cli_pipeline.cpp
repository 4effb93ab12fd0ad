// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_pipeline.hpp"

#include <cmath>

#include "allanite/demo.hpp"
#include "allanite/export.hpp"
#include "allanite/sha256.hpp"
#include "cli_import.hpp"

namespace allanite::cli {
namespace {

Error usage(std::string message) { return Error{ErrorCode::Usage, std::move(message), "", 0, 0}; }

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out(1);
  for (char c : text) {
    if (c == sep) out.emplace_back();
    else if (c != ' ') out.back() += c;
  }
  return out;
}

}  // namespace

const char* pipelineOptionsHelp() {
  return "analysis options:\n"
         "  --stat NAME             adev, oadev (default), mdev, hdev, ohdev, totdev\n"
         "  --tau GRID              octave (default), decade, many, all, or a list of taus in s\n"
         "  --ci LEVEL              confidence level of the intervals (default 0.683; 0: none)\n"
         "  --fit paper|weighted    fit method (default weighted)\n"
         "  --terms LIST            fitted terms among Q,N,B,K,R (default N,B,K)\n"
         "  --region TERM=MIN:MAX   fit TERM only to taus in [MIN, MAX] s (repeatable)\n"
         "  --gauss-markov          add a first-order Gauss-Markov term\n"
         "  --no-fit                curves only\n";
}

Result<PipelineOptions> takePipelineOptions(Args& args) {
  PipelineOptions o;
  o.stat.grid = *parseTauGrid("octave");
  if (auto v = args.value("--stat")) {
    auto s = parseStatistic(*v);
    if (!s) return usage("--stat must be adev, oadev, mdev, tdev, hdev, ohdev or totdev (got '" + *v + "')");
    o.stat.stat = *s;
  }
  if (auto v = args.value("--tau")) {
    auto g = parseTauGrid(*v);
    if (!g) return usage("--tau must be octave, decade, many, all or a comma list of taus in s (got '" + *v + "')");
    o.stat.grid = *g;
    o.tau_grid_text = *v;
  }
  if (auto v = args.value("--ci")) {
    auto c = parseDouble(*v);
    if (!c || *c < 0.0 || *c >= 1.0) return usage("--ci must be a confidence level in [0, 1) (got '" + *v + "')");
    o.stat.ci_level = *c;
  }
  if (auto v = args.value("--fit")) {
    auto m = parseFitMethod(*v);
    if (!m) return usage("--fit must be paper or weighted (got '" + *v + "')");
    o.fit.method = *m;
  }
  if (auto v = args.value("--terms")) {
    o.fit.terms.fill(false);
    for (const auto& t : split(*v, ',')) {
      auto term = parseTerm(t);
      if (!term) return usage("--terms takes a list of Q, N, B, K, R (got '" + *v + "')");
      o.fit.terms[static_cast<std::size_t>(termIndex(*term))] = true;
    }
  }
  for (const auto& r : args.values("--region")) {
    const auto eq = r.find('=');
    const auto colon = r.find(':', eq == std::string::npos ? 0 : eq);
    auto term = eq == std::string::npos ? std::nullopt : parseTerm(r.substr(0, eq));
    std::optional<double> lo, hi;
    if (term && colon != std::string::npos) {
      lo = parseDouble(r.substr(eq + 1, colon - eq - 1));
      hi = parseDouble(r.substr(colon + 1));
    }
    if (!term || !lo || !hi || !(*lo > 0.0) || !(*hi > *lo))
      return usage("--region must be TERM=TMIN:TMAX with 0 < TMIN < TMAX in s (got '" + r + "')");
    o.fit.regions[static_cast<std::size_t>(termIndex(*term))] = TauRange{*lo, *hi};
  }
  o.fit.gauss_markov = args.flag("--gauss-markov");
  o.do_fit = !args.flag("--no-fit");
  if (args.missingValue()) return usage(args.missingValueName() + " needs a value");
  return o;
}

int analyzeInputs(const std::vector<std::string>& files, bool demo, const ImportOptions& import,
                  const PipelineOptions& pipeline, AnalysisRecord& out) {
  Session session;
  std::vector<SourceRecord> sources;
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
      sources.push_back(std::move(src));
    }
  }
  auto rec = analyzeSession(session, pipeline, std::move(sources));
  if (!rec) {
    printError(rec.error());
    return exitCodeFor(rec.error());
  }
  out = std::move(*rec);
  out.settings = makeRecordSettings(pipeline.stat, pipeline.tau_grid_text, pipeline.fit, demo ? nullptr : &import);
  if (demo) out.settings.import.emplace_back("data", "built-in demo session (simulated, fixed seeds)");
  return kExitOk;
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

}  // namespace allanite::cli

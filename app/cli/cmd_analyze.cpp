// allanite-cli analyze: noise-model fit, bias-estimation accuracy and run-to-run statistics
// (Rudyk's Table 2) for one or more runs, or for the built-in demo session.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/text_format.hpp"
#include "allanite/units.hpp"
#include "cli_analyze_options.hpp"
#include "cli_common.hpp"
#include "cli_import.hpp"
#include "cli_pipeline.hpp"

namespace allanite::cli {
namespace {

const char* kHelp =
    "usage: allanite-cli analyze [import options] [--stat oadev] [--taus many] [--ci LEVEL|none]\n"
    "                            [--terms Q,N,B,K,R] [--fit-range auto|all|A:B]\n"
    "                            [--gauss-markov | --sinusoid] [--method paper|weighted] [--fit-range R]\n"
    "                            [--region TERM=TAU_MIN:TAU_MAX]... [--alpha 0.05] [--threads N]\n"
    "                            [--json FILE]\n"
    "                            FILE...|--demo\n"
    "Fits the noise model to each axis of each run (each FILE is one run), derives the optimal\n"
    "averaging time tau_opt and the smallest bias-estimate variance sigma^2_min (Rudyk eq. 11), and\n"
    "prints the run-to-run statistics per axis (the paper's Table 2) with units in every header.\n\n"
    "  --json FILE       write the results as JSON ('-' for stdout) instead of the text table\n"
    "  --demo            analyse the built-in demo session (Gemini CAS211/291-like accelerometer)\n\n"
    "Coefficients are in SI units of the input U: N in U*sqrt(s), B in U, K in U/sqrt(s),\n"
    "Q in U*s, R in U/s; tau in s. A term the data cannot determine is shown as '< bound' (its\n"
    "2-sigma upper bound); the run-to-run statistics use every run's estimate, identified or not\n"
    "('(k/n id.)': identified in k of n runs); tau_opt and sigma_min of the 'mean model' row come\n"
    "from the model of the mean coefficients (the paper's way). A fit whose chi-square under the\n"
    "covariance of the estimates across tau rejects the model is not adequate: a warning names the\n"
    "misfit tau bands and its sigmas are inflated by sqrt(chi2/dof).\n\n";

int usage(const std::string& message) {
  printUsageError(message);
  return kExitUsage;
}

std::string num(double v, int digits = 5) { return formatNumber(v, digits); }

// ---- the text table (a rendering of the pipeline's record) -----------------------------------

constexpr std::size_t kCell = 23;

std::string pad(const std::string& s, std::size_t width) {
  // Width in code points, so that "√" and "²" count once.
  std::size_t cps = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++cps;
  return cps >= width ? s + " " : s + std::string(width - cps, ' ');
}

struct Column {
  std::string header;
  std::string quantity;            // the summary's key
  std::vector<std::string> cells;  // per-run text
};

std::string estimateCell(double value, double sigma, int digits) {
  return num(value, digits) + " ± " + num(sigma, 2);
}

// which: 0 mean, 1 CI low, 2 CI high, 3 SD, 4 the mean model's value (tau_opt, sigma_min).
std::string statRow(const std::string& label, const std::vector<Column>& cols, const AxisSummary* summary, int which) {
  std::string row = pad(label, 22);
  for (const auto& col : cols) {
    const RunToRunStat* s = summary ? summary->find(col.quantity) : nullptr;
    std::string cell = "-";
    if (s && which == 4) {
      if (std::isfinite(s->model_value)) cell = estimateCell(s->model_value, s->model_sigma, 4);
    } else if (s && s->n > 0) {
      const double v = which == 0 ? s->mean : which == 1 ? s->ci_low : which == 2 ? s->ci_high : s->sd;
      cell = std::isfinite(v) ? num(v) : "-";
      if (which == 0 && s->n_identified >= 0 && s->n_identified < static_cast<int>(s->values.size()))
        cell += " (" + std::to_string(s->n_identified) + "/" + std::to_string(s->values.size()) + " id.)";
      else if (which == 0 && s->n < static_cast<int>(s->values.size()))
        cell += " (" + std::to_string(s->n) + "/" + std::to_string(s->values.size()) + ")";
    }
    row += pad(cell, kCell);
  }
  return row + "\n";
}

std::string textReport(const std::string& title, const AnalysisRecord& rec) {
  const AnalysisSettings& st = rec.settings;
  const FitOptions& fo = st.fit;
  std::string out = title + "\n";
  out += "statistic " + std::string(statisticName(st.curves.stat)) + ", " + std::string(fitMethodName(fo.method)) +
         " fit, run-to-run CI: Student t, n-1 dof, alpha " + num(st.alpha, 3) + "\n";
  for (const AxisSummary& summary : rec.summary) {
    const std::string& unit = summary.unit;
    // Columns: the summary's quantities (the requested terms and those model selection added on
    // any run of this axis) and the pooled fit's terms.
    std::array<bool, kNumTerms> shown{};
    // The extra terms' parameters present in the summary (GM1..GM3 sigma and T, the sinusoid's
    // A and f), in the fit's order, under their core names.
    struct Extra {
      std::string name;
      std::string header;
    };
    std::vector<Extra> extras;
    for (const RunToRunStat& st : summary.stats)
      if (const auto t = parseTerm(st.quantity)) shown[static_cast<std::size_t>(termIndex(*t))] = true;
    for (int id = kNumTerms; id < kNumFitParams; ++id) {
      const std::string name(fitParamName(id));
      if (std::none_of(summary.stats.begin(), summary.stats.end(), [&](const RunToRunStat& st) { return st.quantity == name; }))
        continue;
      const bool sin = id >= kParamSinAmplitude, size = (id - kNumTerms) % 2 == 0;
      const std::string what = std::string(extraTermName(id)) + (size ? (sin ? " A" : " σ") : (sin ? " f" : " T"));
      extras.push_back({name, header(what, size ? siLabel(Quantity::Rate, unit) : sin ? "Hz" : "s")});
    }
    for (const auto& t : summary.pooled.terms) shown[static_cast<std::size_t>(termIndex(t.term))] = true;
    std::vector<Column> cols;
    for (Term t : kAllTerms)
      if (shown[static_cast<std::size_t>(termIndex(t))])
        cols.push_back({header(termName(t), siLabel(quantityOf(t), unit)), std::string(termName(t)), {}});
    for (const Extra& e : extras) cols.push_back({e.header, e.name, {}});
    cols.push_back({header("τ_opt", "s"), "tau_opt", {}});
    cols.push_back({header("σ_min", siLabel(Quantity::Rate, unit)), "bias_sigma_min", {}});
    std::vector<std::string> run_names;
    for (const AxisRecord& a : rec.axes) {
      if (a.axis != summary.axis || !a.has_fit) continue;
      run_names.push_back(a.run);
      std::size_t c = 0;
      for (Term term : kAllTerms) {
        if (!shown[static_cast<std::size_t>(termIndex(term))]) continue;
        const auto t = std::find_if(a.terms.begin(), a.terms.end(), [&](const TermRecord& x) { return x.term == term; });
        cols[c++].cells.push_back(t == a.terms.end() ? "-"
                                  : t->determined    ? estimateCell(t->coefficient.value, t->sigma, 5)
                                                     : "< " + num(t->upper_bound, 3));
      }
      for (const Extra& e : extras) {
        const auto p = std::find_if(a.params.begin(), a.params.end(), [&](const ParamRecord& x) { return x.name == e.name; });
        cols[c++].cells.push_back(p == a.params.end() ? "-"
                                  : p->determined     ? estimateCell(p->value.value, p->sigma, 5)
                                                      : "< " + num(p->upper_bound, 3));
      }
      const auto& b = a.bias;
      cols[c++].cells.push_back(b.found ? estimateCell(b.tau_opt.value, b.tau_opt_sigma, 4)
                                        : (b.tau_opt_lower_bound > 0 ? "> " + num(b.tau_opt_lower_bound, 3) : "none"));
      // Without a minimum, the model's floor is only a lower bound of sigma_min (the terms the
      // data could not determine can only add to it): never shown as a value.
      cols[c].cells.push_back(b.found ? estimateCell(b.sigma_min.value, b.sigma_min_sigma, 5)
                                      : (b.sigma_min.value > 0 ? "≥ " + num(b.sigma_min.value, 3) : "none"));
    }
    if (run_names.empty()) continue;
    out += "\naxis " + summary.axis + " [" + (unit.empty() ? std::string("U") : unit) + "]\n";
    std::string head = pad("run", 22);
    for (const auto& col : cols) head += pad(col.header, kCell);
    out += head + "\n";
    for (std::size_t r = 0; r < run_names.size(); ++r) {
      std::string row = pad(run_names[r], 22);
      for (const auto& col : cols) row += pad(col.cells[r], kCell);
      out += row + "\n";
    }
    const std::string pct = num(100.0 * (1.0 - st.alpha), 3);
    out += statRow("mean", cols, &summary, 0);
    out += statRow("CI low (" + pct + " %)", cols, &summary, 1);
    out += statRow("CI high (" + pct + " %)", cols, &summary, 2);
    out += statRow("SD (1σ, run to run)", cols, &summary, 3);
    out += statRow("mean model (paper)", cols, &summary, 4);
    if (const PooledRecord& pr = summary.pooled; pr.found) {
      std::string row = pad("pooled (" + std::to_string(pr.runs) + " runs)", 22);
      for (Term term : kAllTerms) {
        if (!shown[static_cast<std::size_t>(termIndex(term))]) continue;
        const auto t = std::find_if(pr.terms.begin(), pr.terms.end(), [&](const TermRecord& x) { return x.term == term; });
        row += pad(t == pr.terms.end() ? "-"
                   : t->determined     ? estimateCell(t->coefficient.value, t->sigma, 5)
                                       : "< " + num(t->upper_bound, 3),
                   kCell);
      }
      for (std::size_t e = 0; e < extras.size(); ++e) row += pad("", kCell);
      row += pad(pr.bias.found ? estimateCell(pr.bias.tau_opt.value, pr.bias.tau_opt_sigma, 4) : "none", kCell);
      row += pad(pr.bias.found ? estimateCell(pr.bias.sigma_min.value, pr.bias.sigma_min_sigma, 5) : "none", kCell);
      out += row + "\n";
      out += "    pooled: " + (std::isfinite(pr.p_value) ? (pr.p_value >= rec.settings.alpha ? "the runs agree, p = " : "the runs differ, p = ") +
                                                      num(pr.p_value, 3) + " (" + pr.test + ")" : pr.test) +
             "; fit " + (pr.quality.adequate ? "adequate" : "NOT adequate") + " (χ²/dof " + num(pr.quality.reduced_chi2, 3) + ")\n";
    } else if (!pr.reason.empty()) {
      out += "    pooled: none (" + pr.reason + ")\n";
    }
    // What a reader needs beside the numbers: adequacy, the floor, and the reason for every "none".
    for (const AxisRecord& a : rec.axes) {
      if (a.axis != summary.axis || !a.has_fit) continue;
      const FitQuality& q = a.fit_quality;
      std::string line = "  " + a.run + ": fit " + (q.adequate ? "adequate" : "NOT adequate") + " (χ²/dof " +
                         num(q.reduced_chi2, 3) + ", p " + num(q.p_value, 2) + ", " +
                         num(100.0 * q.fraction_inside, 3) + " % of points inside the model's 95 % band";
      if (!q.adequate) line += ", sigmas × " + num(q.sigma_inflation, 3);
      line += ")";
      if (!q.misfit_bands.empty()) {
        line += "; misfit at τ";
        for (std::size_t k = 0; k < q.misfit_bands.size() && k < 4; ++k)
          line += std::string(k ? "," : "") + " " + num(q.misfit_bands[k].tau_min, 3) + "–" + num(q.misfit_bands[k].tau_max, 3) + " s";
        if (q.misfit_bands.size() > 4) line += ", …";
      }
      out += line + "\n";
      out += "    model " + (a.model_terms.empty() ? std::string("(no term)") : a.model_terms) + "; fit range τ " +
             num(a.fit_range.tau_min, 3) + "–" + (std::isfinite(a.fit_range.tau_max) ? num(a.fit_range.tau_max, 3) + " s" : std::string("end")) +
             " (" + a.fit_range.reason + ")\n";
      if (!a.model_selection.empty()) out += "    " + a.model_selection + "\n";
      if (a.bias.floor.found)
        out += "    measured floor σ = " + num(a.bias.floor.dev, 4) + " [" + num(a.bias.floor.dev_lo, 3) + ", " +
               num(a.bias.floor.dev_hi, 3) + "] (95 %) at τ = " + num(a.bias.floor.tau, 3) + " s; σ_min " +
               (a.bias.agrees_with_floor ? "agrees" : "does not agree") + "\n";
      if (!a.bias.found && !a.bias.reason.empty()) out += "    τ_opt none: " + a.bias.reason + "\n";
    }
  }
  return out;
}

// ---- the command -----------------------------------------------------------------------------

int runAnalyze(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    std::cout << kHelp << analyzeOptionsHelp(false) << importOptionsHelp();
    return kExitOk;
  }
  ImportOptions import;
  AnalysisSettings settings;
  if (!takeAnalysisOptions(args, import, settings, false)) return kExitUsage;
  std::optional<std::string> json;
  if (auto v = args.value("--json")) json = *v;
  const bool demo = args.flag("--demo");
  auto files = args.operands();
  if (!files) return usage(files.error().message);
  if (demo && !files->empty()) return usage("give FILE... or --demo, not both");
  if (!demo && files->empty()) return usage("analyze needs at least one FILE (or --demo)");

  AnalysisRecord rec;
  if (int rc = analyzeInputs(*files, demo, import, settings, rec); rc != kExitOk) return rc;
  // An axis whose fit failed is an error of this command (the others are still reported).
  int code = kExitOk;
  bool any_fit = false;
  for (const auto& a : rec.axes) {
    any_fit = any_fit || a.has_fit;
    if (!a.has_fit) {
      printError(Error::computation(a.run + ": axis " + a.axis + ": " + a.fit_error));
      code = kExitComputation;
    }
    for (const auto& w : a.fit_warnings) std::cerr << "allanite: warning: " << a.run << ": axis " << a.axis << ": " << w << '\n';
  }
  if (!any_fit) return kExitComputation;
  const std::string title = (demo ? "demo session: " : "") + rec.session;
  if (json) return writeResultsJson(rec, *json) == kExitOk ? code : kExitInput;
  if (!writeOutput(std::string(), textReport(title, rec))) return kExitInput;
  return code;
}

const Command kCommand("analyze", "noise-model fit, tau_opt / sigma_min and run-to-run statistics (Table 2)", runAnalyze);

}  // namespace
}  // namespace allanite::cli

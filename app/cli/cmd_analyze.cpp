// allanite-cli analyze: noise-model fit, bias-estimation accuracy and run-to-run statistics
// (Rudyk's Table 2) for one or more runs, or for the built-in demo session.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "allanite/bias.hpp"
#include "allanite/demo.hpp"
#include "allanite/fit.hpp"
#include "allanite/multirun.hpp"
#include "allanite/statistics.hpp"
#include "allanite/text_format.hpp"
#include "allanite/units.hpp"
#include "cli_common.hpp"
#include "cli_analyze_options.hpp"
#include "cli_import.hpp"

namespace allanite::cli {
namespace {

const char* kHelp =
    "usage: allanite-cli analyze [import options] [--stat oadev] [--taus many] [--ci LEVEL|none]\n"
    "                            [--terms Q,N,B,K,R]\n"
    "                            [--gauss-markov] [--method paper|weighted]\n"
    "                            [--region TERM=TAU_MIN:TAU_MAX]... [--alpha 0.05] [--json FILE]\n"
    "                            FILE...|--demo\n"
    "Fits the noise model to each axis of each run (each FILE is one run), derives the optimal\n"
    "averaging time tau_opt and the smallest bias-estimate variance sigma^2_min (Rudyk eq. 11), and\n"
    "prints the run-to-run statistics per axis (the paper's Table 2) with units in every header.\n\n"
    "  --json FILE       write the results as JSON ('-' for stdout) instead of the text table\n"
    "  --demo            analyse the built-in demo session (Gemini CAS211/291-like accelerometer)\n\n"
    "Coefficients are in SI units of the input U: N in U*sqrt(s), B in U, K in U/sqrt(s),\n"
    "Q in U*s, R in U/s; tau in s. A term the data cannot determine is shown as '< bound' (its\n"
    "2-sigma upper bound) and left out of the run-to-run statistics.\n\n";

struct AxisResult {
  std::string axis;
  std::string unit;
  FitResult fit;
  BiasAccuracy bias;
};

struct RunResult {
  std::string file;
  std::string run;
  std::vector<AxisResult> axes;
};

int usage(const std::string& message) {
  printUsageError(message);
  return kExitUsage;
}

std::string num(double v, int digits = 5) { return formatNumber(v, digits); }
std::string jnum(double v) { return jsonNumber(v); }

// ---- the text table --------------------------------------------------------------------------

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
  std::vector<std::optional<double>> per_run;  // nullopt: no value in that run
  std::vector<std::string> cells;              // per-run text
};

std::string statRow(const std::string& label, const std::vector<Column>& cols, const std::vector<RunStatistics*>& st,
                    int which) {
  std::string row = pad(label, 22);
  for (std::size_t c = 0; c < cols.size(); ++c) {
    std::string cell = "-";
    if (st[c]) {
      const RunStatistics& s = *st[c];
      const double v = which == 0 ? s.mean : which == 1 ? s.ci_low : which == 2 ? s.ci_high : s.sd;
      cell = which != 0 && !s.has_interval ? "-" : num(v);
      if (which == 0 && s.n < s.runs_total) cell += " (" + std::to_string(s.n) + "/" + std::to_string(s.runs_total) + ")";
    }
    row += pad(cell, kCell);
  }
  return row + "\n";
}

std::string textReport(const std::string& title, const std::vector<RunResult>& runs, const std::vector<std::string>& axis_names,
                       const FitOptions& fo, Statistic stat, double alpha) {
  std::string out = title + "\n";
  out += "statistic " + std::string(statisticName(stat)) + ", " + std::string(fitMethodName(fo.method)) +
         " fit, run-to-run CI: Student t, n-1 dof, alpha " + num(alpha, 3) + "\n";
  for (const auto& name : axis_names) {
    std::string unit;
    std::vector<Column> cols;
    for (int j = 0; j < kNumTerms; ++j)
      if (fo.terms[static_cast<std::size_t>(j)]) cols.push_back({std::string(termName(static_cast<Term>(j))), {}, {}});
    if (fo.gauss_markov) {
      cols.push_back({"GM σ", {}, {}});
      cols.push_back({"GM T", {}, {}});
    }
    cols.push_back({"τ_opt", {}, {}});
    cols.push_back({"σ_min", {}, {}});
    std::vector<std::string> run_names;
    for (const auto& r : runs) {
      auto it = std::find_if(r.axes.begin(), r.axes.end(), [&](const AxisResult& a) { return a.axis == name; });
      if (it == r.axes.end()) continue;
      run_names.push_back(r.run);
      unit = it->unit;
      std::size_t c = 0;
      auto put = [&](const Coefficient& k) {
        cols[c].per_run.push_back(k.identified ? std::optional<double>(k.value) : std::nullopt);
        cols[c].cells.push_back(k.identified ? num(k.value, 5) + " ± " + num(k.sigma, 2) : "< " + num(k.upper_bound, 3));
        ++c;
      };
      for (int j = 0; j < kNumTerms; ++j)
        if (fo.terms[static_cast<std::size_t>(j)]) put(it->fit.coefficients[static_cast<std::size_t>(j)]);
      if (fo.gauss_markov) {
        put(it->fit.markov_sigma);
        put(it->fit.markov_time);
      }
      const auto& b = it->bias;
      cols[c].per_run.push_back(b.has_minimum ? std::optional<double>(b.tau_opt) : std::nullopt);
      cols[c].cells.push_back(b.has_minimum ? num(b.tau_opt, 4) + " ± " + num(b.tau_opt_sigma, 2)
                                            : (b.tau_opt_lower_bound > 0 ? "> " + num(b.tau_opt_lower_bound, 3) : "none"));
      ++c;
      // Without a minimum, the model's floor is only a lower bound of sigma_min (the terms the
      // data could not determine can only add to it): never shown as a value.
      cols[c].per_run.push_back(b.has_minimum ? std::optional<double>(b.sigma_min) : std::nullopt);
      cols[c].cells.push_back(b.has_minimum ? num(b.sigma_min) + " ± " + num(b.sigma_min_sigma, 2)
                                            : (b.sigma_min > 0 ? "≥ " + num(b.sigma_min, 3) : "none"));
    }
    if (run_names.empty()) continue;
    // Headers with units.
    std::size_t c = 0;
    for (int j = 0; j < kNumTerms; ++j)
      if (fo.terms[static_cast<std::size_t>(j)]) {
        cols[c].header = header(termName(static_cast<Term>(j)), siLabel(quantityOf(static_cast<Term>(j)), unit));
        ++c;
      }
    if (fo.gauss_markov) {
      cols[c].header = header("GM σ", siLabel(Quantity::Rate, unit));
      cols[c + 1].header = header("GM T", "s");
      c += 2;
    }
    cols[c].header = header("τ_opt", "s");
    cols[c + 1].header = header("σ_min", siLabel(Quantity::Rate, unit));

    out += "\naxis " + name + " [" + (unit.empty() ? std::string("U") : unit) + "]\n";
    std::string head = pad("run", 22);
    for (const auto& col : cols) head += pad(col.header, kCell);
    out += head + "\n";
    for (std::size_t r = 0; r < run_names.size(); ++r) {
      std::string row = pad(run_names[r], 22);
      for (const auto& col : cols) row += pad(col.cells[r], kCell);
      out += row + "\n";
    }
    std::vector<std::optional<RunStatistics>> stats;
    std::vector<RunStatistics*> ptr;
    for (const auto& col : cols) {
      auto s = runStatistics(std::span<const std::optional<double>>(col.per_run), alpha);
      stats.push_back(s.ok() ? std::optional<RunStatistics>(s.value()) : std::nullopt);
    }
    for (auto& s : stats) ptr.push_back(s ? &*s : nullptr);
    const std::string pct = num(100.0 * (1.0 - alpha), 3);
    out += statRow("mean", cols, ptr, 0);
    out += statRow("CI low (" + pct + " %)", cols, ptr, 1);
    out += statRow("CI high (" + pct + " %)", cols, ptr, 2);
    out += statRow("SD (1σ, run to run)", cols, ptr, 3);
  }
  return out;
}

// ---- JSON ------------------------------------------------------------------------------------

std::string coefficientJson(const Coefficient& c) {
  if (c.identified)
    return "{\"value\":" + jnum(c.value) + ",\"sigma\":" + jnum(c.sigma) + ",\"identified\":true}";
  return "{\"value\":null,\"sigma\":null,\"identified\":false,\"upper_bound\":" + jnum(c.upper_bound) + "}";
}

std::string statsJson(const std::vector<std::optional<double>>& per_run, double alpha) {
  auto s = runStatistics(std::span<const std::optional<double>>(per_run), alpha);
  if (!s.ok()) return "{\"n\":0,\"mean\":null,\"ci_low\":null,\"ci_high\":null,\"sd\":null}";
  std::string values = "[";
  for (std::size_t i = 0; i < per_run.size(); ++i) {
    if (i) values += ',';
    values += per_run[i] ? jnum(*per_run[i]) : std::string("null");
  }
  values += "]";
  return "{\"n\":" + std::to_string(s->n) + ",\"mean\":" + jnum(s->mean) + ",\"ci_low\":" +
         (s->has_interval ? jnum(s->ci_low) : "null") + ",\"ci_high\":" + (s->has_interval ? jnum(s->ci_high) : "null") +
         ",\"sd\":" + (s->n >= 2 ? jnum(s->sd) : "null") + ",\"values\":" + values + "}";
}

std::string jsonReport(const std::string& session, const std::vector<RunResult>& runs,
                       const std::vector<std::string>& axis_names, const FitOptions& fo, Statistic stat, double alpha) {
  std::string out = "{\"session\":" + jsonString(session) + ",\"stat\":" + jsonString(statisticName(stat)) +
                    ",\"method\":" + jsonString(fitMethodName(fo.method)) + ",\"alpha\":" + jnum(alpha) + ",\n\"runs\":[";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    out += (r ? ",\n" : "\n");
    out += "{\"file\":" + jsonString(runs[r].file) + ",\"run\":" + jsonString(runs[r].run) + ",\"axes\":[";
    for (std::size_t a = 0; a < runs[r].axes.size(); ++a) {
      const AxisResult& ax = runs[r].axes[a];
      out += (a ? "," : "");
      out += "{\"axis\":" + jsonString(ax.axis) + ",\"unit\":" + jsonString(ax.unit) + ",\"coefficients\":{";
      bool first = true;
      for (int j = 0; j < kNumTerms; ++j) {
        if (!fo.terms[static_cast<std::size_t>(j)]) continue;
        if (!first) out += ',';
        out += jsonString(termName(static_cast<Term>(j))) + ":" +
               coefficientJson(ax.fit.coefficients[static_cast<std::size_t>(j)]);
        first = false;
      }
      if (fo.gauss_markov) {
        out += std::string(first ? "" : ",") + "\"GM_sigma\":" + coefficientJson(ax.fit.markov_sigma) +
               ",\"GM_T\":" + coefficientJson(ax.fit.markov_time);
      }
      const auto& b = ax.bias;
      out += "},\"tau_opt\":" + (b.has_minimum ? jnum(b.tau_opt) : "null") +
             ",\"tau_opt_sigma\":" + (b.has_minimum ? jnum(b.tau_opt_sigma) : "null") +
             ",\"tau_opt_lower_bound\":" + (b.has_minimum || !(b.tau_opt_lower_bound > 0) ? "null" : jnum(b.tau_opt_lower_bound)) +
             ",\"bias_var_min\":" + (b.has_minimum ? jnum(b.var_min) : "null") +
             ",\"bias_var_min_sigma\":" + (b.has_minimum ? jnum(b.var_min_sigma) : "null") +
             ",\"bias_sigma_min\":" + (b.has_minimum ? jnum(b.sigma_min) : "null") +
             ",\"bias_sigma_min_sigma\":" + (b.has_minimum ? jnum(b.sigma_min_sigma) : "null") +
             ",\"bias_sigma_min_lower_bound\":" + (b.has_minimum || !(b.sigma_min > 0) ? "null" : jnum(b.sigma_min)) +
             ",\"closed_form\":" + (b.closed_form ? "true" : "false") + ",\"reduced_chi2\":" + jnum(ax.fit.reduced_chi2) +
             ",\"points\":" + std::to_string(ax.fit.points_used) + ",\"ieee952\":{";
      for (int j = 0; j < kNumTerms; ++j) {
        const auto& ro = ax.fit.ieee952.terms[static_cast<std::size_t>(j)];
        if (j) out += ',';
        out += jsonString(termName(static_cast<Term>(j))) + ":{\"value\":" + jnum(ro.value) +
               ",\"valid\":" + (ro.valid ? "true" : "false") + "}";
      }
      out += "},\"warnings\":[";
      for (std::size_t w = 0; w < ax.fit.warnings.size(); ++w) {
        if (w) out += ',';
        out += jsonString(ax.fit.warnings[w]);
      }
      out += "]}";
    }
    out += "]}";
  }
  out += "\n],\n\"summary\":[";
  for (std::size_t a = 0; a < axis_names.size(); ++a) {
    const std::string& name = axis_names[a];
    std::vector<std::optional<double>> coef[kNumTerms + 2], tau, smin, vmin;
    for (const auto& r : runs)
      for (const auto& ax : r.axes) {
        if (ax.axis != name) continue;
        for (int j = 0; j < kNumTerms; ++j) {
          const auto& c = ax.fit.coefficients[static_cast<std::size_t>(j)];
          coef[j].push_back(c.identified ? std::optional<double>(c.value) : std::nullopt);
        }
        coef[kNumTerms].push_back(ax.fit.markov_sigma.identified ? std::optional<double>(ax.fit.markov_sigma.value) : std::nullopt);
        coef[kNumTerms + 1].push_back(ax.fit.markov_time.identified ? std::optional<double>(ax.fit.markov_time.value) : std::nullopt);
        tau.push_back(ax.bias.has_minimum ? std::optional<double>(ax.bias.tau_opt) : std::nullopt);
        smin.push_back(ax.bias.has_minimum ? std::optional<double>(ax.bias.sigma_min) : std::nullopt);
        vmin.push_back(ax.bias.has_minimum ? std::optional<double>(ax.bias.var_min) : std::nullopt);
      }
    out += (a ? ",\n" : "\n");
    out += "{\"axis\":" + jsonString(name);
    for (int j = 0; j < kNumTerms; ++j)
      if (fo.terms[static_cast<std::size_t>(j)])
        out += "," + jsonString(termName(static_cast<Term>(j))) + ":" + statsJson(coef[j], alpha);
    if (fo.gauss_markov)
      out += ",\"GM_sigma\":" + statsJson(coef[kNumTerms], alpha) + ",\"GM_T\":" + statsJson(coef[kNumTerms + 1], alpha);
    out += ",\"tau_opt\":" + statsJson(tau, alpha) + ",\"bias_var_min\":" + statsJson(vmin, alpha) +
           ",\"bias_sigma_min\":" + statsJson(smin, alpha) + "}";
  }
  out += "\n]}\n";
  return out;
}

// ---- the command -----------------------------------------------------------------------------

int runAnalyze(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    std::cout << kHelp << analyzeOptionsHelp() << importOptionsHelp();
    return kExitOk;
  }
  auto parsed = takeAnalyzeOptions(args);
  if (!parsed) return usage(parsed.error().message);
  StatOptions so = parsed->stat;
  // The weighted fit needs each point's edf, which the engine computes with the intervals.
  if (!(so.ci_level > 0.0 && so.ci_level < 1.0)) so.ci_level = 0.683;
  const FitOptions fo = parsed->fit;
  const double alpha = parsed->alpha;
  std::optional<std::string> json;
  if (auto v = args.value("--json")) json = *v;
  const bool demo = args.flag("--demo");
  auto import = takeImportOptions(args);
  if (!import) return usage(import.error().message);
  auto files = args.operands();
  if (!files) return usage(files.error().message);
  if (demo && !files->empty()) return usage("give FILE... or --demo, not both");
  if (!demo && files->empty()) return usage("analyze needs at least one FILE (or --demo)");

  // Runs: each file is one run (a file split at gaps gives FILE#k).
  Session session;
  std::vector<std::string> sources;
  if (demo) {
    auto s = makeDemoSession();
    if (!s) {
      printError(s.error());
      return exitCodeFor(s.error());
    }
    session = std::move(s).value();
    for (const auto& r : session.runs) sources.push_back("demo:" + r.name);
  } else {
    session.name = files->size() == 1 ? files->front() : std::to_string(files->size()) + " files";
    for (const auto& path : *files) {
      Session one;
      const int rc = loadSessionOrReport({path}, import.value(), one, nullptr);
      if (rc != kExitOk) return rc;
      for (std::size_t k = 0; k < one.runs.size(); ++k) {
        Run run = std::move(one.runs[k]);
        run.name = one.runs.size() <= 1 ? path : path + "#" + std::to_string(k + 1);
        sources.push_back(path);
        session.runs.push_back(std::move(run));
      }
    }
  }

  std::vector<RunResult> results;
  std::vector<std::string> axis_names;
  int code = kExitOk;
  for (std::size_t r = 0; r < session.runs.size(); ++r) {
    const Run& run = session.runs[r];
    RunResult rr{sources[r], run.name, {}};
    for (const Axis& axis : run.axes) {
      auto curve = computeStatistic(axis, so);
      auto fail = [&](Error e) {
        if (e.path.empty()) e.path = run.name;
        e.message = "axis " + axis.name + ": " + e.message;
        printError(e);
        if (code == kExitOk) code = exitCodeFor(e);
      };
      if (!curve) {
        fail(curve.error());
        continue;
      }
      auto fit = fitNoiseModel(*curve, fo);
      if (!fit) {
        fail(fit.error());
        continue;
      }
      auto bias = biasAccuracy(*fit);
      if (!bias) {
        fail(bias.error());
        continue;
      }
      for (const auto& w : fit->warnings) std::cerr << "allanite: warning: " << run.name << ": axis " << axis.name << ": " << w << '\n';
      if (std::find(axis_names.begin(), axis_names.end(), axis.name) == axis_names.end()) axis_names.push_back(axis.name);
      rr.axes.push_back({axis.name, axis.unit, std::move(fit).value(), bias.value()});
    }
    results.push_back(std::move(rr));
  }
  if (axis_names.empty()) return code == kExitOk ? kExitComputation : code;
  const std::string title = (demo ? "demo session: " : "") + session.name;
  const std::string text = json ? jsonReport(session.name, results, axis_names, fo, so.stat, alpha)
                                : textReport(title, results, axis_names, fo, so.stat, alpha);
  if (!writeOutput(json ? *json : std::string(), text)) return kExitInput;
  return code;
}

const Command kCommand("analyze", "noise-model fit, tau_opt / sigma_min and run-to-run statistics (Table 2)", runAnalyze);

}  // namespace
}  // namespace allanite::cli

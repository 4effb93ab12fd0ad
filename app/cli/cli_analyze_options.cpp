// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_analyze_options.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "cli_lists.hpp"

namespace allanite::cli {

const char* analyzeOptionsHelp(bool with_no_fit) {
  static const std::string base =
      "  --stat S          adev, oadev (default), totdev: the curve that is fitted (mdev, hdev, ohdev\n"
      "                    only with --no-fit)\n"
      "  --taus GRID       octave, decade, many (default), many:N, all or a comma list of taus in s\n"
      "  --ci LEVEL|none   confidence level of each curve point's interval (default 0.683)\n"
      "  --robust          adev / oadev by a robust M-estimator (spikes, heavy tails), with its own\n"
      "                    intervals; the fit uses that curve\n"
      "  --terms LIST      fit exactly these terms, comma list of Q,N,B,K,R (default: N,B,K, plus Q, R\n"
      "                    or one Gauss-Markov term where the data ask for them, chosen by BIC among\n"
      "                    the adequate candidate sets)\n"
      "  --gauss-markov    fit a first-order Gauss-Markov term with the terms (no selection)\n"
      "  --sinusoid        fit a sinusoid (an oscillation bump) with the terms (no selection)\n"
      "  --method M        weighted (default: generalised least squares with the model's covariance of\n"
      "                    the deviations across tau, iterated) or paper (Rudyk's IWLS)\n"
      "  --fit-range R     auto (default: the band-limited short-tau end of each curve is left out), all,\n"
      "                    or A:B in s (A may be 'start', B 'end')\n"
      "  --region T=A:B    fit term T to the taus in [A, B] s only; A may be 'start', B 'end' (repeatable)\n"
      "  --alpha A         confidence-interval level 1-A of the run-to-run mean (default 0.05)\n"
      "  --threads N       threads for the statistics and the axes' fits, at most N (default: all cores)\n";
  static const std::string with = base + "  --no-fit          curves only\n";
  return with_no_fit ? with.c_str() : base.c_str();
}

Result<AnalysisSettings> takeAnalysisSettings(Args& args, bool allow_no_fit) {
  AnalysisSettings s;
  if (allow_no_fit) s.do_fit = !args.flag("--no-fit");
  if (auto v = args.value("--stat")) {
    auto st = parseStatistic(*v);
    if (!st || *st == Statistic::Tdev || (s.do_fit && !statisticIsFittable(*st)))
      return Error::usage(std::string(s.do_fit ? "--stat must be adev, oadev or totdev for the noise fit"
                                               : "--stat must be one of adev, oadev, mdev, hdev, ohdev, totdev") +
                          " (got '" + *v + "')");
    s.curves.stat = *st;
  }
  if (auto v = args.value("--taus")) {
    auto g = parseTauGrid(*v);
    if (!g) return Error::usage("--taus must be octave, decade, many, many:N, all or a comma list of taus in s (got '" + *v + "')");
    s.curves.grid = *g;
  }
  if (auto v = args.value("--ci")) {
    if (*v == "none") {
      s.curves.ci_level = 0.0;  // no interval; the fit still uses each point's edf
    } else {
      auto c = parseDouble(*v);
      if (!c || !(*c > 0.0 && *c < 1.0)) return Error::usage("--ci must be a level in (0,1) or none (got '" + *v + "')");
      s.curves.ci_level = *c;
    }
  }
  if (auto v = args.value("--terms")) {
    s.select_terms = false;  // exactly these terms
    s.fit.terms.fill(false);
    for (const auto& t : splitCommaList(*v)) {
      auto term = parseTerm(t);
      if (!term) return Error::usage("--terms takes a comma list of Q, N, B, K, R (got '" + *v + "')");
      s.fit.terms[static_cast<std::size_t>(termIndex(*term))] = true;
    }
  }
  s.fit.gauss_markov = args.flag("--gauss-markov");
  s.fit.sinusoid = args.flag("--sinusoid");
  if (s.fit.gauss_markov || s.fit.sinusoid) s.select_terms = false;
  s.robust = args.flag("--robust");
  if (auto v = args.value("--method")) {
    auto m = parseFitMethod(*v);
    if (!m) return Error::usage("--method must be paper or weighted (got '" + *v + "')");
    s.fit.method = *m;
  }
  if (auto v = args.value("--fit-range")) {
    if (*v == "all") {
      s.fit_range = TauRange{};
    } else if (*v != "auto") {
      // The region syntax without a term: "0.1:end".
      auto reg = parseRegionSpec("N=" + *v);
      if (!reg) return Error::usage("--fit-range must be auto, all or TAU_MIN:TAU_MAX in s with 0 <= TAU_MIN < TAU_MAX (got '" + *v + "')");
      s.fit_range = reg->second;
    }
  }
  for (const auto& r : args.values("--region")) {
    auto reg = parseRegionSpec(r);
    if (!reg) return Error::usage("--region must be TERM=TAU_MIN:TAU_MAX with 0 <= TAU_MIN < TAU_MAX (got '" + r + "')");
    s.fit.regions[static_cast<std::size_t>(termIndex(reg->first))] = reg->second;
  }
  if (auto v = args.value("--alpha")) {
    auto a = parseDouble(*v);
    if (!a || !(*a > 0.0 && *a < 1.0)) return Error::usage("--alpha must lie in (0, 1) (got '" + *v + "')");
    s.alpha = *a;
  }
  if (auto v = args.value("--threads")) {
    auto t = parseDouble(*v);
    if (!t || *t < 1 || *t > 256 || *t != std::floor(*t)) return Error::usage("--threads must be an integer in 1..256 (got '" + *v + "')");
    s.curves.threads = static_cast<int>(*t);
  }
  if (args.missingValue()) return Error::usage(args.missingValueName() + " needs a value");
  if (auto ok = s.validate(); !ok) return ok.error();
  return s;
}

}  // namespace allanite::cli

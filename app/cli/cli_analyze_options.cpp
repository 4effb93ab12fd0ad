// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_analyze_options.hpp"

#include <optional>
#include <string>
#include <utility>

#include "cli_lists.hpp"

namespace allanite::cli {
namespace {

Error usageError(std::string message) {
  Error e;
  e.code = ErrorCode::Usage;
  e.message = std::move(message);
  return e;
}

// "K=200:end", "N=0.01:1", "B=start:100".
std::optional<std::pair<Term, TauRange>> parseRegion(const std::string& text) {
  const auto eq = text.find('=');
  const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos) return std::nullopt;
  auto term = parseTerm(text.substr(0, eq));
  if (!term) return std::nullopt;
  const std::string lo = text.substr(eq + 1, colon - eq - 1), hi = text.substr(colon + 1);
  TauRange r;
  if (lo != "start" && !lo.empty()) {
    auto v = parseDouble(lo);
    if (!v || *v < 0.0) return std::nullopt;
    r.tau_min = *v;
  }
  if (hi != "end" && hi != "inf" && !hi.empty()) {
    auto v = parseDouble(hi);
    if (!v) return std::nullopt;
    r.tau_max = *v;
  }
  if (!(r.tau_max > r.tau_min)) return std::nullopt;
  return std::make_pair(*term, r);
}

}  // namespace

const char* analyzeOptionsHelp() {
  return "  --stat S          adev, oadev (default), mdev, hdev, ohdev, totdev: the curve that is fitted\n"
         "  --taus GRID       octave, decade, many (default), many:N, all or a comma list of taus in s\n"
         "  --ci LEVEL|none   confidence level of each curve point's interval (default 0.683)\n"
         "  --terms LIST      terms to fit, comma list of Q,N,B,K,R (default N,B,K)\n"
         "  --gauss-markov    add a first-order Gauss-Markov term\n"
         "  --method M        weighted (default: edf weights, Ceres, covariance) or paper (Rudyk's IWLS)\n"
         "  --region T=A:B    fit term T to the taus in [A, B] s only; A may be 'start', B 'end' (repeatable)\n"
         "  --alpha A         confidence-interval level 1-A of the run-to-run mean (default 0.05)\n";
}

Result<AnalyzeOptions> takeAnalyzeOptions(Args& args) {
  AnalyzeOptions o;
  StatOptions& so = o.stat;
  so.stat = Statistic::Oadev;
  so.grid.kind = TauGridKind::Many;
  if (auto v = args.value("--stat")) {
    auto s = parseStatistic(*v);
    if (!s || *s == Statistic::Tdev)
      return usageError("--stat must be one of adev, oadev, mdev, hdev, ohdev, totdev (got '" + *v + "')");
    so.stat = *s;
  }
  if (auto v = args.value("--taus")) {
    auto g = parseTauGrid(*v);
    if (!g) return usageError("--taus must be octave, decade, many, many:N, all or a comma list of taus in s (got '" + *v + "')");
    so.grid = *g;
  }
  if (auto v = args.value("--ci")) {
    if (*v == "none") {
      so.ci_level = 0.0;  // no interval; the fit still uses each point's edf
    } else {
      auto c = parseDouble(*v);
      if (!c || !(*c > 0.0 && *c < 1.0)) return usageError("--ci must be a level in (0,1) or none (got '" + *v + "')");
      so.ci_level = *c;
    }
  }
  FitOptions& fo = o.fit;
  if (auto v = args.value("--terms")) {
    fo.terms.fill(false);
    for (const auto& t : splitCommaList(*v)) {
      auto term = parseTerm(t);
      if (!term) return usageError("--terms takes a comma list of Q, N, B, K, R (got '" + *v + "')");
      fo.terms[static_cast<std::size_t>(termIndex(*term))] = true;
    }
  }
  fo.gauss_markov = args.flag("--gauss-markov");
  if (auto v = args.value("--method")) {
    auto m = parseFitMethod(*v);
    if (!m) return usageError("--method must be paper or weighted (got '" + *v + "')");
    fo.method = *m;
  }
  for (const auto& r : args.values("--region")) {
    auto reg = parseRegion(r);
    if (!reg) return usageError("--region must be TERM=TAU_MIN:TAU_MAX with 0 <= TAU_MIN < TAU_MAX (got '" + r + "')");
    if (!fo.terms[static_cast<std::size_t>(termIndex(reg->first))])
      return usageError("--region names term " + std::string(termName(reg->first)) + ", which is not fitted (see --terms)");
    fo.regions[static_cast<std::size_t>(termIndex(reg->first))] = reg->second;
  }
  if (auto v = args.value("--alpha")) {
    auto a = parseDouble(*v);
    if (!a || !(*a > 0.0 && *a < 1.0)) return usageError("--alpha must lie in (0, 1) (got '" + *v + "')");
    o.alpha = *a;
  }
  return o;
}

}  // namespace allanite::cli

// Costs of the noise-model fit (issue 10): fitRecord of the demo session (3 runs x 3 axes,
// 1.08 M samples each, the default tau grid): the covariance structure of the tau grid (built
// with the curves, prepareFit), the first and the repeated refits (the workbench's live refit),
// without and with a region, for both fit methods, and each axis's fit. Best of 5 wall-clock
// runs each; the curves are computed once.
// usage: bench_fit
// SPDX-License-Identifier: GPL-3.0-or-later
#include <chrono>
#include <cstdio>
#include <functional>

#include "allanite/avar_covariance.hpp"
#include "allanite/demo.hpp"
#include "allanite/fit.hpp"
#include "allanite/pipeline.hpp"
#include "bench/bench_timing.hpp"

using allanite::bench::best;
using allanite::bench::now;

int main() {
  using namespace allanite;
  auto session = makeDemoSession();
  if (!session) return 1;
  AnalysisSettings settings;
  double t = now();
  auto curves = computeCurves(*session, settings);
  if (!curves) return 1;
  std::printf("curves of %zu axes: %.3f s (%zu points on axis 1)\n", curves->axes.size(), now() - t,
              curves->axes.front().curve.size());
  {
    std::vector<std::int64_t> m;
    for (const auto& p : curves->axes.front().curve) m.push_back(p.m);
    const std::int64_t n = curves->axes.front().samples;
    NoiseModel nbk;
    nbk.set(Term::N, 1e-3);
    nbk.set(Term::B, 1e-4);
    nbk.set(Term::K, 1e-5);
    double first = 0.0;
    const double build = best(3, [&] {
      const AvarCovariance ac(m, n, 0.01);
      const double t1 = now();
      (void)ac.covariance(nbk);
      first = now() - t1;
    });
    const AvarCovariance ac(m, n, 0.01);
    (void)ac.covariance(nbk);
    const double next = best(20, [&] { (void)ac.covariance(nbk); });
    std::printf("covariance structure of %zu taus: %.2f ms to build with its first N,B,K covariance (%.2f ms of it "
                "the pair integrals), %.3f ms per covariance after\n",
                m.size(), 1e3 * build, 1e3 * first, 1e3 * next);
  }
  auto refit = [&](const AnalysisSettings& s) {
    AnalysisRecord rec = *curves;
    if (!fitRecord(rec, s)) std::exit(1);
  };
  t = now();
  refit(settings);
  std::printf("fitRecord, weighted, first call (structure built with the curves): %.2f ms\n", 1e3 * (now() - t));
  for (FitMethod m : {FitMethod::Weighted, FitMethod::Paper}) {
    AnalysisSettings s = settings;
    s.fit.method = m;
    const double plain = best(5, [&] { refit(s); });
    s.fit.regions[termIndex(Term::N)] = TauRange{0.05, 2.0};
    const double region = best(5, [&] { refit(s); });
    std::printf("fitRecord, %s, 9 axes: %.2f ms (%.2f ms per axis); with an N region: %.2f ms\n",
                std::string(fitMethodName(m)).c_str(), 1e3 * plain, 1e3 * plain / 9.0, 1e3 * region);
  }
  {
    // The live refit during a region drag (one GLS step per solve) against the full iterated fit
    // on release, in the same run: the ratio is what counts on a shared machine.
    AnalysisSettings s = settings;
    s.fit.regions[termIndex(Term::N)] = TauRange{0.05, 2.0};
    const double full = best(5, [&] { refit(s); });
    s.fit.reweight_steps = 1;
    const double live = best(5, [&] { refit(s); });
    std::printf("live refit (one GLS step per solve), 9 axes with an N region: %.2f ms; full fit %.2f ms; "
                "ratio live/full %.2f\n",
                1e3 * live, 1e3 * full, live / full);
  }
  for (const auto& a : curves->axes) {
    int iterations = 0;
    const double ms = 1e3 * best(3, [&] { iterations = fitNoiseModel(a.curve, settings.fit)->iterations; });
    std::printf("  %s / %s: %zu points, %.2f ms, %d GLS iterations\n", a.run.c_str(), a.axis.c_str(), a.curve.size(), ms,
                iterations);
  }
  return 0;
}

// Shared by the coefficient-recovery tests (test_fit_recovery: 5 seeds in the default suite;
// test_soak_fit_recovery: the full 20 seeds, ctest label soak).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "allanite/fit.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"

namespace allanite::test {

struct Coverage {
  int fits = 0;
  double rel_err[kNumTerms] = {};  // sum of |value - truth| / truth over identified fits
  int inside[kNumTerms] = {};
  int identified[kNumTerms] = {};
  double z2[kNumTerms] = {};
};

// Inside the 2-sigma interval, or for a not-identified term below its (2-sigma) upper bound.
inline bool inside(const Coefficient& c, double truth) {
  if (!c.identified) return truth <= c.upper_bound;
  return std::abs(c.value - truth) <= 2.0 * c.sigma;
}

inline void recover(const AxisNoise& truth, int seeds, TauGridKind grid, FitMethod method, Coverage& cov, double& ms_fit) {
  for (int s = 0; s < seeds; ++s) {
    SimulationSpec spec;
    spec.rate_hz = 100.0;
    spec.duration_s = 3 * 3600.0;
    spec.noise = {truth};
    spec.seed = 9000 + static_cast<std::uint64_t>(s);
    auto run = simulateRun(spec);
    ASSERT_TRUE(run.ok());
    StatOptions so;
    so.stat = Statistic::Oadev;
    so.grid.kind = grid;
    auto curve = computeStatistic(run->axes.front(), so);
    ASSERT_TRUE(curve.ok()) << curve.error().message;
    FitOptions fo;
    fo.method = method;
    const auto t0 = std::chrono::steady_clock::now();
    auto f = fitNoiseModel(*curve, fo);
    ms_fit += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(f.ok()) << f.error().message;
    ++cov.fits;
    const double tv[kNumTerms] = {0.0, truth.N, truth.B, truth.K, 0.0};
    for (int j = 1; j <= 3; ++j) {
      const auto& c = f->coefficients[static_cast<std::size_t>(j)];
      cov.inside[j] += inside(c, tv[j]) ? 1 : 0;
      cov.identified[j] += c.identified ? 1 : 0;
      if (c.identified && c.sigma > 0) cov.z2[j] += std::pow((c.value - tv[j]) / c.sigma, 2);
      if (c.identified) cov.rel_err[j] += std::abs(c.value - tv[j]) / tv[j];
    }
  }
}

inline void report(const char* what, const Coverage& c, double ms) {
  std::printf("%s: %d fits, mean fit %.2f ms\n", what, c.fits, ms / c.fits);
  for (int j = 1; j <= 3; ++j)
    std::printf("  %s inside 2 sigma %2d/%d, identified %2d/%d, rms z %.2f, mean |error| %.2f %%\n",
                std::string(termName(static_cast<Term>(j))).c_str(), c.inside[j], c.fits, c.identified[j], c.fits,
                c.identified[j] ? std::sqrt(c.z2[j] / c.identified[j]) : 0.0,
                c.identified[j] ? 100.0 * c.rel_err[j] / c.identified[j] : 0.0);
}


}  // namespace allanite::test

namespace allanite::test {

// N, B and K all visible within 3 h: white to ~10 s, flicker floor, random walk beyond ~100 s.
inline const AxisNoise kRecoveryTruth{0.0, 1e-3, 1e-4, 1e-5, 0.0, 0.0, std::nullopt};

// The weighted fit's 2-sigma intervals hold the truth in >= 80 % of fits.
inline void checkWeightedCoverage(int seeds) {
  Coverage c;
  double ms = 0;
  recover(kRecoveryTruth, seeds, TauGridKind::Many, FitMethod::Weighted, c, ms);
  report("weighted, many grid", c, ms);
  for (int j = 1; j <= 3; ++j) EXPECT_GE(10 * c.inside[j], 8 * c.fits) << termName(static_cast<Term>(j));
}

// The paper's IWLS has no statistical weights (relative weights give the noisy long-tau points
// as much say as the precise short-tau ones): its sigmas are reported but not trusted here; only
// a sanity bound on its accuracy is required (mean relative error N < 3 %, K < 60 %, B < 100 %).
inline void checkPaperAccuracy(int seeds) {
  Coverage c;
  double ms = 0;
  recover(kRecoveryTruth, seeds, TauGridKind::Many, FitMethod::Paper, c, ms);
  report("paper, many grid", c, ms);
  const double limit[kNumTerms] = {0, 0.03, 1.0, 0.6, 0};
  EXPECT_EQ(c.identified[1], c.fits);  // N always
  for (int j = 1; j <= 3; ++j)
    if (c.identified[j] > 0) {
      EXPECT_LT(c.rel_err[j] / c.identified[j], limit[j]) << termName(static_cast<Term>(j));
    }
}

}  // namespace allanite::test

// `all` tau for every statistic: the FFT numerators (with their error-bounded fall-back) against
// the long-double sums by the definitions (tests/direct_sums.hpp).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "direct_sums.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"
#include "stat_engine.hpp"

using namespace allanite;

namespace {

std::vector<double> normals(std::int64_t n, std::uint64_t seed) {
  std::vector<double> v(static_cast<std::size_t>(n));
  NormalGenerator g(seed, 3);
  g.fill(v);
  return v;
}

long double directSum(detail::SumKind kind, const std::vector<double>& x, std::int64_t m) {
  switch (kind) {
    case detail::SumKind::Mdev: return test::directMdevSum(x, m);
    case detail::SumKind::Ohdev: return test::directOhdevSum(x, m);
    case detail::SumKind::Totdev: return test::directTotdevSum(x, m);
    default: return test::directOadevSum(x, m);
  }
}

struct Case {
  std::string name;
  std::vector<double> x;  // phase
};

// Phase records of white PM, white FM (+ offset), flicker FM and random-walk FM.
std::vector<Case> cases(std::int64_t n) {
  std::vector<Case> out;
  out.push_back({"white PM", normals(n, 1)});
  for (int k = 0; k < 3; ++k) {
    auto y = normals(n - 1, 10 + k);
    if (k == 1) kasdinFilter(1.0, y);
    if (k == 2) kasdinFilter(2.0, y);
    if (k == 0)
      for (auto& v : y) v += 3.0;  // a frequency offset
    std::vector<double> x;
    detail::buildPhase(y, DataKind::Rate, 1.0, x);
    out.push_back({k == 0 ? "white FM" : k == 1 ? "flicker FM" : "random-walk FM", x});
  }
  return out;
}

}  // namespace

// Phase data reach the FFT path through buildPhase, which removes the frequency offset, i.e.
// the line through the end points: with white PM whose end samples differ by d, the prefix sums
// MDEV differences then carry a parabola ~ n d / 8 against their random walk ~ sqrt(n). Left
// in, it inflated every error bound by its square, and at 1e6 samples of white PM 89 % of the
// taus went to the slow direct sums (290 s instead of seconds). Here 20 000 samples whose end
// samples differ by 4 sigma; the bounds stay honest (values match the definition).
TEST(StatAllTau, OffsetFreePhaseStaysOnTheFftPath) {
  const std::int64_t n = 20000;
  std::vector<double> phase = normals(n, 41), x;
  phase.front() = -2.0;
  phase.back() = 2.0;
  detail::buildPhase(phase, DataKind::Phase, 1.0, x);
  for (detail::SumKind kind : {detail::SumKind::Mdev, detail::SumKind::Ohdev}) {
    const Statistic stat = kind == detail::SumKind::Mdev ? Statistic::Mdev : Statistic::Ohdev;
    const std::int64_t m_max = maxAveragingFactor(stat, n);
    std::vector<long double> sums;
    detail::ProgressScope progress;
    std::int64_t direct = 0;
    ASSERT_TRUE(detail::overlappingAllSums(kind, x, m_max, sums, 0, 5e-10, progress, &direct).ok());
    EXPECT_LT(direct, m_max / 100) << statisticName(stat) << ": direct fall-backs " << direct << " of " << m_max;
    for (std::int64_t m : {std::int64_t{1}, std::int64_t{7}, std::int64_t{100}, m_max / 2, m_max}) {
      const long double ref = directSum(kind, x, m);
      EXPECT_LT(static_cast<double>(std::abs(sums[static_cast<std::size_t>(m)] / ref - 1.0L)), 1e-9)
          << statisticName(stat) << " m=" << m;
    }
  }
}

// Every m checked up to 120, then a sparse sweep to the largest m.
TEST(StatAllTau, FftSumsMatchDirectSums) {
  const std::int64_t n = 6000;
  for (const auto& c : cases(n)) {
    for (detail::SumKind kind : {detail::SumKind::Mdev, detail::SumKind::Ohdev, detail::SumKind::Totdev}) {
      const Statistic stat = kind == detail::SumKind::Mdev    ? Statistic::Mdev
                             : kind == detail::SumKind::Ohdev ? Statistic::Ohdev
                                                              : Statistic::Totdev;
      const std::int64_t m_max = maxAveragingFactor(stat, n);
      std::vector<long double> sums;
      detail::ProgressScope progress;
      std::int64_t direct = 0;
      ASSERT_TRUE(detail::overlappingAllSums(kind, c.x, m_max, sums, 0, 5e-10, progress, &direct).ok());
      ASSERT_EQ(static_cast<std::int64_t>(sums.size()), m_max + 1);
      double worst = 0.0;
      std::int64_t worst_m = 0;
      for (std::int64_t m = 1; m <= m_max; m += (m < 120 ? 1 : 53)) {
        const long double ref = directSum(kind, c.x, m);
        const double rel = static_cast<double>(std::abs(sums[static_cast<std::size_t>(m)] / ref - 1.0L));
        if (rel > worst) {
          worst = rel;
          worst_m = m;
        }
      }
      const long double last = directSum(kind, c.x, m_max);
      worst = std::max(worst, static_cast<double>(std::abs(sums[static_cast<std::size_t>(m_max)] / last - 1.0L)));
      // Variances within 1e-9 (deviations within 5e-10).
      EXPECT_LT(worst, 1e-9) << c.name << " " << statisticName(stat) << " worst at m=" << worst_m
                             << ", direct fall-backs " << direct;
      if (c.name != "random-walk FM") {
        EXPECT_LT(direct, m_max / 2) << c.name << " " << statisticName(stat) << ": the FFT path must carry most taus";
      }
    }
  }
}

// Through computeStatistics on a series long enough for the FFT paths (MDEV, TDEV, OHDEV,
// TOTDEV; HDEV's non-overlapping sums are direct), every point against the definition.
TEST(StatAllTau, PublicAllGridMatchesDirect) {
  const std::int64_t n = 40000;
  auto y = normals(n, 77);
  std::vector<double> x;
  detail::buildPhase(y, DataKind::Rate, 0.5, x);
  const Statistic stats[] = {Statistic::Mdev, Statistic::Tdev, Statistic::Hdev, Statistic::Ohdev, Statistic::Totdev};
  StatOptions o;
  o.grid.kind = TauGridKind::All;
  o.ci_level = 0.0;
  auto r = computeStatistics(y, DataKind::Rate, 0.5, stats, o);
  ASSERT_TRUE(r.ok());
  for (const auto& curve : *r) {
    const std::int64_t np = static_cast<std::int64_t>(x.size());
    ASSERT_EQ(static_cast<std::int64_t>(curve.points.size()), maxAveragingFactor(curve.stat, np));
    for (std::int64_t m : {1, 2, 3, 17, 100, 999, 4321, 9000, 13000}) {
      if (m > static_cast<std::int64_t>(curve.points.size())) continue;
      const auto& p = curve.points[static_cast<std::size_t>(m - 1)];
      ASSERT_EQ(p.m, m);
      long double sum = 0.0L;
      switch (curve.stat) {
        case Statistic::Mdev:
        case Statistic::Tdev: sum = test::directMdevSum(x, m); break;
        case Statistic::Hdev: sum = test::directHdevSum(x, m); break;
        case Statistic::Ohdev: sum = test::directOhdevSum(x, m); break;
        default: sum = test::directTotdevSum(x, m); break;
      }
      const double ref = std::sqrt(detail::varianceFromSum(curve.stat, sum, p.n, m, 0.5));
      EXPECT_NEAR(p.dev / ref, 1.0, 1e-9) << statisticName(curve.stat) << " m=" << m;
    }
  }
}

// computeCurves' fast paths against the direct computation (issue 14): short axes side by side on
// workers, long ones one after another in one reused workspace, the non-Gaussian flags from the
// statistics' own phase. Every curve must be bit for bit the one computeStatistic and
// flagNonGaussianPoints give for the axis alone.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "allanite/pipeline.hpp"
#include "allanite/robust_allan.hpp"
#include "allanite/simulate.hpp"
#include "allanite/spikes.hpp"
#include "allanite/statistics.hpp"
#include "robust_fixtures.hpp"
#include "stat_engine.hpp"

using namespace allanite;

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSamePoints(const std::vector<DevPoint>& got, const std::vector<DevPoint>& want, const std::string& who) {
  ASSERT_EQ(got.size(), want.size()) << who;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const DevPoint& g = got[i];
    const DevPoint& w = want[i];
    EXPECT_EQ(g.m, w.m) << who << " point " << i;
    EXPECT_EQ(g.n, w.n) << who << " point " << i;
    EXPECT_TRUE(sameBits(g.tau, w.tau)) << who << " point " << i;
    EXPECT_TRUE(sameBits(g.dev, w.dev)) << who << " point " << i << ": " << g.dev << " vs " << w.dev;
    EXPECT_TRUE(sameBits(g.dev_lo, w.dev_lo)) << who << " point " << i;
    EXPECT_TRUE(sameBits(g.dev_hi, w.dev_hi)) << who << " point " << i;
    EXPECT_TRUE(sameBits(g.alpha, w.alpha)) << who << " point " << i;
    EXPECT_TRUE(sameBits(g.edf, w.edf)) << who << " point " << i;
    EXPECT_EQ(g.non_gaussian, w.non_gaussian) << who << " point " << i;
  }
}

// A run of `axes` rate axes at 100 Hz: coloured noise, every other axis with spikes (so that
// some points are flagged non-Gaussian).
allanite::Run makeRun(const std::string& name, std::int64_t samples, int axes, std::uint64_t seed) {
  allanite::Run run;
  run.name = name;
  run.source_path = name + ".csv";
  for (int a = 0; a < axes; ++a) {
    Axis axis;
    axis.name = "a" + std::to_string(a);
    axis.kind = DataKind::Rate;
    axis.tau0 = 0.01;
    axis.unit = "rad/s";
    axis.data = robust_fixtures::whiteNoise(samples, seed + static_cast<std::uint64_t>(a));
    double walk = 0.0;
    for (double& v : axis.data) {
      walk += 1e-3 * v;
      v += walk;
    }
    if (a % 2 == 1) axis.data = robust_fixtures::contaminate(std::move(axis.data), 0.01, seed + 100);
    run.axes.push_back(std::move(axis));
  }
  return run;
}

// Each axis alone, as computeCurves did it before it had workers and workspaces.
std::vector<std::vector<DevPoint>> direct(const Session& s, const AnalysisSettings& settings) {
  const StatOptions stat = settings.statOptionsForFit();
  std::vector<std::vector<DevPoint>> out;
  for (const allanite::Run& run : s.runs)
    for (const Axis& axis : run.axes) {
      auto c = computeStatistic(axis, stat);
      EXPECT_TRUE(c.ok()) << c.error().message;
      if (!c) return out;
      flagNonGaussianPoints(axis.data, axis.kind, axis.tau0, stat.stat, *c, stat.threads);
      out.push_back(std::move(*c));
    }
  return out;
}

void expectCurvesAreDirect(const Session& s, AnalysisSettings settings) {
  settings.do_fit = false;
  auto rec = computeCurves(s, settings);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  const auto want = direct(s, settings);
  ASSERT_EQ(rec->axes.size(), want.size());
  std::int64_t flagged = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    expectSamePoints(rec->axes[i].curve, want[i], rec->axes[i].run + " / " + rec->axes[i].axis);
    for (const DevPoint& p : want[i]) flagged += p.non_gaussian;
  }
  EXPECT_GT(flagged, 0);  // the flags were exercised
}

}  // namespace

// Short axes (the demo's size and below) are computed side by side: runs of different lengths,
// 2 and 3 axes, for one, two and the hardware's worker count.
TEST(PipelineCurves, SideBySideAxesAreTheDirectCurves) {
  Session s;
  s.name = "side by side";
  s.runs.push_back(makeRun("r1", 200'000, 3, 11));
  s.runs.push_back(makeRun("r2", 150'001, 3, 12));
  s.runs.push_back(makeRun("r3", 300'000, 2, 13));
  for (int threads : {1, 2, 0}) {
    AnalysisSettings settings;
    settings.curves.threads = threads;
    SCOPED_TRACE("threads " + std::to_string(threads));
    expectCurvesAreDirect(s, settings);
  }
}

// Axes above 2^21 samples go one after another through one workspace: a longer axis after a
// shorter one grows the buffer, a shorter one after it reuses it.
TEST(PipelineCurves, LongAxesInOneWorkspaceAreTheDirectCurves) {
  Session s;
  s.name = "long";
  s.runs.push_back(makeRun("r1", (std::int64_t{1} << 21) + 1000, 2, 21));
  s.runs.push_back(makeRun("r2", 400'000, 2, 22));
  AnalysisSettings settings;
  settings.curves.grid = TauGrid{TauGridKind::Octave, 20, {}};
  expectCurvesAreDirect(s, settings);
}

// The workspace's phase is buildPhase's, and a reused workspace gives the curves a fresh one
// gives, whichever series it held before; the flags from that phase are those from the samples.
TEST(PipelineCurves, WorkspacePhaseAndFlagsAreTheDirectOnes) {
  const allanite::Run run = makeRun("r", 120'000, 2, 31);
  const allanite::Run shorter = makeRun("s", 50'000, 1, 32);
  StatOptions o;
  o.grid = TauGrid{TauGridKind::Many, 20, {}};
  StatWorkspace ws;
  EXPECT_TRUE(ws.phase().empty());
  for (const Axis* axis : {&run.axes[1], &shorter.axes[0], &run.axes[0], &run.axes[1]}) {
    auto fresh = computeStatistic(*axis, o);
    auto reused = computeStatistic(*axis, o, {}, &ws);
    ASSERT_TRUE(fresh.ok() && reused.ok());
    std::vector<double> x;
    detail::buildPhase(axis->data, axis->kind, axis->tau0, x);
    ASSERT_EQ(ws.phase().size(), x.size());
    EXPECT_EQ(std::memcmp(ws.phase().data(), x.data(), x.size() * sizeof(double)), 0);
    const std::int64_t flagged = flagNonGaussianPoints(axis->data, axis->kind, axis->tau0, o.stat, *fresh, 2);
    EXPECT_EQ(flagNonGaussianPointsOfPhase(ws.phase(), o.stat, *reused, 2), flagged);
    expectSamePoints(*reused, *fresh, axis->name);
  }
  // A failure before the phase leaves none.
  std::vector<double> bad(1000, 1.0);
  bad[10] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(computeStatistic(bad, DataKind::Rate, 1.0, o, {}, &ws).ok());
  EXPECT_TRUE(ws.phase().empty());
}

// Side by side, the first failing axis in session order is the one named, and a cancel stops
// the whole computation.
TEST(PipelineCurves, SideBySideErrorsAndCancel) {
  Session s;
  s.name = "errors";
  s.runs.push_back(makeRun("r1", 50'000, 3, 41));
  s.runs.push_back(makeRun("r2", 50'000, 3, 42));
  s.runs[1].axes[2].data[7] = std::numeric_limits<double>::infinity();
  s.runs[1].axes[1].data[9] = std::numeric_limits<double>::quiet_NaN();
  AnalysisSettings settings;
  settings.do_fit = false;
  for (int threads : {1, 2}) {
    settings.curves.threads = threads;
    auto rec = computeCurves(s, settings);
    ASSERT_FALSE(rec.ok());
    EXPECT_EQ(rec.error().code, ErrorCode::Number);
    EXPECT_NE(rec.error().message.find("r2 / a1"), std::string::npos) << rec.error().message;
    EXPECT_EQ(rec.error().path, "r2.csv");
  }
  s.runs[1].axes[1].data[9] = 0.0;
  s.runs[1].axes[2].data[7] = 0.0;
  int calls = 0;
  auto rec = computeCurves(s, settings, {}, [&](double) { return ++calls < 2; });
  ASSERT_FALSE(rec.ok());
  EXPECT_EQ(rec.error().code, ErrorCode::Cancelled);
}

namespace {

// flagNonGaussianPoints' check of one point as it was before its checked points shared a walk
// over the phase: the differences stored, then their sums of squares and fourth powers.
bool referenceFlag(std::span<const double> x, Statistic stat, const DevPoint& pt) {
  const std::int64_t terms = static_cast<std::int64_t>(x.size()) - 2 * pt.m;
  if (terms <= 0) return false;
  std::int64_t stride = stat == Statistic::Adev ? pt.m : 1;
  stride = std::max(stride, terms / (std::int64_t{1} << 18));
  std::vector<double> d2;
  for (std::int64_t k = 0; k + 2 * pt.m < static_cast<std::int64_t>(x.size()); k += stride) {
    const auto j = static_cast<std::size_t>(k);
    const double d = x[j + 2 * static_cast<std::size_t>(pt.m)] - 2.0 * x[j + static_cast<std::size_t>(pt.m)] + x[j];
    d2.push_back(d * d);
  }
  double s2 = 0.0, s4 = 0.0;
  for (double v : d2) {
    s2 += v;
    s4 += v * v;
  }
  const double n = static_cast<double>(d2.size());
  if (d2.size() < 8 || !(s2 > 0.0)) return false;
  const double kurt = n * s4 / (s2 * s2) - 3.0;
  double eff_n = std::isfinite(pt.edf) && pt.edf > 0.0 ? pt.edf : static_cast<double>(terms) / static_cast<double>(2 * pt.m);
  eff_n = std::min(eff_n, n);
  return kurt > kurtosisThreshold(static_cast<std::int64_t>(std::max(1.0, eff_n)));
}

}  // namespace

// The grouped walk flags what the per-point check flagged: OADEV and ADEV, grids of 20 and ~100
// points (strided and unstrided), clean and spiky series, one and two workers. Curves of 1 to 4
// points are checked at every point (groups of one to four).
TEST(PipelineCurves, GroupedGaussianityChecksFlagWhatThePerPointOnesFlagged) {
  const allanite::Run run = makeRun("r", (std::int64_t{1} << 20) + 77, 2, 51);
  std::int64_t flagged = 0, unflagged = 0;
  for (const Axis& axis : run.axes)
    for (Statistic stat : {Statistic::Oadev, Statistic::Adev})
      for (const TauGrid& grid : {TauGrid{TauGridKind::Octave, 20, {}}, TauGrid{TauGridKind::Many, 20, {}}}) {
        StatOptions o;
        o.stat = stat;
        o.grid = grid;
        StatWorkspace ws;
        auto c = computeStatistic(axis, o, {}, &ws);
        ASSERT_TRUE(c.ok());
        std::size_t size = 4;
        for (std::size_t b = 0; b < c->size(); b += size, size = size == 1 ? 4 : size - 1) {
          const std::vector<DevPoint> part(c->begin() + static_cast<std::ptrdiff_t>(b),
                                           c->begin() + static_cast<std::ptrdiff_t>(std::min(c->size(), b + size)));
          for (int threads : {1, 2}) {
            auto got = part;
            flagNonGaussianPointsOfPhase(ws.phase(), stat, got, threads);
            for (std::size_t i = 0; i < got.size(); ++i) {
              EXPECT_EQ(got[i].non_gaussian, referenceFlag(ws.phase(), stat, part[i]))
                  << axis.name << " " << statisticName(stat) << " point " << b + i;
              (got[i].non_gaussian ? flagged : unflagged) += 1;
            }
          }
        }
      }
  EXPECT_GT(flagged, 0);
  EXPECT_GT(unflagged, 0);
}

// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "allanite/demo.hpp"
#include "allanite/fit.hpp"
#include "allanite/statistics.hpp"

using namespace allanite;

TEST(Demo, SessionLayoutIsDeterministicAndFast) {
  const auto t0 = std::chrono::steady_clock::now();
  auto a = makeDemoSession();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(a.ok());
  std::printf("demo session generated in %.3f s\n", s);
  EXPECT_LT(s, 10.0);  // ~0.8 s on 2 idle cores, ~3.8 s at load 7; only a gross-regression guard
  EXPECT_EQ(a->name, kDemoSessionName);
  ASSERT_EQ(a->runs.size(), 3u);
  for (const auto& run : a->runs) {
    ASSERT_EQ(run.axes.size(), 3u);
    EXPECT_EQ(run.axes[0].name, "x");
    EXPECT_EQ(run.axes[2].name, "z");
    for (const auto& ax : run.axes) {
      EXPECT_EQ(ax.size(), 1080000);
      EXPECT_DOUBLE_EQ(ax.tau0, 0.01);
      EXPECT_EQ(ax.unit, "m/s^2");
    }
  }
  EXPECT_EQ(a->runs[1].name, "run 2");
  // z carries gravity.
  double mean = 0;
  for (double v : a->runs[0].axes[2].data) mean += v;
  EXPECT_NEAR(mean / 1080000.0, 9.80665, 0.01);
  auto b = makeDemoSession();
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->runs[2].axes[1].data, b->runs[2].axes[1].data);
  EXPECT_NE(a->runs[0].axes[0].data, a->runs[1].axes[0].data);
}

TEST(Demo, FitFindsThePapersWhiteNoiseAndFloor) {
  auto s = makeDemoSession();
  ASSERT_TRUE(s.ok());
  StatOptions so;
  so.grid.kind = TauGridKind::Many;
  auto c = computeStatistic(s->runs[0].axes[0], so);
  ASSERT_TRUE(c.ok());
  auto f = fitNoiseModel(*c);
  ASSERT_TRUE(f.ok());
  const auto& truth = demoNoise()[0][0];
  EXPECT_NEAR(f->coefficient(Term::N).value / truth.N, 1.0, 0.01);
  EXPECT_NEAR(f->coefficient(Term::B).value / truth.B, 1.0, 0.15);
  EXPECT_EQ(makeDemoSession([](double) { return false; }).error().code, ErrorCode::Cancelled);
}

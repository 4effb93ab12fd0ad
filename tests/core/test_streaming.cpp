// Streaming ADEV / OADEV against the in-memory engine.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "allanite/statistics.hpp"
#include "allanite/streaming.hpp"

using namespace allanite;

namespace {

std::vector<double> noise(std::int64_t n, std::uint64_t seed, double offset, double sigma) {
  std::vector<double> v(static_cast<std::size_t>(n));
  std::uint64_t s = seed;
  for (auto& e : v) {  // sum of 4 uniforms: near-Gaussian, enough here
    double acc = 0.0;
    for (int k = 0; k < 4; ++k) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      acc += static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5;
    }
    e = offset + sigma * acc;
  }
  return v;
}

void pushInChunks(StreamingAllan& s, const std::vector<double>& v) {
  std::size_t pos = 0, step = 1;
  while (pos < v.size()) {
    const std::size_t len = std::min(step, v.size() - pos);
    s.push(std::span<const double>(v).subspan(pos, len));
    pos += len;
    step = step * 3 % 7919 + 1;  // ragged chunk sizes, 1 .. ~8000
  }
}

void expectSameCurve(const std::vector<DevPoint>& got, const std::vector<DevPoint>& want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].m, want[k].m);
    EXPECT_EQ(got[k].n, want[k].n);
    EXPECT_DOUBLE_EQ(got[k].tau, want[k].tau);
    EXPECT_NEAR(got[k].dev / want[k].dev, 1.0, tol) << "m=" << got[k].m;
  }
}

StatOptions octave(Statistic s) {
  StatOptions o;
  o.stat = s;
  o.ci_level = 0.0;
  return o;
}

}  // namespace

TEST(Streaming, EqualsInMemoryForRateIncrementAndPhase) {
  const double tau0 = 0.01;
  const auto y = noise(300001, 42, 9.80665, 1e-7);  // 1 g offset on 1e-7 noise
  std::vector<double> inc(y.size()), phase{0.0};
  long double acc = 0.0L;
  for (std::size_t i = 0; i < y.size(); ++i) {
    inc[i] = y[i] * tau0;
    phase.push_back(static_cast<double>(acc += static_cast<long double>(y[i]) * tau0));
  }
  auto adev = computeStatistic(y, DataKind::Rate, tau0, octave(Statistic::Adev));
  auto oadev = computeStatistic(y, DataKind::Rate, tau0, octave(Statistic::Oadev));
  ASSERT_TRUE(adev.ok() && oadev.ok());
  std::vector<DevPoint> oadev_512;
  for (const auto& p : *oadev)
    if (p.m <= 512) oadev_512.push_back(p);

  StreamingAllan rate({tau0, DataKind::Rate, 512, 0.0});
  pushInChunks(rate, y);
  auto r = rate.finish();
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->samples, static_cast<std::int64_t>(y.size()));
  {
    SCOPED_TRACE("rate adev");
    expectSameCurve(r->adev, *adev, 1e-9);
  }
  {
    SCOPED_TRACE("rate oadev");
    expectSameCurve(r->oadev, oadev_512, 1e-9);
  }

  StreamingAllan incr({tau0, DataKind::Increment, 512, 0.0});
  pushInChunks(incr, inc);
  auto ri = incr.finish();
  ASSERT_TRUE(ri.ok());
  {
    // Compared with the in-memory result of the same increments: y * tau0 rounded to double
    // differs from the rate data by ~1e-8 of the 1e-9 noise steps.
    SCOPED_TRACE("increment");
    auto adev_i = computeStatistic(inc, DataKind::Increment, tau0, octave(Statistic::Adev));
    ASSERT_TRUE(adev_i.ok());
    expectSameCurve(ri->adev, *adev_i, 1e-9);
  }

  // Phase input is limited by the rounding of the given phase (|x| ~ 3e4 with 1e-9 steps).
  StreamingAllan ph({tau0, DataKind::Phase, 512, 0.0});
  pushInChunks(ph, phase);
  auto rp = ph.finish();
  ASSERT_TRUE(rp.ok());
  auto adev_p = computeStatistic(phase, DataKind::Phase, tau0, octave(Statistic::Adev));
  ASSERT_TRUE(adev_p.ok());
  SCOPED_TRACE("phase");
  expectSameCurve(rp->adev, *adev_p, 1e-9);
}

TEST(Streaming, Nbs14TenPoint) {
  const std::vector<double> y = {892, 809, 823, 798, 671, 644, 883, 903, 677};
  StreamingAllan s({1.0, DataKind::Rate, 4, 0.683});
  s.push(y);
  auto r = s.finish();
  ASSERT_TRUE(r.ok());
  ASSERT_GE(r->adev.size(), 2u);
  EXPECT_NEAR(r->adev[0].dev / 91.22945, 1.0, 1e-6);
  EXPECT_NEAR(r->adev[1].dev / 115.8082, 1.0, 1e-6);
  ASSERT_GE(r->oadev.size(), 2u);
  EXPECT_NEAR(r->oadev[1].dev / 85.95287, 1.0, 1e-6);
}

TEST(Streaming, CiFromB1AndErrors) {
  const auto y = noise(100000, 7, 0.0, 1.0);
  StreamingAllan s({1.0, DataKind::Rate, 0, 0.683});
  s.push(y);
  auto r = s.finish();
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->oadev.empty());
  for (const auto& p : r->adev) {
    if (p.n < 100) break;
    EXPECT_EQ(p.alpha, 0.0) << p.m;  // white FM
    EXPECT_LT(p.dev_lo, p.dev);
    EXPECT_GT(p.dev_hi, p.dev);
  }
  StreamingAllan bad({1.0, DataKind::Rate, 0, 0.0});
  const std::vector<double> v = {1.0, NAN, 2.0, 3.0};
  bad.push(v);
  EXPECT_EQ(bad.finish().error().code, ErrorCode::Number);
  StreamingAllan shortie({1.0, DataKind::Rate, 0, 0.0});
  EXPECT_EQ(shortie.finish().error().code, ErrorCode::TooShort);
  StreamingAllan no_tau({0.0, DataKind::Rate, 0, 0.0});
  no_tau.push(y);
  EXPECT_EQ(no_tau.finish().error().code, ErrorCode::Usage);
}

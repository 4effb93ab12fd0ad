// Streaming ADEV / OADEV against the in-memory engine.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <utility>
#include <vector>

#include "allanite/statistics.hpp"
#include "allanite/streaming.hpp"
#include "stat_streaming_kernels.hpp"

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

// Every point of every curve, deviation and bounds, bit for bit.
void expectSameBits(const StreamingAllan::Curves& a, const StreamingAllan::Curves& b) {
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t c = 0; c < a.curves.size(); ++c) {
    const auto& p = a.curves[c].points;
    const auto& q = b.curves[c].points;
    ASSERT_EQ(p.size(), q.size());
    ASSERT_FALSE(p.empty());
    for (std::size_t k = 0; k < p.size(); ++k) {
      EXPECT_EQ(std::memcmp(&p[k].dev, &q[k].dev, sizeof(double)), 0) << "curve " << c << " m " << p[k].m;
      EXPECT_EQ(std::memcmp(&p[k].dev_lo, &q[k].dev_lo, sizeof(double)), 0) << "curve " << c << " m " << p[k].m;
    }
  }
}

StatOptions octave(Statistic s) {
  StatOptions o;
  o.stat = s;
  o.ci_level = 0.0;
  return o;
}


const std::vector<Statistic> kAll{Statistic::Adev, Statistic::Oadev, Statistic::Mdev, Statistic::Tdev,
                                  Statistic::Hdev, Statistic::Ohdev, Statistic::Totdev};

// Every statistic of a stream against the in-memory octave curves of the same samples.
void expectSameAsInMemory(const std::vector<double>& v, DataKind kind, double tau0, std::int64_t window_m,
                          bool expect_file, double tol) {
  SCOPED_TRACE("window_m " + std::to_string(window_m));
  StreamingAllan s({tau0, kind, window_m, 0.0, kAll, {}});
  pushInChunks(s, v);
  auto r = s.finish();
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->samples, static_cast<std::int64_t>(v.size()));
  EXPECT_EQ(r->spilled_bytes > 0, expect_file);
  ASSERT_EQ(r->curves.size(), kAll.size());
  for (Statistic stat : kAll) {
    SCOPED_TRACE(std::string(statisticName(stat)));
    auto want = computeStatistic(v, kind, tau0, octave(stat));
    ASSERT_TRUE(want.ok());
    const auto* got = r->curve(stat);
    ASSERT_NE(got, nullptr);
    expectSameCurve(*got, *want, tol);
  }
}

}  // namespace

TEST(Streaming, EveryStatisticEqualsInMemoryFromWindowAndPhaseFile) {
  const double tau0 = 0.01;
  // 1 g offset on 1e-7 noise (input case 20), plus a slow random walk so that the long octaves
  // are not all white noise
  auto y = noise(200001, 42, 9.80665, 1e-7);
  double walk = 0.0;
  const auto steps = noise(static_cast<std::int64_t>(y.size()), 9, 0.0, 1e-9);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += (walk += steps[i]);
  // all octaves in the window (no file), some from the file, all from the file
  expectSameAsInMemory(y, DataKind::Rate, tau0, std::int64_t{1} << 17, false, 1e-9);
  expectSameAsInMemory(y, DataKind::Rate, tau0, 64, true, 1e-9);
  expectSameAsInMemory(y, DataKind::Rate, tau0, 0, true, 1e-9);
}

// The fast paths (phase as a TwoSum pair, offset taken before scaling, double block sums, the
// vector kernels, the pipelined worker, the phase file) against the direct sums in long double of
// a phase built from the rate less its mean: 1e7 samples of 1 g plus 1e-7 noise and a slow random
// walk. Relative error of each deviation below 1e-11 (2e-13 seen; a phase summed without the offset removed,
// or in float, is off by far more).
TEST(Streaming, LargeOffsetTenMillionSamplesEqualDirectSums) {
  const double tau0 = 0.01;
  const std::int64_t samples = 10000001, n = samples + 1;  // n phase points
  std::vector<long double> x(static_cast<std::size_t>(n));
  StreamingAllan s({tau0, DataKind::Rate, std::int64_t{1} << 17, 0.0, kAll, {}, 2});
  {
    std::vector<double> chunk;
    std::uint64_t state = 1234567, walk_state = 89;
    double walk = 0.0;
    long double sum = 0.0L;
    std::vector<double> y(static_cast<std::size_t>(samples));
    for (auto& v : y) {
      auto uniform4 = [](std::uint64_t& st) {
        double acc = 0.0;
        for (int k = 0; k < 4; ++k) {
          st = st * 6364136223846793005ULL + 1442695040888963407ULL;
          acc += static_cast<double>(st >> 11) * 0x1.0p-53 - 0.5;
        }
        return acc;
      };
      walk += 3e-10 * uniform4(walk_state);
      v = 9.80665 + 1e-7 * uniform4(state) + walk;
      sum += v;
    }
    const long double mean = sum / static_cast<long double>(samples);
    x[0] = 0.0L;
    for (std::int64_t i = 0; i < samples; ++i)
      x[static_cast<std::size_t>(i + 1)] = x[static_cast<std::size_t>(i)] + (static_cast<long double>(y[static_cast<std::size_t>(i)]) - mean) * tau0;
    for (std::size_t pos = 0; pos < y.size(); pos += 65536)
      s.push(std::span<const double>(y).subspan(pos, std::min<std::size_t>(65536, y.size() - pos)));
  }
  auto r = s.finish();
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(r->spilled_bytes, 0);  // the long octaves came from the phase file
  auto X = [&](std::int64_t k) { return x[static_cast<std::size_t>(k)]; };
  auto d2 = [&](std::int64_t j, std::int64_t m) { return X(j + 2 * m) - 2.0L * X(j + m) + X(j); };
  auto d3 = [&](std::int64_t j, std::int64_t m) { return X(j + 3 * m) - 3.0L * X(j + 2 * m) + 3.0L * X(j + m) - X(j); };
  auto reflected = [&](std::int64_t k) {  // TOTVAR's extension (SP 1065)
    if (k < 0) return 2.0L * X(0) - X(-k);
    if (k > n - 1) return 2.0L * X(n - 1) - X(2 * (n - 1) - k);
    return X(k);
  };
  for (const std::int64_t m : {std::int64_t{1}, std::int64_t{16}, std::int64_t{1024}, std::int64_t{1} << 16, std::int64_t{1} << 21}) {
    SCOPED_TRACE("m " + std::to_string(m));
    const long double mt2 = static_cast<long double>(m) * m * tau0 * tau0;
    long double adev = 0.0L, hdev = 0.0L, oadev = 0.0L, ohdev = 0.0L, mdev = 0.0L, totdev = 0.0L;
    const std::int64_t na = (n - 1) / m - 1, nh = (n - 1) / m - 2;
    for (std::int64_t j = 0; j < na; ++j) adev += d2(j * m, m) * d2(j * m, m);
    for (std::int64_t j = 0; j < nh; ++j) hdev += d3(j * m, m) * d3(j * m, m);
    for (std::int64_t j = 0; j < n - 2 * m; ++j) oadev += d2(j, m) * d2(j, m);
    for (std::int64_t j = 0; j < n - 3 * m; ++j) ohdev += d3(j, m) * d3(j, m);
    long double inner = 0.0L;  // MDEV: sum_{i=j}^{j+m-1} d_i, slid along
    for (std::int64_t i = 0; i < m; ++i) inner += d2(i, m);
    for (std::int64_t j = 0; j <= n - 3 * m; ++j) {
      mdev += inner * inner;
      if (j < n - 3 * m) inner += d2(j + m, m) - d2(j, m);
    }
    for (std::int64_t i = 1; i <= n - 2; ++i) {
      const long double t = reflected(i - m) - 2.0L * reflected(i) + reflected(i + m);
      totdev += t * t;
    }
    const std::pair<Statistic, long double> want[] = {
        {Statistic::Adev, adev / (2.0L * mt2 * na)},
        {Statistic::Hdev, hdev / (6.0L * mt2 * nh)},
        {Statistic::Oadev, oadev / (2.0L * mt2 * (n - 2 * m))},
        {Statistic::Ohdev, ohdev / (6.0L * mt2 * (n - 3 * m))},
        {Statistic::Mdev, mdev / (2.0L * mt2 * m * m * (n - 3 * m + 1))},
        {Statistic::Totdev, totdev / (2.0L * mt2 * (n - 2))},
    };
    for (const auto& [stat, var] : want) {
      SCOPED_TRACE(std::string(statisticName(stat)));
      const auto* curve = r->curve(stat);
      ASSERT_NE(curve, nullptr);
      const DevPoint* p = nullptr;
      for (const auto& q : *curve)
        if (q.m == m) p = &q;
      ASSERT_NE(p, nullptr);
      EXPECT_NEAR(p->dev / std::sqrt(static_cast<double>(var)), 1.0, 1e-11);
    }
  }
}

// A second thread (the window sums beside the cluster levels) changes no bit of any curve: ragged
// pushes (some long enough for the second thread, some not), rate and phase input, with the
// window holding every octave, some and none.
TEST(Streaming, TwoThreadsGiveTheSameCurvesBitForBit) {
  auto y = noise(150001, 77, 0.5, 1e-3);
  for (DataKind kind : {DataKind::Rate, DataKind::Phase}) {
    for (std::int64_t window_m : {std::int64_t{1} << 16, std::int64_t{32}, std::int64_t{0}}) {
      std::vector<StreamingAllan::Curves> got;
      for (int threads : {1, 2}) {
        StreamingAllan s({0.01, kind, window_m, 0.683, kAll, {}, threads});
        pushInChunks(s, y);
        auto r = s.finish();
        ASSERT_TRUE(r.ok()) << r.error().message;
        got.push_back(std::move(r.value()));
      }
      SCOPED_TRACE("window_m " + std::to_string(window_m));
      expectSameBits(got[0], got[1]);
    }
  }
}

// The portable kernels (a processor without AVX2) give the bits of the vector ones this
// processor takes, with every octave in the window, some and none.
TEST(Streaming, PortableKernelsGiveTheSameBits) {
  auto y = noise(120001, 31, 9.80665, 1e-6);
  for (std::int64_t window_m : {std::int64_t{1} << 16, std::int64_t{32}, std::int64_t{0}}) {
    std::vector<StreamingAllan::Curves> got;
    for (bool vector : {true, false}) {
      detail::setStreamingVectorKernels(vector);
      StreamingAllan s({0.01, DataKind::Rate, window_m, 0.0, kAll, {}, 2});
      pushInChunks(s, y);
      auto r = s.finish();
      detail::setStreamingVectorKernels(true);
      ASSERT_TRUE(r.ok()) << r.error().message;
      got.push_back(std::move(r.value()));
    }
    SCOPED_TRACE("window_m " + std::to_string(window_m));
    expectSameBits(got[0], got[1]);
  }
}

TEST(Streaming, IncrementAndPhaseInput) {
  const double tau0 = 0.01;
  const auto y = noise(100001, 5, 9.80665, 1e-7);
  std::vector<double> inc(y.size()), phase{0.0};
  long double acc = 0.0L;
  for (std::size_t i = 0; i < y.size(); ++i) {
    inc[i] = y[i] * tau0;
    phase.push_back(static_cast<double>(acc += static_cast<long double>(y[i]) * tau0));
  }
  // Compared with the in-memory result of the same increments / phase points.
  expectSameAsInMemory(inc, DataKind::Increment, tau0, 16, true, 1e-9);
  // Phase input is limited by the rounding of the given phase (|x| ~ 1e4 with 1e-9 steps).
  expectSameAsInMemory(phase, DataKind::Phase, tau0, 16, true, 1e-6);
}

TEST(Streaming, Nbs14TenPoint) {
  const std::vector<double> y = {892, 809, 823, 798, 671, 644, 883, 903, 677};
  StreamingAllan s({1.0, DataKind::Rate, 4, 0.683, kAll, {}});
  s.push(y);
  auto r = s.finish();
  ASSERT_TRUE(r.ok());
  const auto& adev = *r->curve(Statistic::Adev);
  ASSERT_GE(adev.size(), 2u);
  EXPECT_NEAR(adev[0].dev / 91.22945, 1.0, 1e-6);
  EXPECT_NEAR(adev[1].dev / 115.8082, 1.0, 1e-6);
  const auto& oadev = *r->curve(Statistic::Oadev);
  ASSERT_GE(oadev.size(), 2u);
  EXPECT_NEAR(oadev[1].dev / 85.95287, 1.0, 1e-6);
  // the others as the in-memory engine (checked there against NIST SP 1065's NBS14 values)
  for (Statistic stat : kAll) {
    SCOPED_TRACE(std::string(statisticName(stat)));
    auto want = computeStatistic(y, DataKind::Rate, 1.0, octave(stat));
    ASSERT_TRUE(want.ok());
    expectSameCurve(*r->curve(stat), *want, 1e-12);
  }
}

TEST(Streaming, CiFromB1AndErrors) {
  const auto y = noise(100000, 7, 0.0, 1.0);
  StreamingAllan s({1.0, DataKind::Rate, 0, 0.683, {Statistic::Adev, Statistic::Oadev}, {}});
  s.push(y);
  auto r = s.finish();
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->curves.size(), 2u);  // adev, oadev by default
  for (Statistic stat : {Statistic::Adev, Statistic::Oadev}) {
    for (const auto& p : *r->curve(stat)) {
      if (p.m > 1000) break;  // B1 from at least 100 clusters
      EXPECT_EQ(p.alpha, 0.0) << p.m;  // white FM
      EXPECT_LT(p.dev_lo, p.dev);
      EXPECT_GT(p.dev_hi, p.dev);
    }
  }
  EXPECT_EQ(s.finish().error().code, ErrorCode::Usage);  // once only
  StreamingAllan bad({1.0, DataKind::Rate, 0, 0.0, {Statistic::Adev, Statistic::Oadev}, {}});
  const std::vector<double> v = {1.0, NAN, 2.0, 3.0};
  bad.push(v);
  EXPECT_EQ(bad.finish().error().code, ErrorCode::Number);
  StreamingAllan shortie({1.0, DataKind::Rate, 0, 0.0, {Statistic::Adev, Statistic::Oadev}, {}});
  EXPECT_EQ(shortie.finish().error().code, ErrorCode::TooShort);
  StreamingAllan no_tau({0.0, DataKind::Rate, 0, 0.0, {Statistic::Adev, Statistic::Oadev}, {}});
  no_tau.push(y);
  EXPECT_EQ(no_tau.finish().error().code, ErrorCode::Usage);
}

TEST(Streaming, PhaseFileThatCannotBeWrittenIsAnIoError) {
  const auto y = noise(300000, 3, 0.0, 1.0);
  StreamingAllan s({1.0, DataKind::Rate, 4, 0.0, {Statistic::Oadev}, "/nonexistent-allanite-dir"});
  pushInChunks(s, y);
  auto r = s.finish();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_NE(r.error().message.find("/nonexistent-allanite-dir"), std::string::npos) << r.error().message;
}

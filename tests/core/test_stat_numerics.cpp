// The statistics engine against direct long-double evaluations and simulated power-law noise.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <thread>
#include <vector>

#include "direct_sums.hpp"
#include "allanite/confidence.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"
#include "stat_engine.hpp"

using namespace allanite;

namespace {

// A small deterministic normal generator (splitmix64 + Marsaglia polar), independent of the
// library's simulator.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : s_(seed) {}
  double next() {
    if (has_) {
      has_ = false;
      return spare_;
    }
    double u, v, q;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      q = u * u + v * v;
    } while (q >= 1.0 || q == 0.0);
    const double f = std::sqrt(-2.0 * std::log(q) / q);
    spare_ = v * f;
    has_ = true;
    return u * f;
  }

 private:
  double uniform() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  std::uint64_t s_;
  double spare_ = 0.0;
  bool has_ = false;
};

std::vector<double> white(std::int64_t n, std::uint64_t seed, double sigma = 1.0) {
  Normal g(seed);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (auto& e : v) e = sigma * g.next();
  return v;
}

// Kasdin & Walter (1992) fractional integration: h_0 = 1, h_k = h_{k-1} (a/2 + k - 1) / k,
// S(f) ~ f^-a. Direct convolution (short series only).
std::vector<double> kasdin(const std::vector<double>& w, double a) {
  const auto n = w.size();
  std::vector<double> h(n);
  h[0] = 1.0;
  for (std::size_t k = 1; k < n; ++k) h[k] = h[k - 1] * (a / 2.0 + static_cast<double>(k) - 1.0) / static_cast<double>(k);
  std::vector<double> out(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    long double acc = 0.0L;
    for (std::size_t k = 0; k <= i; ++k) acc += h[k] * w[i - k];
    out[i] = static_cast<double>(acc);
  }
  return out;
}

std::vector<double> randomWalk(const std::vector<double>& w) {
  std::vector<double> out(w.size());
  long double acc = 0.0L;
  for (std::size_t i = 0; i < w.size(); ++i) out[i] = static_cast<double>(acc += w[i]);
  return out;
}

using allanite::test::directOadevSum;

double slope(const std::vector<DevPoint>& p, double tau_lo, double tau_hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& q : p) {
    if (q.tau < tau_lo || q.tau > tau_hi) continue;
    const double lx = std::log(q.tau), ly = std::log(q.dev);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++n;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

StatOptions opts(Statistic s, TauGridKind g, double ci = 0.683) {
  StatOptions o;
  o.stat = s;
  o.grid.kind = g;
  o.ci_level = ci;
  return o;
}

}  // namespace

// 1 g offset + 1e-7 m/s^2 white noise: cluster means in long double straight from the raw
// samples (no mean removal) against the engine.
TEST(StatNumerics, OneGOffsetMatchesDirectClusterMeans) {
  const double tau0 = 0.01;
  auto y = white(200000, 7, 1e-7);
  for (auto& v : y) v += 9.80665;
  for (Statistic s : {Statistic::Adev, Statistic::Oadev}) {
    auto r = computeStatistic(y, DataKind::Rate, tau0, opts(s, TauGridKind::Octave, 0.0));
    ASSERT_TRUE(r.ok());
    for (const auto& p : *r) {
      const std::int64_t m = p.m;
      const std::int64_t n = static_cast<std::int64_t>(y.size());
      const std::int64_t stride = s == Statistic::Adev ? m : 1;
      long double sum = 0.0L;
      std::int64_t terms = 0;
      for (std::int64_t i = 0; i + 2 * m <= n; i += stride) {
        long double a = 0.0L, b = 0.0L;
        for (std::int64_t k = 0; k < m; ++k) {
          a += y[i + k];
          b += y[i + m + k];
        }
        const long double d = (b - a) / m;
        sum += d * d;
        ++terms;
        if (s == Statistic::Oadev && m > 64 && terms > 2000) break;  // keep the reference quick
      }
      if (s == Statistic::Oadev && m > 64) continue;  // only checked where complete
      ASSERT_EQ(terms, p.n);
      const double direct = std::sqrt(static_cast<double>(sum / (2.0L * terms)));
      EXPECT_NEAR(p.dev / direct, 1.0, 1e-6) << statisticName(s) << " m=" << m;
    }
  }
}

TEST(StatNumerics, RateIncrementPhaseAgree) {
  auto y = white(5000, 11);
  for (auto& v : y) v = 3.0 + 0.01 * v;
  const double tau0 = 0.005;
  std::vector<double> inc(y.size()), phase{0.0};
  long double acc = 0.0L;
  for (std::size_t i = 0; i < y.size(); ++i) {
    inc[i] = y[i] * tau0;
    phase.push_back(static_cast<double>(acc += static_cast<long double>(y[i]) * tau0));
  }
  for (Statistic s : kAllStatistics) {
    auto a = computeStatistic(y, DataKind::Rate, tau0, opts(s, TauGridKind::Octave));
    auto b = computeStatistic(inc, DataKind::Increment, tau0, opts(s, TauGridKind::Octave));
    auto c = computeStatistic(phase, DataKind::Phase, tau0, opts(s, TauGridKind::Octave));
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    ASSERT_EQ(a->size(), b->size());
    ASSERT_EQ(a->size(), c->size());
    for (std::size_t k = 0; k < a->size(); ++k) {
      EXPECT_NEAR((*b)[k].dev / (*a)[k].dev, 1.0, 1e-9) << statisticName(s);
      EXPECT_NEAR((*c)[k].dev / (*a)[k].dev, 1.0, 1e-9) << statisticName(s);
      EXPECT_EQ((*a)[k].alpha, (*c)[k].alpha);
    }
  }
}

// Every m of the `all` grid (FFT path with error-bounded fall-back) against the direct sum.
TEST(StatNumerics, AllTauOadevMatchesDirectWhiteAndRandomWalk) {
  const std::int64_t n = 60000;
  for (int kind = 0; kind < 2; ++kind) {
    auto w = white(n, 100 + kind);
    const auto y = kind == 0 ? w : randomWalk(w);
    std::vector<double> x;
    detail::buildPhase(y, DataKind::Rate, 1.0, x);
    std::vector<long double> sums;
    detail::ProgressScope progress;
    std::int64_t direct = 0;
    const std::int64_t m_max = (static_cast<std::int64_t>(x.size()) - 1) / 2;
    ASSERT_TRUE(detail::oadevAllSums(x, m_max, sums, 0, 1e-11, progress, &direct).ok());
    double worst = 0.0;
    for (std::int64_t m = 1; m <= m_max; m += (m < 200 ? 1 : 37)) {
      const long double ref = directOadevSum(x, m);
      worst = std::max(worst, static_cast<double>(std::abs(sums[m] / ref - 1.0L)));
    }
    EXPECT_LT(worst, 1e-9) << (kind == 0 ? "white" : "random walk") << ", direct fall-backs " << direct;
    EXPECT_LT(direct, m_max) << "the FFT path must carry some taus";
  }
  // Through the public entry point.
  const auto y = white(n, 5);
  StatOptions o = opts(Statistic::Oadev, TauGridKind::All, 0.0);
  auto r = computeStatistic(y, DataKind::Rate, 1.0, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(static_cast<std::int64_t>(r->size()), n / 2);
  std::vector<double> x;
  detail::buildPhase(y, DataKind::Rate, 1.0, x);
  for (std::int64_t m : {1, 2, 3, 50, 999, 12345, 29999, 30000}) {
    const auto& p = (*r)[static_cast<std::size_t>(m - 1)];
    ASSERT_EQ(p.m, m);
    const double ref = std::sqrt(static_cast<double>(directOadevSum(x, m) / (2.0L * p.n * m * m)));
    EXPECT_NEAR(p.dev / ref, 1.0, 1e-9) << m;
  }
}

TEST(StatNumerics, SimulatedPowerLawNoiseIdAndSlopes) {
  const std::int64_t n = 8192;
  struct Sim {
    const char* name;
    std::vector<double> y;
    int alpha;
    double slope;
  };
  const auto w = white(n, 2024);
  std::vector<Sim> sims = {{"white FM", w, 0, -0.5}, {"flicker FM", kasdin(w, 1.0), -1, 0.0},
                           {"random-walk FM", randomWalk(w), -2, 0.5}};
  for (const auto& s : sims) {
    auto r = computeStatistic(s.y, DataKind::Rate, 1.0, opts(Statistic::Oadev, TauGridKind::Octave));
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(slope(*r, 1.0, 256.0), s.slope, 0.12) << s.name;
    int checked = 0;
    for (const auto& p : *r) {
      if (p.m > 64) break;
      EXPECT_EQ(p.alpha, s.alpha) << s.name << " m=" << p.m;
      EXPECT_GT(p.edf, 0.0);
      EXPECT_LT(p.dev_lo, p.dev);
      EXPECT_GT(p.dev_hi, p.dev);
      ++checked;
    }
    EXPECT_GE(checked, 6);
    // Direct noise identification, lag-1 method for the Hadamard range too.
    std::vector<double> x;
    detail::buildPhase(s.y, DataKind::Rate, 1.0, x);
    auto id = identifyNoise(x, 4, 3);
    ASSERT_TRUE(id.has_value());
    EXPECT_EQ(id->alpha, s.alpha) << s.name;
    EXPECT_FALSE(id->by_b1);
  }
  // White PM (phase white) -> alpha 2.
  auto xw = white(n, 9);
  auto id = identifyNoise(xw, 2, 2);
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->alpha, 2);
}

TEST(StatNumerics, B1NoiseIdForShortSeries) {
  // 600 points at m = 30: 20 decimated points, below the lag-1 method's 30.
  const auto w = white(600, 77);
  std::vector<double> x;
  detail::buildPhase(w, DataKind::Rate, 1.0, x);
  auto id = identifyNoise(x, 30, 2);
  ASSERT_TRUE(id.has_value());
  EXPECT_TRUE(id->by_b1);
  EXPECT_EQ(id->alpha, 0);
  auto rw = randomWalk(white(600, 78));
  detail::buildPhase(rw, DataKind::Rate, 1.0, x);
  id = identifyNoise(x, 30, 2);
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->alpha, -2);
}

TEST(StatNumerics, EdfGreenhallRileyKnownValues) {
  // m = 1, N = 1001, white FM: the overlapping and the non-overlapping estimators coincide.
  EXPECT_NEAR(edfGreenhallRiley(0, 2, 1, 1001, true, false) / edfGreenhallRiley(0, 2, 1, 1001, false, false), 1.0, 1e-12);
  // White PM, non-overlapping Allan: large-r limit (a0 - a1/r)/M with a0 = C(8,4)/C(4,2)^2 = 35/18.
  const double edf = edfGreenhallRiley(2, 2, 10, 100001, false, false);
  const double M = 1.0 + std::floor((100001.0 - 21.0) / 10.0);  // L = m/F + m d = 21
  EXPECT_NEAR(edf, 1.0 / ((35.0 / 18.0 - 1.0 / M) / M), 1e-6 * edf);
  // EDF grows with the record and shrinks with tau.
  EXPECT_GT(edfFor(Statistic::Oadev, -1, 8, 20000), edfFor(Statistic::Oadev, -1, 8, 2000));
  EXPECT_GT(edfFor(Statistic::Mdev, 0, 4, 5000), edfFor(Statistic::Mdev, 0, 64, 5000));
  EXPECT_TRUE(std::isnan(edfGreenhallRiley(-3, 2, 4, 1000, true, false)));  // alpha + 2d must exceed 1
  EXPECT_NEAR(edfTotdev(0, 10, 1001), 150.0, 1e-9);
  // At m = 1 TOTVAR is OAVAR: the same EDF (the table alone would claim 1.5 (N-1)).
  EXPECT_DOUBLE_EQ(edfTotdev(0, 1, 1001), edfFor(Statistic::Oadev, 0, 1, 1001));
  EXPECT_GE(edfTotdev(-2, 64, 1001), edfFor(Statistic::Oadev, -2, 64, 1001));
  // Chi-square interval: wider at 95 % than at 68.3 %, brackets the deviation.
  const auto a = chiSquareInterval(1.0, 50.0, 0.683), b = chiSquareInterval(1.0, 50.0, 0.95);
  EXPECT_LT(b.lo, a.lo);
  EXPECT_GT(b.hi, a.hi);
  EXPECT_LT(a.lo, 1.0);
  EXPECT_GT(a.hi, 1.0);
  EXPECT_TRUE(std::isnan(chiSquareInterval(1.0, 50.0, 1.5).lo));
}

TEST(StatNumerics, TauGrids) {
  const std::int64_t np = 1001;
  auto octave = tauFactors(TauGrid{}, Statistic::Oadev, np, 1.0);
  EXPECT_EQ(octave.m, (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32, 64, 128, 256}));
  // Stable32 / allantools "decade": 1, 2, 4 per decade; the 1-2-5 grid is "decade125".
  TauGrid decade{TauGridKind::Decade, 20, {}};
  EXPECT_EQ(tauFactors(decade, Statistic::Oadev, np, 1.0).m,
            (std::vector<std::int64_t>{1, 2, 4, 10, 20, 40, 100, 200, 400}));
  EXPECT_EQ(tauFactors(decade, Statistic::Mdev, np, 1.0).m, (std::vector<std::int64_t>{1, 2, 4, 10, 20, 40, 100, 200}));
  TauGrid decade125{TauGridKind::Decade125, 20, {}};
  EXPECT_EQ(tauFactors(decade125, Statistic::Oadev, np, 1.0).m,
            (std::vector<std::int64_t>{1, 2, 5, 10, 20, 50, 100, 200, 500}));
  EXPECT_EQ(tauFactors(decade125, Statistic::Mdev, np, 1.0).m, (std::vector<std::int64_t>{1, 2, 5, 10, 20, 50, 100, 200}));
  EXPECT_EQ(parseTauGrid("decade125")->kind, TauGridKind::Decade125);
  TauGrid many{TauGridKind::Many, 20, {}};
  auto mm = tauFactors(many, Statistic::Oadev, 10000001, 1.0).m;
  EXPECT_GT(mm.size(), 120u);
  EXPECT_LT(mm.size(), 140u);
  for (std::size_t i = 1; i < mm.size(); ++i) EXPECT_LT(mm[i - 1], mm[i]);
  TauGrid all{TauGridKind::All, 20, {}};
  EXPECT_EQ(tauFactors(all, Statistic::Ohdev, np, 1.0).m.size(), 333u);
  auto ex = parseTauGrid("0.01, 0.02,0.021,5,1e9");
  ASSERT_TRUE(ex.has_value());
  auto f = tauFactors(*ex, Statistic::Oadev, np, 0.01);
  EXPECT_EQ(f.m, (std::vector<std::int64_t>{1, 2, 500}));
  EXPECT_EQ(f.rejected_taus, (std::vector<double>{1e9}));
  EXPECT_FALSE(parseTauGrid("1,,2").has_value());
  EXPECT_FALSE(parseTauGrid("-1").has_value());
  EXPECT_FALSE(parseTauGrid("weekly").has_value());
  EXPECT_EQ(parseTauGrid("many:40")->per_decade, 40);
  for (Statistic s : kAllStatistics) {
    EXPECT_EQ(parseStatistic(statisticName(s)), s);
    const std::int64_t mx = maxAveragingFactor(s, np);
    EXPECT_GE(termCount(s, np, mx), 1);
    EXPECT_LT(termCount(s, np, mx + 1), 1) << statisticName(s);
  }
}

TEST(StatNumerics, ErrorsAndCancel) {
  const std::vector<double> two = {1.0, 2.0};
  auto r = computeStatistic(two, DataKind::Phase, 1.0, opts(Statistic::Oadev, TauGridKind::Octave));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::TooShort);
  const std::vector<double> bad = {1.0, NAN, 2.0, 3.0};
  r = computeStatistic(bad, DataKind::Rate, 1.0, opts(Statistic::Oadev, TauGridKind::Octave));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Number);
  r = computeStatistic(two, DataKind::Rate, 0.0, opts(Statistic::Oadev, TauGridKind::Octave));
  EXPECT_EQ(r.error().code, ErrorCode::Usage);

  const auto y = white(400000, 3);
  int calls = 0;
  r = computeStatistic(y, DataKind::Rate, 1.0, opts(Statistic::Mdev, TauGridKind::Many),
                       [&](double f) {
                         EXPECT_GE(f, 0.0);
                         EXPECT_LE(f, 1.0);
                         return ++calls < 2;
                       });
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Cancelled);

  // The FFT all-tau path reports from inside its recursion and stops on cancel.
  const auto w = white(60000, 4);
  calls = 0;
  double last = -1.0;
  r = computeStatistic(w, DataKind::Rate, 1.0, opts(Statistic::Oadev, TauGridKind::All, 0.0), [&](double f) {
    EXPECT_GE(f, last);
    last = f;
    // Slower than the ~20 ms report throttle, so that every report opportunity calls back.
    std::this_thread::sleep_for(std::chrono::milliseconds(21));
    return ++calls < 6;
  });
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Cancelled);
  EXPECT_EQ(calls, 6);
  EXPECT_LT(last, 0.5);  // stopped inside the FFT stage, not at its end
}

TEST(StatNumerics, SeveralStatisticsShareOnePass) {
  const auto y = white(20000, 15);
  const Statistic stats[] = {Statistic::Mdev, Statistic::Tdev, Statistic::Totdev};
  StatOptions o = opts(Statistic::Oadev, TauGridKind::Decade);
  auto r = computeStatistics(y, DataKind::Rate, 0.1, stats, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 3u);
  for (std::size_t k = 0; k < (*r)[0].points.size(); ++k) {
    const auto& md = (*r)[0].points[k];
    const auto& td = (*r)[1].points[k];
    EXPECT_NEAR(td.dev, md.dev * md.tau / std::sqrt(3.0), 1e-12 * td.dev);
    EXPECT_EQ(td.edf, md.edf);
  }
}

// The longest octave tau leaves 2 clusters: B1 cannot identify anything there, so the alpha of
// the previous tau is carried and the EDF stays near the few independent clusters (not n).
TEST(StatNumerics, LongestTauCarriesAlphaAndSmallEdf) {
  const auto y = white(20000, 31);
  auto r = computeStatistic(y, DataKind::Rate, 0.01, opts(Statistic::Oadev, TauGridKind::Octave));
  ASSERT_TRUE(r.ok());
  const auto& last = r->back();
  ASSERT_EQ(last.m, 8192);
  ASSERT_GE(r->size(), 2u);
  EXPECT_EQ(last.alpha, (*r)[r->size() - 2].alpha);  // carried from the previous tau
  EXPECT_GT(last.edf, 0.5);
  EXPECT_LT(last.edf, 5.0) << "n = " << last.n;
  for (const auto& p : *r) {
    if (p.m <= 128) {  // lag-1 method with >= 157 points
      EXPECT_EQ(p.alpha, 0.0) << "m=" << p.m;
    }
    // FM noise: never more degrees of freedom than ~1.5 T/tau (independent cluster pairs).
    if (p.alpha <= 0.0) {
      EXPECT_LT(p.edf, 1.5 * 20000.0 / static_cast<double>(p.m) + 2.0) << "m=" << p.m;
    }
  }
  std::vector<double> x;
  detail::buildPhase(y, DataKind::Rate, 1.0, x);
  EXPECT_FALSE(identifyNoise(x, 8192, 2).has_value());
}

// A 3-hour 100 Hz accelerometer log (the paper's N, B, K magnitudes, simulator of issue 4):
// FM noise along the whole curve, and no tau with more EDF than independent cluster pairs.
TEST(StatNumerics, ThreeHourLogHasPlausibleNoiseIdAndEdf) {
  SimulationSpec spec;
  spec.rate_hz = 100.0;
  spec.duration_s = 3 * 3600.0;
  spec.seed = 3;
  AxisNoise noise;
  noise.N = 1.05e-3;
  noise.B = 4.6e-4;
  noise.K = 8e-6;
  noise.offset = 9.80665;
  spec.noise = {noise};
  auto run = simulateRun(spec);
  ASSERT_TRUE(run.ok()) << run.error().message;
  auto r = computeStatistic(run->axes[0], opts(Statistic::Oadev, TauGridKind::Octave));
  ASSERT_TRUE(r.ok());
  const double T = spec.duration_s;
  for (const auto& p : *r) {
    EXPECT_LE(p.alpha, 0.0) << "tau " << p.tau;
    EXPECT_GE(p.alpha, -2.0) << "tau " << p.tau;
    EXPECT_LT(p.edf, 1.5 * T / p.tau + 2.0) << "tau " << p.tau;
    EXPECT_LT(p.dev_lo, p.dev);
    EXPECT_GT(p.dev_hi, p.dev);
  }
  EXPECT_EQ(r->front().alpha, 0.0);  // white rate noise at 10 ms
}

// Greenhall-Riley switch from the exact basic sum (J <= 100) to the tables (Table 1 modified,
// Table 2 unmodified): the EDF must run on smoothly across the switch (~ M/m, a few % per step).
TEST(StatNumerics, EdfContinuousAcrossTableSwitch) {
  const std::int64_t n = 200000;
  for (int alpha : {0, -1, -2}) {
    for (bool modified : {false, true}) {
      for (int d : {2, 3}) {
        const std::int64_t last_sum = 100 / (d + 1);  // J = (d+1) m <= 100 uses the basic sum
        const double a = edfGreenhallRiley(alpha, d, last_sum, n, true, modified);
        const double b = edfGreenhallRiley(alpha, d, last_sum + 1, n, true, modified);
        ASSERT_TRUE(std::isfinite(a) && std::isfinite(b)) << alpha << " " << modified << " " << d;
        const double expected = static_cast<double>(last_sum) / static_cast<double>(last_sum + 1);
        EXPECT_NEAR((b / a) / expected, 1.0, 0.06) << "alpha " << alpha << (modified ? " mod" : " unmod") << " d " << d
                                                   << ": " << a << " -> " << b;
      }
    }
  }
}

// MDEV's blocked sliding window (double inside a block, compensated between blocks) against a
// long-double sliding window, on a 1 g offset log and a random walk.
TEST(StatNumerics, MdevMatchesLongDoubleWindow) {
  for (int kind = 0; kind < 2; ++kind) {
    auto y = white(150000, 60 + kind, 1e-7);
    if (kind == 1) y = randomWalk(y);
    for (auto& v : y) v += 9.80665;
    auto r = computeStatistic(y, DataKind::Rate, 0.01, opts(Statistic::Mdev, TauGridKind::Many, 0.0));
    ASSERT_TRUE(r.ok());
    std::vector<double> x;
    detail::buildPhase(y, DataKind::Rate, 0.01, x);
    const auto n = static_cast<std::int64_t>(x.size());
    for (const auto& p : *r) {
      const std::int64_t m = p.m;
      auto d2 = [&](std::int64_t i) { return static_cast<long double>(x[i + 2 * m]) - 2.0L * x[i + m] + x[i]; };
      long double w = 0.0L, sum = 0.0L;
      for (std::int64_t i = 0; i < m; ++i) w += d2(i);
      const std::int64_t terms = n - 3 * m + 1;
      for (std::int64_t j = 0; j < terms; ++j) {
        sum += w * w;
        if (j + 1 < terms) w += d2(j + m) - d2(j);
      }
      ASSERT_EQ(p.n, terms);
      const double ref = std::sqrt(static_cast<double>(sum / (2.0L * terms * m * m * m * m * 0.01L * 0.01L)));
      EXPECT_NEAR(p.dev / ref, 1.0, 1e-9) << (kind ? "random walk" : "white") << " m=" << m;
    }
  }
}

// A constant rate: every statistic is exactly zero (not rounding noise), with a warning, also on
// the all-tau path; one changed sample makes it non-zero again.
TEST(StatNumerics, ConstantSignalGivesZeros) {
  std::vector<double> y(100000, 9.80665);
  const Statistic stats[] = {Statistic::Adev, Statistic::Oadev, Statistic::Mdev, Statistic::Totdev};
  auto r = computeStatistics(y, DataKind::Rate, 0.01, stats, opts(Statistic::Oadev, TauGridKind::Octave));
  ASSERT_TRUE(r.ok());
  for (const auto& c : *r) {
    ASSERT_FALSE(c.points.empty());
    EXPECT_FALSE(c.warnings.empty());
    for (const auto& p : c.points) {
      EXPECT_EQ(p.dev, 0.0);
      EXPECT_TRUE(std::isnan(p.dev_lo));
    }
  }
  auto all = computeStatistic(y, DataKind::Rate, 0.01, opts(Statistic::Oadev, TauGridKind::All, 0.0));
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->size(), 50000u);
  y[500] += 1e-6;
  auto one = computeStatistic(y, DataKind::Rate, 0.01, opts(Statistic::Oadev, TauGridKind::Octave));
  ASSERT_TRUE(one.ok());
  EXPECT_GT(one->front().dev, 0.0);
}

// Grid kind names are what parseTauGrid reads back (projects store them).
TEST(StatNumerics, TauGridKindNamesRoundTrip) {
  for (TauGridKind k : {TauGridKind::Octave, TauGridKind::Decade, TauGridKind::Decade125, TauGridKind::Many, TauGridKind::All}) {
    auto g = parseTauGrid(tauGridKindName(k));
    ASSERT_TRUE(g.has_value()) << tauGridKindName(k);
    EXPECT_EQ(g->kind, k);
  }
  EXPECT_EQ(tauGridKindName(TauGridKind::Explicit), "explicit");
}

// The OADEV numerator's vector loop (AVX2, when the processor has it) is bit-identical to the
// portable one over every alignment, tail length and averaging factor tried, on a random walk
// with a large offset; and both equal the direct sum to 1e-13.
// Several taus in one loop (the all-tau blocks of OADEV): each factor's sum is bit for bit the
// portable single sum, for groups of 1-4 factors, ranges that start off a block and end in a
// tail, and factors far apart and next to each other.
TEST(StatNumerics, OadevGroupSumsAreBitIdenticalToPortable) {
  const std::int64_t n = 200003;
  std::vector<double> x(static_cast<std::size_t>(n));
  std::uint64_t s = 7;
  double acc = -5e2;
  for (auto& v : x) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    acc += static_cast<double>(static_cast<std::int64_t>(s >> 11) - (std::int64_t{1} << 52)) * 1e-16;
    v = acc;
  }
  const std::vector<std::vector<std::int64_t>> groups = {
      {5}, {1, 2}, {3, 4, 5}, {1000, 1170, 1369, 1602}, {65536, 7, 4097}, {33000, 33001, 40000, 1}};
  for (const auto& ms : groups) {
    std::int64_t top = 0;
    for (auto m : ms) top = std::max(top, m);
    const std::int64_t terms = n - 2 * top;
    for (std::int64_t b : {std::int64_t{0}, std::int64_t{3}, std::int64_t{4095}, std::int64_t{16384}}) {
      for (std::int64_t e : {terms, terms - 1, terms - 7, b + 4100, b + 3, b + 1}) {
        if (e <= b || e > terms) continue;
        long double sums[detail::kOadevGroup];
        detail::oadevGroupSums(x.data(), n, ms.data(), static_cast<int>(ms.size()), b, e, sums);
        for (std::size_t k = 0; k < ms.size(); ++k) {
          const long double port = detail::partialSumPortable(detail::SumKind::Oadev, x.data(), n, ms[k], b, e);
          ASSERT_EQ(std::memcmp(&sums[k], &port, 10), 0) << "m " << ms[k] << " of " << ms.size() << " [" << b << ", " << e << ")";
        }
      }
    }
  }
}

TEST(StatNumerics, OadevVectorSumIsBitIdenticalToPortable) {
  const std::int64_t n = 300007;
  std::vector<double> x(static_cast<std::size_t>(n));
  std::uint64_t s = 99;
  double acc = 1e3;
  for (auto& v : x) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    acc += static_cast<double>(static_cast<std::int64_t>(s >> 11) - (std::int64_t{1} << 52)) * 1e-16;
    v = acc;
  }
  for (std::int64_t m : {1, 2, 3, 7, 64, 1000, 4097, 65536, 100003}) {
    const std::int64_t terms = n - 2 * m;
    for (std::int64_t b : {std::int64_t{0}, std::int64_t{1}, std::int64_t{3}, std::int64_t{4095}}) {
      for (std::int64_t e : {terms, terms - 1, terms - 5, b + 4100, b + 3}) {
        if (e <= b || e > terms) continue;
        const long double fast = detail::partialSum(detail::SumKind::Oadev, x.data(), n, m, b, e);
        const long double port = detail::partialSumPortable(detail::SumKind::Oadev, x.data(), n, m, b, e);
        ASSERT_EQ(std::memcmp(&fast, &port, 10), 0) << "m " << m << " [" << b << ", " << e << ")";
      }
    }
    long double direct = 0.0L;
    for (std::int64_t j = 0; j < terms; ++j) {
      const long double t = static_cast<long double>(x[static_cast<std::size_t>(j + 2 * m)]) -
                            2.0L * x[static_cast<std::size_t>(j + m)] + x[static_cast<std::size_t>(j)];
      direct += t * t;
    }
    const long double fast = detail::partialSum(detail::SumKind::Oadev, x.data(), n, m, 0, terms);
    EXPECT_LE(std::abs(static_cast<double>((fast - direct) / direct)), 1e-13) << "m " << m;
  }
}

// threads = 1 keeps the first touch of a big phase buffer on this thread; the phase is the same.
TEST(StatNumerics, PhaseBuildIsTheSameOnOneThread) {
  const std::size_t n = 2200000;  // 17.6 MB of phase: a second thread would touch half of it
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = std::sin(0.001 * static_cast<double>(i)) + 1e-3 * static_cast<double>(i % 7);
  std::vector<double> one(n + 1), two(n + 1);
  ASSERT_TRUE(detail::buildPhaseInto(y, DataKind::Rate, 0.01, one, nullptr, 1));
  ASSERT_TRUE(detail::buildPhaseInto(y, DataKind::Rate, 0.01, two, nullptr, 2));
  ASSERT_EQ(one, two);
}

// The blocked phase (each block integrated from its own start value, on any number of
// threads) is the same for every thread count and, up to a linear phase (the mean increment
// rounds differently; no statistic sees a linear phase), as close to a quad-precision
// integration as one long double running sum over the whole series (the old, single-threaded
// definition) is, to a factor 2, for each data kind.
TEST(StatNumerics, BlockedPhaseMatchesOneRunningSum) {
  const std::size_t n = 1500001;  // 22.9 blocks of 2^16: several per worker, a short last one
  std::vector<double> y(n);
  std::uint64_t state = 12345;
  for (std::size_t i = 0; i < n; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    y[i] = 9.80665 + 1e-3 * (static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5) + 1e-9 * static_cast<double>(i);
  }
  for (DataKind kind : {DataKind::Rate, DataKind::Increment, DataKind::Phase}) {
    const double tau0 = 0.001;
    const std::int64_t np = phasePointCount(kind, static_cast<std::int64_t>(n));
    const auto steps = static_cast<std::size_t>(np - 1);
    auto inc = [&](std::size_t i) -> __float128 {
      if (kind == DataKind::Rate) return static_cast<__float128>(tau0) * y[i];
      if (kind == DataKind::Increment) return y[i];
      return static_cast<__float128>(y[i + 1]) - y[i];
    };
    __float128 total = 0;
    long double total_ld = 0.0L;
    for (std::size_t i = 0; i < steps; ++i) {
      total += inc(i);
      total_ld += static_cast<long double>(inc(i));
    }
    const __float128 mean = total / static_cast<__float128>(steps);
    const long double mean_ld = total_ld / static_cast<long double>(steps);
    std::vector<__float128> exact(steps + 1, 0);
    std::vector<double> old(steps + 1, 0.0);
    __float128 acc = 0;
    long double acc_ld = 0.0L;
    double scale = 0.0;
    for (std::size_t i = 0; i < steps; ++i) {
      acc += inc(i) - mean;
      acc_ld += static_cast<long double>(inc(i)) - mean_ld;
      exact[i + 1] = acc;
      old[i + 1] = static_cast<double>(acc_ld);
      scale = std::max(scale, std::abs(static_cast<double>(acc)));
    }
    std::vector<double> one(steps + 1);
    ASSERT_TRUE(detail::buildPhaseInto(y, kind, tau0, one, nullptr, 1));
    for (int threads : {2, 3, 8}) {
      std::vector<double> many(steps + 1);
      ASSERT_TRUE(detail::buildPhaseInto(y, kind, tau0, many, nullptr, threads));
      ASSERT_EQ(one, many) << "threads " << threads;
    }
    // The largest deviation from the exact phase once the line through the end points is removed.
    auto error = [&](const std::vector<double>& x) {
      const double slope = static_cast<double>((static_cast<__float128>(x.back()) - exact.back()) / steps);
      double worst = 0.0;
      for (std::size_t i = 0; i <= steps; ++i)
        worst = std::max(worst, std::abs(static_cast<double>(static_cast<__float128>(x[i]) - exact[i]) - slope * static_cast<double>(i)));
      return worst;
    };
    const double blocked = error(one), running = error(old);
    EXPECT_EQ(one[0], 0.0);
    EXPECT_LE(blocked, 2.0 * running + 2.0 * std::numeric_limits<double>::epsilon() * scale) << "kind " << static_cast<int>(kind);
    EXPECT_LE(blocked, 1e-13 * scale) << "kind " << static_cast<int>(kind);
  }
}

TEST(StatNumerics, BlockedPhaseBuildCancels) {
  std::vector<double> y(std::size_t{1} << 22, 1.0);
  std::vector<double> x(y.size() + 1);
  detail::ProgressScope scope([](double) { return false; });
  EXPECT_FALSE(detail::buildPhaseInto(y, DataKind::Rate, 1.0, x, &scope, 2));
}

// The whole-series scans of a long series run on workers: the first non-finite sample is still
// the one named, and a constant rate still gives exact zeros.
TEST(StatNumerics, LongSeriesScansOnWorkers) {
  std::vector<double> y((std::size_t{1} << 22) + 3, 9.80665);
  StatOptions o = opts(Statistic::Oadev, TauGridKind::Octave, 0.0);
  o.threads = 2;
  auto zero = computeStatistic(y, DataKind::Rate, 0.001, o);
  ASSERT_TRUE(zero.ok());
  for (const auto& p : *zero) EXPECT_EQ(p.dev, 0.0);
  y[4000000] = std::numeric_limits<double>::infinity();
  y[3000000] = std::numeric_limits<double>::quiet_NaN();  // in the second worker's range: still the first
  for (int threads : {1, 2, 3}) {
    o.threads = threads;
    auto r = computeStatistic(y, DataKind::Rate, 0.001, o);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("sample 3000001 is not finite"), std::string::npos) << r.error().message;
  }
}

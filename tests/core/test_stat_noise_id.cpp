// Lag-1 noise identification on signals whose trend matters, against a literal implementation
// of the published algorithm (W. J. Riley & C. A. Greenhall, "Power law noise identification
// using the lag 1 autocorrelation", EFTF 2004; NIST SP 1065 5.6), with phase and frequency input.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "allanite/confidence.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"
#include "stat_engine.hpp"

using namespace allanite;

namespace {

std::vector<double> normals(std::int64_t n, std::uint64_t seed) {
  std::vector<double> v(static_cast<std::size_t>(n));
  NormalGenerator g(seed, 7);
  g.fill(v);
  return v;
}

// Least-squares residual of a polynomial of degree `deg` by Gram-Schmidt on 1, t, t^2 (long
// double): a different route from the library's normal equations.
std::vector<double> refDetrend(const std::vector<double>& v, int deg) {
  const std::size_t n = v.size();
  std::vector<std::vector<long double>> basis;
  for (int k = 0; k <= deg; ++k) {
    std::vector<long double> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = std::pow(static_cast<long double>(i) - (n - 1) / 2.0L, k);
    for (const auto& q : basis) {
      long double dot = 0.0L;
      for (std::size_t i = 0; i < n; ++i) dot += b[i] * q[i];
      for (std::size_t i = 0; i < n; ++i) b[i] -= dot * q[i];
    }
    long double norm = 0.0L;
    for (auto e : b) norm += e * e;
    norm = std::sqrt(norm);
    for (auto& e : b) e /= norm;
    basis.push_back(std::move(b));
  }
  std::vector<long double> r(v.begin(), v.end());
  for (const auto& q : basis) {
    long double dot = 0.0L;
    for (std::size_t i = 0; i < n; ++i) dot += r[i] * q[i];
    for (std::size_t i = 0; i < n; ++i) r[i] -= dot * q[i];
  }
  return {r.begin(), r.end()};
}

double refLag1(const std::vector<double>& v) {
  long double mean = 0.0L;
  for (double e : v) mean += e;
  mean /= static_cast<long double>(v.size());
  long double num = 0.0L, den = 0.0L;
  for (std::size_t i = 0; i < v.size(); ++i) {
    den += (v[i] - mean) * (v[i] - mean);
    if (i + 1 < v.size()) num += (v[i] - mean) * (v[i + 1] - mean);
  }
  return static_cast<double>(num / den);
}

// The published algorithm on the data as given: phase decimated by m, a quadratic removed;
// frequency averaged over m (whole blocks), a line removed; differenced while
// delta = r1/(1 + r1) >= 0.25 and d < dmax; alpha = -round(2 delta) - 2d (+2 for phase).
// -99 when fewer than 30 points remain (the method does not apply).
int publishedAlpha(const std::vector<double>& data, bool phase, std::int64_t m, int dmax, bool detrend = true) {
  std::vector<double> v;
  if (phase) {
    for (std::size_t i = 0; i < data.size(); i += static_cast<std::size_t>(m)) v.push_back(data[i]);
  } else {
    for (std::size_t b = 0; b + static_cast<std::size_t>(m) <= data.size(); b += static_cast<std::size_t>(m)) {
      long double s = 0.0L;
      for (std::int64_t k = 0; k < m; ++k) s += data[b + static_cast<std::size_t>(k)];
      v.push_back(static_cast<double>(s / m));
    }
  }
  if (v.size() < 30) return -99;
  if (detrend) v = refDetrend(v, phase ? 2 : 1);
  for (int d = 0;; ++d) {
    const double r1 = refLag1(v);
    const double delta = r1 / (1.0 + r1);
    if (delta < 0.25 || d >= dmax) {
      const int alpha = static_cast<int>(-std::lround(2.0 * delta)) - 2 * d + (phase ? 2 : 0);
      return std::clamp(alpha, 2 - 2 * dmax, 2);
    }
    std::vector<double> diff(v.size() - 1);
    for (std::size_t i = 0; i + 1 < v.size(); ++i) diff[i] = v[i + 1] - v[i];
    v = std::move(diff);
  }
}

struct Signal {
  std::string name;
  std::vector<double> phase;  // x_i, s (tau0 = 1 s)
  int truth;                  // alpha of the noise under the trend
};

std::vector<double> frequencyOf(const std::vector<double>& x) {
  std::vector<double> y(x.size() - 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) y[i] = x[i + 1] - x[i];
  return y;
}

// White PM plus a frequency offset and a drift; flicker PM with drift; white FM with a linear
// frequency drift. Each trend is far above the noise over the record.
std::vector<Signal> trendSignals() {
  const std::int64_t n = 16384;
  std::vector<Signal> out;
  {
    auto w = normals(n, 31);
    std::vector<double> x(w.size());
    for (std::int64_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i);
      x[i] = 1e-9 * w[i] + 1e-8 * t + 0.5 * 1e-13 * t * t;
    }
    out.push_back({"white PM + offset + drift", x, 2});
  }
  {
    auto w = normals(n, 32);
    kasdinFilter(1.0, w);  // phase PSD ~ 1/f: flicker PM
    std::vector<double> x(w.size());
    for (std::int64_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i);
      x[i] = 1e-9 * w[i] + 0.5 * 1e-13 * t * t;
    }
    out.push_back({"flicker PM + drift", x, 1});
  }
  {
    auto w = normals(n, 33);
    std::vector<double> x{0.0};
    long double acc = 0.0L;
    for (std::int64_t i = 0; i < n; ++i) x.push_back(static_cast<double>(acc += 1e-9 * w[i] + 1e-12 * i));
    out.push_back({"white FM + linear frequency drift", x, 0});
  }
  return out;
}

std::vector<std::int64_t> octaves(std::int64_t m_max) {
  std::vector<std::int64_t> ms;
  for (std::int64_t m = 1; m <= m_max; m *= 2) ms.push_back(m);
  return ms;
}

}  // namespace

// identifyNoise (phase and frequency branches) gives what the published algorithm gives at
// every averaging factor where the lag-1 method applies, and that is the true noise type.
TEST(StatNoiseId, TrendSignalsMatchPublishedAlgorithm) {
  for (const auto& s : trendSignals()) {
    const auto y = frequencyOf(s.phase);
    std::vector<double> x;
    detail::buildPhase(s.phase, DataKind::Phase, 1.0, x);
    NoiseIdWorkspace ws;
    for (bool phase : {true, false}) {
      const NoiseIdInput input = phase ? NoiseIdInput::Phase : NoiseIdInput::Frequency;
      int checked = 0;
      for (int dmax : {2, 3}) {
        for (std::int64_t m : octaves(static_cast<std::int64_t>(x.size()) / 3)) {
          const int ref = publishedAlpha(phase ? s.phase : y, phase, m, dmax);
          const auto id = identifyNoise(x, m, dmax, &ws, input);
          const std::string where = s.name + (phase ? " phase" : " frequency") + " m=" + std::to_string(m) +
                                    " dmax=" + std::to_string(dmax);
          if (ref == -99) {  // below 30 points: the B1 fallback
            EXPECT_LT(noiseIdPoints(static_cast<std::int64_t>(x.size()), m, input), kLag1MinPoints) << where;
            if (id) {
              EXPECT_TRUE(id->by_b1) << where;
            }
            continue;
          }
          ASSERT_TRUE(id.has_value()) << where;
          EXPECT_FALSE(id->by_b1) << where;
          EXPECT_EQ(id->alpha, ref) << where;
          // The true type where enough points resolve it (flicker PM from a few hundred
          // detrended points reads as white PM, for the published algorithm as well).
          const std::int64_t points = noiseIdPoints(static_cast<std::int64_t>(x.size()), m, input);
          if (points >= (s.truth == 1 ? 512 : 64)) {
            EXPECT_EQ(id->alpha, s.truth) << where;
          }
          ++checked;
        }
      }
      EXPECT_GE(checked, 16) << s.name;
    }
  }
}

// Through computeStatistic: phase input is identified as phase, rate input as frequency, at
// every m of the octave grid the lag-1 method covers.
TEST(StatNoiseId, EngineUsesPublishedBranchPerInputKind) {
  for (const auto& s : trendSignals()) {
    const auto y = frequencyOf(s.phase);
    for (Statistic stat : {Statistic::Oadev, Statistic::Mdev, Statistic::Ohdev, Statistic::Totdev}) {
      StatOptions o;
      o.stat = stat;
      o.grid.kind = TauGridKind::Octave;
      for (bool phase : {true, false}) {
        auto r = phase ? computeStatistic(s.phase, DataKind::Phase, 1.0, o) : computeStatistic(y, DataKind::Rate, 1.0, o);
        ASSERT_TRUE(r.ok());
        for (const auto& p : *r) {
          const int ref = publishedAlpha(phase ? s.phase : y, phase, p.m, noiseIdMaxDifferences(stat));
          if (ref == -99) continue;
          EXPECT_EQ(p.alpha, ref) << s.name << " " << statisticName(stat) << (phase ? " phase" : " rate") << " m=" << p.m;
        }
      }
    }
  }
}

// Why the detrending is there: without it the drift reads as red noise at long averaging
// factors (the published algorithm without its first step gets it wrong too).
TEST(StatNoiseId, WithoutDetrendingTheDriftMisleads) {
  const auto sigs = trendSignals();
  const auto& s = sigs[0];  // white PM + offset + drift
  std::vector<double> x;
  detail::buildPhase(s.phase, DataKind::Phase, 1.0, x);
  int wrong = 0;
  for (std::int64_t m : octaves(static_cast<std::int64_t>(x.size()) / 30)) {
    const auto raw = identifyNoise(x, m, 2, nullptr, NoiseIdInput::Phase, false);
    ASSERT_TRUE(raw.has_value());
    EXPECT_EQ(raw->alpha, publishedAlpha(s.phase, true, m, 2, false)) << m;
    if (raw->alpha != 2) ++wrong;
  }
  EXPECT_GE(wrong, 3);
}

// SP 1065 has TOTVAR EDFs for FM only; for white and flicker PM the TOTDEV EDF is the
// overlapping-ADEV EDF (Stable32's choice); the FM cases follow Table 7.
TEST(StatNoiseId, TotdevEdfForPmIsOverlappingAdevEdf) {
  const std::int64_t n = 100001;
  for (int alpha : {2, 1}) {
    for (std::int64_t m : {1, 2, 10, 100, 1024, 4096, 30000}) {
      const double oadev = edfFor(Statistic::Oadev, alpha, m, n);
      ASSERT_TRUE(std::isfinite(oadev)) << alpha << " " << m;
      EXPECT_DOUBLE_EQ(edfFor(Statistic::Totdev, alpha, m, n), oadev) << alpha << " " << m;
    }
  }
  // FM: b T/tau - c (Table 7) where that exceeds the overlapping-ADEV EDF.
  const struct {
    int alpha;
    double b, c;
  } fm[] = {{0, 1.50, 0.0}, {-1, 1.17, 0.22}, {-2, 0.93, 0.36}};
  for (const auto& f : fm) {
    for (std::int64_t m : {2, 16, 1024, 4096}) {
      const double table = f.b * static_cast<double>(n - 1) / static_cast<double>(m) - f.c;
      const double oadev = edfFor(Statistic::Oadev, f.alpha, m, n);
      EXPECT_NEAR(edfFor(Statistic::Totdev, f.alpha, m, n), std::max(table, oadev), 1e-9 * table) << f.alpha << " " << m;
    }
  }
}

// On long series the lag-1 loops (decimation, detrending, the autocorrelation, the differences)
// run on several workers, each block's partial sums added in block order: every identification
// is the same bit for bit as on one thread, for both input kinds, with and without differencing
// (white FM needs none; random-walk FM needs one difference, and a second for HDEV's dmax = 3).
TEST(StatNoiseId, WorkersGiveTheSameIdentificationBitForBit) {
  const std::int64_t n = (std::int64_t{1} << 21) + 12345;  // worker ranges that are not whole blocks
  const std::vector<double> white = normals(n, 11);
  std::vector<double> walk(white.size());
  double level = 0.0;
  for (std::size_t i = 0; i < white.size(); ++i) walk[i] = level += white[i];
  const std::vector<double>* series[] = {&white, &walk};
  int differenced = 0;
  for (const std::vector<double>* y : series) {
    std::vector<double> x;
    detail::buildPhase(*y, DataKind::Rate, 0.01, x);
    for (NoiseIdInput input : {NoiseIdInput::Frequency, NoiseIdInput::Phase}) {
      for (std::int64_t m : {std::int64_t{1}, std::int64_t{2}, std::int64_t{3}}) {
        for (int dmax : {2, 3}) {
          NoiseIdWorkspace one;
          const auto a = identifyNoise(x, m, dmax, &one, input);
          ASSERT_TRUE(a.has_value());
          differenced += a->d > 0 ? 1 : 0;
          for (int threads : {2, 3}) {
            NoiseIdWorkspace many;
            many.threads = threads;
            const auto b = identifyNoise(x, m, dmax, &many, input);
            ASSERT_TRUE(b.has_value());
            EXPECT_EQ(a->alpha, b->alpha);
            EXPECT_EQ(a->d, b->d);
            EXPECT_EQ(std::memcmp(&a->rho, &b->rho, sizeof(double)), 0) << "m " << m << " threads " << threads;
            EXPECT_EQ(std::memcmp(&a->alpha_estimate, &b->alpha_estimate, sizeof(double)), 0);
          }
        }
      }
    }
  }
  EXPECT_GT(differenced, 0);  // the differencing loop was run
}

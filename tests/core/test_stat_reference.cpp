// The statistics engine against the published NBS14 reference values (NIST SP 1065, Riley 2008, Tables 30-31).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "allanite/confidence.hpp"
#include "allanite/statistics.hpp"

using namespace allanite;

namespace {

const std::vector<double> kNbs14Rate = {892, 809, 823, 798, 671, 644, 883, 903, 677};

std::vector<double> runningSum(const std::vector<double>& y, double tau0) {
  std::vector<double> x{0.0};
  long double acc = 0.0L;
  for (double v : y) {
    acc += static_cast<long double>(v) * tau0;
    x.push_back(static_cast<double>(acc));
  }
  return x;
}

// The 1000-point set: n_{i+1} = 16807 n_i mod (2^31 - 1), n_0 = 1234567890, y_i = n_i / (2^31 - 1).
std::vector<double> nbs1000() {
  std::vector<double> y;
  std::uint64_t n = 1234567890;
  for (int i = 0; i < 1000; ++i) {
    y.push_back(static_cast<double>(n) / 2147483647.0);
    n = (16807 * n) % 2147483647ULL;
  }
  return y;
}

StatOptions explicitTaus(Statistic s, std::vector<double> taus) {
  StatOptions o;
  o.stat = s;
  o.grid.kind = TauGridKind::Explicit;
  o.grid.taus = std::move(taus);
  o.ci_level = 0.0;
  return o;
}

void expectRel(double got, double want, double tol, const std::string& what) {
  EXPECT_NEAR(got / want, 1.0, tol) << what << ": got " << got << ", want " << want;
}

struct Case {
  Statistic stat;
  std::vector<double> devs;
};

}  // namespace

TEST(StatReference, LcgCheckValues) {
  std::uint64_t n = 1234567890;
  n = (16807 * n) % 2147483647ULL;
  EXPECT_EQ(n, 395529916u);
  n = (16807 * n) % 2147483647ULL;
  EXPECT_EQ(n, 1209410747u);
  n = (16807 * n) % 2147483647ULL;
  EXPECT_EQ(n, 633705974u);
}

TEST(StatReference, Nbs14TenPointAllStatisticsRateAndPhase) {
  const std::vector<Case> cases = {
      {Statistic::Adev, {91.22945, 115.8082}},  {Statistic::Oadev, {91.22945, 85.95287}},
      {Statistic::Mdev, {91.22945, 74.78849}},  {Statistic::Tdev, {52.67135, 86.35831}},
      {Statistic::Hdev, {70.80608, 116.7980}},  {Statistic::Ohdev, {70.80607, 85.61487}},
      {Statistic::Totdev, {91.22945, 93.90379}},
  };
  const auto phase = runningSum(kNbs14Rate, 1.0);
  for (const auto& c : cases) {
    for (DataKind kind : {DataKind::Rate, DataKind::Phase, DataKind::Increment}) {
      const auto& data = kind == DataKind::Phase ? phase : kNbs14Rate;
      auto r = computeStatistic(data, kind, 1.0, explicitTaus(c.stat, {1, 2}));
      ASSERT_TRUE(r.ok()) << r.error().message;
      ASSERT_EQ(r->size(), 2u);
      for (int k = 0; k < 2; ++k) {
        EXPECT_EQ((*r)[k].m, k + 1);
        EXPECT_DOUBLE_EQ((*r)[k].tau, k + 1.0);
        expectRel((*r)[k].dev, c.devs[k], 1e-6,
                  std::string(statisticName(c.stat)) + " " + std::string(dataKindName(kind)) + " tau " +
                      std::to_string(k + 1));
      }
    }
  }
}

TEST(StatReference, Nbs1000AllStatisticsRateAndPhase) {
  const std::vector<Case> cases = {
      {Statistic::Adev, {2.922319e-01, 9.965736e-02, 3.897804e-02}},
      {Statistic::Oadev, {2.922319e-01, 9.159953e-02, 3.241343e-02}},
      {Statistic::Mdev, {2.922319e-01, 6.172376e-02, 2.170921e-02}},
      {Statistic::Tdev, {1.687202e-01, 3.563623e-01, 1.253382e+00}},
      {Statistic::Hdev, {2.943883e-01, 1.052754e-01, 3.910860e-02}},
      {Statistic::Ohdev, {2.943883e-01, 9.581083e-02, 3.237638e-02}},
      {Statistic::Totdev, {2.922319e-01, 9.134743e-02, 3.406530e-02}},
  };
  const std::map<Statistic, std::vector<std::int64_t>> terms = {
      {Statistic::Oadev, {999, 981, 801}}, {Statistic::Mdev, {999, 972, 702}}, {Statistic::Ohdev, {998, 971, 701}}};
  const auto y = nbs1000();
  const auto phase = runningSum(y, 1.0);
  for (const auto& c : cases) {
    for (DataKind kind : {DataKind::Rate, DataKind::Phase}) {
      const auto& data = kind == DataKind::Phase ? phase : y;
      auto r = computeStatistic(data, kind, 1.0, explicitTaus(c.stat, {1, 10, 100}));
      ASSERT_TRUE(r.ok()) << r.error().message;
      ASSERT_EQ(r->size(), 3u);
      for (int k = 0; k < 3; ++k) {
        expectRel((*r)[k].dev, c.devs[k], 1e-6,
                  std::string(statisticName(c.stat)) + " " + std::string(dataKindName(kind)) + " point " +
                      std::to_string(k));
        if (terms.count(c.stat)) {
          EXPECT_EQ((*r)[k].n, terms.at(c.stat)[k]) << statisticName(c.stat);
        }
      }
    }
  }
}

TEST(StatReference, Nbs1000OneSigmaIntervalWhiteFm) {
  const auto y = nbs1000();
  // Stable32 convention: alpha = 0 (white FM), 68.3 %, Greenhall-Riley EDF.
  const double dev = 2.922319e-01;
  const double edf = edfFor(Statistic::Oadev, 0, 1, 1001);
  const DevInterval iv = chiSquareInterval(dev, edf, 0.683);
  EXPECT_NEAR(iv.lo / 2.8515e-01, 1.0, 1e-3);
  EXPECT_NEAR(iv.hi / 2.9987e-01, 1.0, 1e-3);

  // The full path identifies white FM itself and gives the same interval.
  StatOptions o = explicitTaus(Statistic::Oadev, {1});
  o.ci_level = 0.683;
  auto r = computeStatistic(y, DataKind::Rate, 1.0, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ((*r)[0].alpha, 0.0);
  EXPECT_NEAR((*r)[0].edf / edf, 1.0, 1e-12);
  EXPECT_NEAR((*r)[0].dev_lo / 2.8515e-01, 1.0, 1e-3);
  EXPECT_NEAR((*r)[0].dev_hi / 2.9987e-01, 1.0, 1e-3);
}

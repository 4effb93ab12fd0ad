// The importer's spike / kurtosis QA and --spikes keep|remove|split, through importBuffer.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "allanite/import.hpp"
#include "allanite/robust_allan.hpp"
#include "allanite/simulate.hpp"
#include "allanite/statistics.hpp"
#include "robust_fixtures.hpp"

using namespace allanite;

namespace {

constexpr std::int64_t kHeaderLines = 2;  // a comment line and the header: sample i is on line i + 3

std::vector<double> clean(std::uint64_t seed) { return robust_fixtures::colouredNoise(1000.0, seed); }

std::string csv(const std::vector<double>& x, const std::vector<double>& y) {
  std::string out = "# simulated gyro\nx,y\n";
  char buf[64];
  for (std::size_t i = 0; i < x.size(); ++i) {
    auto r = std::to_chars(buf, buf + sizeof buf, x[i]);
    out.append(buf, r.ptr);
    out += ',';
    r = std::to_chars(buf, buf + sizeof buf, y[i]);
    out.append(buf, r.ptr);
    out += '\n';
  }
  return out;
}

ImportOptions options(SpikePolicy policy) {
  ImportOptions o;
  o.rate_hz = 100.0;
  o.spikes.policy = policy;
  return o;
}

const ImportWarning* findWarning(const ImportSummary& s, const std::string& code, const std::string& axis) {
  for (const auto& w : s.warnings)
    if (warningCodeName(w.code) == code && w.message.find("axis '" + axis + "'") != std::string::npos) return &w;
  return nullptr;
}

struct Spiked {
  std::vector<double> x_clean, x, y;
  std::vector<std::int64_t> at;  // sample indices of the spikes in x
};

Spiked spiked() {
  Spiked s;
  s.x_clean = clean(21);
  s.y = clean(22);
  s.x = s.x_clean;
  s.at = {1234, 5000, 5001, 33333, 77777, 99990};
  const double size[] = {30, -25, 28, -40, 18, 35};
  for (std::size_t i = 0; i < s.at.size(); ++i) s.x[static_cast<std::size_t>(s.at[i])] += size[i];
  return s;
}

}  // namespace

TEST(ImportSpikes, KeepWarnsWithExactCountsAndLines) {
  const Spiked d = spiked();
  auto r = importBuffer(csv(d.x, d.y), "gyro.csv", options(SpikePolicy::Keep));
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const ImportSummary& s = r->summary;
  ASSERT_EQ(s.signal_shape.size(), 2u);
  EXPECT_EQ(s.signal_shape[0].axis, "x");
  EXPECT_EQ(s.signal_shape[0].spikes, 6);
  std::vector<std::int64_t> lines;
  for (auto i : d.at) lines.push_back(i + kHeaderLines + 1);
  EXPECT_EQ(s.signal_shape[0].spike_lines, lines);
  EXPECT_EQ(s.signal_shape[1].spikes, 0);
  const ImportWarning* w = findWarning(s, "spikes", "x");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->line, lines.front());
  EXPECT_NE(w->message.find("6 spike(s)"), std::string::npos) << w->message;
  EXPECT_NE(w->message.find("1237, 5003, 5004, 33336"), std::string::npos) << w->message;
  EXPECT_EQ(findWarning(s, "spikes", "y"), nullptr);
  EXPECT_EQ(findWarning(s, "kurtosis", "x"), nullptr);  // spikes aside, the noise is Gaussian
  EXPECT_TRUE(s.spike_changes.empty());
  // Keep means kept: the data are as read.
  ASSERT_EQ(r->runs.size(), 1u);
  EXPECT_EQ(r->runs[0].axes[0].data[1234], d.x[1234]);
}

TEST(ImportSpikes, RemoveRestoresTheCleanCurveAndListsEverySample) {
  const Spiked d = spiked();
  auto r = importBuffer(csv(d.x, d.y), "gyro.csv", options(SpikePolicy::Remove));
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const ImportSummary& s = r->summary;
  ASSERT_EQ(s.spike_changes.size(), d.at.size());
  for (std::size_t i = 0; i < d.at.size(); ++i) {
    EXPECT_EQ(s.spike_changes[i].axis, "x");
    EXPECT_EQ(s.spike_changes[i].line, d.at[i] + kHeaderLines + 1);
    EXPECT_EQ(s.spike_changes[i].old_value, d.x[static_cast<std::size_t>(d.at[i])]);
    EXPECT_EQ(r->runs[0].axes[0].data[static_cast<std::size_t>(d.at[i])], s.spike_changes[i].new_value);
  }
  // Every other sample is untouched.
  std::int64_t changed = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) changed += r->runs[0].axes[0].data[i] != d.x[i];
  EXPECT_EQ(changed, 6);
  const ImportWarning* w = findWarning(s, "spikes", "x");
  ASSERT_NE(w, nullptr);
  EXPECT_NE(w->message.find("replaced"), std::string::npos);
  // The clean curve lies inside the intervals of the cleaned one (and the spiked one does not).
  StatOptions o;
  o.ci_level = 0.95;
  o.threads = 1;
  auto want = computeStatistic(d.x_clean, DataKind::Rate, 0.01, o);
  auto got = computeStatistic(r->runs[0].axes[0], o);
  auto raw = computeStatistic(d.x, DataKind::Rate, 0.01, o);
  ASSERT_TRUE(want.ok() && got.ok() && raw.ok());
  for (std::size_t i = 0; i < want->size(); ++i) {
    EXPECT_GE((*want)[i].dev, (*got)[i].dev_lo) << "m " << (*want)[i].m;
    EXPECT_LE((*want)[i].dev, (*got)[i].dev_hi) << "m " << (*want)[i].m;
  }
  EXPECT_GT((*raw)[0].dev, (*want)[0].dev_hi);
}

TEST(ImportSpikes, SplitStartsARunAfterEachCluster) {
  const Spiked d = spiked();
  auto r = importBuffer(csv(d.x, d.y), "gyro.csv", options(SpikePolicy::Split));
  ASSERT_TRUE(r.ok()) << r.error().toString();
  // Clusters: 1234, 5000-5001, 33333, 77777, 99990 -> 6 runs.
  ASSERT_EQ(r->runs.size(), 6u);
  EXPECT_EQ(r->summary.runs, 6);
  EXPECT_EQ(r->runs[0].first_line, 3);
  EXPECT_EQ(r->runs[0].axes[0].size(), 1234);
  EXPECT_EQ(r->runs[1].first_line, 1235 + kHeaderLines + 1);
  EXPECT_EQ(r->runs[1].axes[0].size(), 5000 - 1235);
  EXPECT_EQ(r->runs[2].first_line, 5002 + kHeaderLines + 1);
  EXPECT_EQ(r->runs[5].axes[0].size(), 100000 - 99991);
  // Both axes are cut at the same rows; every dropped sample of each axis is listed.
  for (const allanite::Run& run : r->runs) EXPECT_EQ(run.axes[0].size(), run.axes[1].size());
  EXPECT_EQ(r->summary.spike_changes.size(), 2u * 6u);
  for (const auto& c : r->summary.spike_changes) EXPECT_TRUE(std::isnan(c.new_value));
  std::int64_t total = 0;
  for (const allanite::Run& run : r->runs) total += run.axes[0].size();
  EXPECT_EQ(total, 100000 - 6);
}

// The two real logs, in shape: isolated -17..+11 deg/s spikes on SD 0.35 deg/s, and
// heavy-tailed noise with ~9 % of the samples beyond 5 robust SD.
TEST(ImportSpikes, RealShapedCasesWarnWithCounts) {
  std::vector<double> a(200000), b(200000);
  NormalGenerator g(5);
  g.fill(a);
  for (double& v : a) v *= 0.35;
  const std::vector<std::int64_t> at{11700, 40450, 40460, 51470, 150000};
  const double val[] = {-17.0, 11.0, -9.0, 6.5, -12.0};
  for (std::size_t i = 0; i < at.size(); ++i) a[static_cast<std::size_t>(at[i])] = val[i];
  g.fill(b);
  std::uint64_t state = 7;
  for (double& v : b) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    if (static_cast<double>(state >> 11) * 0x1.0p-53 < 0.12) v *= 20.0;
  }
  auto r = importBuffer(csv(a, b), "two.csv", options(SpikePolicy::Keep));
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const ImportSummary& s = r->summary;
  EXPECT_EQ(s.signal_shape[0].spikes, 5);
  const ImportWarning* w = findWarning(s, "spikes", "x");
  ASSERT_NE(w, nullptr);
  EXPECT_NE(w->message.find("5 spike(s)"), std::string::npos);
  EXPECT_EQ(findWarning(s, "kurtosis", "x"), nullptr);
  const ImportWarning* k = findWarning(s, "kurtosis", "y");
  ASSERT_NE(k, nullptr) << "no kurtosis warning";
  EXPECT_TRUE(s.signal_shape[1].non_gaussian);
  EXPECT_NEAR(s.signal_shape[1].tail_fraction, 0.09, 0.02);
  EXPECT_NE(k->message.find("% of the samples beyond 5 robust SD"), std::string::npos);
}

TEST(ImportSpikes, BadThresholdIsAUsageError) {
  ImportOptions o = options(SpikePolicy::Keep);
  o.spikes.k = 1.0;
  auto r = importBuffer("x\n1\n2\n3\n", "a.csv", o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Usage);
}

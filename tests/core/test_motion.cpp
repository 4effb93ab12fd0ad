// Static-ness check: real-shaped static logs (white + flicker + random walk, drift, spikes,
// quantisation) are static; rotations, level changes and handling are found at their times.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "axis_noise.hpp"
#include "allanite/import.hpp"
#include "allanite/motion.hpp"
#include "allanite/simulate.hpp"
#include "select_rank.hpp"

namespace allanite {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A 6-axis static log at 100 Hz: gyro with the noise of a consumer MEMS part (ADIS16405-like:
// N = 0.035 deg/sqrt(s)... per sample SD 0.35 deg/s), accelerometers with mg-level noise; flicker
// and random walk so that the window medians wander as on hardware.
Run staticLog(double duration_s, std::uint64_t seed) {
  SimulationSpec g;
  g.rate_hz = 100.0;
  g.duration_s = duration_s;
  g.axes = {"gyro_x", "gyro_y", "gyro_z"};
  AxisNoise gn;
  gn.N = 0.035 * kDeg;
  gn.B = 0.004 * kDeg;
  gn.K = 2e-4 * kDeg;
  gn.offset = 0.1 * kDeg;
  g.noise = {gn};
  g.unit = "rad/s";
  g.seed = seed;
  Run gyro = *simulateRun(g);
  SimulationSpec a = g;
  a.axes = {"accel_x", "accel_y", "accel_z"};
  AxisNoise an;
  an.N = 2e-3;
  an.B = 1e-4;
  an.K = 2e-5;
  a.noise = {an, an, allanite::test::axisNoise(0.0, 2e-3, 1e-4, 2e-5, 0.0, 9.80665)};
  a.unit = "m/s^2";
  a.seed = seed + 1000;
  Run accel = *simulateRun(a);
  for (Axis& ax : accel.axes) gyro.axes.push_back(std::move(ax));
  return gyro;
}

Axis& axis(Run& run, const std::string& name) {
  for (Axis& a : run.axes)
    if (a.name == name) return a;
  throw std::runtime_error("no axis " + name);
}

TEST(Motion, StaticLogsAreStatic) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const allanite::Run run = staticLog(1800.0, seed);
    const MotionReport r = detectMotion(run);
    ASSERT_TRUE(r.checked);
    EXPECT_TRUE(r.isStatic()) << "seed " << seed << ": " << (describeMotion(r).empty() ? "" : describeMotion(r)[0]);
    EXPECT_EQ(r.static_begin, 0);
    EXPECT_EQ(r.static_end, run.axes[0].size());
  }
}

TEST(Motion, SpikesDriftAndQuantisationAreNotMotion) {
  allanite::Run run = staticLog(1800.0, 7);
  // 29 isolated spikes of -17..+11 deg/s (as on a real ADIS16405 log), a temperature drift of
  // 0.05 deg/s over the record, and accelerometers quantised to a 3.33 mg LSB.
  Axis& gx = axis(run, "gyro_x");
  for (int i = 0; i < 29; ++i) gx.data[static_cast<std::size_t>(1000 + i * 5981)] += (i % 2 ? 11.0 : -17.0) * kDeg;
  const double n = static_cast<double>(gx.size());
  for (std::size_t i = 0; i < gx.data.size(); ++i) gx.data[i] += 0.05 * kDeg * static_cast<double>(i) / n;
  const double lsb = 3.33e-3 * 9.80665;
  for (const char* name : {"accel_x", "accel_y", "accel_z"})
    for (double& v : axis(run, name).data) v = lsb * std::round(v / lsb);
  const MotionReport r = detectMotion(run);
  EXPECT_TRUE(r.isStatic()) << describeMotion(r)[0];
}

TEST(Motion, RotationAfter51sIsFoundWithItsTime) {
  allanite::Run run = staticLog(600.0, 11);
  // At 51 s the sensor turns 90 deg about z in 3 s (30 deg/s), then stays in the new orientation:
  // gyro_z shows the rate, accel_x/accel_y swap a small tilt component.
  const std::size_t a = 5100, b = 5400;
  Axis& gz = axis(run, "gyro_z");
  for (std::size_t i = a; i < b; ++i) gz.data[i] += 30.0 * kDeg;
  Axis& ax = axis(run, "accel_x");
  for (std::size_t i = a; i < ax.data.size(); ++i) ax.data[i] += 0.15;  // ~15 mg tilt change
  const MotionReport r = detectMotion(run);
  ASSERT_FALSE(r.isStatic());
  ASSERT_EQ(r.segments.size(), 1u) << describeMotion(r)[0];
  const MotionSegment& s = r.segments[0];
  EXPECT_LE(s.t_begin, 51.0);
  EXPECT_GE(s.t_begin, 49.0);
  EXPECT_GE(s.t_end, 54.0);
  EXPECT_LE(s.t_end, 56.0);
  EXPECT_TRUE(s.level_change);
  EXPECT_NE(std::find(s.axes.begin(), s.axes.end(), "gyro_z"), s.axes.end());
  EXPECT_NE(std::find(s.axes.begin(), s.axes.end(), "accel_x"), s.axes.end());
  // The longest static stretch is the one after the turn (546 s against 49 s).
  EXPECT_GE(r.static_begin, 5400);
  EXPECT_EQ(r.static_end, run.axes[0].size());
  const allanite::Run cut = cutToStatic(run, r);
  EXPECT_EQ(cut.axes[0].size(), r.static_end - r.static_begin);
  EXPECT_DOUBLE_EQ(cut.start_time, run.start_time + static_cast<double>(r.static_begin) * 0.01);
  EXPECT_TRUE(detectMotion(cut).isStatic());
  const auto lines = describeMotion(r);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("s (gyro_z"), std::string::npos) << lines[0];
}

TEST(Motion, SteadyRotationBetweenStepsIsMotionThroughout) {
  allanite::Run run = staticLog(900.0, 13);
  // 200 s on a rate table at 5 deg/s in the middle of the log: the piece at the other level is
  // motion as a whole, not only its edges.
  Axis& gz = axis(run, "gyro_z");
  for (std::size_t i = 30000; i < 50000; ++i) gz.data[i] += 5.0 * kDeg;
  const MotionReport r = detectMotion(run);
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_NEAR(r.segments[0].t_begin, 300.0, 1.5);
  EXPECT_NEAR(r.segments[0].t_end, 500.0, 1.5);
  EXPECT_GE(r.static_begin, 50000);  // 400 s after against 300 s before
}

TEST(Motion, HandlingVibrationIsFound) {
  allanite::Run run = staticLog(600.0, 17);
  // 8 s of handling: accelerometer noise x10 (no change of level).
  NormalGenerator gen(99);
  for (const char* name : {"accel_x", "accel_y", "accel_z"}) {
    Axis& a = axis(run, name);
    for (std::size_t i = 20000; i < 20800; ++i) a.data[i] += 0.2 * gen.next();
  }
  const MotionReport r = detectMotion(run);
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_TRUE(r.segments[0].spread);
  EXPECT_NEAR(r.segments[0].t_begin, 200.0, 1.5);
  EXPECT_NEAR(r.segments[0].t_end, 208.0, 1.5);
}

TEST(Motion, ShortOrPhaseRecordsAreNotChecked) {
  allanite::Run run = staticLog(10.0, 3);  // 10 windows
  EXPECT_FALSE(detectMotion(run).checked);
  allanite::Run phase = staticLog(600.0, 3);
  for (Axis& a : phase.axes) a.kind = DataKind::Phase;
  EXPECT_FALSE(detectMotion(phase).checked);
}
}  // namespace
}  // namespace allanite

namespace allanite {
namespace {

// The same rotation as a CSV through the importer: a "motion" warning with its line; under
// static_only the run is cut to the stretch after the turn, and that is said too.
std::string movingCsv() {
  allanite::Run run = staticLog(300.0, 21);
  for (std::size_t i = 5100; i < 5400; ++i) axis(run, "gyro_z").data[i] += 30.0 * kDeg;
  for (std::size_t i = 5100; i < axis(run, "accel_x").data.size(); ++i) axis(run, "accel_x").data[i] += 0.15;
  std::string text = "# a preamble line\ntime";
  for (const Axis& a : run.axes) text += "," + a.name;
  text += "\n";
  char buf[64];
  for (std::int64_t i = 0; i < run.axes[0].size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.2f", 0.01 * static_cast<double>(i));
    text += buf;
    for (const Axis& a : run.axes) {
      std::snprintf(buf, sizeof buf, ",%.9g", a.data[static_cast<std::size_t>(i)]);
      text += buf;
    }
    text += "\n";
  }
  return text;
}

TEST(MotionImport, WarnsWithLineAndCutsOnRequest) {
  const std::string csv = movingCsv();
  ImportOptions o;
  o.units = {"rad/s", "rad/s", "rad/s", "m/s^2", "m/s^2", "m/s^2"};
  auto all = importBuffer(csv, "moving.csv", o);
  ASSERT_TRUE(all.ok()) << all.error().message;
  const ImportWarning* motion = nullptr;
  for (const ImportWarning& w : all->summary.warnings)
    if (w.code == WarningCode::Motion) motion = &w;
  ASSERT_NE(motion, nullptr);
  // Sample 5000 (the window before the turn) is on line 5003: preamble, header, then data.
  EXPECT_GE(motion->line, 4903);
  EXPECT_LE(motion->line, 5103);
  EXPECT_NE(motion->message.find("gyro_z"), std::string::npos) << motion->message;
  EXPECT_EQ(all->runs[0].axes[0].size(), 30000);  // warned, not altered

  o.static_only = true;
  auto cut = importBuffer(csv, "moving.csv", o);
  ASSERT_TRUE(cut.ok());
  const allanite::Run& run = cut->runs[0];
  EXPECT_GE(run.axes[0].size(), 24000);
  EXPECT_LE(run.axes[0].size(), 24900);
  const std::int64_t dropped = 30000 - run.axes[0].size();
  EXPECT_EQ(run.first_line, 3 + dropped);
  EXPECT_NEAR(run.start_time, 0.01 * static_cast<double>(dropped), 1e-9);
  bool said = false;
  for (const ImportWarning& w : cut->summary.warnings) said = said || w.code == WarningCode::StaticOnly;
  EXPECT_TRUE(said);
  EXPECT_TRUE(detectMotion(run).isStatic());
}

// 1..1200 values of one shape: 0 Gaussian, 1 quantised (many ties), 2 sorted, 3 reversed, 4 constant.
std::vector<double> rankTestData(int shape, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const std::size_t n = 1 + rng() % 1200;
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = g(rng);
    v[i] = shape == 0 ? r : shape == 1 ? std::round(2.0 * r) : shape == 2 ? static_cast<double>(i)
         : shape == 3 ? -static_cast<double>(i) : 0.5;
  }
  return v;
}

// The window quantiles' selection gives exactly std::nth_element's element, and leaves the array
// partitioned at the rank, on random, quantised (many ties), sorted, reversed and constant data.
TEST(Motion, SelectRankEqualsNthElement) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 4000; ++trial) {
    const int shape = trial % 5;
    const std::vector<double> v = rankTestData(shape, rng);
    const std::size_t n = v.size();
    for (std::size_t k : {std::size_t{0}, n / 4, n / 2, (3 * n) / 4, n - 1}) {
      std::vector<double> a = v, b = v;
      std::nth_element(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(k), b.end());
      const double got = detail::selectRank(a.data(), n, k);
      ASSERT_EQ(got, b[k]) << "n " << n << " k " << k << " shape " << shape;
      ASSERT_EQ(a[k], got);
      for (std::size_t i = 0; i < k; ++i) ASSERT_LE(a[i], got);
      for (std::size_t i = k + 1; i < n; ++i) ASSERT_GE(a[i], got);
    }
  }
}

// The window quantiles' several-rank selection (the median and quartiles of each window in one
// partition tree) gives exactly std::nth_element's elements on the same shapes, and on ranks that
// coincide or sit at the ends.
TEST(Motion, SelectRanksEqualsNthElement) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 4000; ++trial) {
    const int shape = trial % 5;
    const std::vector<double> v = rankTestData(shape, rng);
    const std::size_t n = v.size();
    std::vector<std::size_t> ks = {n / 4, n / 2, (3 * n) / 4};
    if (trial % 3 == 1) ks = {0, n / 2, n / 2, n - 1};
    if (trial % 3 == 2) ks = {rng() % n};
    std::sort(ks.begin(), ks.end());
    std::vector<double> a = v, scratch(n), got(ks.size());
    detail::selectRanks(a.data(), scratch.data(), n, ks.data(), ks.size(), got.data());
    for (std::size_t i = 0; i < ks.size(); ++i) {
      std::vector<double> b = v;
      std::nth_element(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(ks[i]), b.end());
      ASSERT_EQ(got[i], b[ks[i]]) << "n " << n << " k " << ks[i] << " shape " << shape;
    }
  }
}

}  // namespace
}  // namespace allanite

// Kalibr imu.yaml: parsed back with a strict reader; reductions, inflation and refusals.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "allanite/kalibr.hpp"

using namespace allanite;

namespace {

// A strict reader for the flat YAML subset Kalibr's imu.yaml uses: blank lines, "# comments",
// and "key: scalar  # comment". Anything else, or a duplicated key, fails the test.
std::map<std::string, std::string> readFlatYaml(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  const std::regex kv(R"(^([a-z_]+): ([^ #]+)( +#.*)?$)");
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::smatch m;
    EXPECT_TRUE(std::regex_match(line, m, kv)) << "line " << n << " is not 'key: value': " << line;
    if (m.empty()) continue;
    EXPECT_TRUE(out.emplace(m[1], m[2]).second) << "duplicate key " << m[1];
  }
  return out;
}

// PyYAML (YAML 1.1) resolves a plain scalar as float only with this pattern; "1e-05" would be a string.
bool isYaml11Float(const std::string& s) {
  static const std::regex f(R"(^[-+]?([0-9][0-9_]*)?\.[0-9.]*([eE][-+][0-9]+)?$)");
  return std::regex_match(s, f);
}

double num(const std::string& s) {
  double v = NAN;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << s;
  return v;
}

std::vector<KalibrAxisNoise> gyro() {
  return {{"gx", "rad/s", 1.0e-4, 2.0e-6}, {"gy", "rad/s", 3.0e-4, 1.0e-6}, {"gz", "rad/s", 2.0e-4, 6.0e-6}};
}
std::vector<KalibrAxisNoise> accel() {
  return {{"ax", "m/s^2", 1.5e-3, 4.0e-5}, {"ay", "m/s^2", 1.0e-3, 5.0e-5}, {"az", "m/s^2", 2.0e-3, 3.0e-5}};
}

KalibrOptions opts() {
  KalibrOptions o;
  o.update_rate = 200.0;
  o.rostopic = "/imu0/data";
  return o;
}

}  // namespace

TEST(Kalibr, MaxReductionWritesEveryKeyAsYamlFloat) {
  auto o = opts();
  o.comments = {"source: log.csv sha256 0123abcd", "multi\nline"};
  auto y = writeKalibrYaml(gyro(), accel(), o);
  ASSERT_TRUE(y.ok()) << y.error().toString();
  auto kv = readFlatYaml(*y);
  ASSERT_EQ(kv.size(), 6u) << *y;
  for (const char* k : {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
                        "gyroscope_random_walk", "update_rate"}) {
    ASSERT_TRUE(kv.count(k)) << k;
    EXPECT_TRUE(isYaml11Float(kv[k])) << k << " = " << kv[k];
  }
  EXPECT_EQ(num(kv["accelerometer_noise_density"]), 2.0e-3);
  EXPECT_EQ(num(kv["accelerometer_random_walk"]), 5.0e-5);
  EXPECT_EQ(num(kv["gyroscope_noise_density"]), 3.0e-4);
  EXPECT_EQ(num(kv["gyroscope_random_walk"]), 6.0e-6);
  EXPECT_EQ(num(kv["update_rate"]), 200.0);
  EXPECT_EQ(kv["rostopic"], "/imu0/data");
  EXPECT_NE(y->find("# source: log.csv sha256 0123abcd\n"), std::string::npos);
  EXPECT_NE(y->find("# multi line\n"), std::string::npos);  // a newline cannot break out of the comment
  EXPECT_NE(y->find("max over gx, gy, gz"), std::string::npos);
}

TEST(Kalibr, MeanAxisAndInflation) {
  auto o = opts();
  o.reduce = KalibrReduce::Mean;
  o.inflate = 10.0;
  auto v = reduceKalibr(gyro(), accel(), o);
  ASSERT_TRUE(v.ok()) << v.error().toString();
  EXPECT_NEAR(v->gyroscope_noise_density, 10.0 * 2.0e-4, 1e-18);
  EXPECT_NEAR(v->gyroscope_random_walk, 10.0 * 3.0e-6, 1e-19);
  EXPECT_NEAR(v->accelerometer_noise_density, 10.0 * 1.5e-3, 1e-17);
  EXPECT_NEAR(v->accelerometer_random_walk, 10.0 * 4.0e-5, 1e-18);
  auto y = writeKalibrYaml(gyro(), accel(), o);
  ASSERT_TRUE(y.ok());
  EXPECT_NE(y->find("inflated by a factor 10"), std::string::npos);

  o = opts();
  o.reduce = KalibrReduce::Axis;
  for (const char* which : {"y", "Y", "2"}) {
    o.axis = which;
    auto a = reduceKalibr(gyro(), accel(), o);
    ASSERT_TRUE(a.ok()) << which;
    EXPECT_EQ(a->gyroscope_noise_density, 3.0e-4);
    EXPECT_EQ(a->accelerometer_random_walk, 5.0e-5);
    EXPECT_EQ(a->gyro_source, "axis gy");
  }
  o.axis = "w";
  auto bad = reduceKalibr(gyro(), accel(), o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::Usage);
  EXPECT_NE(bad.error().message.find("ax, ay, az"), std::string::npos) << bad.error().message;
}

TEST(Kalibr, RefusesUndeterminedOrNonPositiveTerms) {
  for (double badv : {double(NAN), 0.0, -1e-6, double(INFINITY)}) {
    auto g = gyro();
    g[2].random_walk = badv;
    auto y = writeKalibrYaml(g, accel(), opts());
    ASSERT_FALSE(y.ok()) << badv;
    EXPECT_EQ(y.error().code, ErrorCode::Computation);
    EXPECT_NE(y.error().message.find("gz"), std::string::npos) << y.error().message;
    EXPECT_NE(y.error().message.find("random walk"), std::string::npos) << y.error().message;
  }
  // The undetermined axis is not used when another is chosen.
  auto g = gyro();
  g[2].random_walk = NAN;
  auto o = opts();
  o.reduce = KalibrReduce::Axis;
  o.axis = "gx";
  auto gx = reduceKalibr(g, accel(), o);
  ASSERT_TRUE(gx.ok()) << gx.error().toString();
  EXPECT_EQ(gx->accel_source, "axis ax");
  auto a = accel();
  a[0].noise_density = NAN;
  auto y = writeKalibrYaml(gyro(), a, opts());
  ASSERT_FALSE(y.ok());
  EXPECT_NE(y.error().message.find("accelerometer axis 'ax'"), std::string::npos) << y.error().message;
}

TEST(Kalibr, RefusesBadOptionsAndNonSiUnits) {
  auto o = opts();
  o.update_rate = 0.0;
  EXPECT_EQ(writeKalibrYaml(gyro(), accel(), o).error().code, ErrorCode::Usage);
  o = opts();
  o.inflate = -2.0;
  EXPECT_EQ(writeKalibrYaml(gyro(), accel(), o).error().code, ErrorCode::Usage);
  o = opts();
  o.rostopic = "/imu0\nrostopic: /evil";
  EXPECT_EQ(writeKalibrYaml(gyro(), accel(), o).error().code, ErrorCode::Usage);
  o = opts();
  EXPECT_EQ(writeKalibrYaml({}, accel(), o).error().code, ErrorCode::Usage);
  EXPECT_EQ(writeKalibrYaml(gyro(), {}, o).error().code, ErrorCode::Usage);
  auto g = gyro();
  g[0].unit = "deg/s";
  auto y = writeKalibrYaml(g, accel(), o);
  ASSERT_FALSE(y.ok());
  EXPECT_NE(y.error().message.find("deg/s"), std::string::npos);
}

TEST(Kalibr, NumbersRoundTripExactly) {
  auto g = gyro();
  auto a = accel();
  g[0].noise_density = 1.0e-5;        // to_chars shortest gives "1e-05": must become "1.0e-05"
  g[1].noise_density = 1.0e-5;
  g[2].noise_density = 1.0e-5;
  a[1].random_walk = 0.1234567890123456789;
  auto o = opts();
  o.update_rate = 400.0;
  auto y = writeKalibrYaml(g, a, o);
  ASSERT_TRUE(y.ok());
  auto kv = readFlatYaml(*y);
  EXPECT_EQ(kv["gyroscope_noise_density"], "1.0e-05");
  EXPECT_EQ(num(kv["accelerometer_random_walk"]), 0.1234567890123456789);
  EXPECT_TRUE(isYaml11Float(kv["update_rate"])) << kv["update_rate"];
}

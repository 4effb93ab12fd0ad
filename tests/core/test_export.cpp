// Curve and coefficient exports: parsed back (strict CSV and JSON readers), exact numbers, NaN,
// quoting, locale independence.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <charconv>
#include <clocale>
#include <cmath>
#include <sstream>

#include "allanite/export.hpp"
#include "core/json_reader.hpp"

using namespace allanite;
using allanite::test::Json;
using allanite::test::JsonReader;

namespace {

// RFC 4180 reader: fields may be quoted with doubled quotes inside.
std::vector<std::vector<std::string>> readCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field), field.clear();
    } else if (c == '\n') {
      row.push_back(field), field.clear();
      rows.push_back(row), row.clear();
    } else {
      field += c;
    }
  }
  EXPECT_TRUE(field.empty() && row.empty()) << "CSV does not end with a newline";
  return rows;
}

double num(const std::string& s) {
  if (s.empty()) return NAN;
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << s;
  return v;
}

std::vector<CurveExport> sample() {
  CurveExport a;
  a.run = "run, \"one\"";
  a.axis = "gx";
  a.unit = "rad/s";
  a.stat = Statistic::Oadev;
  a.points = {{0.01, 1, 9999, 1.0 / 3.0, 0.3, 0.37, 0.0, 9000.5},
              {0.02, 2, 9997, 0.1234567890123456789, 0.1, 0.15, -1.0, 4000.25},
              {1000.0, 100000, 3, 2.5e-7, NAN, NAN, NAN, NAN}};
  CurveExport b = a;
  b.run = "";
  b.axis = "ax";
  b.unit = "m/s^2";
  b.stat = Statistic::Mdev;
  b.ci_level = 0.95;
  b.points.resize(1);
  return {a, b};
}

}  // namespace

TEST(Export, CurvesCsvReadsBackExactly) {
  auto curves = sample();
  auto rows = readCsv(curvesCsv(curves));
  ASSERT_EQ(rows.size(), 1u + 3u + 1u);
  const std::vector<std::string> header{"run", "axis", "statistic", "unit", "tau_s", "m", "n",
                                        "dev", "dev_lo", "dev_hi", "alpha", "edf", "ci_level"};
  EXPECT_EQ(rows[0], header);
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_EQ(rows[i].size(), header.size()) << i;
  EXPECT_EQ(rows[1][0], "run, \"one\"");
  EXPECT_EQ(rows[1][2], "oadev");
  EXPECT_EQ(num(rows[1][7]), 1.0 / 3.0);
  EXPECT_EQ(num(rows[2][7]), 0.1234567890123456789);
  EXPECT_EQ(num(rows[2][10]), -1.0);
  EXPECT_EQ(rows[2][5], "2");
  EXPECT_EQ(rows[3][5], "100000");
  EXPECT_TRUE(rows[3][8].empty() && rows[3][9].empty() && rows[3][10].empty() && rows[3][11].empty());
  EXPECT_EQ(rows[4][2], "mdev");
  EXPECT_EQ(num(rows[4][12]), 0.95);
}

TEST(Export, CurvesJsonIsValidAndExact) {
  auto curves = sample();
  std::size_t at = 0;
  auto j = JsonReader::parse(curvesJson(curves), &at);
  ASSERT_TRUE(j.has_value()) << "invalid JSON at offset " << at;
  EXPECT_EQ((*j)["format"].str, "allanite-curves");
  EXPECT_EQ((*j)["version"].num, 1.0);
  const Json& cs = (*j)["curves"];
  ASSERT_EQ(cs.arr.size(), 2u);
  EXPECT_EQ(cs[0]["run"].str, "run, \"one\"");
  EXPECT_EQ(cs[0]["statistic"].str, "oadev");
  ASSERT_EQ(cs[0]["points"].arr.size(), 3u);
  EXPECT_EQ(cs[0]["points"][1]["dev"].num, 0.1234567890123456789);
  EXPECT_EQ(cs[0]["points"][0]["edf"].num, 9000.5);
  EXPECT_TRUE(cs[0]["points"][2]["dev_lo"].isNull());
  EXPECT_TRUE(cs[0]["points"][2]["alpha"].isNull());
  EXPECT_EQ(cs[1]["unit"].str, "m/s^2");
  EXPECT_EQ(cs[1]["ci_level"].num, 0.95);
}

TEST(Export, CoefficientsCsvAndJson) {
  std::vector<CoefficientExport> rows{{"", "gx", "N", 1.5e-4, 1.4e-4, 1.6e-4, "rad/s*sqrt(s)", true},
                                      {"", "gx", "K", 0.0, NAN, 2e-7, "rad/s/sqrt(s)", false}};
  auto csv = readCsv(coefficientsCsv(rows));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[0], (std::vector<std::string>{"run", "axis", "term", "value", "lo", "hi", "unit", "determined"}));
  EXPECT_EQ(num(csv[1][3]), 1.5e-4);
  EXPECT_EQ(csv[2][7], "false");
  EXPECT_TRUE(csv[2][4].empty());
  auto j = JsonReader::parse(coefficientsJson(rows));
  ASSERT_TRUE(j.has_value());
  ASSERT_EQ((*j)["coefficients"].arr.size(), 2u);
  EXPECT_EQ((*j)["coefficients"][0]["hi"].num, 1.6e-4);
  EXPECT_TRUE((*j)["coefficients"][1]["lo"].isNull());
  EXPECT_FALSE((*j)["coefficients"][1]["determined"].b);
  EXPECT_EQ((*j)["coefficients"][1]["determined"].type, Json::Type::Bool);
}

TEST(Export, EmptyInputsAreStillValid) {
  EXPECT_EQ(readCsv(curvesCsv({})).size(), 1u);
  EXPECT_TRUE(JsonReader::parse(curvesJson({})).has_value());
  EXPECT_TRUE(JsonReader::parse(coefficientsJson({})).has_value());
}

TEST(Export, OutputDoesNotDependOnTheLocale) {
  auto curves = sample();
  const std::string before = curvesCsv(curves) + curvesJson(curves);
  if (!std::setlocale(LC_ALL, "de_DE.UTF-8")) GTEST_FAIL() << "de_DE.UTF-8 locale missing (scripts/common.sh generates it)";
  const std::string after = curvesCsv(curves) + curvesJson(curves);
  std::setlocale(LC_ALL, "C");
  EXPECT_EQ(before, after);
}

// allanite-cli compute, end to end through the real binary.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"

using allanite::test::runCli;
namespace fs = std::filesystem;

namespace {

fs::path tempDir() {
  return allanite::test::scratchDir("allanite-compute-test");
}

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path p = tempDir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double num(const std::string& s) {
  double v = 0.0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << "not a number: '" << s << "'";
  return v;
}

// Rows of a CSV (header dropped), each split into its 11 cells.
std::vector<std::vector<std::string>> rows(const std::string& csv) {
  std::vector<std::vector<std::string>> out;
  auto lines = split(csv, '\n');
  EXPECT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "file,axis,stat,tau,m,n,dev,dev_lo,dev_hi,alpha,edf,non_gaussian,robust");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    out.push_back(split(lines[i], ','));
    EXPECT_EQ(out.back().size(), 13u) << lines[i];
  }
  return out;
}

const char* kNbs14 = "892\n809\n823\n798\n671\n644\n883\n903\n677\n";

std::string nbs1000Csv(bool phase) {
  std::string s;
  std::uint64_t n = 1234567890;
  long double acc = 0.0L;
  char buf[64];
  if (phase) s += "0\n";
  for (int i = 0; i < 1000; ++i) {
    const double y = static_cast<double>(n) / 2147483647.0;
    n = (16807 * n) % 2147483647ULL;
    const double v = phase ? static_cast<double>(acc += y) : y;
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
    s += '\n';
  }
  return s;
}

}  // namespace

TEST(CliCompute, Nbs14AllStatisticsCsv) {
  const auto file = writeFile("nbs14.csv", kNbs14);
  auto r = runCli({"compute", "--rate", "1", "--stat", "adev,oadev,mdev,tdev,hdev,ohdev,totdev", "--taus", "1,2",
                   file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::map<std::string, std::pair<double, double>> want = {
      {"adev", {91.22945, 115.8082}}, {"oadev", {91.22945, 85.95287}}, {"mdev", {91.22945, 74.78849}},
      {"tdev", {52.67135, 86.35831}}, {"hdev", {70.80608, 116.7980}},  {"ohdev", {70.80607, 85.61487}},
      {"totdev", {91.22945, 93.90379}}};
  auto rs = rows(r.out);
  ASSERT_EQ(rs.size(), 14u);
  for (const auto& row : rs) {
    EXPECT_EQ(row[0], file.string());
    EXPECT_EQ(row[1], "col1");  // a single unnamed column
    ASSERT_TRUE(want.count(row[2])) << row[2];
    const double tau = num(row[3]);
    const double ref = tau == 1.0 ? want.at(row[2]).first : want.at(row[2]).second;
    EXPECT_NEAR(num(row[6]) / ref, 1.0, 1e-6) << row[2] << " tau " << tau;
    EXPECT_EQ(row[4], tau == 1.0 ? "1" : "2");
    // Default 68.3 % CI: bounds bracket the deviation, alpha and edf present.
    EXPECT_LT(num(row[7]), num(row[6]));
    EXPECT_GT(num(row[8]), num(row[6]));
    EXPECT_FALSE(row[9].empty());
    EXPECT_GT(num(row[10]), 0.0);
  }
  // 10 significant digits.
  EXPECT_NE(r.out.find(",91.22944974,"), std::string::npos) << r.out;
}

TEST(CliCompute, Nbs1000PhaseInputTermsAndOneSigmaInterval) {
  const auto file = writeFile("nbs1000_phase.csv", nbs1000Csv(true));
  auto r = runCli({"compute", "--rate", "1", "--input", "phase", "--taus", "1,10,100", file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto rs = rows(r.out);
  ASSERT_EQ(rs.size(), 3u);
  EXPECT_EQ(rs[0][5], "999");
  EXPECT_EQ(rs[1][5], "981");
  EXPECT_EQ(rs[2][5], "801");
  EXPECT_NEAR(num(rs[0][6]) / 2.922319e-01, 1.0, 1e-6);
  EXPECT_NEAR(num(rs[1][6]) / 9.159953e-02, 1.0, 1e-6);
  EXPECT_NEAR(num(rs[2][6]) / 3.241343e-02, 1.0, 1e-6);
  EXPECT_EQ(rs[0][9], "0");  // white FM identified
  EXPECT_NEAR(num(rs[0][7]) / 2.8515e-01, 1.0, 1e-3);
  EXPECT_NEAR(num(rs[0][8]) / 2.9987e-01, 1.0, 1e-3);
}

TEST(CliCompute, JsonShapeAndNamedColumns) {
  const auto file = writeFile("two.csv", std::string("gx,gy\n") + "1,5\n2,3\n4,4\n3,1\n5,2\n1,1\n2,2\n");
  auto r = runCli({"compute", "--rate", "10", "--format", "json", "--ci", "none", "--taus", "0.1", file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"results\":[", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"axis\":\"gx\""), std::string::npos);
  EXPECT_NE(r.out.find("\"axis\":\"gy\""), std::string::npos);
  EXPECT_NE(r.out.find("\"stat\":\"oadev\",\"points\":[{\"tau\":0.1,\"m\":1,\"n\":6,\"dev\":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"dev_lo\":null,\"dev_hi\":null,\"alpha\":null,\"edf\":null}"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.substr(r.out.size() - 3), "]}\n");
}

TEST(CliCompute, CiNoneLeavesEmptyCellsAndOutputFile) {
  const auto file = writeFile("nbs14b.csv", kNbs14);
  const auto out = tempDir() / "out.csv";
  auto r = runCli({"compute", "--rate", "1", "--ci", "none", "-o", out.string(), file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  auto rs = rows(allanite::test::slurp(out));
  ASSERT_EQ(rs.size(), 3u);  // octave m = 1, 2, 4
  for (const auto& row : rs)
    for (int c = 7; c <= 11; ++c) EXPECT_TRUE(row[c].empty());  // intervals, alpha, edf, non_gaussian
}

TEST(CliCompute, StreamingMatchesInMemory) {
  const auto file = writeFile("nbs1000_rate.csv", nbs1000Csv(false));
  const std::string all = "adev,oadev,mdev,tdev,hdev,ohdev,totdev";
  auto a = runCli({"compute", "--rate", "1", "--stat", all, "--ci", "none", file.string()});
  auto b = runCli({"compute", "--rate", "1", "--stat", all, "--ci", "none", "--streaming", file.string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  auto ra = rows(a.out), rb = rows(b.out);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i][2], rb[i][2]);
    EXPECT_EQ(ra[i][4], rb[i][4]);
    EXPECT_EQ(ra[i][5], rb[i][5]);
    EXPECT_NEAR(num(rb[i][6]) / num(ra[i][6]), 1.0, 1e-9);
  }
  // Other grids cannot stream: refused with the reason.
  auto bad = runCli({"compute", "--rate", "1", "--taus", "decade", "--streaming", file.string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("octave taus only"), std::string::npos) << bad.err;
  // Automatic streaming when the file is large for the (here: pretended) memory; the long
  // octaves come from the phase file, to the record's limit.
  auto c = runCli({"compute", "--rate", "1", "--stat", all, "--ci", "none", file.string()},
                  {"ALLANITE_MEMORY_BYTES=10000"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.err.find("streaming mode"), std::string::npos) << c.err;
  auto rc = rows(c.out);
  ASSERT_EQ(rc.size(), ra.size());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_NEAR(num(rc[i][6]) / num(ra[i][6]), 1.0, 1e-9);
  // A request streaming cannot serve stays in memory.
  auto d = runCli({"compute", "--rate", "1", "--stat", "mdev", "--taus", "decade", "--ci", "none", file.string()},
                  {"ALLANITE_MEMORY_BYTES=10000"});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_EQ(d.err.find("streaming mode"), std::string::npos) << d.err;
}

TEST(CliCompute, ErrorsAndWarnings) {
  const auto file = writeFile("nbs14c.csv", kNbs14);
  auto r = runCli({"compute", "--rate", "1", "--stat", "bogus", file.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("allanite: error: --stat"), std::string::npos) << r.err;
  EXPECT_EQ(runCli({"compute", "--rate", "1", "--ci", "1.5", file.string()}).exit_code, 1);
  EXPECT_EQ(runCli({"compute", "--rate", "1", "--taus", "weekly", file.string()}).exit_code, 1);
  EXPECT_EQ(runCli({"compute", "--rate", "1", "--format", "xml", file.string()}).exit_code, 1);
  EXPECT_EQ(runCli({"compute", "--rate", "1"}).exit_code, 1);
  EXPECT_EQ(runCli({"compute", "--rate", "1", "--bogus", file.string()}).exit_code, 1);
  r = runCli({"compute", "--rate", "1", (tempDir() / "missing.csv").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.csv"), std::string::npos);
  // A tau out of range is left out with a warning; the rest is computed.
  r = runCli({"compute", "--rate", "1", "--taus", "1,1000", file.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rows(r.out).size(), 1u);
  EXPECT_NE(r.err.find("allanite: warning:"), std::string::npos);
  EXPECT_NE(r.err.find("1000"), std::string::npos);
  // Too short for hdev: an input error naming the file.
  const auto tiny = writeFile("tiny.csv", "1\n2\n");  // 3 phase points: no hdev term
  r = runCli({"compute", "--rate", "1", "--stat", "hdev", tiny.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("tiny.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(runCli({"compute", "--help"}).exit_code, 0);
}

// The same samples as raw float64 (--raw f64) and as CSV give the same curves; --timings says
// where the time went.
TEST(CliCompute, RawBinaryMatchesCsvAndTimingsAreShown) {
  const std::string csv = nbs1000Csv(false);
  const auto text = writeFile("nbs1000_raw.csv", csv);
  std::string bytes;
  std::size_t pos = 0;
  while (pos < csv.size()) {
    const auto nl = csv.find('\n', pos);
    const double v = std::stod(csv.substr(pos, nl - pos));
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
    pos = nl + 1;
  }
  const auto raw = writeFile("nbs1000.f64", bytes);
  auto a = runCli({"compute", "--rate", "1", "--ci", "none", "--timings", text.string()});
  auto b = runCli({"compute", "--rate", "1", "--ci", "none", "--raw", "f64", raw.string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(a.err.find("timings: import"), std::string::npos) << a.err;
  auto ra = rows(a.out), rb = rows(b.out);
  ASSERT_EQ(ra.size(), rb.size());
  ASSERT_FALSE(ra.empty());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i][6], rb[i][6]) << i;
  auto bad = runCli({"compute", "--rate", "1", "--raw", "f16", raw.string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--raw must be"), std::string::npos) << bad.err;
}

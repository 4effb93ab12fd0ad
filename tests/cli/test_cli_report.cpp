// allanite-cli report / run / export end to end: a simulated IMU log and the demo session to PDF,
// HTML, plots, JSON and a project that is replayed; missing/changed data and bad projects.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cstdio>
#include <iterator>
#include <sstream>
#include <regex>

#include "allanite/sha256.hpp"
#include "cli/cli_run.hpp"
#include "cli/imu_fixture.hpp"

using allanite::test::runCli;
using allanite::test::slurp;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  static const fs::path d = allanite::test::scratchDir("allanite-report-test");
  return d;
}

const fs::path& imuLog() {
  const fs::path& p = allanite::test::defaultImuLog("allanite-report-test");
  EXPECT_FALSE(p.empty()) << "the IMU fixture log could not be written";
  return p;
}

// Output of a poppler tool; a missing tool fails the test (poppler-utils is a dependency).
std::string tool(const std::string& cmd) {
  std::FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return {};
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int rc = ::pclose(p);
  EXPECT_EQ(rc, 0) << cmd << " failed (is poppler-utils installed?)";
  return out;
}

int pdfPages(const fs::path& pdf) {
  std::smatch m;
  const std::string info = tool("pdfinfo '" + pdf.string() + "'");
  if (!std::regex_search(info, m, std::regex(R"(Pages:\s+(\d+))"))) return 0;
  return std::stoi(m[1]);
}

std::string withoutTimestamps(std::string json) {
  return std::regex_replace(json, std::regex(R"("created_utc": "[^"]*")"), "\"created_utc\": \"\"");
}

// report/run exist only in builds with the UI (ALLANITE_BUILD_UI=ON).
class CliReport : public ::testing::Test {
 protected:
  void SetUp() override {
    static const bool has_report = runCli({"--help"}).out.find("  report ") != std::string::npos;
    if (!has_report) GTEST_SKIP() << "allanite-cli was built without ALLANITE_BUILD_UI: no report/run commands";
  }
};

// No display at all: the CLI must pick the offscreen platform itself.
const std::vector<std::string> kNoDisplay{"DISPLAY=", "WAYLAND_DISPLAY=", "QT_QPA_PLATFORM="};

}  // namespace

TEST_F(CliReport, LogToPdfHtmlPlotsAndJson) {
  const fs::path pdf = dir() / "r.pdf", html = dir() / "r.html", png = dir() / "r.png", svg = dir() / "r.svg",
                 json = dir() / "r.json", curves = dir() / "c.csv", coefs = dir() / "k.json";
  auto r = runCli({"report", "--unit", "rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2", "--taus", "octave", "--pdf", pdf.string(),
                   "--html", html.string(), "--plot", png.string(), "--json", json.string(), "--curves",
                   curves.string(), "--coefficients", coefs.string(), "--page", "letter", "--title", "Bench IMU report",
                   imuLog().string()},
                  kNoDisplay);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const int pages = pdfPages(pdf);
  EXPECT_GE(pages, 6);   // front matter + one section per axis
  EXPECT_LE(pages, 12);
  EXPECT_NE(tool("pdfinfo '" + pdf.string() + "'").find("612 x 792"), std::string::npos);
  const std::string fonts = tool("pdffonts '" + pdf.string() + "'");
  EXPECT_NE(fonts.find("DejaVuSans"), std::string::npos);
  {
    // name, type (1-2 words), encoding, emb, sub, uni, object, ID: "emb" is the fifth field from the end.
    std::istringstream lines(fonts);
    std::string line;
    int n = 0;
    while (std::getline(lines, line)) {
      if (++n <= 2 || line.empty()) continue;
      std::istringstream words(line);
      std::vector<std::string> f{std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
      ASSERT_GE(f.size(), 7u) << line;
      EXPECT_EQ(f[f.size() - 5], "yes") << "font not embedded: " << line;
    }
    EXPECT_GE(n, 3) << fonts;
  }
  const std::string text = tool("pdftotext -layout '" + pdf.string() + "' -");
  auto sha = allanite::sha256File(imuLog().string());
  ASSERT_TRUE(sha.ok());
  for (const std::string& s : {std::string("Bench IMU report"), *sha, std::string("200000"), std::string("gx [rad/s]"),
                              std::string("az [m/s²]"), std::string("Bias-estimation accuracy"), std::string("Fit residuals")})
    EXPECT_NE(text.find(s), std::string::npos) << s;
  const std::string h = slurp(html);
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(h.find(*sha), std::string::npos);
  int svgs = 0;
  for (std::size_t at = h.find("<svg"); at != std::string::npos; at = h.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, 12);  // 6 axes: an Allan plot and a residual plot each
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
  auto rsvg = runCli({"report", "--demo", "--no-fit", "--plot", svg.string()}, kNoDisplay);
  ASSERT_EQ(rsvg.exit_code, 0) << rsvg.err;
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  EXPECT_NE(slurp(json).find("\"format\": \"allanite-results\""), std::string::npos);
  EXPECT_EQ(slurp(curves).rfind("run,axis,statistic,unit,tau_s,m,n,dev,dev_lo,dev_hi,alpha,edf,ci_level\n", 0), 0u);
  EXPECT_NE(slurp(coefs).find("\"term\":\"K\""), std::string::npos);
}

TEST_F(CliReport, ReportAndRunWriteTheSpikeAndTailTable) {
  // The per-axis spike / tail QA travels in the record's sources: before, only the workbench
  // handed its import summaries to the report, and `report` / `run` had no such section.
  const fs::path data = dir() / "qa.csv", proj = dir() / "qa.allanite", html = dir() / "qa.html",
                 replayed = dir() / "qa-run.html", json = dir() / "qa.json";
  fs::copy_file(imuLog(), data, fs::copy_options::overwrite_existing);
  auto r = runCli({"report", "--unit", "rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2", "--taus", "octave", "--html", html.string(),
                   "--json", json.string(), "--project", proj.string(), data.string()},
                  kNoDisplay);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto run = runCli({"run", proj.string(), "--report", replayed.string()}, kNoDisplay);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const fs::path& p : {html, replayed}) {
    const std::string h = slurp(p);
    const auto at = h.find("Spikes and heavy tails (per axis)");
    ASSERT_NE(at, std::string::npos) << p;
    for (const char* axis : {"gx", "gy", "gz", "ax", "ay", "az"}) EXPECT_NE(h.find(std::string(">") + axis + "<", at), std::string::npos) << p << ": " << axis;
    EXPECT_NE(h.find("close to Gaussian", at), std::string::npos) << p;
  }
  EXPECT_NE(slurp(json).find("\"signal_shape\""), std::string::npos);
}

TEST_F(CliReport, ProjectReplaysWithIdenticalNumbers) {
  const fs::path data = dir() / "replay.csv";
  fs::copy_file(imuLog(), data, fs::copy_options::overwrite_existing);
  const fs::path proj = dir() / "p.allanite", j1 = dir() / "j1.json", j2 = dir() / "j2.json", rep = dir() / "run.pdf";
  auto r = runCli({"report", "--unit", "rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2", "--taus", "octave", "--region", "N=0.01:1",
                   "--json", j1.string(), "--project", proj.string(), data.string()},
                  kNoDisplay);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto run = runCli({"run", proj.string(), "--json", j2.string(), "--report", rep.string()}, kNoDisplay);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("identical to the stored ones"), std::string::npos) << run.err;
  EXPECT_EQ(withoutTimestamps(slurp(j1)), withoutTimestamps(slurp(j2)));
  EXPECT_GE(pdfPages(rep), 6);
  EXPECT_NE(tool("pdftotext '" + rep.string() + "' -").find("N: 0.01–1 s"), std::string::npos);

  // Changed data: a clear error, exit 2.
  {
    std::ofstream out(data, std::ios::app);
    out << "2000,0,0,0,0,0,9.8\n";
  }
  auto changed = runCli({"run", proj.string(), "--json", j2.string()}, kNoDisplay);
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_NE(changed.err.find("changed since the project was saved"), std::string::npos) << changed.err;
  // Missing data: exit 2 naming the file; the stored results still come out with --stored.
  fs::remove(data);
  auto missing = runCli({"run", proj.string()}, kNoDisplay);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("missing"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find(data.string()), std::string::npos) << missing.err;
  const fs::path j3 = dir() / "j3.json";
  auto stored = runCli({"run", proj.string(), "--stored", "--json", j3.string()}, kNoDisplay);
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  EXPECT_EQ(withoutTimestamps(slurp(j1)), withoutTimestamps(slurp(j3)));
}

TEST_F(CliReport, DemoProjectRoundTrip) {
  const fs::path proj = dir() / "demo.allanite", pdf = dir() / "demo.pdf";
  auto r = runCli({"report", "--demo", "--taus", "octave", "--pdf", pdf.string(), "--project", proj.string()}, kNoDisplay);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(tool("pdftotext -layout '" + pdf.string() + "' -").find("Run-to-run statistics over 3 runs"), std::string::npos);
  auto run = runCli({"run", proj.string()}, kNoDisplay);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("identical"), std::string::npos) << run.err;
}

TEST_F(CliReport, BadProjectsAreClearErrors) {
  const fs::path corrupt = dir() / "corrupt.allanite", newer = dir() / "newer.allanite";
  {
    std::ofstream(corrupt) << "{\"format\": \"allanite-project\", \"schema_version\": 1, \"data\": [";
    std::ofstream(newer) << "{\"format\": \"allanite-project\", \"schema_version\": 99, \"software\": \"Allanite 7.0\"}";
  }
  auto c = runCli({"run", corrupt.string()}, kNoDisplay);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("corrupt or truncated"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find(corrupt.string() + ":1"), std::string::npos) << c.err;
  auto n = runCli({"run", newer.string()}, kNoDisplay);
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.err.find("newer Allanite"), std::string::npos) << n.err;
  auto none = runCli({"run", (dir() / "absent.allanite").string()}, kNoDisplay);
  EXPECT_EQ(none.exit_code, 2);
}

TEST_F(CliReport, UsageErrors) {
  EXPECT_EQ(runCli({"report", "--demo"}).exit_code, 1);                          // no output
  EXPECT_EQ(runCli({"report", "--demo", "--pdf", "x.pdf", "--page", "a5"}).exit_code, 1);
  EXPECT_EQ(runCli({"report", "--pdf", "x.pdf"}).exit_code, 1);                  // no input
  EXPECT_EQ(runCli({"report", "--demo", "--plot", (dir() / "x.gif").string()}, kNoDisplay).exit_code, 1);
  auto w = runCli({"report", "--demo", "--pdf", "/proc/allanite/x.pdf"}, kNoDisplay);
  EXPECT_EQ(w.exit_code, 2);
  EXPECT_NE(w.err.find("allanite: error: /proc/allanite/x.pdf"), std::string::npos) << w.err;
  EXPECT_EQ(runCli({"run"}).exit_code, 1);
  EXPECT_EQ(runCli({"export", "--demo"}).exit_code, 1);
}

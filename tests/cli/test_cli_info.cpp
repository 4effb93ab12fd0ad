// allanite-cli info end to end: exit codes, the stderr format, text and JSON output.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <string>

#include "cli/cli_run.hpp"

using allanite::test::runCli;

namespace {

std::string fixture(const std::string& name) { return std::string(ALLANITE_TEST_DATA_DIR) + "/" + name; }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(CliInfo, DescribesAFile) {
  auto r = runCli({"info", fixture("preamble.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(has(r.out, "delimiter:   comma"));
  EXPECT_TRUE(has(r.out, "header:      yes (line 7)"));
  EXPECT_TRUE(has(r.out, "columns:     time, ax, ay"));
  EXPECT_TRUE(has(r.out, "rows:        10"));
  EXPECT_TRUE(has(r.out, "tau0:        0.01 s (rate 100 Hz"));
  EXPECT_TRUE(has(r.out, "duration:    0.1 s"));
  EXPECT_TRUE(has(r.out, "data kind:   rate"));
  EXPECT_TRUE(has(r.out, "[preamble]"));
}

TEST(CliInfo, JsonHasTheSameFields) {
  auto r = runCli({"info", "--json", fixture("gap.csv"), "--gaps", "split"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "{\"files\":[{\"path\":"));
  EXPECT_TRUE(has(r.out, "\"delimiter\":\"comma\""));
  EXPECT_TRUE(has(r.out, "\"header\":true"));
  EXPECT_TRUE(has(r.out, "\"columns\":[\"time\",\"ax\",\"ay\"]"));
  EXPECT_TRUE(has(r.out, "\"rows\":10"));
  EXPECT_TRUE(has(r.out, "\"tau0\":0.01"));
  EXPECT_TRUE(has(r.out, "\"rate_hz\":100"));
  EXPECT_TRUE(has(r.out, "\"runs\":2"));
  EXPECT_TRUE(has(r.out, "\"gaps\":1,\"gap_lines\":[7]"));
  EXPECT_TRUE(has(r.out, "\"kind\":\"rate\""));
  EXPECT_TRUE(has(r.out, "\"code\":\"gap\""));
}

TEST(CliInfo, InputErrorNamesFileLineAndColumn) {
  const std::string f = fixture("text_cell.csv");
  auto r = runCli({"info", f});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("allanite: error: " + f + ":4:8: ", 0), 0u) << r.err;
}

TEST(CliInfo, TimeProblemUnderStopIsAnInputError) {
  const std::string f = fixture("gap.csv");
  auto r = runCli({"info", f});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("allanite: error: " + f + ":7: gap", 0), 0u) << r.err;
}

TEST(CliInfo, JsonReportsAFailedFileAndGoesOn) {
  auto r = runCli({"info", "--json", fixture("empty.csv"), fixture("run_a.csv")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.out, "\"ok\":false,\"error\":{\"code\":\"layout\""));
  EXPECT_TRUE(has(r.out, "\"rows\":20"));
  EXPECT_TRUE(has(r.err, "allanite: error: " + fixture("empty.csv") + ": the file is empty"));
}

TEST(CliInfo, BadRatesAreUsageErrors) {
  for (const char* rate : {"0", "-5", "nan", "inf", "1e12", "abc"}) {
    auto r = runCli({"info", "--rate", rate, fixture("rate_only.csv")});
    EXPECT_EQ(r.exit_code, 1) << rate;
    EXPECT_TRUE(has(r.err, "allanite: error: --rate")) << r.err;
  }
  auto ok = runCli({"info", "--rate=200", fixture("rate_only.csv")});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(has(ok.out, "tau0:        0.005 s (rate 200 Hz, from --rate)"));
}

TEST(CliInfo, ImportOptionsAreParsed) {
  auto r = runCli({"info", "--delimiter", "semicolon", "--decimal-comma", "--time-column", "1", "--columns", "ay,2",
                   "--scale", "2", "--unit", "g", "--input", "rate", fixture("decimal_comma.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "delimiter:   semicolon, decimal comma"));
  EXPECT_TRUE(has(r.out, "axes:        ay [m/s^2] x19.6133, ax [m/s^2] x19.6133"));
  auto ns = runCli({"info", "--time-unit", "ns", "--time-column", "time_ns", fixture("ns_near_2p63.csv")});
  EXPECT_EQ(ns.exit_code, 0) << ns.err;
  EXPECT_TRUE(has(ns.out, "time column: time_ns (ns)"));
}

TEST(CliInfo, BadOptionValuesAreUsageErrors) {
  const std::string f = fixture("run_a.csv");
  for (std::vector<std::string> args : std::vector<std::vector<std::string>>{
           {"--time-unit", "hours"}, {"--gaps", "fill"}, {"--input", "speed"}, {"--delimiter", "pipe-or-so"},
           {"--scale", "0"}, {"--unit", "furlong"}, {"--columns", "1,,2"}, {"--decimal-comma", "--delimiter", ","},
           {"--frobnicate"}, {"--rate"}}) {
    std::vector<std::string> full{"info"};
    full.insert(full.end(), args.begin(), args.end());
    full.push_back(f);
    auto r = runCli(full);
    EXPECT_EQ(r.exit_code, 1) << args[0] << ": " << r.err;
    EXPECT_TRUE(has(r.err, "allanite: error: ")) << r.err;
  }
  auto none = runCli({"info"});
  EXPECT_EQ(none.exit_code, 1);
}

TEST(CliInfo, MissingFileAndDirectory) {
  auto r = runCli({"info", fixture("nope.csv")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "allanite: error: " + fixture("nope.csv") + ": no such file")) << r.err;
  auto d = runCli({"info", ALLANITE_TEST_DATA_DIR});
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_TRUE(has(d.err, "is a directory")) << d.err;
}

TEST(CliInfo, SameOutputUnderAGermanLocale) {
  auto c = runCli({"info", "--json", fixture("epoch_9_decimals.csv")}, {"LANG=C", "LC_ALL=C"});
  auto de = runCli({"info", "--json", fixture("epoch_9_decimals.csv")}, {"LANG=de_DE.UTF-8", "LC_ALL=de_DE.UTF-8"});
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_EQ(de.exit_code, 0);
  EXPECT_EQ(c.out, de.out);
  EXPECT_TRUE(has(c.out, "\"tau0\":0.0025"));
}

TEST(CliInfo, HelpListsTheImportOptions) {
  auto r = runCli({"info", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(has(r.out, "--gaps stop|split|ignore"));
  EXPECT_TRUE(has(r.out, "--json"));
}

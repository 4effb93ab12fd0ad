// Importer tests: one per case of docs/input-cases.md items 1-22 that concerns the importer, on the
// fixtures of tests/data (made by tests/data/make_fixtures.py) or on files made here at run time.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <dlfcn.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <atomic>
#include <charconv>
#include <chrono>
#include <clocale>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "allanite/import.hpp"
#include "import_text.hpp"
#include "no_threads.hpp"

#include <zlib.h>

namespace fs = std::filesystem;
using namespace allanite;

namespace {

std::string fixture(const std::string& name) { return std::string(ALLANITE_TEST_DATA_DIR) + "/" + name; }

Result<ImportResult> load(const std::string& name, ImportOptions o = {}) { return importFile(fixture(name), o); }

ImportOptions rate100() {
  ImportOptions o;
  o.rate_hz = 100.0;
  return o;
}

// The columns of the BASE fixture: ax = (7 i) mod 5 - 2, ay = (3 i) mod 4, t = 0.01 i.
std::vector<double> baseAx(int n = 10) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back((i * 7) % 5 - 2);
  return v;
}
std::vector<double> baseAy(int n = 10) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back((i * 3) % 4);
  return v;
}

void expectBase(const Result<ImportResult>& r, int n = 10) {
  ASSERT_TRUE(r.ok()) << r.error().toString();
  ASSERT_EQ(r->runs.size(), 1u);
  const Run& run = r->runs[0];
  ASSERT_EQ(run.axes.size(), 2u);
  EXPECT_EQ(run.axes[0].name, "ax");
  EXPECT_EQ(run.axes[1].name, "ay");
  EXPECT_EQ(run.axes[0].data, baseAx(n));
  EXPECT_EQ(run.axes[1].data, baseAy(n));
  EXPECT_NEAR(run.axes[0].tau0, 0.01, 1e-15);
  EXPECT_EQ(r->summary.rows_read, n);
}

void expectError(const Result<ImportResult>& r, ErrorCode code, std::int64_t line, std::int64_t column = -1) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, code) << r.error().toString();
  EXPECT_EQ(r.error().line, line) << r.error().toString();
  if (column >= 0) {
    EXPECT_EQ(r.error().column, column) << r.error().toString();
  }
  EXPECT_FALSE(r.error().path.empty());
}

bool hasWarning(const ImportSummary& s, const std::string& code, std::int64_t line = -1) {
  return std::any_of(s.warnings.begin(), s.warnings.end(),
                     [&](const ImportWarning& w) { return warningCodeName(w.code) == code && (line < 0 || w.line == line); });
}

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("allanite-import-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, ec);
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] fs::path file(const std::string& name, const std::string& content) const {
    fs::path p = path_ / fs::u8path(name);
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string shortest(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

// ---- 1, 2: empty and tiny files -------------------------------------------------------------

TEST(ImportFiles, EmptyFileIsLayoutError) {
  auto r = load("empty.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Layout);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos);
}

TEST(ImportFiles, BlankOnlyIsLayoutError) {
  auto r = load("blank_only.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Layout);
  EXPECT_NE(r.error().message.find("blank"), std::string::npos);
}

TEST(ImportFiles, CommentsOnlyIsLayoutError) {
  auto r = load("comments_only.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Layout);
  EXPECT_NE(r.error().message.find("comment"), std::string::npos);
  EXPECT_EQ(r.error().line, 3);
}

TEST(ImportFiles, HeaderOnlyIsLayoutErrorAtTheHeader) {
  auto r = load("header_only.csv");
  expectError(r, ErrorCode::Layout, 1);
  EXPECT_NE(r.error().message.find("header only"), std::string::npos);
}

TEST(ImportFiles, SingleRowNeedsARateAndThenImportsOneSample) {
  expectError(load("single_row.csv"), ErrorCode::Time, 2);
  auto r = load("single_row.csv", rate100());
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->runs[0].axes[0].data, std::vector<double>{1.5});
  EXPECT_EQ(r->runs[0].axes[1].data, std::vector<double>{2.5});
  EXPECT_DOUBLE_EQ(r->summary.tau0, 0.01);
}

TEST(ImportFiles, FewRowsImportAsTheyAre) {
  auto r = load("few_rows.csv");
  expectBase(r, 3);
}

// ---- 3: encodings -----------------------------------------------------------------------

TEST(ImportEncoding, Utf8BomIsSkipped) {
  auto r = load("bom_utf8.csv");
  expectBase(r);
  EXPECT_EQ(r->summary.column_names[0], "time");
  EXPECT_EQ(r->summary.encoding, "utf-8 bom");
}

TEST(ImportEncoding, Utf16LittleEndianIsDecoded) {
  auto r = load("utf16le.csv");
  expectBase(r);
  EXPECT_EQ(r->summary.encoding, "utf-16le");
}

TEST(ImportEncoding, Utf16BigEndianIsDecoded) {
  auto r = load("utf16be.csv");
  expectBase(r);
  EXPECT_EQ(r->summary.encoding, "utf-16be");
}

TEST(ImportEncoding, Latin1HeaderBecomesUtf8) {
  auto r = load("latin1_header.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.column_names[1], "temp \xC2\xB0" "C");
  EXPECT_EQ(r->summary.column_names[2], "rate \xC2\xB5g");
  EXPECT_TRUE(hasWarning(r->summary, "latin1-header", 1));
  EXPECT_EQ(r->runs[0].axes[0].data, baseAx());
}

// ---- 4: line endings ---------------------------------------------------------------------

TEST(ImportLineEndings, Crlf) { expectBase(load("crlf.csv")); }
TEST(ImportLineEndings, LoneCr) { expectBase(load("cr_only.csv")); }
TEST(ImportLineEndings, Mixed) { expectBase(load("mixed_endings.csv")); }
TEST(ImportLineEndings, NoNewlineAfterTheLastLine) { expectBase(load("no_final_newline.csv")); }

TEST(ImportLineEndings, LineNumbersCountLoneCrAndCrlf) {
  // line 5 of a mixed-ending text has too few fields
  std::string text = "time,ax\r\n0,1\r0.01,2\n0.02,3\r\n0.03\n0.04,5\n";
  auto r = importBuffer(text, "mixed.csv", {});
  expectError(r, ErrorCode::Layout, 5);
}

TEST(ImportLineEndings, TruncatedLastLineIsSkippedWithAWarning) {
  auto r = load("truncated_last_line.csv");
  expectBase(r);
  EXPECT_TRUE(hasWarning(r->summary, "truncated-last-line", 12));
  ASSERT_FALSE(r->summary.skipped.empty());
  EXPECT_EQ(r->summary.skipped.back().reason, "truncated");
  EXPECT_EQ(r->summary.skipped.back().first_line, 12);
}

// ---- 5: binary, long lines, directories, missing and unreadable files --------------------

TEST(ImportFiles, NulBytesAreAnEncodingError) {
  expectError(load("binary_nul.csv"), ErrorCode::Encoding, 3, 7);
}

TEST(ImportFiles, BinaryJunkIsAnEncodingError) {
  auto r = load("binary_junk.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Encoding);
}

TEST(ImportFiles, TenMegabyteLineWithoutNewlineIsRefusedQuickly) {
  TempDir dir;
  std::string text = "time,ax\n0,1\n0.01,2\n0.02,3\n";
  text += std::string(10u << 20, '7');
  auto p = dir.file("long.csv", text);
  auto t0 = std::chrono::steady_clock::now();
  auto r = importFile(p.string(), {});
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expectError(r, ErrorCode::Layout, 5);
  EXPECT_NE(r.error().message.find("longer than"), std::string::npos);
  EXPECT_LT(secs, 5.0);
  // the same through the in-memory parser
  auto m = importBuffer(text, "long.csv", {});
  expectError(m, ErrorCode::Layout, 5);
}

TEST(ImportFiles, DirectoryIsAnIoError) {
  TempDir dir;
  auto r = importFile(dir.path().string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_NE(r.error().message.find("directory"), std::string::npos);
  EXPECT_EQ(r.error().path, dir.path().string());
}

TEST(ImportFiles, MissingFileIsAnIoError) {
  auto r = importFile(fixture("does-not-exist.csv"), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_NE(r.error().message.find("no such file"), std::string::npos);
}

TEST(ImportFiles, UnreadableFile) {
  TempDir dir;
  auto p = dir.file("secret.csv", slurp(fixture("run_a.csv")));
  ::chmod(p.c_str(), 0);
  auto r = importFile(p.string(), {});
  if (::geteuid() == 0) {
    // root reads a mode-000 file: what can be tested is that the result is the real data
    ASSERT_TRUE(r.ok()) << r.error().toString();
    EXPECT_EQ(r->summary.rows_read, 20);
  } else {
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Io);
    EXPECT_NE(r.error().message.find("cannot open"), std::string::npos);
  }
}

// ---- 6: paths ---------------------------------------------------------------------------

TEST(ImportFiles, PathsWithSpacesAndNonAscii) {
  TempDir dir;
  auto p = dir.file("dir with spaces/d\xC3\xA4t\xC3\xA4 \xC3\xBC \xE2\x88\x86.csv", slurp(fixture("few_rows.csv")));
  auto r = importFile(p.string(), {});
  expectBase(r, 3);
  EXPECT_EQ(r->runs[0].source_path, p.string());
  EXPECT_EQ(r->runs[0].name, "d\xC3\xA4t\xC3\xA4 \xC3\xBC \xE2\x88\x86");
  auto bad = dir.file("dir with spaces/bad \xC3\xA9.csv", "time,ax\n0,1\n0.01,x\n0.02,3\n");
  auto e = importFile(bad.string(), {});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().path, bad.string());
  EXPECT_EQ(e.error().toString().rfind(bad.string() + ":3:6: ", 0), 0u) << e.error().toString();
}

// ---- 7: delimiters ----------------------------------------------------------------------

TEST(ImportLayout, Comma) {
  auto r = load("run_a.csv");
  expectBase(r, 20);
  EXPECT_EQ(r->summary.delimiter_name, "comma");
}

TEST(ImportLayout, Semicolon) {
  auto r = load("semicolon.csv");
  expectBase(r);
  EXPECT_EQ(r->summary.delimiter_name, "semicolon");
}

TEST(ImportLayout, Tab) {
  auto r = load("tab.tsv");
  expectBase(r);
  EXPECT_EQ(r->summary.delimiter_name, "tab");
}

TEST(ImportLayout, RunsOfSpaces) {
  auto r = load("spaces.txt");
  expectBase(r);
  EXPECT_EQ(r->summary.delimiter_name, "whitespace");
}

TEST(ImportLayout, TabAndSpaceMixed) {
  auto r = load("tab_space_mixed.txt");
  expectBase(r);
  EXPECT_EQ(r->summary.delimiter_name, "whitespace");
}

TEST(ImportLayout, TrailingDelimiter) {
  auto r = load("trailing_delimiter.csv");
  expectBase(r);
  EXPECT_EQ(r->summary.column_names.size(), 3u);
}

TEST(ImportLayout, DelimiterOverride) {
  ImportOptions o;
  o.delimiter = ';';
  expectBase(load("semicolon.csv", o));
  // forcing the wrong one: the fields do not split, a clear number error
  auto r = load("run_a.csv", o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Number);
  EXPECT_EQ(r.error().line, 2);
}

// ---- 8: quoting, names, no header --------------------------------------------------------

TEST(ImportLayout, QuotedFieldsWithTheDelimiterInside) {
  auto r = load("quoted.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const auto& s = r->summary;
  ASSERT_EQ(s.column_names.size(), 3u);
  EXPECT_EQ(s.column_names[0], "time, s");
  EXPECT_EQ(s.column_names[1], "acc \"x\"");
  EXPECT_EQ(s.column_names[2], "note");
  EXPECT_TRUE(s.time.has_time_column);
  ASSERT_EQ(r->runs[0].axes.size(), 1u);  // "note" is text
  EXPECT_EQ(r->runs[0].axes[0].data, baseAx());
  EXPECT_TRUE(hasWarning(s, "ignored-column"));
}

TEST(ImportLayout, DuplicateAndEmptyColumnNames) {
  auto r = load("duplicate_names.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const auto& n = r->summary.column_names;
  ASSERT_EQ(n.size(), 4u);
  EXPECT_EQ(n[1], "ax");
  EXPECT_EQ(n[2], "ax#3");
  EXPECT_EQ(n[3], "col4");
  EXPECT_TRUE(hasWarning(r->summary, "column-name", 1));
  EXPECT_EQ(r->runs[0].axes[2].data[9], 27.0);
}

TEST(ImportLayout, NoHeaderGetsColNames) {
  auto r = load("no_header.csv", rate100());
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_FALSE(r->summary.has_header);
  EXPECT_EQ(r->summary.column_names, (std::vector<std::string>{"col1", "col2"}));
  EXPECT_EQ(r->runs[0].axes[0].data, baseAx());
  EXPECT_EQ(r->runs[0].axes[1].data, baseAy());
  // without a rate and without a time column: a clear time error
  auto e = load("no_header.csv");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code, ErrorCode::Time);
  EXPECT_NE(e.error().message.find("--rate"), std::string::npos);
}

// ---- 9: preamble ------------------------------------------------------------------------

TEST(ImportLayout, PreambleBeforeTheHeader) {
  auto r = load("preamble.csv");
  expectBase(r);
  const auto& s = r->summary;
  EXPECT_EQ(s.header_line, 7);
  EXPECT_EQ(s.first_data_line, 8);
  EXPECT_TRUE(hasWarning(s, "preamble", 1));
  std::int64_t preamble = 0, comment = 0;
  for (const auto& k : s.skipped) {
    if (k.reason == "preamble") preamble = k.count;
    if (k.reason == "comment") comment = k.count;
  }
  EXPECT_EQ(preamble, 2);
  EXPECT_EQ(comment, 3);
}

TEST(ImportLayout, HashTimestampHeaderInNanoseconds) {
  auto r = load("hash_timestamp.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const auto& s = r->summary;
  EXPECT_TRUE(s.has_header);
  EXPECT_EQ(s.column_names[0], "timestamp [ns]");
  EXPECT_EQ(s.time.unit, TimeUnit::Nanoseconds);
  EXPECT_DOUBLE_EQ(s.tau0, 0.005);
  EXPECT_EQ(s.time.jitter_max, 0.0);
  ASSERT_EQ(r->runs[0].axes.size(), 2u);
  EXPECT_EQ(r->runs[0].axes[1].name, "w_RS_S_y [rad s^-1]");
  EXPECT_DOUBLE_EQ(r->runs[0].axes[1].data[9], -0.018);
  EXPECT_NEAR(r->runs[0].start_time, 1403636579.758555392, 1e-6);
}

// ---- 10: field counts -------------------------------------------------------------------

TEST(ImportLayout, TooFewFields) {
  auto r = load("too_few_fields.csv");
  expectError(r, ErrorCode::Layout, 6);
  EXPECT_NE(r.error().message.find("too few"), std::string::npos);
}

TEST(ImportLayout, TooManyFields) {
  auto r = load("too_many_fields.csv");
  expectError(r, ErrorCode::Layout, 6);
  EXPECT_NE(r.error().message.find("too many"), std::string::npos);
}

// ---- 11: number syntax ------------------------------------------------------------------

TEST(ImportNumbers, ValidForms) {
  auto r = load("numbers_valid.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const auto& v = r->runs[0].axes[0].data;
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0], 1.0);   // +1
  EXPECT_EQ(v[1], 1.0);   // " 1 "
  EXPECT_EQ(v[2], 1.0);   // 1.
  EXPECT_EQ(v[3], 0.5);   // .5
  EXPECT_EQ(v[4], 1e-3);  // 1E-3
  EXPECT_EQ(v[5], 0.0);   // -0
  EXPECT_TRUE(std::signbit(v[5]));
}

class InvalidNumber : public ::testing::TestWithParam<const char*> {};
TEST_P(InvalidNumber, IsAnErrorWithLineAndColumn) {
  auto r = load(std::string("bad_number_") + GetParam() + ".csv");
  expectError(r, ErrorCode::Number, 4, 6);
  EXPECT_NE(r.error().message.find("not a number"), std::string::npos) << r.error().message;
}
INSTANTIATE_TEST_SUITE_P(ImportNumbers, InvalidNumber,
                         ::testing::Values("hex", "underscore", "exp", "double_sign", "double_dot", "thousands"));

TEST(ImportNumbers, ThousandsSeparatorInACommaFileIsAFieldCountError) {
  expectError(load("thousands_comma.csv"), ErrorCode::Layout, 4);
}

// ---- 12: decimal comma -------------------------------------------------------------------

TEST(ImportNumbers, DecimalCommaIsAnErrorWithoutTheMode) {
  auto r = load("decimal_comma.csv");
  expectError(r, ErrorCode::Number, 2, 1);
  EXPECT_NE(r.error().message.find("--decimal-comma"), std::string::npos);
  auto s = load("decimal_comma_no_time.csv", rate100());
  expectError(s, ErrorCode::Number, 1, 1);
}

TEST(ImportNumbers, DecimalCommaMode) {
  ImportOptions o;
  o.decimal_comma = true;
  o.time_column = "zeit";
  auto r = load("decimal_comma.csv", o);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.delimiter_name, "semicolon");
  EXPECT_DOUBLE_EQ(r->summary.tau0, 0.01);
  const auto& ax = r->runs[0].axes[0].data;
  const auto& ay = r->runs[0].axes[1].data;
  ASSERT_EQ(ax.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_DOUBLE_EQ(ax[static_cast<std::size_t>(i)], 1.5 + i);
    EXPECT_DOUBLE_EQ(ay[static_cast<std::size_t>(i)], 2.3 - i);
  }
  ImportOptions p = rate100();
  p.decimal_comma = true;
  auto s = load("decimal_comma_no_time.csv", p);
  ASSERT_TRUE(s.ok()) << s.error().toString();
  EXPECT_EQ(s->runs[0].axes[0].data, (std::vector<double>{1.5, 1.6, 1.7, 1.8}));
  EXPECT_EQ(s->runs[0].axes[1].data, (std::vector<double>{2.3, 2.4, 2.5, 2.6}));
}

// ---- 13: non-finite, empty, text ---------------------------------------------------------

class NonFinite : public ::testing::TestWithParam<const char*> {};
TEST_P(NonFinite, IsAnErrorWithLineAndColumn) {
  auto r = load(std::string("nonfinite_") + GetParam() + ".csv");
  expectError(r, ErrorCode::Number, 4, 6);
}
INSTANTIATE_TEST_SUITE_P(ImportNumbers, NonFinite, ::testing::Values("nan", "NaN", "inf", "minus_infinity", "1e999"));

TEST(ImportNumbers, NanMessageSaysSo) {
  auto r = load("nonfinite_NaN.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("NaN and infinity are not accepted"), std::string::npos);
  auto big = load("nonfinite_1e999.csv");
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.error().message.find("range"), std::string::npos);
}

TEST(ImportNumbers, EmptyCell) {
  auto r = load("empty_cell.csv");
  expectError(r, ErrorCode::Number, 3, 6);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos);
}

TEST(ImportNumbers, TextInANumericColumn) {
  auto r = load("text_cell.csv");
  expectError(r, ErrorCode::Number, 4, 8);
  EXPECT_NE(r.error().message.find("'oops'"), std::string::npos);
}

// ---- 14: locale ----------------------------------------------------------------------------

TEST(ImportLocale, ResultsDoNotDependOnTheProcessLocale) {
  ImportOptions o;
  auto c_result = load("epoch_9_decimals.csv", o);
  ASSERT_TRUE(c_result.ok());
  const char* set = std::setlocale(LC_ALL, "de_DE.UTF-8");
  if (!set) {
    GTEST_FAIL() << "the de_DE.UTF-8 locale is missing: scripts/test.sh generates it (install_missing in "
                    "scripts/common.sh runs locale-gen); run it once as root";
  }
  auto de = load("epoch_9_decimals.csv", o);
  ImportOptions dc;
  dc.decimal_comma = true;
  dc.time_column = "zeit";
  auto de_comma = load("decimal_comma.csv", dc);
  auto de_bad = load("decimal_comma.csv");
  std::setlocale(LC_ALL, "C");
  ASSERT_TRUE(de.ok());
  EXPECT_EQ(de->runs[0].axes[0].data, c_result->runs[0].axes[0].data);
  EXPECT_EQ(de->summary.tau0, c_result->summary.tau0);
  EXPECT_EQ(de->runs[0].start_time, c_result->runs[0].start_time);
  ASSERT_TRUE(de_comma.ok());
  EXPECT_DOUBLE_EQ(de_comma->runs[0].axes[0].data[1], 2.5);
  ASSERT_FALSE(de_bad.ok());  // "1,5" is still not a number without --decimal-comma
  EXPECT_EQ(de_bad.error().code, ErrorCode::Number);
}

// ---- 15: time order -------------------------------------------------------------------------

TEST(ImportTime, NonMonotonicStopSplitIgnore) {
  expectError(load("non_monotonic.csv"), ErrorCode::Time, 7);
  ImportOptions split;
  split.gaps = GapPolicy::Split;
  auto s = load("non_monotonic.csv", split);
  ASSERT_TRUE(s.ok()) << s.error().toString();
  ASSERT_EQ(s->runs.size(), 2u);
  EXPECT_EQ(s->runs[0].axes[0].size(), 5);
  EXPECT_EQ(s->runs[1].axes[0].size(), 5);
  EXPECT_EQ(s->runs[1].first_line, 7);
  ImportOptions ignore;
  ignore.gaps = GapPolicy::Ignore;
  auto g = load("non_monotonic.csv", ignore);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->runs.size(), 1u);
  EXPECT_EQ(g->summary.time.non_monotonic, 1);
  EXPECT_EQ(g->summary.time.non_monotonic_lines, std::vector<std::int64_t>{7});
  EXPECT_TRUE(hasWarning(g->summary, "non-monotonic", 7));
}

TEST(ImportTime, DuplicateStamps) {
  auto r = load("duplicate_time.csv");
  expectError(r, ErrorCode::Time, 7);
  EXPECT_NE(r.error().message.find("duplicate"), std::string::npos);
  ImportOptions ignore;
  ignore.gaps = GapPolicy::Ignore;
  auto g = load("duplicate_time.csv", ignore);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->summary.time.duplicates, 1);
  EXPECT_EQ(g->summary.time.duplicate_lines, std::vector<std::int64_t>{7});
}

TEST(ImportTime, ConstantTimeColumn) {
  auto r = load("constant_time.csv");
  expectError(r, ErrorCode::Time, 3);
  EXPECT_NE(r.error().message.find("constant"), std::string::npos);
}

// ---- 16: gaps and jitter ----------------------------------------------------------------------

TEST(ImportTime, GapStopSplitIgnore) {
  auto stop = load("gap.csv");
  expectError(stop, ErrorCode::Time, 7);
  EXPECT_NE(stop.error().message.find("gap"), std::string::npos);
  ImportOptions split;
  split.gaps = GapPolicy::Split;
  auto s = load("gap.csv", split);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->runs.size(), 2u);
  EXPECT_EQ(s->runs[0].axes[0].data, baseAx(5));
  EXPECT_EQ(s->runs[1].axes[0].data, (std::vector<double>{baseAx(13)[8], baseAx(13)[9], baseAx(13)[10],
                                                           baseAx(13)[11], baseAx(13)[12]}));
  EXPECT_EQ(s->runs[1].first_line, 7);
  EXPECT_NEAR(s->runs[1].start_time, 0.08, 1e-9);
  EXPECT_EQ(s->runs[1].name, "gap #2");
  ImportOptions ignore;
  ignore.gaps = GapPolicy::Ignore;
  auto g = load("gap.csv", ignore);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->runs.size(), 1u);
  EXPECT_EQ(g->runs[0].axes[0].size(), 10);
  EXPECT_EQ(g->summary.time.gaps, 1);
  EXPECT_EQ(g->summary.time.gap_lines, std::vector<std::int64_t>{7});
  EXPECT_DOUBLE_EQ(g->summary.tau0, 0.01);
}

TEST(ImportTime, ManyGapsSplitIntoRuns) {
  ImportOptions split;
  split.gaps = GapPolicy::Split;
  auto r = load("many_gaps.csv", split);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->runs.size(), 5u);
  for (const auto& run : r->runs) EXPECT_EQ(run.axes[0].size(), 4);
  EXPECT_EQ(r->summary.time.gaps, 4);
  EXPECT_EQ(r->summary.time.gap_lines, (std::vector<std::int64_t>{6, 10, 14, 18}));
}

TEST(ImportTime, JitteryStepsGiveTheMedianAndJitterStatistics) {
  auto r = load("jitter.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  // the same stamps computed here, their median step
  std::vector<double> t, dt;
  for (int k = 0; k < 50; ++k) t.push_back(std::round((k * 0.01 + ((k * 37) % 11 - 5) * 0.0002) * 1e4) / 1e4);
  for (std::size_t k = 1; k < t.size(); ++k) dt.push_back(t[k] - t[k - 1]);
  std::sort(dt.begin(), dt.end());
  const double median = dt[(dt.size() - 1) / 2];
  EXPECT_NEAR(r->summary.tau0, median, 1e-9);
  EXPECT_EQ(r->summary.time.gaps, 0);
  double mean = 0, ss = 0;
  for (double d : dt) mean += d / static_cast<double>(dt.size());
  for (double d : dt) ss += (d - mean) * (d - mean) / static_cast<double>(dt.size());
  EXPECT_NEAR(r->summary.time.jitter_sd, std::sqrt(ss), 1e-6);
  EXPECT_NEAR(r->summary.time.max_dt, dt.back(), 1e-6);
  EXPECT_NEAR(r->summary.time.min_dt, dt.front(), 1e-6);
}

// ---- 17: time formats -------------------------------------------------------------------------

TEST(ImportTime, EpochSecondsWithNineDecimalsKeepTheStep) {
  auto r = load("epoch_9_decimals.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.tau0, 0.0025);        // exact: the step is taken in decimal arithmetic
  EXPECT_EQ(r->summary.time.jitter_max, 0.0);
  EXPECT_EQ(r->summary.time.gaps, 0);
  EXPECT_EQ(r->summary.rows_read, 400);
  EXPECT_NEAR(r->runs[0].start_time, 1700000000.123456789, 1e-6);
}

TEST(ImportTime, IntegerNanosecondsNear2To63) {
  auto r = load("ns_near_2p63.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.time.unit, TimeUnit::Nanoseconds);
  EXPECT_EQ(r->summary.tau0, 0.01);
  EXPECT_EQ(r->summary.time.jitter_max, 0.0);
  EXPECT_EQ(r->summary.time.non_monotonic, 0);
}

TEST(ImportTime, NegativeTimes) {
  auto r = load("negative_times.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_DOUBLE_EQ(r->summary.tau0, 0.01);
  EXPECT_NEAR(r->runs[0].start_time, -0.05, 1e-12);
  EXPECT_EQ(r->summary.time.gaps + r->summary.time.non_monotonic, 0);
}

TEST(ImportTime, WrappingTickCounterIsUnwrappedAndReported) {
  auto r = load("tick_wrap_u32.csv");
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.time.unit, TimeUnit::Microseconds);
  EXPECT_DOUBLE_EQ(r->summary.tau0, 0.01);
  EXPECT_EQ(r->summary.time.wraps, 1);
  EXPECT_EQ(r->summary.time.non_monotonic, 0);
  EXPECT_TRUE(hasWarning(r->summary, "counter-wrap", 6));
  EXPECT_EQ(r->runs[0].axes[0].size(), 10);
}

TEST(ImportTime, TimeUnitOptionOverridesTheName) {
  ImportOptions o;
  o.time_unit = TimeUnit::Milliseconds;
  auto r = load("ns_near_2p63.csv", o);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->summary.tau0, 1e4);  // 1e7 ms
  EXPECT_TRUE(hasWarning(r->summary, "time-unit"));
}

// ---- 18: rate ---------------------------------------------------------------------------------

TEST(ImportTime, BadRatesAreUsageErrors) {
  for (double rate : {0.0, -100.0, std::nan(""), static_cast<double>(INFINITY), 1e12}) {
    ImportOptions o;
    o.rate_hz = rate;
    auto r = load("rate_only.csv", o);
    ASSERT_FALSE(r.ok()) << rate;
    EXPECT_EQ(r.error().code, ErrorCode::Usage) << rate;
  }
  auto ok = load("rate_only.csv", rate100());
  ASSERT_TRUE(ok.ok());
  EXPECT_DOUBLE_EQ(ok->summary.tau0, 0.01);
  EXPECT_TRUE(ok->summary.rate_from_option);
}

// ---- 19: constant and clipped signals ----------------------------------------------------------

TEST(ImportSignals, ConstantSignalWarns) {
  auto r = load("constant_signal.csv");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(hasWarning(r->summary, "constant-signal"));
  EXPECT_EQ(r->runs[0].axes[0].data, std::vector<double>(100, 1.25));
}

TEST(ImportSignals, ClippedSignalWarns) {
  auto r = load("clipped.csv");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(hasWarning(r->summary, "clipped"));
  EXPECT_FALSE(hasWarning(r->summary, "constant-signal"));
  // a clean signal does not warn
  auto clean = load("jitter.csv");
  ASSERT_TRUE(clean.ok());
  EXPECT_FALSE(hasWarning(clean->summary, "clipped"));
}

// ---- 20: large offset, tiny noise: every digit kept ----------------------------------------------

TEST(ImportSignals, LargeOffsetTinyNoiseRoundTripsExactly) {
  std::mt19937_64 rng(20);
  std::normal_distribution<double> noise(0.0, 1e-7);
  std::vector<double> x;
  std::string text = "time,ax\n";
  for (int k = 0; k < 2000; ++k) {
    x.push_back(9.80665 + noise(rng));
    text += shortest(k * 0.01) + "," + shortest(x.back()) + "\n";
  }
  auto r = importBuffer(text, "offset.csv", {});
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->runs[0].axes[0].data, x);  // bit-exact
}

// ---- 21: quantization -----------------------------------------------------------------------------

TEST(ImportSignals, PrintedResolutionNearTheNoiseWarns) {
  auto r = load("quantized_6dp.csv");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(hasWarning(r->summary, "quantization"));
  auto counts = load("integer_counts.csv");
  ASSERT_TRUE(counts.ok());
  EXPECT_TRUE(hasWarning(counts->summary, "quantization"));
  // a resolution far below the noise: no warning
  auto fine = load("jitter.csv");
  ASSERT_TRUE(fine.ok());
  EXPECT_FALSE(hasWarning(fine->summary, "quantization"));
}

// ---- 22: 64-bit sizes --------------------------------------------------------------------------

TEST(ImportHuge, IndexArithmeticIs64Bit) {
  // rows and lines beyond 2^31 in the row -> line map
  detail::RegionState st;
  const std::int64_t big = std::int64_t{3} << 31;
  st.jumps = {{0, 5}, {big, big + 100}};
  EXPECT_EQ(st.lineOfRow(10), 15);
  EXPECT_EQ(st.lineOfRow(big - 1), big + 4);
  EXPECT_EQ(st.lineOfRow(big + 7), big + 107);
  // exact stamps beyond 2^63 ns parse (uint64 tick counters)
  detail::TimeFixed t = 0;
  bool integral = false;
  const std::string s = "18446744073709551615";
  ASSERT_TRUE(detail::toTimeFixed(s.data(), s.data() + s.size(), '.', t, integral));
  EXPECT_TRUE(integral);
  EXPECT_EQ(static_cast<unsigned long long>(t / static_cast<detail::TimeFixed>(1000000000) / 1000000000),
            18446744073709551615ull);
  static_assert(std::is_same_v<decltype(ImportSummary{}.rows_read), std::int64_t>);
  static_assert(std::is_same_v<decltype(Axis{}.size()), std::int64_t>);
}

TEST(ImportHuge, ProgressAndCancel) {
  TempDir dir;
  std::string text = "time,ax,ay,az\n";
  for (int k = 0; k < 400000; ++k)
    text += shortest(k * 0.01) + "," + std::to_string(k % 7) + "," + std::to_string(k % 5) + ",1.5\n";
  auto p = dir.file("big.csv", text);
  std::vector<double> seen;
  auto r = importFile(p.string(), {}, [&](double f) {
    seen.push_back(f);
    return true;
  });
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.rows_read, 400000);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  auto c = importFile(p.string(), {}, [](double f) { return f < 0.05; });
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::Cancelled);
}

// ---- parallel parse == serial parse, with line numbers ------------------------------------------

TEST(ImportParallel, TwoThreadsGiveTheSameResultAndLines) {
  TempDir dir;
  std::string text = "# big file\ntime,ax,ay\n";
  const int n = 700000;  // ~ 16 MB: above the parallel threshold
  for (int k = 0; k < n; ++k) {
    if (k == 100000) text += "\n";  // a blank line in the first half: region B moves down by one row
    if (k == 600000) text += "\n# a comment in the second half\n";
    text += shortest(k * 0.01) + "," + shortest(std::sin(k * 0.1)) + "," + std::to_string(k % 11) + "\n";
  }
  auto p = dir.file("par.csv", text);
  ImportOptions one, two;
  one.threads = 1;
  two.threads = 2;
  auto a = importFile(p.string(), one);
  auto b = importFile(p.string(), two);
  ASSERT_TRUE(a.ok()) << a.error().toString();
  ASSERT_TRUE(b.ok()) << b.error().toString();
  EXPECT_EQ(a->summary.rows_read, n);
  EXPECT_EQ(b->summary.rows_read, n);
  EXPECT_EQ(a->runs[0].axes[0].data, b->runs[0].axes[0].data);
  EXPECT_EQ(a->runs[0].axes[1].data, b->runs[0].axes[1].data);
  EXPECT_EQ(a->summary.tau0, b->summary.tau0);
  EXPECT_NEAR(a->summary.tau0, 0.01, 1e-12);  // the histogram median of 700k steps
  EXPECT_EQ(a->summary.time.gaps, 0);
  EXPECT_EQ(a->summary.time.jitter_max, b->summary.time.jitter_max);
  EXPECT_EQ(b->summary.lines, n + 5);
  // an error late in the second half: same line either way
  std::string bad = text;
  const std::string needle = "\n" + shortest(650000 * 0.01) + ",";
  auto at = bad.find(needle);
  ASSERT_NE(at, std::string::npos);
  bad.insert(at + needle.size(), "x");
  auto q = dir.file("bad.csv", bad);
  auto ea = importFile(q.string(), one);
  auto eb = importFile(q.string(), two);
  ASSERT_FALSE(ea.ok());
  ASSERT_FALSE(eb.ok());
  EXPECT_EQ(ea.error().line, 650000 + 2 + 2 + 1 + 1);
  EXPECT_EQ(eb.error().line, ea.error().line);
  EXPECT_EQ(eb.error().column, ea.error().column);
  // a gap in the second half, split: same runs
  ImportOptions split2 = two;
  split2.gaps = GapPolicy::Split;
  std::string gap = text;
  auto g = gap.find("\n" + shortest(500000 * 0.01) + ",");
  auto g_end = gap.find("\n" + shortest(500010 * 0.01) + ",");
  gap.erase(g, g_end - g);
  auto gp = dir.file("gap.csv", gap);
  auto sg = importFile(gp.string(), split2);
  ASSERT_TRUE(sg.ok()) << sg.error().toString();
  ASSERT_EQ(sg->runs.size(), 2u);
  EXPECT_EQ(sg->runs[0].axes[0].size(), 500000);
  EXPECT_EQ(sg->runs[1].first_line, 500010 + 3 - 10 + 1);  // ten rows were removed, one blank line added
  EXPECT_NEAR(sg->runs[1].start_time, 500010 * 0.01, 1e-6);
}

// ---- gzip, several files, units, streaming ------------------------------------------------------

TEST(ImportFiles, GzipIsDecompressed) {
  auto r = load("data.csv.gz");
  expectBase(r);
  EXPECT_TRUE(r->summary.gzip);
  EXPECT_EQ(r->runs[0].name, "data");
}

TEST(ImportFiles, SeveralFilesAreRunsOfTheSameAxes) {
  std::vector<ImportSummary> sums;
  auto r = importFiles({fixture("run_a.csv"), fixture("run_b.csv")}, {}, &sums);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  ASSERT_EQ(r->runs.size(), 2u);
  EXPECT_EQ(r->runs[0].axes[0].size(), 20);
  EXPECT_EQ(r->runs[1].axes[0].size(), 30);
  EXPECT_NEAR(r->runs[1].start_time, 100.0, 1e-9);
  EXPECT_EQ(sums.size(), 2u);
  auto m = importFiles({fixture("run_a.csv"), fixture("run_mismatch.csv")}, {});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Layout);
  EXPECT_EQ(m.error().path, fixture("run_mismatch.csv"));
}

TEST(ImportUnits, ScaleAndUnitGiveSi) {
  ImportOptions o;
  o.columns = {"ax_counts", "3"};
  o.scales = {0.000061, 1.0};
  o.units = {"g", "deg/s"};
  auto r = load("units_g.csv", o);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const auto& ax = r->runs[0].axes[0];
  const auto& gz = r->runs[0].axes[1];
  EXPECT_EQ(ax.unit, "m/s^2");
  EXPECT_EQ(gz.unit, "rad/s");
  EXPECT_DOUBLE_EQ(ax.data[1], 16385 * 0.000061 * 9.80665);
  EXPECT_DOUBLE_EQ(gz.data[1], 0.5 * std::numbers::pi / 180.0);
  EXPECT_EQ(r->summary.kind, DataKind::Rate);
  ImportOptions inc;
  inc.kind = DataKind::Increment;
  inc.units = {"deg"};
  inc.columns = {"gz_dps"};
  auto i = load("units_g.csv", inc);
  ASSERT_TRUE(i.ok());
  EXPECT_EQ(i->runs[0].axes[0].kind, DataKind::Increment);
  EXPECT_EQ(i->runs[0].axes[0].unit, "rad");
  ImportOptions wrong;
  wrong.units = {"furlong"};
  auto w = load("units_g.csv", wrong);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, ErrorCode::Usage);
  ImportOptions missing;
  missing.columns = {"gx"};
  auto mc = load("units_g.csv", missing);
  ASSERT_FALSE(mc.ok());
  EXPECT_EQ(mc.error().code, ErrorCode::Layout);
  EXPECT_NE(mc.error().message.find("'gx'"), std::string::npos);
}

TEST(ImportStream, ChunksMatchTheWholeImport) {
  TempDir dir;
  std::string text = "time,ax,ay\n";
  for (int k = 0; k < 200000; ++k)
    text += shortest(k * 0.01) + "," + shortest(std::cos(k * 0.3)) + "," + std::to_string(k % 9) + "\n";
  auto p = dir.file("stream.csv", text);
  auto whole = importFile(p.string(), {});
  ASSERT_TRUE(whole.ok());
  std::vector<double> ax, ay;
  std::int64_t chunks = 0;
  ImportSummary s;
  auto st = streamFile(p.string(), {}, [&](const StreamChunk& c) {
    ++chunks;
    EXPECT_LE(c.rows(), 65536);
    EXPECT_EQ(c.first_sample, static_cast<std::int64_t>(ax.size()));
    EXPECT_EQ(c.tau0, 0.01);
    ax.insert(ax.end(), c.axes[0].begin(), c.axes[0].end());
    ay.insert(ay.end(), c.axes[1].begin(), c.axes[1].end());
    return true;
  }, &s);
  ASSERT_TRUE(st.ok()) << st.error().toString();
  EXPECT_GE(chunks, 4);
  EXPECT_EQ(ax, whole->runs[0].axes[0].data);
  EXPECT_EQ(ay, whole->runs[0].axes[1].data);
  EXPECT_EQ(s.rows_read, 200000);
  // a gap under split: a new segment; under stop: an error with the line
  std::string gap = text;
  auto g = gap.find("\n" + shortest(150000 * 0.01) + ",");
  auto g_end = gap.find("\n" + shortest(150005 * 0.01) + ",");
  gap.erase(g, g_end - g);
  auto gp = dir.file("gap.csv", gap);
  ImportOptions split;
  split.gaps = GapPolicy::Split;
  std::int64_t last_segment = 0, seg1_rows = 0;
  auto sg = streamFile(gp.string(), split, [&](const StreamChunk& c) {
    last_segment = c.segment;
    if (c.segment == 1) seg1_rows += c.rows();
    return true;
  });
  ASSERT_TRUE(sg.ok());
  EXPECT_EQ(last_segment, 1);
  EXPECT_EQ(seg1_rows, 200000 - 150005);
  auto stop = streamFile(gp.string(), {}, [](const StreamChunk&) { return true; });
  ASSERT_FALSE(stop.ok());
  EXPECT_EQ(stop.error().code, ErrorCode::Time);
  EXPECT_EQ(stop.error().line, 150005 + 2 - 5);  // five rows were removed
  auto cancel = streamFile(p.string(), {}, [](const StreamChunk&) { return false; });
  ASSERT_FALSE(cancel.ok());
  EXPECT_EQ(cancel.error().code, ErrorCode::Cancelled);
}

// ---- the exact fast decimal conversion equals std::from_chars ---------------------------------

TEST(ImportNumbers, FastConversionEqualsFromChars) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> digits(1, 19), frac(0, 19), expo(-30, 30), kind(0, 3);
  for (int i = 0; i < 200000; ++i) {
    std::string s;
    if (rng() & 1) s += '-';
    int nd = digits(rng);
    for (int d = 0; d < nd; ++d) s += static_cast<char>('0' + rng() % 10);
    int k = kind(rng);
    if (k >= 1) {
      s += '.';
      int nf = frac(rng);
      for (int d = 0; d < nf; ++d) s += static_cast<char>('0' + rng() % 10);
    }
    if (k == 3) s += "e" + std::to_string(expo(rng));
    auto scan = detail::scanNumber(s.data(), s.data() + s.size(), '.');
    ASSERT_TRUE(scan.ok && scan.end == s.data() + s.size()) << s;
    double fast = 0, ref = 0;
    ASSERT_EQ(detail::convertNumber(scan, s.data(), s.data() + s.size(), false, fast), detail::NumStatus::Ok) << s;
    std::from_chars(s[0] == '+' ? s.data() + 1 : s.data(), s.data() + s.size(), ref);
    ASSERT_EQ(fast, ref) << s;
    ASSERT_EQ(std::signbit(fast), std::signbit(ref)) << s;
  }
}

// The 17-19 digit path (Eisel-Lemire, std::from_chars only where its product cannot decide) and the
// eight-at-a-time scan behind it give std::from_chars's double, bit for bit, on four million
// strings as the parser sees them (followed by a line end and padding): doubles printed with
// 15-19 significant digits from 1e-30 to 1e30, random 1-19 digit mantissas with leading zeros,
// fractions and exponents from -45 to 45, and random 19-digit mantissas (of which ~450 would
// round wrongly without the midpoint fallback).
TEST(ImportNumbers, SeventeenDigitPathEqualsFromCharsOnMillionsOfStrings) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> mag(-30.0, 30.0);
  std::uniform_int_distribution<int> prec(15, 19), ndig(1, 19), lead(0, 6), expo(-45, 45);
  std::string buf;
  long long mismatches = 0;
  for (int i = 0; i < 4000000; ++i) {
    char text[96];
    int n = 0;
    if (i % 4 == 3) {  // 19 digits d.dddddddddddddddddde-10..9: ~1 in 2000 is a 64-bit midpoint
      const std::string d = std::to_string(1000000000000000000ull + rng() % 9000000000000000000ull);
      n = std::snprintf(text, sizeof text, "%c.%se%d", d[0], d.c_str() + 1, static_cast<int>(rng() % 20) - 10);
    } else if (i % 2 == 0) {
      const double v = (rng() & 1 ? -1.0 : 1.0) * std::pow(10.0, mag(rng)) * (1.0 + static_cast<double>(rng() % 100000) / 1e5);
      n = std::snprintf(text, sizeof text, "%.*g", prec(rng), v);
    } else {
      std::string t;
      if (rng() & 1) t += '-';
      const int nd = ndig(rng), point = static_cast<int>(rng() % (nd + 1));
      if (point == 0) t += "0.";
      for (int z = lead(rng); point == 0 && z > 0; --z) t += '0';
      for (int d = 0; d < nd; ++d) {
        if (d == point && point > 0) t += '.';
        t += static_cast<char>('0' + (d == 0 ? 1 + rng() % 9 : rng() % 10));
      }
      if (rng() % 3 == 0) t += "e" + std::to_string(expo(rng));
      n = std::snprintf(text, sizeof text, "%s", t.c_str());
    }
    buf.assign(text, static_cast<std::size_t>(n));
    buf += '\n';
    buf.append(48, ' ');
    const char* b = buf.data();
    const auto scan = detail::scanNumber(b, b + buf.size(), '.');
    ASSERT_TRUE(scan.ok) << text;
    ASSERT_EQ(scan.end, b + n) << text;
    double fast = 0, ref = 0;
    ASSERT_EQ(detail::convertNumber(scan, b, scan.end, false, fast), detail::NumStatus::Ok) << text;
    std::from_chars(b, b + n, ref);
    if (std::memcmp(&fast, &ref, sizeof fast) != 0 && ++mismatches < 10)
      ADD_FAILURE() << text << ": " << fast << " instead of " << ref;
  }
  EXPECT_EQ(mismatches, 0);
}

// The eight-digits-at-a-time scan equals the byte-wise one on every shape a logger prints (and
// on broken ones): the same end, flags and fraction digits, and the same double.
TEST(ImportNumbers, WordScanEqualsByteScan) {
  std::mt19937_64 rng(5);
  const std::string alphabet = "0123456789.eE+-,x ";
  std::uniform_int_distribution<int> len(0, 30), pick(0, static_cast<int>(alphabet.size()) - 1), kind(0, 4);
  std::uniform_real_distribution<double> mag(-12.0, 12.0);
  for (int i = 0; i < 300000; ++i) {
    std::string s;
    switch (kind(rng)) {
      case 0:  // random bytes of number characters
        for (int n = len(rng); n > 0; --n) s += alphabet[static_cast<std::size_t>(pick(rng))];
        break;
      default: {  // a printed double: %.9g, %.17g, fixed with 0..12 decimals
        char buf[64];
        const double v = (rng() & 1 ? -1.0 : 1.0) * std::pow(10.0, mag(rng)) * (1.0 + static_cast<double>(rng() % 1000) / 1000.0);
        const int f = static_cast<int>(rng() % 3);
        if (f == 0) std::snprintf(buf, sizeof buf, "%.9g", v);
        else if (f == 1) std::snprintf(buf, sizeof buf, "%.17g", v);
        else std::snprintf(buf, sizeof buf, "%.*f", static_cast<int>(rng() % 13), v);
        s = buf;
        if (rng() % 4 == 0) s += alphabet[static_cast<std::size_t>(pick(rng))];
      }
    }
    const std::string padded = s + std::string(48, rng() & 1 ? ',' : '\n');
    for (char point : {'.', ','}) {
      const char* b = padded.data();
      const char* e = padded.data() + padded.size();
      const auto fast = detail::scanNumber(b, e, point);
      const auto ref = detail::scanNumberBytes(b, e, point);
      ASSERT_EQ(fast.end, ref.end) << s;
      ASSERT_EQ(fast.ok, ref.ok) << s;
      if (!ref.ok) continue;
      ASSERT_EQ(fast.frac_digits, ref.frac_digits) << s;
      ASSERT_EQ(fast.exponent, ref.exponent) << s;
      ASSERT_EQ(fast.negative, ref.negative) << s;
      double a = 0, c = 0;
      const auto sa = detail::convertNumber(fast, b, fast.end, point == ',', a);
      const auto sc = detail::convertNumber(ref, b, ref.end, point == ',', c);
      ASSERT_EQ(sa, sc) << s;
      if (sa == detail::NumStatus::Ok) {
        ASSERT_EQ(std::memcmp(&a, &c, sizeof a), 0) << s;
      }
    }
  }
}

// The column size comes from the head's line length (one read of the file, no line count): a
// head of long lines and a body of short ones outgrows it in both regions; the rows that do not
// fit go on in columns of their own and the result is that of the exact in-memory parse.
TEST(ImportParallel, ShortEstimateFromALongHeadGivesTheSameResult) {
  TempDir dir;
  std::string text = "time,ax,ay\n";
  const int n = 600000;
  for (int k = 0; k < n; ++k) {
    const std::string pad = k < 10000 ? std::string(120, ' ') : std::string();  // ~1.3 MB of wide lines
    if (k == 400000) text += "# a comment in the second region\n";
    text += shortest(k * 0.01) + "," + pad + shortest(std::sin(k * 0.1)) + "," + std::to_string(k % 7 - 3) + "\n";
  }
  auto p = dir.file("wide_head.csv", text);
  auto whole = importBuffer(text, p.string(), {});
  ASSERT_TRUE(whole.ok()) << whole.error().toString();
  for (int threads : {1, 2}) {
    ImportOptions o;
    o.threads = threads;
    auto r = importFile(p.string(), o);
    ASSERT_TRUE(r.ok()) << r.error().toString();
    EXPECT_EQ(r->summary.rows_read, n);
    EXPECT_EQ(r->summary.lines, whole->summary.lines);
    ASSERT_EQ(r->runs.size(), 1u);
    for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(r->runs[0].axes[k].data, whole->runs[0].axes[k].data) << threads;
    EXPECT_EQ(r->summary.tau0, whole->summary.tau0);
    EXPECT_EQ(r->summary.time.jitter_max, whole->summary.time.jitter_max);
    EXPECT_EQ(r->summary.time.max_dt, whole->summary.time.max_dt);
    ASSERT_EQ(r->summary.skipped.size(), whole->summary.skipped.size());
    EXPECT_EQ(r->summary.skipped[0].first_line, whole->summary.skipped[0].first_line);
  }
  // an error after the spill, in the second region: the line of the exact parse
  std::string bad = text;
  const std::string needle = "\n" + shortest(550000 * 0.01) + ",";
  bad.insert(bad.find(needle) + needle.size(), "1e");
  auto q = dir.file("wide_bad.csv", bad);
  auto eb = importFile(q.string(), {});
  auto em = importBuffer(bad, q.string(), {});
  ASSERT_FALSE(eb.ok());
  ASSERT_FALSE(em.ok());
  EXPECT_EQ(eb.error().line, 550000 + 3);
  EXPECT_EQ(eb.error().line, em.error().line);
  EXPECT_EQ(eb.error().column, em.error().column);
  EXPECT_EQ(eb.error().message, em.error().message);
}

// ---- big inputs through the .gz, UTF-16 and streaming readers -----------------------------------

namespace {

std::string bigText(int n) {
  std::string text = "# made by the test\ntime,ax,ay\n";
  for (int k = 0; k < n; ++k)
    text += shortest(k * 0.005) + "," + shortest(std::sin(k * 0.01)) + "," + std::to_string(k % 13) + "\n";
  return text;
}

}  // namespace

TEST(ImportFiles, LargeGzipMatchesThePlainFile) {
  TempDir dir;
  const std::string text = bigText(120000);  // ~ 3 MB: beyond the in-memory head
  auto plain = dir.file("big.csv", text);
  const fs::path gz = dir.path() / "big.csv.gz";
  gzFile f = gzopen(gz.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(f);
  auto a = importFile(plain.string(), {});
  auto b = importFile(gz.string(), {});
  ASSERT_TRUE(a.ok()) << a.error().toString();
  ASSERT_TRUE(b.ok()) << b.error().toString();
  EXPECT_TRUE(b->summary.gzip);
  EXPECT_EQ(a->runs[0].axes[0].data, b->runs[0].axes[0].data);
  EXPECT_EQ(a->runs[0].axes[1].data, b->runs[0].axes[1].data);
  EXPECT_EQ(b->summary.tau0, 0.005);
  EXPECT_EQ(b->summary.lines, 120002);
  // an error deep in the compressed stream keeps its line
  std::string bad = text;
  bad.insert(bad.find("\n" + shortest(100000 * 0.005) + ",") + 1, "?");
  const fs::path gzb = dir.path() / "bad.csv.gz";
  gzFile g = gzopen(gzb.c_str(), "wb");
  gzwrite(g, bad.data(), static_cast<unsigned>(bad.size()));
  gzclose(g);
  auto e = importFile(gzb.string(), {});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code, ErrorCode::Number);
  EXPECT_EQ(e.error().line, 100000 + 3);
  EXPECT_EQ(e.error().column, 1);
  // streaming the .gz
  std::int64_t rows = 0;
  auto st = streamFile(gz.string(), {}, [&](const StreamChunk& c) {
    rows += c.rows();
    return true;
  });
  ASSERT_TRUE(st.ok()) << st.error().toString();
  EXPECT_EQ(rows, 120000);
}

TEST(ImportEncoding, LargeUtf16File) {
  TempDir dir;
  const std::string text = bigText(60000);  // > 1 MiB as UTF-16
  std::string u16 = "\xFF\xFE";
  for (char c : text) {
    u16 += c;
    u16 += '\0';
  }
  auto p = dir.file("wide.csv", u16);
  auto r = importFile(p.string(), {});
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.encoding, "utf-16le");
  EXPECT_EQ(r->summary.rows_read, 60000);
  EXPECT_EQ(r->runs[0].axes[1].data[59999], 59999 % 13);
}

TEST(ImportTime, ExponentTimeStampsAreExactAndBounded) {
  detail::TimeFixed t = 0;
  bool integral = false;
  for (std::string s : {"0e99999", "0.0e-99999"}) {
    ASSERT_TRUE(detail::toTimeFixed(s.data(), s.data() + s.size(), '.', t, integral)) << s;
    EXPECT_EQ(t, 0) << s;
  }
  std::string big = "1e99999";
  EXPECT_FALSE(detail::toTimeFixed(big.data(), big.data() + big.size(), '.', t, integral));
  std::string ms = "2.5e-3";
  ASSERT_TRUE(detail::toTimeFixed(ms.data(), ms.data() + ms.size(), '.', t, integral));
  EXPECT_EQ(t, static_cast<detail::TimeFixed>(2500000000000000));
  EXPECT_FALSE(integral);
  auto r = importBuffer("t,ax\n0e0,1\n1e-2,2\n2e-2,3\n3.0E-2,4\n", "exp.csv", {});
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.tau0, 0.01);
}

TEST(ImportStream, SignalWarningsMatchTheWholeImport) {
  for (const char* name : {"clipped.csv", "constant_signal.csv", "quantized_6dp.csv", "integer_counts.csv", "jitter.csv"}) {
    auto whole = load(name);
    ASSERT_TRUE(whole.ok()) << name;
    ImportSummary s;
    auto st = streamFile(fixture(name), {}, [](const StreamChunk&) { return true; }, &s);
    ASSERT_TRUE(st.ok()) << name << ": " << st.error().toString();
    for (const char* code : {"clipped", "constant-signal", "quantization"})
      EXPECT_EQ(hasWarning(s, code), hasWarning(whole->summary, code)) << name << " " << code;
    EXPECT_EQ(s.rows_read, whole->summary.rows_read) << name;
    EXPECT_EQ(s.tau0, whole->summary.tau0) << name;
  }
}

// Warning codes are an enum with one name table: every code has a distinct name that parses back.
TEST(ImportWarnings, CodeNamesRoundTrip) {
  std::set<std::string_view> seen;
  for (int i = 0; i <= static_cast<int>(WarningCode::Kurtosis); ++i) {
    const auto code = static_cast<WarningCode>(i);
    const std::string_view name = warningCodeName(code);
    EXPECT_NE(name, "unknown") << i;
    EXPECT_TRUE(seen.insert(name).second) << name;
    EXPECT_EQ(parseWarningCode(name), code) << name;
  }
  EXPECT_FALSE(parseWarningCode("no-such-warning").has_value());
}

// Comment lines and rows the plain-row path leaves to the general loop (blanks after the
// delimiter), spread over a long file: the values are the parsed text's exactly, and the plain
// rows still go the fast way after hundreds of such lines (it used to give up after 65 of them).
TEST(ImportParser, FastRowPathSurvivesCommentsAndOddRowsAndGivesTheSameValues) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "time,gx,gy\n";
  std::vector<double> want_x, want_y;
  const int rows = 20000;
  int odd = 0, comments = 0;
  char buf[96];
  for (int i = 0; i < rows; ++i) {
    if (i % 97 == 5) {
      text += "# a comment line\n";
      ++comments;
    }
    const double x = 1e-3 * g(rng), y = -9.80665 + 0.02 * g(rng);
    const bool spaced = i % 50 == 7;
    odd += spaced ? 1 : 0;
    std::snprintf(buf, sizeof buf, spaced ? "%.3f, %.17g, %.9g\n" : "%.3f,%.17g,%.9g\n", 0.01 * i, x, y);
    text += buf;
    const char* b = std::strchr(buf, ',') + 1;
    while (*b == ' ') ++b;
    double vx = 0, vy = 0;
    const char* e = std::strchr(b, ',');
    std::from_chars(b, e, vx);
    ++e;
    while (*e == ' ') ++e;
    std::from_chars(e, std::strchr(e, '\n'), vy);
    want_x.push_back(vx);
    want_y.push_back(vy);
  }
  ASSERT_GT(comments, 65);
  ASSERT_GT(odd, 65);
  ImportOptions opt;
  auto layout = detail::analyzeLayout(std::string_view(text).substr(0, 1 << 14), false, opt, "f.csv");
  ASSERT_TRUE(layout.ok()) << layout.error().toString();
  const detail::Layout& L = *layout;
  ASSERT_EQ(L.axes(), 2);
  ASSERT_GE(L.time_col, 0);
  std::vector<std::vector<double>> cols(2, std::vector<double>(rows + 16));
  std::vector<double*> ptrs{cols[0].data(), cols[1].data()};
  std::vector<float> dt(rows + 16);
  detail::RegionState st;
  st.reset(L, L.data_line);
  detail::RowOutput out{ptrs.data(), dt.data(), rows + 16};
  const char* stop = detail::parseLines(L, text.data() + L.data_offset, text.data() + text.size(), true, "f.csv",
                                        1.0, st, out);
  ASSERT_NE(stop, nullptr) << st.error->toString();
  ASSERT_EQ(st.rows, rows);
  EXPECT_EQ(st.comment, comments);
  for (int i = 0; i < rows; ++i) {
    ASSERT_EQ(cols[0][static_cast<std::size_t>(i)], want_x[static_cast<std::size_t>(i)]) << i;
    ASSERT_EQ(cols[1][static_cast<std::size_t>(i)], want_y[static_cast<std::size_t>(i)]) << i;
  }
  EXPECT_EQ(st.fast_rows, rows - odd);
}

// Plain rows (every field an axis, no time column) go through a run loop of their own; a text
// parsed in one call gives exactly what the general parser gives line by line (each line on its
// own is shorter than the run loop's 64-byte margin): the values bit for bit, rows, line numbers
// and their jumps, blank and comment counts, printed digits and exponents, and the same error at
// the same line and column. Lines of other shapes (a leading blank, a trailing delimiter, CRLF,
// a quoted number, a bad number) sit between the plain runs, and every fourth text has none.
TEST(Import, PlainRowRunsMatchTheGeneralParser) {
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> g(0.0, 1.0);
  auto number = [&](bool long_shapes, bool dcomma) {
    char buf[64];
    const double v = g(rng);
    switch (rng() % (long_shapes ? 7 : 5)) {
      case 0: std::snprintf(buf, sizeof buf, "%.9g", 0.01 * v); break;
      case 1: std::snprintf(buf, sizeof buf, "%.6e", 1e3 * v); break;
      case 2: std::snprintf(buf, sizeof buf, "%d", static_cast<int>(1000 * v)); break;
      case 3: std::snprintf(buf, sizeof buf, "+%.3f", std::abs(v)); break;
      case 4: std::snprintf(buf, sizeof buf, "%.9g", 1e-30 * v); break;
      case 5: std::snprintf(buf, sizeof buf, "%.17g", v); break;
      default: std::snprintf(buf, sizeof buf, "0.%019llu%03d", static_cast<unsigned long long>(rng() % 10000000000000000000ull), static_cast<int>(rng() % 1000)); break;
    }
    std::string t(buf);
    if (dcomma) std::replace(t.begin(), t.end(), '.', ',');
    return t;
  };
  for (int trial = 0; trial < 48; ++trial) {
    const int cols = 1 + trial % 3;
    const bool dcomma = trial % 8 == 3;
    const char delim = dcomma ? ';' : trial % 5 == 4 ? '\t' : ',';
    const bool with_error = trial % 6 == 5;
    std::string text;
    for (int c = 0; c < cols; ++c) text += (c ? std::string(1, delim) : std::string()) + "a" + std::to_string(c);
    text += '\n';
    for (int r = 0; r < 4000; ++r) {
      const auto odd = trial % 4 == 0 ? 200 : rng() % 200;  // every fourth text all plain
      if (odd == 0) { text += "\n"; continue; }
      if (odd == 1) { text += "# a note\n"; continue; }
      std::string line;
      for (int c = 0; c < cols; ++c) {
        if (c) line += delim;
        if (odd == 2 && c == 0) line += ' ';
        const std::string v = number(cols < 3, dcomma);
        line += odd == 3 && c == cols - 1 ? '"' + v + '"' : v;
      }
      if (odd == 4 && delim != '\t') line += delim;  // (a trailing tab counts as a blank)
      if (with_error && r == 3000) line = "1x" + line;
      text += line;
      text += odd == 5 ? "\r\n" : "\n";
    }
    ImportOptions opt;
    opt.rate_hz = 100.0;
    opt.decimal_comma = dcomma;
    auto layout = detail::analyzeLayout(std::string_view(text).substr(0, 1 << 14), false, opt, "p.csv");
    ASSERT_TRUE(layout.ok()) << layout.error().toString();
    const detail::Layout& L = *layout;
    ASSERT_EQ(L.axes(), cols);
    ASSERT_LT(L.time_col, 0);
    struct Parsed {
      std::vector<std::vector<double>> cols;
      detail::RegionState st;
      bool ok = true;
    };
    auto prepare = [&](Parsed& P) {
      P.cols.assign(static_cast<std::size_t>(cols), std::vector<double>(4100, -1.0));
      P.st.reset(L, L.data_line);
    };
    auto output = [&](Parsed& P, std::vector<double*>& ptrs) {
      ptrs.clear();
      for (auto& c : P.cols) ptrs.push_back(c.data());
      return detail::RowOutput{ptrs.data(), nullptr, 4100};
    };
    const char* b = text.data() + L.data_offset;
    const char* e = text.data() + text.size();
    Parsed whole, lines;
    std::vector<double*> pw, pl;
    prepare(whole);
    whole.ok = detail::parseLines(L, b, e, true, "p.csv", 1.0, whole.st, output(whole, pw)) != nullptr;
    prepare(lines);
    const detail::RowOutput lo = output(lines, pl);
    for (const char* p = b; p < e && lines.ok;) {
      const char* next = detail::nextLineStart(p, e);
      ASSERT_LT(next - p, 64) << "a line the run loop would take";
      lines.ok = detail::parseLines(L, p, next, next == e, "p.csv", 1.0, lines.st, lo) == next;
      p = next;
    }
    ASSERT_EQ(whole.ok, !with_error) << "trial " << trial << ": " << (whole.st.error ? whole.st.error->toString() : "");
    ASSERT_EQ(lines.ok, whole.ok) << "trial " << trial;
    if (with_error) {
      EXPECT_EQ(whole.st.error->toString(), lines.st.error->toString());
      continue;
    }
    EXPECT_GT(whole.st.fast_rows, 3000);
    const detail::RegionState& a = whole.st;
    const detail::RegionState& c = lines.st;
    ASSERT_EQ(a.rows, c.rows);
    EXPECT_EQ(a.line, c.line);
    EXPECT_EQ(a.blank, c.blank);
    EXPECT_EQ(a.blank_first, c.blank_first);
    EXPECT_EQ(a.comment, c.comment);
    EXPECT_EQ(a.comment_first, c.comment_first);
    EXPECT_EQ(a.next_expected_line, c.next_expected_line);
    EXPECT_EQ(a.frac_digits, c.frac_digits);
    EXPECT_EQ(a.exponent, c.exponent);
    ASSERT_EQ(a.jumps.size(), c.jumps.size());
    for (std::size_t j = 0; j < a.jumps.size(); ++j) {
      EXPECT_EQ(a.jumps[j].row, c.jumps[j].row);
      EXPECT_EQ(a.jumps[j].line, c.jumps[j].line);
    }
    for (int k = 0; k < cols; ++k)
      for (std::int64_t r = 0; r < a.rows; ++r)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(whole.cols[static_cast<std::size_t>(k)][static_cast<std::size_t>(r)]),
                  std::bit_cast<std::uint64_t>(lines.cols[static_cast<std::size_t>(k)][static_cast<std::size_t>(r)]))
            << "trial " << trial << " axis " << k << " row " << r;
  }
}

// --threads 1: the helpers beside the parse (first touch of the big columns, the spike scan, the
// motion check) run on the calling thread, with the same result as two threads. 2.2 M rows:
// columns of 17.6 MB and more than 2^20 rows, so that each helper has a thread of its own
// unless told otherwise.
namespace {

// 2.2 M rows of two axes with spikes and a stretch of motion (made once).
const std::string& bigTwoAxisText() {
  static const std::string text = [] {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0.0, 1.0);
    const int n = 2200000;
    std::string t = "gx,gy\n";
    t.reserve(static_cast<std::size_t>(n) * 28);
    char buf[64];
    for (int k = 0; k < n; ++k) {
      double x = 1e-3 * g(rng), y = 2e-3 * g(rng);
      if (k % 300007 == 1000) x += 0.5;         // spikes
      if (k > 1500000 && k < 1600000) y += 0.2;  // a stretch of motion
      const int len = std::snprintf(buf, sizeof buf, "%.6g,%.6g\n", x, y);
      t.append(buf, static_cast<std::size_t>(len));
    }
    return t;
  }();
  return text;
}

// How a forked child that imports `text` with `threads` under test::forbidThreads ends: 0 when
// it imported without starting a thread, "SIGSYS" when it started one, else what happened.
std::string importWithoutThreads(const std::string& text, int threads) {
  ImportOptions o;
  o.rate_hz = 100.0;
  o.threads = threads;
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!test::forbidThreads()) ::_exit(3);
    ::_exit(importBuffer(text, "big.csv", o).ok() ? 0 : 4);
  }
  int st = 0;
  if (pid < 0 || ::waitpid(pid, &st, 0) != pid) return "fork or wait failed";
  if (WIFSIGNALED(st)) return WTERMSIG(st) == SIGSYS ? "SIGSYS" : "signal " + std::to_string(WTERMSIG(st));
  return WEXITSTATUS(st) == 0 ? "0" : WEXITSTATUS(st) == 3 ? "no seccomp filter" : "import failed";
}

// The threads running at once in this process (the main one included), and the most there were:
// pthread_create is interposed here (std::thread calls it), each new thread counted while it runs.
std::atomic<int> g_live_threads{1}, g_peak_threads{1};

}  // namespace

extern "C" int pthread_create(pthread_t* t, const pthread_attr_t* attr, void* (*fn)(void*), void* arg) {
  using Real = int (*)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);
  static const Real real = reinterpret_cast<Real>(::dlsym(RTLD_NEXT, "pthread_create"));
  struct Start {
    void* (*fn)(void*);
    void* arg;
  };
  auto* start = new Start{fn, arg};
  const int rc = real(t, attr, [](void* p) -> void* {
    const Start s = *static_cast<Start*>(p);
    delete static_cast<Start*>(p);
    const int now = ++g_live_threads;
    for (int peak = g_peak_threads.load(); now > peak && !g_peak_threads.compare_exchange_weak(peak, now);) {
    }
    void* r = s.fn(s.arg);
    --g_live_threads;
    return r;
  }, start);
  if (rc != 0) delete start;
  return rc;
}

namespace {

// The most threads at once while `f` runs.
template <class F>
int peakThreads(F&& f) {
  g_peak_threads = g_live_threads.load();
  f();
  return g_peak_threads.load();
}

}  // namespace

// --threads 2: no more than two threads at once (the spike scan beside the level checks takes
// the axes one by one, not two at a time on a third thread); by default it may.
TEST(ImportParallel, TwoThreadsRunAtMostTwoAtOnce) {
  const std::string& text = bigTwoAxisText();
  ImportOptions o;
  o.rate_hz = 100.0;
  o.threads = 2;
  EXPECT_EQ(peakThreads([&] { ASSERT_TRUE(importBuffer(text, "big.csv", o).ok()); }), 2);
  o.threads = 1;
  EXPECT_EQ(peakThreads([&] { ASSERT_TRUE(importBuffer(text, "big.csv", o).ok()); }), 1);
}

// --threads 1 starts no thread at all (the parse, first touch, spike scan and motion check all
// run on the calling thread); with 2 the helpers do start threads (the check can see them).
TEST(ImportParallel, OneThreadStartsNoThread) {
  if (!test::kNoThreadsFilter) GTEST_SKIP() << "the thread filter is for x86-64 Linux";
  const std::string& text = bigTwoAxisText();
  EXPECT_EQ(importWithoutThreads(text, 1), "0");
  EXPECT_EQ(importWithoutThreads(text, 2), "SIGSYS");
}

TEST(ImportParallel, OneThreadGivesTheSameResultAsTwoForEveryHelper) {
  const std::string& text = bigTwoAxisText();
  ImportOptions one, two;
  one.rate_hz = two.rate_hz = 100.0;
  one.threads = 1;
  two.threads = 2;
  auto a = importBuffer(text, "big.csv", one);
  auto b = importBuffer(text, "big.csv", two);
  ASSERT_TRUE(a.ok()) << a.error().toString();
  ASSERT_TRUE(b.ok()) << b.error().toString();
  ASSERT_EQ(a->runs.size(), b->runs.size());
  for (std::size_t r = 0; r < a->runs.size(); ++r)
    for (std::size_t k = 0; k < 2; ++k) ASSERT_EQ(a->runs[r].axes[k].data, b->runs[r].axes[k].data);
  ASSERT_EQ(a->summary.warnings.size(), b->summary.warnings.size());
  bool spikes = false, motion = false;
  for (std::size_t i = 0; i < a->summary.warnings.size(); ++i) {
    EXPECT_EQ(a->summary.warnings[i].message, b->summary.warnings[i].message);
    EXPECT_EQ(a->summary.warnings[i].line, b->summary.warnings[i].line);
    motion = motion || a->summary.warnings[i].code == WarningCode::Motion;
  }
  ASSERT_EQ(a->summary.signal_shape.size(), 2u);
  ASSERT_EQ(b->summary.signal_shape.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a->summary.signal_shape[k].spikes, b->summary.signal_shape[k].spikes);
    EXPECT_EQ(a->summary.signal_shape[k].spike_lines, b->summary.signal_shape[k].spike_lines);
    EXPECT_EQ(a->summary.signal_shape[k].robust_sd, b->summary.signal_shape[k].robust_sd);
    spikes = spikes || a->summary.signal_shape[k].spikes > 0;
  }
  EXPECT_TRUE(spikes);
  EXPECT_TRUE(motion);
}

// ---- the Eisel-Lemire conversion equals std::from_chars, bit for bit --------------------------

namespace {

// Converts `text` as the row parser does (followed by a line end and padding, so that the
// eight-at-a-time scan runs) and as std::from_chars does; false with a message on any difference
// of status or bits.
::testing::AssertionResult convertsAsFromChars(const std::string& text) {
  std::string buf = text + '\n';
  buf.append(48, ' ');
  const char* b = buf.data();
  const auto scan = detail::scanNumber(b, b + buf.size(), '.');
  if (!scan.ok || scan.end != b + text.size()) return ::testing::AssertionFailure() << text << ": scan";
  double fast = 0, ref = 0;
  const auto st = detail::convertNumber(scan, b, scan.end, false, fast);
  const char* rb = text[0] == '+' ? b + 1 : b;
  const auto r = std::from_chars(rb, b + text.size(), ref);
  const auto ref_st = r.ec == std::errc::result_out_of_range ? detail::NumStatus::Range
                      : r.ec == std::errc() && r.ptr == b + text.size() ? detail::NumStatus::Ok
                                                                         : detail::NumStatus::Invalid;
  if (st != ref_st) return ::testing::AssertionFailure() << text << ": status " << int(st) << " vs " << int(ref_st);
  if (st == detail::NumStatus::Ok && std::memcmp(&fast, &ref, sizeof fast) != 0)
    return ::testing::AssertionFailure() << text << ": " << fast << " instead of " << ref;
  return ::testing::AssertionSuccess();
}

std::string printed(const char* fmt, int prec, double v) {
  char t[128];
  const int n = std::snprintf(t, sizeof t, fmt, prec, v);
  return std::string(t, static_cast<std::size_t>(n));
}

}  // namespace

// The table of powers of five and the exponent formula are checked when they are compiled
// (static_asserts in import_number.hpp); here the results. Every shape a logger prints, over
// the whole range of doubles: %g and %e with 1-19 significant digits, signs, 'E' and '+'
// exponents, subnormals and the ends of the range (these go to std::from_chars); 20-25 digit
// mantissas (the truncation w and w + 1); exact midpoints between two doubles (integers above
// 2^53, n + 1/2, n + 1/4 + 1/8 ...) and the decimals one unit of the last digit beside them,
// where a product that cannot decide must hand over to std::from_chars.
TEST(ImportNumbers, EiselLemireEqualsFromCharsOnEveryShape) {
  std::mt19937_64 rng(314);
  std::uniform_int_distribution<int> prec(0, 18), bexp(-1074, 1023), lead(0, 8), ndig(20, 25), dexp(-60, 60);
  const char* fmts[] = {"%.*g", "%.*e", "%.*E", "%+.*e"};
  long long bad = 0;
  auto check = [&](const std::string& t) {
    auto r = convertsAsFromChars(t);
    if (!r && ++bad <= 10) ADD_FAILURE() << r.message();
  };
  for (int i = 0; i < 1500000; ++i) {  // random doubles over the whole range
    double v = std::ldexp(1.0 + static_cast<double>(rng() >> 12) * 0x1p-52, bexp(rng));
    if (rng() & 1) v = -v;
    check(printed(fmts[i % 4], prec(rng) + (i % 4 == 0 ? 1 : 0), v));
  }
  for (int i = 0; i < 300000; ++i) {  // subnormals and the ends of the range
    const double v = i % 3 == 0   ? std::ldexp(static_cast<double>(rng() % (1ull << 52)), -1074)
                     : i % 3 == 1 ? std::numeric_limits<double>::max() * (1.0 - static_cast<double>(rng() % 1000) * 1e-17)
                                  : std::numeric_limits<double>::min() * (1.0 + static_cast<double>(rng() % 1000) * 1e-3);
    check(printed("%.*g", 1 + prec(rng), v));
  }
  for (int i = 0; i < 500000; ++i) {  // 20-25 significant digits, leading zeros
    std::string t = rng() & 1 ? "-" : "";
    const int nd = ndig(rng), point = static_cast<int>(rng() % static_cast<unsigned>(nd + 1));
    if (point == 0) {
      t += "0.";
      t.append(static_cast<std::size_t>(lead(rng)), '0');
    }
    for (int d = 0; d < nd; ++d) {
      if (d == point && point > 0) t += '.';
      t += static_cast<char>('0' + (d == 0 ? 1 + rng() % 9 : rng() % 10));
    }
    if (rng() & 1) {
      t += 'e';
      t += std::to_string(dexp(rng));
    }
    check(t);
  }
  for (int i = 0; i < 600000; ++i) {  // midpoints between two doubles, exact and one digit beside
    const int k = static_cast<int>(rng() % 14);  // spacing 2^(k-3): x.125 .. 1024
    const double d = std::ldexp(1.0 + static_cast<double>(rng() >> 12) * 0x1p-52, 52 + k - 3);
    if (d >= 1e19) continue;
    const long double mid = (static_cast<long double>(d) + static_cast<long double>(std::nextafter(d, 2 * d))) / 2;
    char t[64];
    std::snprintf(t, sizeof t, "%.4Lf", mid);  // exact: 2^-4 divides every midpoint here
    std::string s = t;
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    const std::size_t digits = s.size() - (s.find('.') != std::string::npos ? 1 : 0);
    if (digits > 19) s.resize(s.size() - (digits - 19));  // a 19-digit decimal beside the midpoint
    check(s);
    std::string up = s;  // one unit of the last digit above
    for (std::size_t c = up.size(); c-- > 0;) {
      if (up[c] == '.') continue;
      if (up[c] < '9') {
        ++up[c];
        break;
      }
      up[c] = '0';
      if (c == 0) up.insert(up.begin(), '1');
    }
    check(up);
    std::string neg = "-";
    neg += s;
    neg += "e-";
    neg += std::to_string(rng() % 3);
    check(neg);
  }
  EXPECT_EQ(bad, 0);
}

// The fast path decides nearly every number itself: of a million %.17g doubles (the round-trip
// form) fewer than one in a thousand are left to std::from_chars.
TEST(ImportNumbers, EiselLemireDecidesNearlyAllRoundTripNumbers) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mag(-20.0, 20.0);
  int undecided = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double v = std::pow(10.0, mag(rng));
    const std::string t = printed("%.*g", 17, v);
    const auto scan = detail::scanNumberBytes(t.data(), t.data() + t.size(), '.');
    ASSERT_TRUE(scan.ok && scan.sig_digits <= 19) << t;
    double out = 0;
    if (!detail::eiselLemire(scan.mant, scan.exp10, false, out)) ++undecided;
    else ASSERT_EQ(out, v) << t;
  }
  EXPECT_LT(undecided, 1000);
  // an exact midpoint is never decided by the product: 2^53 + 1 and 2^53 + 3 (ties to even,
  // down and up), 0.5 + 2^-54 written out in full is longer than 19 digits
  double out = 0;
  EXPECT_FALSE(detail::eiselLemire(9007199254740993ull, 0, false, out));
  EXPECT_FALSE(detail::eiselLemire(9007199254740995ull, 0, true, out));
  EXPECT_TRUE(convertsAsFromChars("9007199254740993"));
  EXPECT_TRUE(convertsAsFromChars("-9007199254740995"));
  EXPECT_TRUE(convertsAsFromChars("1.00000000000000011102230246251565404236316680908203125"));
  ASSERT_TRUE(detail::eiselLemire(9007199254740994ull, 0, false, out));
  EXPECT_EQ(out, 9007199254740994.0);
}

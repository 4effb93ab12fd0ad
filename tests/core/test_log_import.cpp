// Binary logs against the CSV of the same samples: ROS 1 bags written by python3-rosbag (plain,
// bz2, lz4 chunks) and by the spec writer, ROS 2 .db3 and MCAP (plain, zstd, lz4) from the spec
// writers, HDF5 from h5py, MAT v5/v7 from scipy.io.savemat and v7.3 from matio; then bad input.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "allanite/import.hpp"
#include "allanite/log_import.hpp"
#include "allanite/statistics.hpp"
#include "log_writers.hpp"

using namespace allanite;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kSamples = 3000;  // 15 s at 200 Hz

class LogImport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("allanite-log-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    log_ = test::makeImuLog(kSamples);
    test::writeCsv(dir_ / "imu.csv", log_);
    python_ok_ = test::makePythonFixtures(dir_ / "imu.csv", dir_);
    test::writeDb3(dir_ / "imu.db3", {{"/imu", "sensor_msgs/msg/Imu", &log_},
                                      {"/status", "std_msgs/msg/String", nullptr},
                                      {"/imu_empty", "sensor_msgs/msg/Imu", nullptr}});
    for (const char* c : {"", "zstd", "lz4"})
      test::writeMcap(dir_ / (std::string("imu_") + (*c ? c : "plain") + ".mcap"), log_, c);
    for (const char* c : {"none", "bz2", "lz4"})
      test::writeRos1Bag(dir_ / (std::string("spec_") + c + ".bag"), log_, c);
    mat73_ok_ = test::writeMat73(dir_ / "imu_v73.mat", log_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path dir_;
  static test::ImuLog log_;
  static bool python_ok_;
  static bool mat73_ok_;
};
fs::path LogImport::dir_;
test::ImuLog LogImport::log_;
bool LogImport::python_ok_ = false;
bool LogImport::mat73_ok_ = false;

std::vector<double> oadev(const Axis& ax) {
  StatOptions o;
  o.stat = Statistic::Oadev;
  o.ci_level = 0;
  auto r = computeStatistic(ax, o);
  EXPECT_TRUE(r.ok());
  std::vector<double> d;
  if (r)
    for (const auto& p : *r) d.push_back(p.dev);
  return d;
}

// The log gives exactly the CSV's samples, tau0 and deviations. `axes` maps log axes to CSV ones.
void expectSameAsCsv(const std::string& path, const ImportOptions& opt, const std::vector<int>& csv_axes = {0, 1, 2, 3, 4, 5}) {
  SCOPED_TRACE(path);
  auto csv = importFile((fs::path(path).parent_path() / "imu.csv").string(), ImportOptions{});
  ASSERT_TRUE(csv.ok()) << csv.error().toString();
  auto log = importFile(path, opt);
  ASSERT_TRUE(log.ok()) << log.error().toString();
  ASSERT_EQ(log->runs.size(), 1u);
  const Run& a = log->runs[0];
  const Run& b = csv->runs[0];
  ASSERT_EQ(a.axes.size(), csv_axes.size());
  EXPECT_EQ(log->summary.rows_read, static_cast<std::int64_t>(kSamples));
  EXPECT_EQ(log->summary.tau0, csv->summary.tau0);
  EXPECT_DOUBLE_EQ(a.start_time, b.start_time);
  for (std::size_t k = 0; k < csv_axes.size(); ++k) {
    const Axis& x = a.axes[k];
    const Axis& y = b.axes[static_cast<std::size_t>(csv_axes[k])];
    ASSERT_EQ(x.data.size(), y.data.size());
    for (std::size_t i = 0; i < x.data.size(); ++i) ASSERT_EQ(x.data[i], y.data[i]) << x.name << " sample " << i;
    EXPECT_EQ(x.tau0, y.tau0);
    auto dx = oadev(x), dy = oadev(y);
    ASSERT_EQ(dx.size(), dy.size());
    for (std::size_t i = 0; i < dx.size(); ++i) EXPECT_NEAR(dx[i], dy[i], 1e-12 * dy[i]);
  }
}

TEST_F(LogImport, PythonFixturesWereWritten) { ASSERT_TRUE(python_ok_) << "make_log_fixtures.py failed"; }

TEST_F(LogImport, DetectsFormatsByMagic) {
  EXPECT_EQ(detectLogFormat((dir_ / "imu.csv").string()), LogFormat::Text);
  EXPECT_EQ(detectLogFormat((dir_ / "spec_bz2.bag").string()), LogFormat::Ros1Bag);
  EXPECT_EQ(detectLogFormat((dir_ / "imu.db3").string()), LogFormat::Ros2Sqlite);
  EXPECT_EQ(detectLogFormat((dir_ / "imu_zstd.mcap").string()), LogFormat::Mcap);
  ASSERT_TRUE(python_ok_);
  EXPECT_EQ(detectLogFormat((dir_ / "imu.h5").string()), LogFormat::Hdf5);
  EXPECT_EQ(detectLogFormat((dir_ / "imu_v5.mat").string()), LogFormat::Mat);
  EXPECT_EQ(detectLogFormat((dir_ / "imu_v73.mat").string()), LogFormat::Mat);
  EXPECT_TRUE(hasLogExtension("a/b.BAG"));
  EXPECT_FALSE(hasLogExtension("a/b.csv"));
}

TEST_F(LogImport, Ros1BagsFromRosbagMatchCsv) {
  ASSERT_TRUE(python_ok_);
  for (const char* c : {"none", "bz2", "lz4"}) {
    ImportOptions o;
    o.topic = "/imu/data";  // imu_none.bag also has /gyro (Vector3Stamped): the choice is needed there
    expectSameAsCsv((dir_ / (std::string("imu_") + c + ".bag")).string(), o);
  }
  auto r = importFile((dir_ / "imu_bz2.bag").string(), {});  // the one Imu topic without --topic
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(r->summary.selection, "topic /imu/data");
  EXPECT_EQ(r->summary.format, "ros1-bag");
  ASSERT_EQ(r->summary.axis_names.size(), 6u);
  EXPECT_EQ(r->summary.axis_names[0], "gyro_x");
  EXPECT_EQ(r->summary.axis_units[0], "rad/s");
  EXPECT_EQ(r->summary.axis_units[5], "m/s^2");
}

TEST_F(LogImport, Ros1Vector3StampedTopic) {
  ASSERT_TRUE(python_ok_);
  ImportOptions o;
  o.topic = "/gyro";
  expectSameAsCsv((dir_ / "imu_none.bag").string(), o, {0, 1, 2});
  auto r = importFile((dir_ / "imu_none.bag").string(), o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->summary.axis_names[0], "gyro_x");
  EXPECT_EQ(r->summary.axis_units[0], "");
}

TEST_F(LogImport, Ros1SpecWriterBagsMatchCsv) {
  for (const char* c : {"none", "bz2", "lz4"}) expectSameAsCsv((dir_ / (std::string("spec_") + c + ".bag")).string(), {});
}

TEST_F(LogImport, Ros2Db3MatchesCsv) {
  expectSameAsCsv((dir_ / "imu.db3").string(), {});
  // a bag folder with metadata.yaml
  fs::create_directories(dir_ / "bagdir");
  fs::copy_file(dir_ / "imu.db3", dir_ / "bagdir" / "bagdir_0.db3", fs::copy_options::overwrite_existing);
  std::ofstream(dir_ / "bagdir" / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  relative_file_paths:\n"
         "    - bagdir_0.db3\n  duration:\n    nanoseconds: 1\n";
  EXPECT_EQ(detectLogFormat((dir_ / "bagdir").string()), LogFormat::Ros2Sqlite);
  fs::copy_file(dir_ / "imu.csv", dir_ / "bagdir" / "imu.csv", fs::copy_options::overwrite_existing);
  expectSameAsCsv((dir_ / "bagdir").string(), {});
}

TEST_F(LogImport, McapMatchesCsv) {
  for (const char* c : {"plain", "zstd", "lz4"}) expectSameAsCsv((dir_ / (std::string("imu_") + c + ".mcap")).string(), {});
}

TEST_F(LogImport, Hdf5MatchesCsv) {
  ASSERT_TRUE(python_ok_);
  // /imu/time + /imu/accel (Nx3) + /imu/gyro (Nx3), visited by name: accel first
  expectSameAsCsv((dir_ / "imu.h5").string(), {}, {3, 4, 5, 0, 1, 2});
  expectSameAsCsv((dir_ / "imu_ns.h5").string(), {}, {3, 4, 5, 0, 1, 2});  // integer time_ns + six vectors
  ImportOptions o;
  o.datasets = {"/imu/accel"};
  expectSameAsCsv((dir_ / "imu.h5").string(), o, {3, 4, 5});
  auto r = importFile((dir_ / "imu.h5").string(), {});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->summary.axis_names[0], "accel_x");
  EXPECT_EQ(r->summary.time.column, "/imu/time");
}

TEST_F(LogImport, MatMatchesCsv) {
  ASSERT_TRUE(python_ok_);
  ASSERT_TRUE(mat73_ok_);
  for (const char* f : {"imu_v5.mat", "imu_v7.mat", "imu_v73.mat"}) {
    ImportOptions o;
    o.datasets = {"gyro", "accel"};
    expectSameAsCsv((dir_ / f).string(), o);
  }
}

TEST_F(LogImport, ListsTopicsAndDatasets) {
  ASSERT_TRUE(python_ok_);
  auto l = listLog((dir_ / "imu_none.bag").string());
  ASSERT_TRUE(l.ok()) << l.error().toString();
  ASSERT_EQ(l->candidates.size(), 2u);
  EXPECT_EQ(l->candidates[0].name, "/gyro");
  EXPECT_EQ(l->candidates[0].type, "geometry_msgs/Vector3Stamped");
  EXPECT_EQ(l->candidates[1].name, "/imu/data");
  EXPECT_EQ(l->candidates[1].type, "sensor_msgs/Imu");
  EXPECT_EQ(l->candidates[1].count, static_cast<std::int64_t>(kSamples));
  EXPECT_NEAR(l->candidates[1].rate_hz, 200.0, 1e-9);
  EXPECT_TRUE(l->candidates[1].selected);
  EXPECT_FALSE(l->candidates[0].selected);

  auto d = listLog((dir_ / "imu.db3").string());
  ASSERT_TRUE(d.ok());
  ASSERT_EQ(d->candidates.size(), 3u);
  EXPECT_EQ(d->candidates[0].name, "/imu");
  EXPECT_EQ(d->candidates[0].count, static_cast<std::int64_t>(kSamples));

  auto h = listLog((dir_ / "imu.h5").string());
  ASSERT_TRUE(h.ok());
  int time = 0, selected = 0;
  for (const auto& c : h->candidates) {
    time += c.is_time;
    selected += c.selected;
    if (c.is_time) {
      EXPECT_NEAR(c.rate_hz, 200.0, 1e-6);
    }
  }
  EXPECT_EQ(time, 1);
  EXPECT_EQ(selected, 2);  // gyro and accel; not notes_len
}

TEST_F(LogImport, StreamingGivesTheSameSamples) {
  for (const char* f : {"spec_bz2.bag", "imu.db3", "imu_zstd.mcap"}) {
    SCOPED_TRACE(f);
    auto whole = importFile((dir_ / f).string(), {});
    ASSERT_TRUE(whole.ok());
    std::vector<std::vector<double>> got(6);
    ImportSummary s;
    auto st = streamFile((dir_ / f).string(), {}, [&](const StreamChunk& ch) {
      EXPECT_EQ(ch.segment, 0);
      for (std::size_t k = 0; k < 6; ++k) got[k].insert(got[k].end(), ch.axes[k].begin(), ch.axes[k].end());
      return true;
    }, &s);
    ASSERT_TRUE(st.ok()) << st.error().toString();
    EXPECT_EQ(s.rows_read, static_cast<std::int64_t>(kSamples));
    for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(got[k], whole->runs[0].axes[k].data);
  }
}

// ---- bad input ----------------------------------------------------------------------------

std::vector<char> readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeAll(const fs::path& p, const std::vector<char>& b) {
  std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

TEST_F(LogImport, TruncatedBagNamesTopicAndMessage) {
  ASSERT_TRUE(python_ok_);
  for (const char* f : {"imu_bz2.bag", "spec_lz4.bag"}) {
    auto b = readAll(dir_ / f);
    b.resize(b.size() / 2);
    writeAll(dir_ / "cut.bag", b);
    auto r = importFile((dir_ / "cut.bag").string(), {});
    ASSERT_FALSE(r.ok()) << f;
    EXPECT_EQ(r.error().code, ErrorCode::Format);
    EXPECT_EQ(r.error().path, (dir_ / "cut.bag").string());
    EXPECT_NE(r.error().message.find("topic /imu"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("after message"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
  }
  auto m = readAll(dir_ / "imu_zstd.mcap");
  m.resize(m.size() * 2 / 3);
  writeAll(dir_ / "cut.mcap", m);
  auto r = importFile((dir_ / "cut.mcap").string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("topic /imu: at byte"), std::string::npos) << r.error().message;
}

TEST_F(LogImport, CorruptChunkIsAnError) {
  for (const char* f : {"spec_bz2.bag", "spec_lz4.bag", "imu_zstd.mcap", "imu_lz4.mcap"}) {
    SCOPED_TRACE(f);
    auto b = readAll(dir_ / f);
    // garble 64 bytes inside a compressed chunk: a bag's first chunk starts after the 4096-byte bag
    // header record; an MCAP's middle is inside one of its chunks
    const std::size_t at = std::string_view(f).ends_with(".bag") ? 4700 : b.size() / 2;
    for (std::size_t i = at; i < at + 64; ++i) b[i] = static_cast<char>(b[i] ^ 0x5A);
    const fs::path bad = dir_ / (std::string("bad_") + f);
    writeAll(bad, b);
    auto r = importFile(bad.string(), {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Format);
    EXPECT_NE(r.error().message.find("topic /imu"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("after message"), std::string::npos) << r.error().message;
  }
}

TEST_F(LogImport, TopicOfAnotherTypeOrMissing) {
  ImportOptions o;
  o.topic = "/status";
  auto r = importFile((dir_ / "imu.db3").string(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Layout);
  EXPECT_NE(r.error().message.find("topic /status is std_msgs/msg/String"), std::string::npos) << r.error().message;
  o.topic = "/nope";
  r = importFile((dir_ / "imu.db3").string(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no topic /nope"), std::string::npos);
  EXPECT_NE(r.error().message.find("/imu (sensor_msgs/msg/Imu)"), std::string::npos) << r.error().message;
}

TEST_F(LogImport, EmptyTopicIsAnError) {
  ImportOptions o;
  o.topic = "/imu_empty";
  auto r = importFile((dir_ / "imu.db3").string(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Layout);
  EXPECT_NE(r.error().message.find("topic /imu_empty has no messages"), std::string::npos) << r.error().message;
}

TEST_F(LogImport, SeveralImuTopicsNeedTopic) {
  ASSERT_TRUE(python_ok_);
  auto r = importFile((dir_ / "two_imus.bag").string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("several IMU topics (/imu_a, /imu_b): choose one with --topic"), std::string::npos)
      << r.error().message;
}

TEST_F(LogImport, NanInDatasetNamesSample) {
  ASSERT_TRUE(python_ok_);
  auto r = importFile((dir_ / "imu_nan.h5").string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Number);
  EXPECT_NE(r.error().message.find("dataset /gyro, sample 42: gyro_z is NaN"), std::string::npos) << r.error().message;
}

TEST_F(LogImport, TimeQaUsesMessageIndices) {
  test::ImuLog g = log_;
  // a gap before message 101 (one message dropped), a duplicate stamp at 201, a step back at 301
  g.t_ns.erase(g.t_ns.begin() + 100);
  g.v.erase(g.v.begin() + 100);
  g.t_ns[200] = g.t_ns[199];
  std::swap(g.t_ns[299], g.t_ns[300]);
  test::writeDb3(dir_ / "qa.db3", {{"/imu", "sensor_msgs/msg/Imu", &g}});
  auto r = importFile((dir_ / "qa.db3").string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Time);
  EXPECT_NE(r.error().message.find("topic /imu, message 101: gap in the time stamps"), std::string::npos)
      << r.error().message;
  EXPECT_NE(r.error().message.find("--gaps split"), std::string::npos);
  ImportOptions o;
  o.gaps = GapPolicy::Ignore;
  r = importFile((dir_ / "qa.db3").string(), o);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  // gaps: the dropped message (101), after the duplicate (202), around the swap (300, 302)
  EXPECT_EQ(r->summary.time.gaps, 4);
  EXPECT_EQ(r->summary.time.gap_lines, (std::vector<std::int64_t>{101, 202, 300, 302}));
  EXPECT_EQ(r->summary.time.duplicates, 1);
  EXPECT_EQ(r->summary.time.duplicate_lines[0], 201);
  EXPECT_EQ(r->summary.time.non_monotonic, 1);
  EXPECT_EQ(r->summary.time.non_monotonic_lines[0], 301);
  o.gaps = GapPolicy::Split;
  r = importFile((dir_ / "qa.db3").string(), o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->runs.size(), 7u);
  EXPECT_EQ(r->runs[1].first_line, 101);
  std::size_t total = 0;
  for (const auto& run : r->runs) total += run.axes[0].data.size();
  EXPECT_EQ(total, kSamples - 1);
}

TEST_F(LogImport, NotALogAtAll) {
  std::ofstream(dir_ / "junk.bag") << "#ROSBAG V2.0\n\x05\x00\x00\x00zzzz";
  auto r = importFile((dir_ / "junk.bag").string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Format);
  std::ofstream(dir_ / "junk.h5") << "\x89HDF\r\n\x1a\n" << std::string(100, 'x');
  r = importFile((dir_ / "junk.h5").string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Format);
  std::ofstream(dir_ / "junk.mat") << "MATLAB 5.0 MAT-file" << std::string(200, '\0');
  r = importFile((dir_ / "junk.mat").string(), {});
  ASSERT_FALSE(r.ok());
}

// The input cases of docs/input-cases.md that apply to binary logs, for every importer: the log
// written by each format's writer (ROS 1 bag 2.0, ROS 2 .db3, MCAP, HDF5 via libhdf5, MAT v7.3
// via matio; MAT v5 from scipy in the fixtures above) with a bad sample, a single sample, a
// constant signal, at a path with spaces and non-ASCII characters, empty, or missing.
struct LogWriter {
  const char* ext;
  bool (*write)(const fs::path&, const test::ImuLog&);
};
const LogWriter kWriters[] = {
    {".bag", [](const fs::path& p, const test::ImuLog& l) { test::writeRos1Bag(p, l, "lz4"); return true; }},
    {".db3", [](const fs::path& p, const test::ImuLog& l) {
       test::writeDb3(p, {{"/imu", "sensor_msgs/msg/Imu", &l}});
       return true;
     }},
    {".mcap", [](const fs::path& p, const test::ImuLog& l) { test::writeMcap(p, l, "zstd"); return true; }},
    {".h5", [](const fs::path& p, const test::ImuLog& l) { return test::writeHdf5(p, l); }},
    {".mat", [](const fs::path& p, const test::ImuLog& l) { return test::writeMat73(p, l); }},
};

TEST_F(LogImport, EveryImporterSurvivesTheInputCases) {
  const fs::path odd = dir_ / "a folder with spaces" / "ünïcödé";  // case 6
  fs::create_directories(odd);
  for (const LogWriter& w : kWriters) {
    SCOPED_TRACE(w.ext);
    // case 6: spaces and non-ASCII in the path; the numbers are the CSV's
    const fs::path good = odd / (std::string("imu log ü") + w.ext);
    ASSERT_TRUE(w.write(good, log_));
    auto r = importFile(good.string(), {});
    ASSERT_TRUE(r.ok()) << r.error().toString();
    ASSERT_EQ(r->runs.size(), 1u);
    const Axis* gx = nullptr;
    for (const Axis& a : r->runs[0].axes)
      if (a.name == "gyro_x") gx = &a;
    ASSERT_NE(gx, nullptr);
    ASSERT_EQ(gx->data.size(), kSamples);
    for (std::size_t i = 0; i < kSamples; i += 997) EXPECT_EQ(gx->data[i], log_.v[i][0]);

    // case 13: NaN in a sample names the file, the source and the sample (message) index
    test::ImuLog bad = log_;
    bad.v[41][2] = std::nan("");
    const fs::path nan = dir_ / (std::string("nan") + w.ext);
    ASSERT_TRUE(w.write(nan, bad));
    r = importFile(nan.string(), {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Number);
    EXPECT_EQ(r.error().path, nan.string());
    EXPECT_NE(r.error().message.find(" 42: gyro_z is NaN"), std::string::npos) << r.error().message;

    // case 2: a single sample loads; the statistics then say it is too short
    test::ImuLog one;
    one.t_ns = {log_.t_ns[0]};
    one.v = {log_.v[0]};
    const fs::path single = dir_ / (std::string("single") + w.ext);
    ASSERT_TRUE(w.write(single, one));
    r = importFile(single.string(), {});
    if (r.ok()) {
      ASSERT_FALSE(r->runs.empty());
      StatOptions o;
      auto st = computeStatistic(r->runs[0].axes.at(0), o);
      ASSERT_FALSE(st.ok());
      EXPECT_EQ(st.error().code, ErrorCode::TooShort);
    } else {
      EXPECT_EQ(r.error().path, single.string()) << r.error().toString();
    }

    // case 19: a constant signal is a warning, not a crash or a NaN
    test::ImuLog flat = log_;
    for (auto& v : flat.v) v = {1e-3, 1e-3, 1e-3, 9.81, 9.81, 9.81};
    const fs::path constant = dir_ / (std::string("constant") + w.ext);
    ASSERT_TRUE(w.write(constant, flat));
    r = importFile(constant.string(), {});
    ASSERT_TRUE(r.ok()) << r.error().toString();
    bool said = false;
    for (const auto& warning : r->summary.warnings) said = said || warning.code == WarningCode::ConstantSignal;
    EXPECT_TRUE(said);

    // cases 1 and 5: an empty file, a folder and a missing file of that name
    const fs::path empty = dir_ / (std::string("empty") + w.ext);
    std::ofstream(empty).close();
    const fs::path folder = dir_ / (std::string("folder") + w.ext);
    fs::create_directories(folder);
    for (const fs::path& p : {empty, folder, dir_ / (std::string("missing") + w.ext)}) {
      auto e = importFile(p.string(), {});
      ASSERT_FALSE(e.ok()) << p;
      EXPECT_EQ(e.error().path, p.string()) << e.error().toString();
      EXPECT_FALSE(e.error().message.empty());
    }

    // a cut-off file: an error, never a crash
    auto bytes = readAll(good);
    for (std::size_t cut : {bytes.size() / 3, bytes.size() - 7}) {
      bytes.resize(cut);
      const fs::path cut_file = dir_ / (std::string("cut") + w.ext);
      writeAll(cut_file, bytes);
      auto c = importFile(cut_file.string(), {});
      if (!c.ok()) {
        EXPECT_EQ(c.error().path, cut_file.string()) << c.error().toString();
      }
    }
  }
}

}  // namespace


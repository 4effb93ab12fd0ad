// Log files that lie about their sizes (found by hand and by the fuzz harnesses, tests/fuzz/): each
// file is built byte by byte here and must end in a clear error naming the file and what is
// wrong, never in numbers read from memory the file did not fill.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "allanite/log_import.hpp"
#include "log_writers.hpp"

using namespace allanite;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<std::uint8_t>;

void put32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void pad8(Bytes& b) {
  while (b.size() % 8) b.push_back(0);
}
void element(Bytes& b, std::uint32_t type, const Bytes& data) {
  put32(b, type);
  put32(b, static_cast<std::uint32_t>(data.size()));
  b.insert(b.end(), data.begin(), data.end());
  pad8(b);
}

// A MAT v5 double matrix `name`, dims d0 x d1, holding `values` (which may be fewer than d0*d1).
Bytes mat5Matrix(const std::string& name, std::int32_t d0, std::int32_t d1, const std::vector<double>& values) {
  Bytes m, flags, dims, nm(name.begin(), name.end()), real(values.size() * 8);
  put32(flags, 6);  // mxDOUBLE_CLASS
  put32(flags, 0);
  put32(dims, static_cast<std::uint32_t>(d0));
  put32(dims, static_cast<std::uint32_t>(d1));
  std::memcpy(real.data(), values.data(), real.size());
  element(m, 6, flags);   // miUINT32
  element(m, 5, dims);    // miINT32
  element(m, 1, nm);      // miINT8
  element(m, 9, real);    // miDOUBLE
  Bytes out;
  element(out, 14, m);  // miMATRIX
  return out;
}

Bytes mat5Header() {
  Bytes h(128, ' ');
  const char text[] = "MATLAB 5.0 MAT-file, written by test_log_bad_files";
  std::memcpy(h.data(), text, sizeof text - 1);
  for (int i = 116; i < 124; ++i) h[static_cast<std::size_t>(i)] = 0;
  h[124] = 0x00;
  h[125] = 0x01;
  h[126] = 'I';
  h[127] = 'M';
  return h;
}

// The same matrix inside a miCOMPRESSED element (MAT v7).
Bytes compressed(const Bytes& matrix) {
  uLongf n = compressBound(static_cast<uLong>(matrix.size()));
  Bytes z(n);
  EXPECT_EQ(compress2(z.data(), &n, matrix.data(), static_cast<uLong>(matrix.size()), 6), Z_OK);
  z.resize(n);
  Bytes out;
  put32(out, 15);
  put32(out, static_cast<std::uint32_t>(z.size()));
  out.insert(out.end(), z.begin(), z.end());  // not padded
  return out;
}

std::vector<double> ramp(std::size_t n, double step) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<double>(i) * step;
  return v;
}

class LogBadFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("allanite-bad-logs-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const Bytes& b) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    return p.string();
  }
  fs::path dir_;
};

TEST_F(LogBadFiles, Mat5WellFormedFixtureImports) {
  // the builder itself: 20 samples at 100 Hz read back exactly
  Bytes b = mat5Header();
  for (const Bytes& m : {mat5Matrix("time", 20, 1, ramp(20, 0.01)), mat5Matrix("gyro", 20, 1, ramp(20, 1e-3))})
    b.insert(b.end(), m.begin(), m.end());
  const std::string path = write("good.mat", b);
  auto r = importLog(path, LogFormat::Mat, {});
  ASSERT_TRUE(r.ok()) << r.error().toString();
  ASSERT_EQ(r->runs[0].axes[0].data.size(), 20u);
  EXPECT_EQ(r->runs[0].axes[0].data[19], 19 * 1e-3);
}

TEST_F(LogBadFiles, Mat5VariableClaimingMoreValuesThanItHolds) {
  // dims say 2000 x 1, the data element holds 20: matio fills the rest with whatever memory held
  for (bool zip : {false, true}) {
    Bytes b = mat5Header();
    for (const Bytes& m : {mat5Matrix("time", 2000, 1, ramp(20, 0.01)), mat5Matrix("gyro", 2000, 1, ramp(20, 1e-3))}) {
      const Bytes e = zip ? compressed(m) : m;
      b.insert(b.end(), e.begin(), e.end());
    }
    const std::string path = write(zip ? "short_v7.mat" : "short_v5.mat", b);
    auto r = importLog(path, LogFormat::Mat, {});
    ASSERT_FALSE(r.ok()) << (zip ? "v7" : "v5") << ": imported " << r->runs[0].axes[0].data.size() << " samples";
    EXPECT_EQ(r.error().code, ErrorCode::Format);
    EXPECT_EQ(r.error().path, path);
    EXPECT_NE(r.error().message.find("is 2000x1 but holds 20 values"), std::string::npos) << r.error().message;
  }
}

TEST_F(LogBadFiles, Mat5FileCutOffInsideTheData) {
  Bytes b = mat5Header();
  for (const Bytes& m : {mat5Matrix("time", 200, 1, ramp(200, 0.01)), mat5Matrix("gyro", 200, 1, ramp(200, 1e-3))})
    b.insert(b.end(), m.begin(), m.end());
  b.resize(b.size() - 800);  // the last 100 values of gyro are missing
  const std::string path = write("cut.mat", b);
  auto r = importLog(path, LogFormat::Mat, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, path);
  EXPECT_NE(r.error().message.find("gyro"), std::string::npos) << r.error().message;
}

Bytes readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

long peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

TEST_F(LogBadFiles, Ros1ChunkClaimingFourGigabytes) {
  // a 40 kB bag whose first chunk says it decompresses to 4 GB: an error, without the 4 GB
  const auto log = allanite::test::makeImuLog(400);
  for (const char* comp : {"bz2", "lz4"}) {
    const std::string path = (dir_ / (std::string("huge_") + comp + ".bag")).string();
    allanite::test::writeRos1Bag(path, log, comp);
    Bytes b = readAll(path);
    const std::uint8_t field[] = {9, 0, 0, 0, 's', 'i', 'z', 'e', '='};
    auto at = std::search(b.begin(), b.end(), std::begin(field), std::end(field));
    ASSERT_NE(at, b.end());
    const std::uint32_t huge = 0xFFFFFFF0u;
    std::memcpy(&*(at + 9), &huge, 4);
    write(std::string("huge_") + comp + ".bag", b);
    auto r = importLog(path, LogFormat::Ros1Bag, {});
    ASSERT_FALSE(r.ok()) << comp;
    EXPECT_EQ(r.error().code, ErrorCode::Format);
    EXPECT_EQ(r.error().path, path);
    EXPECT_NE(r.error().message.find("chunk does not decompress"), std::string::npos) << r.error().message;
  }
  EXPECT_LT(peakRssMb(), 1024) << "the claimed size was allocated";
}

TEST_F(LogBadFiles, McapChunkClaimingFourGigabytes) {
  const auto log = allanite::test::makeImuLog(400);
  for (const char* comp : {"zstd", "lz4"}) {
    const std::string path = (dir_ / (std::string("huge_") + comp + ".mcap")).string();
    allanite::test::writeMcap(path, log, comp, 100);
    Bytes b = readAll(path);
    // records after the 8-byte magic: opcode, u64 length, content; a chunk (0x06) holds
    // start, end and then the uncompressed size (u64)
    std::size_t pos = 8;
    bool patched = false;
    while (pos + 9 <= b.size() && !patched) {
      std::uint64_t len = 0;
      std::memcpy(&len, &b[pos + 1], 8);
      if (b[pos] == 0x06) {
        const std::uint64_t huge = 0xFFFFFFF0u;
        std::memcpy(&b[pos + 9 + 16], &huge, 8);
        patched = true;
      }
      pos += 9 + static_cast<std::size_t>(len);
    }
    ASSERT_TRUE(patched);
    write(std::string("huge_") + comp + ".mcap", b);
    auto r = importLog(path, LogFormat::Mcap, {});
    ASSERT_FALSE(r.ok()) << comp;
    EXPECT_EQ(r.error().code, ErrorCode::Format);
    EXPECT_EQ(r.error().path, path);
    EXPECT_NE(r.error().message.find("chunk does not decompress"), std::string::npos) << r.error().message;
  }
  EXPECT_LT(peakRssMb(), 1024) << "the claimed size was allocated";
}

TEST_F(LogBadFiles, CompressedChunksStillReadExactly) {
  // the growing output gives the same samples as before for every compression
  const auto log = allanite::test::makeImuLog(3000);
  for (const char* comp : {"none", "bz2", "lz4"}) {
    const std::string path = (dir_ / (std::string("ok_") + comp + ".bag")).string();
    allanite::test::writeRos1Bag(path, log, comp);
    auto r = importLog(path, LogFormat::Ros1Bag, {});
    ASSERT_TRUE(r.ok()) << r.error().toString();
    ASSERT_EQ(r->runs[0].axes[0].data.size(), log.v.size());
    for (std::size_t i = 0; i < log.v.size(); ++i) ASSERT_EQ(r->runs[0].axes[5].data[i], log.v[i][5]) << comp << " " << i;
  }
  for (const char* comp : {"", "zstd", "lz4"}) {
    const std::string path = (dir_ / (std::string("ok_") + comp + ".mcap")).string();
    allanite::test::writeMcap(path, log, comp, 700);
    auto r = importLog(path, LogFormat::Mcap, {});
    ASSERT_TRUE(r.ok()) << r.error().toString();
    ASSERT_EQ(r->runs[0].axes[0].data.size(), log.v.size());
    for (std::size_t i = 0; i < log.v.size(); ++i) ASSERT_EQ(r->runs[0].axes[2].data[i], log.v[i][2]) << comp << " " << i;
  }
}

}  // namespace

namespace {

// An HDF5 file with an int64 time dataset `time_name` and a 1-D double dataset /gx.
std::string writeIntTimeHdf5(const std::string& path, const char* time_name, const std::vector<std::int64_t>& t) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = t.size();
  std::vector<double> gx(t.size());
  for (std::size_t i = 0; i < gx.size(); ++i) gx[i] = 1e-3 * static_cast<double>(i % 7);
  for (const auto& [name, type, data] : {std::tuple{time_name, H5T_NATIVE_INT64, static_cast<const void*>(t.data())},
                                         std::tuple{"gx", H5T_NATIVE_DOUBLE, static_cast<const void*>(gx.data())}}) {
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t d = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(space);
  }
  H5Fclose(f);
  return path;
}

}  // namespace

TEST_F(LogBadFiles, IntegerTimeStampsScaleExactlyOrFailOnOverflow) {
  // found by fuzz_log_files (UBSan: a float-to-int64 conversion out of range)
  std::vector<std::int64_t> us(400);
  for (std::size_t i = 0; i < us.size(); ++i) us[i] = 1700000000000001LL + 5000 * static_cast<std::int64_t>(i);
  const std::string exact = writeIntTimeHdf5((dir_ / "time_us.h5").string(), "time_us", us);
  auto r = importLog(exact, LogFormat::Hdf5, {});
  ASSERT_TRUE(r.ok()) << r.error().toString();
  // 1.7e18 ns is beyond a double's exact integers: scaled through a double the 5 ms steps would vary
  EXPECT_EQ(r->summary.time.min_dt, r->summary.time.max_dt);
  EXPECT_EQ(r->summary.time.jitter_sd, 0.0);
  EXPECT_EQ(r->summary.time.median_dt, 0.005);

  std::vector<std::int64_t> s(50);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<std::int64_t>(i);
  s[31] = 10000000000000LL;  // 1e13 s: 1e22 ns
  const std::string big = writeIntTimeHdf5((dir_ / "time_s.h5").string(), "time", s);
  auto o = importLog(big, LogFormat::Hdf5, {});
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.error().code, ErrorCode::Number);
  EXPECT_EQ(o.error().toString(),
            big + ": time dataset /time, sample 32: 10000000000000 does not fit in 64-bit nanoseconds");
}

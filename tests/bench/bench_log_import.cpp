// Parse speed of binary logs: a 1-hour, 200 Hz sensor_msgs/Imu recording (720 000 messages) as a
// ROS 1 bag (plain, bz2, lz4 chunks), ROS 2 .db3, MCAP (plain, zstd, lz4), HDF5, MAT v5 and v7.3,
// and the same samples as CSV for reference. Prints the best of 3 importFile wall times.
// usage: bench_log_import [SECONDS (default 3600)] [RATE_HZ (default 200)]
// SPDX-License-Identifier: GPL-3.0-or-later
#include <matio.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "allanite/import.hpp"
#include "log_writers.hpp"

namespace fs = std::filesystem;
using allanite::test::ImuLog;

namespace {

void writeMat5(const fs::path& path, const ImuLog& log) {
  fs::remove(path);
  mat_t* m = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  const std::size_t n = log.t_ns.size();
  std::vector<double> t(n), gyro(3 * n), accel(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(log.t_ns[i]) * 1e-9;
    for (std::size_t k = 0; k < 3; ++k) {
      gyro[i + k * n] = log.v[i][k];
      accel[i + k * n] = log.v[i][k + 3];
    }
  }
  auto put = [&](const char* name, std::vector<double>& d, std::size_t cols) {
    std::size_t dims[2] = {n, cols};
    matvar_t* v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, d.data(), MAT_F_DONT_COPY_DATA);
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
  };
  put("time", t, 1);
  put("gyro", gyro, 3);
  put("accel", accel, 3);
  Mat_Close(m);
}

double bestOf3(const std::string& path, const allanite::ImportOptions& o, std::int64_t* rows) {
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = allanite::importFile(path, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r) {
      std::printf("  %s: %s\n", path.c_str(), r.error().toString().c_str());
      return -1;
    }
    *rows = r->summary.rows_read;
    best = std::min(best, s);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3600.0;
  const double rate = argc > 2 ? std::atof(argv[2]) : 200.0;
  const fs::path dir = fs::temp_directory_path() / "allanite-bench-logs";
  fs::create_directories(dir);
  const auto n = static_cast<std::size_t>(seconds * rate);
  std::printf("bench_log_import: %zu samples (%g s at %g Hz), 6 axes; best of 3 importFile runs\n", n, seconds, rate);
  const ImuLog log = allanite::test::makeImuLog(n, rate, 1700000000LL * 1000000000LL);
  struct Case {
    std::string file;
    std::function<void(const fs::path&)> write;
    allanite::ImportOptions opt;
  };
  allanite::ImportOptions mat;
  mat.datasets = {"gyro", "accel"};
  std::vector<Case> cases = {
      {"imu.csv", [&](const fs::path& p) { allanite::test::writeCsv(p, log); }, {}},
      {"imu_none.bag", [&](const fs::path& p) { allanite::test::writeRos1Bag(p, log, "none", "/imu", 2000); }, {}},
      {"imu_bz2.bag", [&](const fs::path& p) { allanite::test::writeRos1Bag(p, log, "bz2", "/imu", 2000); }, {}},
      {"imu_lz4.bag", [&](const fs::path& p) { allanite::test::writeRos1Bag(p, log, "lz4", "/imu", 2000); }, {}},
      {"imu.db3", [&](const fs::path& p) { allanite::test::writeDb3(p, {{"/imu", "sensor_msgs/msg/Imu", &log}}); }, {}},
      {"imu_plain.mcap", [&](const fs::path& p) { allanite::test::writeMcap(p, log, "", 2000); }, {}},
      {"imu_zstd.mcap", [&](const fs::path& p) { allanite::test::writeMcap(p, log, "zstd", 2000); }, {}},
      {"imu_lz4.mcap", [&](const fs::path& p) { allanite::test::writeMcap(p, log, "lz4", 2000); }, {}},
      {"imu.h5", [&](const fs::path& p) { allanite::test::writeHdf5(p, log); }, {}},
      {"imu_v5.mat", [&](const fs::path& p) { writeMat5(p, log); }, mat},
      {"imu_v73.mat", [&](const fs::path& p) { allanite::test::writeMat73(p, log); }, mat},
  };
  std::printf("%-16s %10s %10s %12s\n", "file", "MiB", "best s", "Msamples/s");
  for (auto& c : cases) {
    const fs::path p = dir / c.file;
    c.write(p);
    std::int64_t rows = 0;
    const double s = bestOf3(p.string(), c.opt, &rows);
    const double mib = static_cast<double>(fs::file_size(p)) / 1048576.0;
    if (s >= 0) std::printf("%-16s %10.1f %10.3f %12.2f\n", c.file.c_str(), mib, s, static_cast<double>(rows) / s / 1e6);
    fs::remove(p);
  }
  fs::remove_all(dir);
  return 0;
}

// Writes small seed files (with the harness's selector byte first), from tests/log_writers.hpp:
// for fuzz_logs, ROS 1 bags with plain, bz2 and lz4 chunks and MCAP files with plain, zstd and lz4
// chunks; for fuzz_log_files (FILES_OUTDIR), a ROS 2 .db3, an HDF5 file and MAT v5, v7 and v7.3.
// usage: fuzz_log_seeds OUTDIR [FILES_OUTDIR]
// SPDX-License-Identifier: GPL-3.0-or-later
#include <filesystem>
#include <fstream>
#include <iterator>

#include "log_writers.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) return 2;
  namespace fs = std::filesystem;
  const fs::path out = argv[1];
  fs::create_directories(out);
  const auto log = allanite::test::makeImuLog(12);
  auto seed = [&](const fs::path& file, unsigned char sel, const std::string& name) {
    std::ifstream in(file, std::ios::binary);
    std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(out / name, std::ios::binary) << static_cast<char>(sel) << body;
    fs::remove(file);
  };
  const fs::path tmp = out / "tmp.log";
  for (const char* c : {"none", "bz2", "lz4"}) {
    allanite::test::writeRos1Bag(tmp, log, c, "/imu", 5);
    seed(tmp, 0x00, std::string("seed-ros1-") + c);
  }
  for (const char* c : {"", "zstd", "lz4"}) {
    allanite::test::writeMcap(tmp, log, c, 5);
    seed(tmp, 0x01, std::string("seed-mcap-") + (*c ? c : "plain"));
  }
  if (argc == 3) {
    const fs::path files = argv[2];
    fs::create_directories(files);
    auto file_seed = [&](unsigned char sel, const std::string& name) {
      std::ifstream in(tmp, std::ios::binary);
      std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      for (unsigned char extra : {0x00, 0x04, 0x08, 0x24})  // default, by name, streamed, 2nd candidate
        std::ofstream(files / (name + "-" + std::to_string(extra)), std::ios::binary)
            << static_cast<char>(sel | extra) << body;
      fs::remove(tmp);
    };
    allanite::test::writeDb3(tmp, {{"/imu", "sensor_msgs/msg/Imu", &log}, {"/odom", "nav_msgs/msg/Odometry", nullptr}});
    file_seed(0x00, "seed-db3");
    if (!allanite::test::writeHdf5(tmp, log)) return 1;
    file_seed(0x01, "seed-hdf5");
    if (!allanite::test::writeMat(tmp, log, MAT_FT_MAT5)) return 1;
    file_seed(0x02, "seed-mat5");
    if (!allanite::test::writeMat(tmp, log, MAT_FT_MAT5, MAT_COMPRESSION_ZLIB)) return 1;
    file_seed(0x02, "seed-mat7");
    if (!allanite::test::writeMat(tmp, log, MAT_FT_MAT73)) return 1;
    file_seed(0x03, "seed-mat73");
  }
  return 0;
}

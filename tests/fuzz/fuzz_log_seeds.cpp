// Writes small seed files for fuzz_logs (with its selector byte first): ROS 1 bags with plain,
// bz2 and lz4 chunks and MCAP files with plain, zstd and lz4 chunks, from tests/log_writers.hpp.
// usage: fuzz_log_seeds OUTDIR
// SPDX-License-Identifier: GPL-3.0-or-later
#include <filesystem>
#include <fstream>
#include <iterator>

#include "log_writers.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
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
  return 0;
}

// libFuzzer harness over the log formats that go through a library reading a file: ROS 2 .db3
// (SQLite), HDF5 (libhdf5) and MAT v5/v7/v7.3 (matio). The input is written to a file in a private
// temporary folder, then listed and imported as the CLI does (listLog, importLog, with a candidate
// chosen by the selector byte). The first byte: bits 0-1 the format (0 db3, 1 HDF5, 2/3 MAT),
// bit 2 choose a candidate by name, bit 3 stream instead of import, bit 4 a nominal rate.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "allanite/log_import.hpp"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("allanite-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

bool writeAll(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace allanite;
  if (size < 1) return 0;
  const std::uint8_t sel = data[0];
  static const char* const kNames[] = {"fuzz.db3", "fuzz.h5", "fuzz.mat", "fuzz.mat"};
  static const LogFormat kFormats[] = {LogFormat::Ros2Sqlite, LogFormat::Hdf5, LogFormat::Mat, LogFormat::Mat};
  const std::filesystem::path path = folder() / kNames[sel & 3];
  if (!writeAll(path, data + 1, size - 1)) return 0;
  const LogFormat format = kFormats[sel & 3];
  ImportOptions o;
  if (sel & 16) o.rate_hz = 100.0;
  if (sel & 4) {
    auto listing = listLog(path.string(), o);
    if (listing && !listing->candidates.empty()) {
      const LogCandidate& c = listing->candidates[(sel >> 5) % listing->candidates.size()];
      if (format == LogFormat::Ros2Sqlite) o.topic = c.name;
      else o.datasets = {c.name};
    }
  }
  double sum = 0;
  if (sel & 8) {
    ImportSummary summary;
    auto st = streamLog(path.string(), format, o, [&](const StreamChunk& chunk) {
      for (const auto& column : chunk.axes)
        for (double v : column) sum += v;
      return true;
    }, &summary);
    if (!st) (void)st.error().toString();
  } else {
    auto r = importLog(path.string(), format, o);
    if (r) {
      for (const auto& run : r->runs)
        for (const auto& ax : run.axes)
          for (double v : ax.data) sum += v;
    } else {
      (void)r.error().toString();
    }
  }
  (void)sum;
  return 0;
}

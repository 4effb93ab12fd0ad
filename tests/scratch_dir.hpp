// Scratch folders of a test process, e.g. /tmp/allanite-report-test-1234: created on first use
// and removed with everything in them when the process ends normally (a crashed test leaves its
// folder for inspection). Each gtest case runs in its own process under ctest, so without the
// removal every suite run would leave gigabytes of logs in the temporary directory.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace allanite::test {

namespace detail {
struct ScratchRegistry {
  std::mutex mutex;
  std::vector<std::filesystem::path> dirs;
  ::pid_t owner = ::getpid();
  ~ScratchRegistry() {
    if (::getpid() != owner) return;  // a forked child (death test) leaves the parent's folders
    for (const auto& d : dirs) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }
};
inline ScratchRegistry& scratchRegistry() {
  static ScratchRegistry registry;
  return registry;
}
}  // namespace detail

// temp_directory_path()/"<prefix>-<pid>", created if needed and removed at exit.
inline std::filesystem::path scratchDir(const std::string& prefix) {
  namespace fs = std::filesystem;
  const fs::path p = fs::temp_directory_path() / (prefix + "-" + std::to_string(::getpid()));
  auto& registry = detail::scratchRegistry();
  {
    std::lock_guard lock(registry.mutex);
    bool known = false;
    for (const auto& d : registry.dirs) known = known || d == p;
    if (!known) registry.dirs.push_back(p);
  }
  fs::create_directories(p);
  return p;
}

}  // namespace allanite::test

// allanite-cli compute --threads N: no thread beyond what the user allowed, in the import's helpers
// (first touch of big columns, the spike scan, the motion check) as in the statistics.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "no_threads.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {

// 2.2 M samples of one axis: columns and a phase buffer over 16 MiB, more than 2^20 rows, so
// that every helper would start a thread of its own.
fs::path bigFile() {
  const fs::path dir = allanite::test::scratchDir("allanite-threads-test");
  const fs::path p = dir / "big.csv";
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1e-3);
  std::string text = "gx\n";
  char buf[32];
  for (int k = 0; k < 2200000; ++k) text.append(buf, static_cast<std::size_t>(std::snprintf(buf, sizeof buf, "%.6g\n", g(rng))));
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// How `allanite-cli compute --threads N FILE` ends under test::forbidThreads: "exit 0", "SIGSYS"
// (it started a thread), or what else happened.
std::string computeWithoutThreads(const fs::path& file, int threads) {
  const std::string n = std::to_string(threads), path = file.string(), out = path + ".out" + n;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0) ::_exit(125);
    if (!allanite::test::forbidThreads()) ::_exit(126);
    ::execl(ALLANITE_CLI, ALLANITE_CLI, "compute", "--rate", "100", "--threads", n.c_str(), path.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int st = 0;
  if (pid < 0 || ::waitpid(pid, &st, 0) != pid) return "fork or wait failed";
  if (WIFSIGNALED(st)) return WTERMSIG(st) == SIGSYS ? "SIGSYS" : "signal " + std::to_string(WTERMSIG(st));
  return "exit " + std::to_string(WEXITSTATUS(st));
}

}  // namespace

TEST(CliThreads, ComputeWithOneThreadStartsNoThread) {
  if (!allanite::test::kNoThreadsFilter) GTEST_SKIP() << "the thread filter is for x86-64 Linux";
  const fs::path file = bigFile();
  EXPECT_EQ(computeWithoutThreads(file, 1), "exit 0");
  EXPECT_EQ(computeWithoutThreads(file, 2), "SIGSYS");  // the check sees the threads
  fs::remove_all(file.parent_path());
}

// allanite-cli compute and analyze --threads N: no thread beyond what the user allowed, in the import's helpers
// (first touch of big columns, the spike scan, the motion check) as in the statistics and in
// streaming mode.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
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

// A 3-axis log of 20 min at 100 Hz (white noise and a random walk): short enough that the
// statistics run on one thread, long enough for a fit of N, B, K with model selection.
fs::path threeAxisLog() {
  const fs::path p = allanite::test::scratchDir("allanite-threads-test") / "imu3.csv";
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "gx,gy,gz\n";
  char buf[32];
  double walk[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < 120000; ++k)
    for (int a = 0; a < 3; ++a) {
      walk[a] += 2e-6 * g(rng);
      text.append(buf, static_cast<std::size_t>(std::snprintf(buf, sizeof buf, "%.6g", 1e-3 * g(rng) + walk[a])));
      text += a == 2 ? '\n' : ',';
    }
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// How `allanite-cli ARGS...` ends under test::forbidThreads: "exit 0", "SIGSYS" (it started a
// thread), or what else happened. Its output goes to `out`.
std::string runWithoutThreads(const std::vector<std::string>& args, const fs::path& out) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0) ::_exit(125);
    if (!allanite::test::forbidThreads()) ::_exit(126);
    std::vector<char*> argv{const_cast<char*>(ALLANITE_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(ALLANITE_CLI, argv.data());
    ::_exit(127);
  }
  int st = 0;
  if (pid < 0 || ::waitpid(pid, &st, 0) != pid) return "fork or wait failed";
  if (WIFSIGNALED(st)) return WTERMSIG(st) == SIGSYS ? "SIGSYS" : "signal " + std::to_string(WTERMSIG(st));
  return "exit " + std::to_string(WEXITSTATUS(st));
}

std::string computeWithoutThreads(const fs::path& file, int threads, bool streaming = false) {
  const std::string n = std::to_string(threads);
  if (streaming)
    return runWithoutThreads({"compute", "--rate", "100", "--streaming", "--stat", "oadev,mdev", "--threads", n, file.string()},
                             file.string() + ".out" + n + "s");
  return runWithoutThreads({"compute", "--rate", "100", "--threads", n, file.string()}, file.string() + ".out" + n);
}

}  // namespace

TEST(CliThreads, ComputeWithOneThreadStartsNoThread) {
  if (!allanite::test::kNoThreadsFilter) GTEST_SKIP() << "the thread filter is for x86-64 Linux";
  const fs::path file = bigFile();
  EXPECT_EQ(computeWithoutThreads(file, 1), "exit 0");
  EXPECT_EQ(computeWithoutThreads(file, 2), "SIGSYS");  // the check sees the threads
  // streaming one axis: the window sums' helper thread too
  EXPECT_EQ(computeWithoutThreads(file, 1, true), "exit 0");
  EXPECT_EQ(computeWithoutThreads(file, 2, true), "SIGSYS");
  fs::remove_all(file.parent_path());
}

// analyze --threads 1: the axes' fits (with model selection) and the pooled fits run on the
// calling thread; by default they take the cores.
TEST(CliThreads, AnalyzeWithOneThreadStartsNoThread) {
  if (!allanite::test::kNoThreadsFilter) GTEST_SKIP() << "the thread filter is for x86-64 Linux";
  const fs::path file = threeAxisLog();
  const fs::path out = file.string() + ".analyze";
  const std::vector<std::string> args{"analyze", "--rate", "100", "--unit", "rad/s", file.string(), file.string()};
  auto with = [&](std::vector<std::string> a, const std::string& n) {
    a.insert(a.end() - 2, {"--threads", n});
    return a;
  };
  EXPECT_EQ(runWithoutThreads(with(args, "1"), out), "exit 0") << out;
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("τ_opt"), std::string::npos) << text;
  EXPECT_EQ(runWithoutThreads(with(args, "2"), out), "SIGSYS");  // the check sees threads
}

// Parse benchmark: a generated 3-axis, 100 Hz, 10-hour CSV log (3.6 M rows with a time column).
// Prints MB/s single- and dual-threaded, streaming MB/s, and peak RSS against 8 bytes per sample
// per axis. Each measurement runs in its own child process so that peak RSS is its own.
// usage: bench_import [ROWS] (default 3600000); the file is kept in /tmp between runs.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "allanite/import.hpp"
#include "bench/bench_timing.hpp"

namespace {

using allanite::bench::now;

double cpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double peakRssMb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // kB -> MiB
}

void append(std::string& out, double v, int decimals) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  out.append(buf, r.ptr);
}

std::string makeLog(long long rows) {
  const std::string path = "/tmp/allanite-bench-import-" + std::to_string(rows) + ".csv";
  if (std::filesystem::exists(path)) return path;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::perror(path.c_str());
    std::exit(1);
  }
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  std::string buf = "time,ax,ay,az\n";
  for (long long i = 0; i < rows; ++i) {
    append(buf, static_cast<double>(i) * 0.01, 2);
    buf += ',';
    append(buf, 0.0123 + 2e-3 * n(rng), 7);
    buf += ',';
    append(buf, -0.0456 + 2e-3 * n(rng), 7);
    buf += ',';
    append(buf, 9.80665 + 2e-3 * n(rng), 7);
    buf += '\n';
    if (buf.size() > (1u << 22)) {
      std::fwrite(buf.data(), 1, buf.size(), f);
      buf.clear();
    }
  }
  std::fwrite(buf.data(), 1, buf.size(), f);
  std::fclose(f);
  return path;
}

// Runs fn in a child; the child prints one line. Returns false if the child failed.
template <class Fn>
bool inChild(Fn fn) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    int rc = fn();
    std::fflush(stdout);
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  const long long rows = argc > 1 ? std::atoll(argv[1]) : 3600000;
  std::printf("bench_import: generating/using a 3-axis 100 Hz log of %lld rows\n", rows);
  const std::string path = makeLog(rows);
  const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  const double floor_mb = static_cast<double>(rows) * 3 * 8 / (1024.0 * 1024.0);
  std::printf("file: %s, %.1f MB; 8 bytes/sample/axis = %.1f MiB\n", path.c_str(), mb, floor_mb);
  // warm the page cache
  inChild([&] {
    allanite::ImportOptions o;
    o.threads = 1;
    auto r = allanite::importFile(path, o);
    return r.ok() ? 0 : 1;
  });
  double secs[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    for (int rep = 0; rep < 2; ++rep) {
      inChild([&] {
        allanite::ImportOptions o;
        o.threads = threads;
        double t0 = now(), c0 = cpuSeconds();
        auto r = allanite::importFile(path, o);
        double t = now() - t0, c = cpuSeconds() - c0;
        if (!r) {
          std::printf("error: %s\n", r.error().toString().c_str());
          return 1;
        }
        const double rss = peakRssMb();
        std::printf("importFile, %d thread%s: wall %.3f s = %.0f MB/s; CPU %.3f s = %.0f MB/s per core; rows %lld, "
                    "tau0 %g s; peak RSS %.1f MiB = %.2f x 8 B/sample/axis\n",
                    threads, threads > 1 ? "s" : " ", t, mb / t, c, mb / c,
                    static_cast<long long>(r->summary.rows_read), r->summary.tau0, rss, rss / floor_mb);
        return 0;
      });
    }
  }
  (void)secs;
  inChild([&] {
    double t0 = now(), c0 = cpuSeconds();
    long long n = 0;
    double sum = 0;
    auto st = allanite::streamFile(path, {}, [&](const allanite::StreamChunk& c) {
      n += c.rows();
      for (double v : c.axes[0]) sum += v;
      return true;
    });
    double t = now() - t0, c = cpuSeconds() - c0;
    if (!st) return 1;
    std::printf("streamFile (1 thread): wall %.3f s = %.0f MB/s; CPU %.3f s = %.0f MB/s; rows %lld; peak RSS %.1f MiB "
                "(bounded)\n", t, mb / t, c, mb / c, n, peakRssMb());
    return 0;
  });
  // the floor set by fresh memory on this machine: touching the output once
  inChild([&] {
    const std::size_t bytes = static_cast<std::size_t>(rows) * 3 * 8;
    double t0 = now();
    std::printf("load average: ");
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
      char line[128] = {0};
      if (std::fgets(line, sizeof line, f)) std::printf("%s", line);
      std::fclose(f);
    }
    t0 = now();
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    std::memset(p, 1, bytes);
    double t = now() - t0;
    std::printf("reference: first touch of %.1f MiB of output memory alone takes %.3f s (page faults)\n",
                static_cast<double>(bytes) / 1048576.0, t);
    munmap(p, bytes);
    return 0;
  });
  return 0;
}

// Row-parser benchmark: MB/s per core of the text importer's hot loop (detail::parseLines) on
// realistic number shapes, from memory (no file reading, no QA), timed by the thread's own CPU
// clock so that a loaded machine distorts it less than wall time. Shapes:
//   g9      one column of %.9g near-Gaussian noise ("-0.0104320657", "4.3958e-05"), as
//           scripts/bench_compute.sh writes it
//   g17     one column of %.17g (17-18 significant digits: the round-trip form of a double)
//   imu6    time (%.3f s) and six axes of %.7g with signs and exponents, comma-separated
//   ws4     four whitespace-separated columns of %.6e
// usage: bench_parse [ROWS] [REPEATS] [SHAPE]   (defaults 2000000, 5 and every shape; prints the
// median of REPEATS)
// SPDX-License-Identifier: GPL-3.0-or-later
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "allanite/import.hpp"
#include "import_text.hpp"

namespace {

double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void put(std::string& out, const char* fmt, double v) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, fmt, v);
  out.append(buf, static_cast<std::size_t>(n));
}

std::string makeText(const std::string& shape, long long rows) {
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string out;
  out.reserve(static_cast<std::size_t>(rows) * (shape == "imu6" ? 80 : 24));
  if (shape == "g9" || shape == "g17") {
    out += "gyro_x\n";
    const char* fmt = shape == "g9" ? "%.9g\n" : "%.17g\n";
    for (long long i = 0; i < rows; ++i) put(out, fmt, 0.01 * g(rng));
  } else if (shape == "imu6") {
    out += "time,gx,gy,gz,ax,ay,az\n";
    for (long long i = 0; i < rows; ++i) {
      put(out, "%.3f", 1000.0 + 0.01 * static_cast<double>(i));
      for (int k = 0; k < 3; ++k) put(out, ",%.7g", 1e-3 * g(rng) + (k == 2 ? 1e-5 : 0.0));
      for (int k = 0; k < 3; ++k) put(out, ",%.7g", 0.02 * g(rng) + (k == 2 ? -9.80665 : 0.0));
      out += '\n';
    }
  } else {  // ws4
    out += "a b c d\n";
    for (long long i = 0; i < rows; ++i) {
      for (int k = 0; k < 4; ++k) {
        put(out, "%.6e", (k + 1) * 1e-3 * g(rng));
        out += k == 3 ? '\n' : ' ';
      }
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace allanite;
  const long long rows = argc > 1 ? std::atoll(argv[1]) : 2000000;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  std::printf("bench_parse: %lld rows per shape, median of %d parses, MB/s per core (thread CPU time)\n", rows,
              repeats);
  const std::string only = argc > 3 ? argv[3] : "";
  for (const std::string shape : {"g9", "g17", "imu6", "ws4"}) {
    if (!only.empty() && shape != only) continue;
    const std::string text = makeText(shape, rows);
    ImportOptions opt;
    opt.rate_hz = 100.0;
    const std::string_view head(text.data(), std::min<std::size_t>(text.size(), 1 << 16));
    auto layout = detail::analyzeLayout(head, false, opt, shape);
    if (!layout) {
      std::printf("%s: layout error: %s\n", shape.c_str(), layout.error().toString().c_str());
      return 1;
    }
    const detail::Layout& L = layout.value();
    const auto na = static_cast<std::size_t>(L.axes());
    std::vector<std::vector<double>> cols(na, std::vector<double>(static_cast<std::size_t>(rows) + 16));
    std::vector<double*> ptrs;
    for (auto& c : cols) ptrs.push_back(c.data());
    std::vector<float> dt(static_cast<std::size_t>(rows) + 16);
    std::vector<double> secs;
    long long got = 0;
    for (int r = 0; r < repeats; ++r) {
      detail::RegionState st;
      st.reset(L, L.data_line);
      detail::RowOutput out{ptrs.data(), L.time_col >= 0 ? dt.data() : nullptr, rows + 16};
      const char* b = text.data() + L.data_offset;
      const char* e = text.data() + text.size();
      const double c0 = threadCpu();
      const char* stop = detail::parseLines(L, b, e, true, shape, 1.0, st, out);
      secs.push_back(threadCpu() - c0);
      if (!stop) {
        std::printf("%s: parse error: %s\n", shape.c_str(), st.error->toString().c_str());
        return 1;
      }
      got = st.rows;
    }
    std::sort(secs.begin(), secs.end());
    const double med = secs[secs.size() / 2];
    const double mb = static_cast<double>(text.size() - L.data_offset) / 1e6;
    double check = 0.0;
    for (auto& c : cols) check += c[static_cast<std::size_t>(got / 2)];
    std::printf("%-5s %8.1f MB, %lld rows, %zu axes: %.3f s CPU = %.0f MB/s per core (min %.3f, max %.3f s) [%g]\n",
                shape.c_str(), mb, got, na, med, mb / med, secs.front(), secs.back(), check);
  }
  return 0;
}

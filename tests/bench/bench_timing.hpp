// Wall-clock timing shared by the benchmarks: now() in seconds, best() of a few runs.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>

namespace allanite::bench {

// Seconds on the steady clock.
inline double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The shortest wall time of `reps` runs of f, s.
inline double best(int reps, const std::function<void()>& f) {
  double b = 1e300;
  for (int i = 0; i < reps; ++i) {
    const double t = now();
    f();
    b = std::min(b, now() - t);
  }
  return b;
}

}  // namespace allanite::bench

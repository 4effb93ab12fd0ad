// Reference sums by the definitions, in long double: the O(N)-per-tau evaluations the fast
// engine is checked against (tests) and timed against (benchmarks).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

namespace allanite::test {

// Sum over i of (x[i+2m] - 2 x[i+m] + x[i])^2 for a phase array x (OADEV numerator).
inline long double directOadevSum(const std::vector<double>& x, std::int64_t m) {
  long double s = 0.0L;
  const auto n = static_cast<std::int64_t>(x.size());
  for (std::int64_t i = 0; i + 2 * m < n; ++i) {
    const long double d = static_cast<long double>(x[i + 2 * m]) - 2.0L * x[i + m] + x[i];
    s += d * d;
  }
  return s;
}

}  // namespace allanite::test

// Exact order statistics of small arrays (internal): a branchless quickselect.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>

namespace allanite::detail {

// The element of rank k (0-based) of a[0, n), as std::nth_element would put at a + k, with a
// branchless partition (random data mispredicts about every other branch of introselect): the
// elements below the pivot to the front, then, above them, those equal to it (so that runs of
// equal values, common in quantised data, always make progress). Reorders a and leaves
// it partitioned at k (nothing after a + k is below a[k], nothing before it above).
inline double selectRank(double* a, std::size_t n, std::size_t k) {
  int budget = 64;  // partitions before introselect takes over (a pathological order)
  while (n > 24) {
    if (--budget < 0) {
      std::nth_element(a, a + k, a + n);
      return a[k];
    }
    double p0 = a[0], p1 = a[n / 2], p2 = a[n - 1];
    if (p1 < p0) std::swap(p0, p1);
    if (p2 < p1) p1 = p2 < p0 ? p0 : p2;
    const double pivot = p1;  // median of three
    std::size_t lt = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = a[i];
      a[i] = a[lt];
      a[lt] = v;
      lt += v < pivot;
    }
    if (k < lt) {
      n = lt;
      continue;
    }
    std::size_t eq = lt;
    for (std::size_t i = lt; i < n; ++i) {
      const double v = a[i];
      a[i] = a[eq];
      a[eq] = v;
      eq += !(pivot < v);
    }
    if (k < eq) return pivot;
    a += eq;
    k -= eq;
    n -= eq;
  }
  for (std::size_t i = 1; i < n; ++i) {  // insertion sort of the rest
    const double v = a[i];
    std::size_t j = i;
    for (; j > 0 && v < a[j - 1]; --j) a[j] = a[j - 1];
    a[j] = v;
  }
  return a[k];
}

}  // namespace allanite::detail

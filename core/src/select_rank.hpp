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

namespace select_detail {

// selectRanks on the segment src[0, n), which holds the ranks [base, base + n) of the whole
// array: partitions it into dst (the same offsets), then goes on in each part that holds wanted
// ranks, the buffers swapping roles.
inline void ranksOf(double* src, double* dst, std::size_t n, std::size_t base, const std::size_t* k,
                    std::size_t count, double* out, int budget) {
  if (count == 0) return;
  if (n <= 8 || budget <= 0) {  // small, or a pathological order: sort what is left
    if (n <= 8) {
      for (std::size_t i = 1; i < n; ++i) {
        const double v = src[i];
        std::size_t j = i;
        for (; j > 0 && v < src[j - 1]; --j) src[j] = src[j - 1];
        src[j] = v;
      }
    } else {
      std::sort(src, src + n);
    }
    for (std::size_t i = 0; i < count; ++i) out[i] = src[k[i] - base];
    return;
  }
  double p0 = src[0], p1 = src[n / 2], p2 = src[n - 1];
  if (p1 < p0) std::swap(p0, p1);
  if (p2 < p1) p1 = p2 < p0 ? p0 : p2;
  const double pivot = p1;  // median of three: an element, so at least one equals it
  // Each value is written at both ends and kept by the end that moves on: no load waits for an
  // earlier store (the in-place swap's a[lt] does), and no branch.
  std::size_t lo = 0, hi = n - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = src[i];
    dst[lo] = v;
    dst[hi] = v;
    lo += v < pivot;
    hi -= pivot < v;
  }
  // dst[0, lo) < pivot, [lo, hi] equal to it (left as written: never read), (hi, n) > pivot
  std::size_t below = 0;
  while (below < count && k[below] < base + lo) ++below;
  std::size_t above = below;
  while (above < count && k[above] <= base + hi) out[above++] = pivot;
  ranksOf(dst, src, lo, base, k, below, out, budget - 1);
  ranksOf(dst + hi + 1, src + hi + 1, n - hi - 1, base + hi + 1, k + above, count - above, out + above, budget - 1);
}

}  // namespace select_detail

// The elements of ranks k[0] <= k[1] <= ... (count of them, each < n) of a[0, n) into out, each
// exactly std::nth_element's element of that rank; a and scratch (n elements) are overwritten.
// Several ranks share the partitions above them (the median and quartiles: about 1.5 n moves).
inline void selectRanks(double* a, double* scratch, std::size_t n, const std::size_t* k, std::size_t count,
                        double* out) {
  select_detail::ranksOf(a, scratch, n, 0, k, count, out, 64);
}

}  // namespace allanite::detail

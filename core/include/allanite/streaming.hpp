// Streaming Allan variance for logs that do not fit in memory: samples are pushed chunk by
// chunk and never stored.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/series.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

struct StreamingOptions {
  double tau0 = 0.0;                   // s, > 0
  DataKind kind = DataKind::Rate;
  std::int64_t max_overlap_m = 0;      // overlapping AVAR at the octave m <= this (0: none);
                                       // keeps a window of ~4 * max_overlap_m phase points
  double ci_level = 0.683;             // bounds from B1 noise identification; <= 0: none
};

// Non-overlapping ADEV at every octave m = 2^k in one pass with O(number of taus) state (the
// recurrent form of the cluster-mean differences, Rudyk eq. 9: each level's cluster sum is the
// sum of two clusters of the level below), and overlapping ADEV at the octave m up to
// max_overlap_m from a bounded window of the last ~2 max_overlap_m phase points, summed chunk
// by chunk. Both equal the in-memory adev/oadev of the same data.
class StreamingAllan {
 public:
  explicit StreamingAllan(const StreamingOptions& options);

  // Feeds the next samples (any chunk size). Non-finite samples are counted and make finish fail.
  void push(std::span<const double> samples);

  struct Curves {
    std::vector<DevPoint> adev;    // octave m with at least one term
    std::vector<DevPoint> oadev;   // octave m <= max_overlap_m with at least one term
    std::int64_t samples = 0;      // samples pushed
  };
  // The curves so far (push may go on afterwards). Fails with Usage (tau0 <= 0), Number
  // (a non-finite sample was pushed) or TooShort (fewer than 3 phase points).
  [[nodiscard]] Result<Curves> finish() const;

 private:
  void addIncrement(long double u);

  struct Level {                   // cluster size 2^k increments
    long double partial = 0.0L;    // sum of the first child cluster (level > 0)
    bool half = false;             // one child cluster is in `partial`
    long double prev = 0.0L;       // sum of the last complete cluster
    bool has_prev = false;
    long double sum_sq_diff = 0.0L;   // sum of (S_j - S_{j-1})^2
    long double sum = 0.0L, sum_sq = 0.0L;  // of the cluster sums (for the B1 ratio)
    std::int64_t clusters = 0;
  };
  StreamingOptions options_;
  std::vector<Level> levels_;
  void overlapChunk(std::size_t first_new);

  // Overlapping part: the last ~2 max_overlap_m phase points plus the current chunk (re-based
  // to stay small), and one numerator per octave m.
  std::vector<double> hist_;
  std::int64_t hist_base_ = 0;     // global phase index of hist_[0]
  std::vector<std::int64_t> overlap_m_;
  std::vector<long double> overlap_sum_;
  long double phase_ = 0.0L;       // running phase (offset removed)
  std::int64_t points_ = 0;        // phase points so far (incl. the origin once a sample came)
  long double offset_ = 0.0L;      // first increment, removed from all (keeps sums small)
  bool have_offset_ = false;
  double last_phase_sample_ = 0.0; // Phase input: previous sample
  std::int64_t samples_ = 0;
  std::int64_t non_finite_ = 0;
};

}  // namespace allanite

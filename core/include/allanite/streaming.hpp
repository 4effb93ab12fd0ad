// Streaming Allan-family statistics for logs that do not fit in memory: samples are pushed chunk
// by chunk; every statistic on octave taus up to the record's limit.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/series.hpp"
#include "allanite/statistics.hpp"

namespace allanite {

struct StreamingOptions {
  double tau0 = 0.0;                   // s, > 0
  DataKind kind = DataKind::Rate;
  std::int64_t window_m = 0;           // overlapping sums at the octave m <= this are taken from an
                                       // in-memory window of at most windowPoints() phase points;
                                       // longer octaves are summed in finish() from a temporary
                                       // file of the phase (8 bytes per sample) in spill_dir
  double ci_level = 0.683;             // bounds from B1 noise identification; <= 0: none
  std::vector<Statistic> stats{Statistic::Adev, Statistic::Oadev};  // any of the seven
  std::string spill_dir;               // "": the system's temporary folder (TMPDIR)
  int threads = 1;                     // 2 or more: push() sums the window octaves on a second
                                       // thread beside the cluster levels (the same results)

  // The window's largest size in phase points for these stats and window_m (0: no window).
  [[nodiscard]] std::int64_t windowPoints() const;
};

// One pass over the samples, then finish():
// - ADEV and HDEV (non-overlapping) at every octave m = 2^k with O(number of taus) state: each
//   level's cluster sum is the sum of two clusters of the level below (Rudyk eq. 9);
// - OADEV, MDEV/TDEV, OHDEV and TOTDEV (SP 1065 eqs. 11, 15, 18, 25 and the TOTVAR reflection) at
//   every octave m up to the record's limit (as maxAveragingFactor): m <= window_m chunk by chunk
//   from the window of the last ~3 m phase points, longer m from the phase file, one sequential
//   pass per octave with four read cursors (m apart). Memory: the window plus 4 MB of read
//   buffers; disk: 8 bytes per phase point once the record outgrows the window.
// All equal the in-memory computeStatistics of the same data on the octave grid (to rounding).
class StreamingAllan {
 public:
  explicit StreamingAllan(const StreamingOptions& options);
  ~StreamingAllan();
  StreamingAllan(const StreamingAllan&) = delete;
  StreamingAllan& operator=(const StreamingAllan&) = delete;

  // Feeds the next samples (any chunk size). Non-finite samples are counted and make finish fail.
  void push(std::span<const double> samples);

  struct Curves {
    std::vector<StatCurve> curves;   // one per options.stats, in that order
    std::int64_t samples = 0;        // samples pushed
    std::int64_t spilled_bytes = 0;  // size of the phase file (0: none was needed)
    // The curve of `stat`, or nullptr.
    [[nodiscard]] const std::vector<DevPoint>* curve(Statistic stat) const;
  };
  // Ends the record and computes the curves (call once). Fails with Usage (tau0 <= 0), Number
  // (a non-finite sample was pushed), TooShort (fewer than 3 phase points) or Io (the phase
  // file could not be written or read; the message says where and why).
  [[nodiscard]] Result<Curves> finish();

 private:
  struct Level {                   // cluster size 2^k increments
    long double partial = 0.0L;    // sum of the first child cluster (level > 0)
    bool half = false;             // one child cluster is in `partial`
    long double prev = 0.0L, prev2 = 0.0L;  // sums of the last two complete clusters
    std::int64_t clusters = 0;
    long double sum_sq_diff = 0.0L;   // sum of (S_j - S_{j-1})^2      (ADEV)
    long double sum_sq_diff2 = 0.0L;  // sum of (S_j - 2S_{j-1} + S_{j-2})^2  (HDEV)
    long double sum = 0.0L, sum_sq = 0.0L;  // of the cluster sums (for the B1 ratio)
  };
  struct OctaveSums;                // overlapping sums of one octave (stat_streaming.cpp)

  long double addPhase(long double u);  // the phase point of increment u; u less the offset
  void addLevels(long double u);        // the cluster levels of that increment
  void flushLevel0();
  void windowChunk();
  void compact();
  bool readPhase(std::int64_t first, std::int64_t count, double* out);
  bool fileOctave(OctaveSums& o, std::int64_t n);

  StreamingOptions options_;
  bool want_[7] = {};              // per Statistic
  int span_ = 0;                   // window span in m: 3 (mdev, ohdev), 2 (oadev, totdev), 0
  std::vector<Level> levels_;
  // Level 0 sees every increment: its sums run in double over blocks, added to levels_[0] in
  // long double (flushLevel0); the increments are noise-sized once the offset is removed.
  double prev0_ = 0.0, prev20_ = 0.0;
  double acc0_[4] = {0.0, 0.0, 0.0, 0.0};  // (S_j - S_{j-1})^2, HDEV term^2, S_j, S_j^2
  int acc0_n_ = 0;
  std::vector<OctaveSums> octaves_;  // window octaves
  std::vector<long double> incs_;    // a push's increments (with threads >= 2), reused

  std::vector<double> hist_;       // phase points hist_base_ .. ; values minus shift_
  std::vector<double> head_;       // the first points (TOTDEV start edges of window octaves)
  std::int64_t hist_base_ = 0;
  long double shift_ = 0.0L;       // subtracted from hist_ so far (the stored phase stays small)
  long double phase_ = 0.0L;       // running phase (offset removed), minus shift_
  std::int64_t points_ = 0;        // phase points so far (incl. the origin once a sample came)
  long double offset_ = 0.0L;      // first increment, removed from all (keeps sums small)
  bool have_offset_ = false;
  double last_phase_sample_ = 0.0; // Phase input: previous sample
  std::int64_t samples_ = 0;
  std::int64_t non_finite_ = 0;

  std::FILE* spill_ = nullptr;     // phase points 0 .. hist_base_ (unlinked temporary file)
  std::string spill_error_;
  std::int64_t spilled_ = 0;       // points written
  bool finished_ = false;
};

}  // namespace allanite

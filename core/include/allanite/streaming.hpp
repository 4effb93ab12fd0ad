// Streaming Allan-family statistics for logs that do not fit in memory: samples are pushed chunk
// by chunk; every statistic on octave taus up to the record's limit.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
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
  int threads = 1;                     // 2 or more: a second thread sums the window octaves of
                                       // each push while the caller reads the next (finish() splits
                                       // the file octaves and TOTDEV's edges); the same bits

  // The window's largest size in phase points for these stats and window_m (0: no window).
  [[nodiscard]] std::int64_t windowPoints() const;
};

// One pass over the samples, then finish():
// - ADEV and HDEV (non-overlapping) at every octave m = 2^k with O(number of taus) state: each
//   level's cluster sum is the sum of two clusters of the level below (Rudyk eq. 9);
// - OADEV, MDEV/TDEV, OHDEV and TOTDEV (SP 1065 eqs. 11, 15, 18, 25 and the TOTVAR reflection) at
//   every octave m up to the record's limit (as maxAveragingFactor): m <= window_m chunk by chunk
//   from the window of the last ~3 m phase points, longer m from the phase file, one sequential
//   pass per octave with four read cursors (m apart). Memory: the window (8 bytes per point,
//   windowPoints() at most for pushes of up to 65536 samples) plus 4 MB of read buffers per
//   thread; disk: 8 bytes per phase point once the record outgrows the window.
// Precision: the offset (the first sample) is removed before scaling by tau0, the phase is a
// running TwoSum pair rounded once to double per point, and every sum is taken in double over
// blocks of 4096 terms added in long double. All equal the in-memory computeStatistics of the
// same data on the octave grid and the direct long double sums (to rounding, ~1e-13 relative).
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
    double partial = 0.0;          // sum of the first child cluster (levels above the block)
    bool half = false;             // one child cluster is in `partial`
    double prev = 0.0, prev2 = 0.0;  // sums of the last two complete clusters
    std::int64_t clusters = 0;
    long double sum_sq_diff = 0.0L;   // sum of (S_j - S_{j-1})^2      (ADEV)
    long double sum_sq_diff2 = 0.0L;  // sum of (S_j - 2S_{j-1} + S_{j-2})^2  (HDEV)
    long double sum = 0.0L, sum_sq = 0.0L;  // of the cluster sums (for the B1 ratio)
  };
  struct OctaveSums;                // overlapping sums of one octave (stat_streaming.cpp)
  struct Worker;                    // the second thread of push() (threads >= 2)

  void addSamples(const double* v, std::int64_t count);  // increments, phase and level blocks
  void levelBlock(std::int64_t len);  // the clusters of the aligned block of increments in lvl_
  void levelTerms(Level& level, const double* c, std::int64_t len);
  void upperLevels(double c);         // a complete cluster of the block's size, cascaded up
  void windowOctaves(int owner, std::int64_t end);  // the owner's window octaves up to point end
  void compact();
  bool readPhase(std::int64_t first, std::int64_t count, double* out, std::string& error) const;
  bool fileOctave(OctaveSums& o, std::int64_t n, std::string& error) const;

  StreamingOptions options_;
  bool want_[7] = {};              // per Statistic
  bool want_h_ = false;            // OHDEV or MDEV/TDEV: the third differences too
  int span_ = 0;                   // window span in m: 3 (mdev, ohdev), 2 (oadev, totdev), 0
  std::vector<Level> levels_;
  std::vector<double> lvl_;        // the increments of the current aligned block, then its clusters
  std::int64_t lvl_n_ = 0;         // increments in lvl_
  std::vector<OctaveSums> octaves_;  // window octaves
  std::unique_ptr<Worker> worker_;
  std::vector<int> owner_;         // per window octave: 0 this thread, 1 the worker
  std::int64_t worker_end_ = 0;    // the point up to which the worker's job sums

  // Phase points in memory that is not zeroed before it is written, in 2 MB pages where the
  // system has them (a 4 kB page fault per 512 points costs more than summing them).
  class PhaseWindow {
   public:
    PhaseWindow() = default;
    PhaseWindow(const PhaseWindow&) = delete;
    PhaseWindow& operator=(const PhaseWindow&) = delete;
    ~PhaseWindow();
    void reserve(std::size_t n);
    double* extend(std::size_t n);  // n more points, not initialised; grows as needed
    void push_back(double v) { *extend(1) = v; }
    void shrink(std::size_t n) { size_ = n < size_ ? n : size_; }
    [[nodiscard]] std::size_t size() const { return size_; }
    [[nodiscard]] std::size_t capacity() const { return cap_; }
    [[nodiscard]] double* data() { return p_; }
    [[nodiscard]] const double* data() const { return p_; }
    double& operator[](std::size_t i) { return p_[i]; }
    double operator[](std::size_t i) const { return p_[i]; }

   private:
    double* p_ = nullptr;
    std::size_t size_ = 0, cap_ = 0;
  };
  PhaseWindow hist_;               // phase points hist_base_ .. ; values minus shift_
  std::vector<double> head_;       // the first points (TOTDEV start edges of window octaves)
  std::int64_t hist_base_ = 0;
  long double shift_ = 0.0L;       // subtracted from hist_ so far (the stored phase stays small)
  double phase_hi_ = 0.0, phase_lo_ = 0.0;  // running phase (offset removed) minus shift_, TwoSum pair
  std::int64_t points_ = 0;        // phase points so far (incl. the origin once a sample came)
  double first_ = 0.0;             // the first sample (rate, increment) or increment (phase)
  bool have_offset_ = false;
  double last_phase_sample_ = 0.0; // Phase input: previous sample
  std::int64_t samples_ = 0;
  std::int64_t non_finite_ = 0;

  std::FILE* spill_ = nullptr;     // phase points 0 .. hist_base_ (unlinked temporary file)
  std::string spill_error_;
  std::vector<double> spill_buf_;  // points converted for the file, reused
  std::int64_t spilled_ = 0;       // points written
  bool finished_ = false;
};

}  // namespace allanite

// Internal pieces of the statistics engine: phase building, per-statistic sums, threads.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <utility>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"
#include "allanite/statistics.hpp"

namespace allanite::detail {

// The estimator numerators that the seven statistics share (tdev reuses mdev's).
enum class SumKind { Adev, Oadev, Mdev, Hdev, Ohdev, Totdev };
SumKind sumKindOf(Statistic stat);

// Phase x with x[0] = 0 and the mean increment removed (a linear phase trend does not change
// any of the seven statistics), integrated in long double so that a large offset (1 g on a
// 1e-7 noise) costs no precision. Rate y: increments tau0*y; increment: as is; phase: the
// differences of the given points. x.size() must be phasePointCount(kind, n). Returns false
// when progress (optional, reported once per block) cancels.
class ProgressScope;
// `threads` as StatOptions::threads (workerCount): 1 keeps the first touch of x on this thread.
// The increments are integrated in blocks of 2^16 from each block's long double start value, on
// up to `threads` workers; x is the same bit for bit for every thread count.
bool buildPhaseInto(std::span<const double> samples, DataKind kind, double tau0, std::span<double> x,
                    ProgressScope* progress = nullptr, int threads = 0);
// The same into a vector resized to fit (on this thread only: the resize has touched its pages).
inline void buildPhase(std::span<const double> samples, DataKind kind, double tau0, std::vector<double>& x) {
  x.resize(static_cast<std::size_t>(
      std::max<std::int64_t>(phasePointCount(kind, static_cast<std::int64_t>(samples.size())), 0)));
  buildPhaseInto(samples, kind, tau0, x, nullptr, 1);
}

// An uninitialised double buffer for long series; on Linux, buffers of 4 MiB and more are
// 2 MiB aligned and advised for transparent huge pages, so that the first touch costs one
// fault per 2 MiB instead of per 4 KiB (faults dominate a fresh 80 MB buffer on small VMs).
class HugeBuffer {
 public:
  explicit HugeBuffer(std::size_t n);
  ~HugeBuffer();
  HugeBuffer(const HugeBuffer&) = delete;
  HugeBuffer& operator=(const HugeBuffer&) = delete;
  [[nodiscard]] bool ok() const { return n_ == 0 || p_ != nullptr; }
  [[nodiscard]] std::span<double> span() { return {p_, n_}; }
  [[nodiscard]] std::span<const double> span() const { return {p_, n_}; }

 private:
  double* p_ = nullptr;
  std::size_t n_ = 0;
};

// Number of terms (as termCount) for a sum kind.
std::int64_t sumTerms(SumKind kind, std::int64_t n_phase, std::int64_t m);

// Numerator of the estimator over the term indices [begin, end) of 0..sumTerms-1.
long double partialSum(SumKind kind, const double* x, std::int64_t n_phase, std::int64_t m,
                       std::int64_t begin, std::int64_t end);
// The same without the vector (AVX2) loops that partialSum picks when the processor has them;
// the two are bit-identical (tested).
long double partialSumPortable(SumKind kind, const double* x, std::int64_t n_phase, std::int64_t m,
                               std::int64_t begin, std::int64_t end);

// OADEV numerators of `count` (1..kOadevGroup) factors ms[0..count) over one term range
// [begin, end): sums[k] is bit-identical to partialSum(Oadev, x, n_phase, ms[k], begin, end)
// (tested). The factors share one loop: their independent accumulators hide the latency of the
// add that a single sum waits on, and x[j] is loaded once for all of them.
inline constexpr int kOadevGroup = 4;
void oadevGroupSums(const double* x, std::int64_t n_phase, const std::int64_t* ms, int count, std::int64_t begin,
                    std::int64_t end, long double* sums);

// Variance from the full numerator (SP 1065 normalisations), for the statistic itself
// (tdev: the time variance tau^2/3 * mvar).
double varianceFromSum(Statistic stat, long double sum, std::int64_t terms, std::int64_t m,
                       double tau0);

// Throttled progress over a sub-range [base, base + span] of the caller's [0, 1], reported
// only from the thread that owns it; other threads see the cancel flag.
class ProgressScope {
 public:
  explicit ProgressScope(ProgressFn fn = {}, double base = 0.0, double span = 1.0)
      : fn_(std::move(fn)), base_(base), span_(span) {}
  // fraction in [0, 1] of this scope; false once cancelled. Calls fn at most every ~20 ms.
  bool report(double fraction, bool force = false);
  [[nodiscard]] bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] ProgressScope sub(double base, double span) const {
    return ProgressScope(fn_, base_ + span_ * base, span_ * span);
  }

 private:
  ProgressFn fn_;
  double base_, span_;
  std::atomic<bool> cancelled_{false};
  std::chrono::steady_clock::time_point last_{};
};

// Runs fn(w, begin, end) over `workers` consecutive ranges of [0, count) (w = 0 on this
// thread; ranges whose thread cannot start run here too) and returns when all are done; an
// exception of fn is rethrown here after every range has stopped.
void forEachRange(int workers, std::int64_t count, const std::function<void(int, std::int64_t, std::int64_t)>& fn);

// Worker count for `work` element operations (1 for small jobs), capped by `requested`
// (0: hardware threads, at most 8).
int workerCount(int requested, double work);

// Numerators for every m in ms (one per m, into sums), the term range of each split over
// `threads` workers. Cancelled when progress says so.
Status sumsForFactors(SumKind kind, std::span<const double> x, std::span<const std::int64_t> ms,
                      std::vector<long double>& sums, int threads, ProgressScope& progress);

// The lock every FFTW planner call in allanite_core should hold (fftw_plan_* and
// fftw_destroy_plan are not thread-safe; fftw_execute on distinct plans is).
std::mutex& fftwPlannerMutex();

// OADEV numerators for every m = 1..m_max (sums[m]; sums[0] unused) through FFT
// autocorrelation of x, with the m whose estimated rounding error exceeds rel_tol of the
// result recomputed directly (their count in *direct_count).
Status oadevAllSums(std::span<const double> x, std::int64_t m_max, std::vector<long double>& sums,
                    int threads, double rel_tol, ProgressScope& progress,
                    std::int64_t* direct_count = nullptr, std::vector<double>* error_bounds = nullptr);

// MDEV (and TDEV), OHDEV or TOTDEV numerators for every m = 1..m_max (sums[m]; sums[0]
// unused) through FFT correlations (see stat_fft_all.cpp), with the m whose error bound
// exceeds rel_tol of the result recomputed directly (their count in *direct_count).
Status overlappingAllSums(SumKind kind, std::span<const double> x, std::int64_t m_max, std::vector<long double>& sums,
                          int threads, double rel_tol, ProgressScope& progress, std::int64_t* direct_count = nullptr);

}  // namespace allanite::detail

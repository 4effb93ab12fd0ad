// SPDX-License-Identifier: GPL-3.0-or-later
#include "stat_engine.hpp"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <functional>
#include <system_error>
#include <vector>
#include <thread>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace allanite::detail {
namespace {

constexpr std::int64_t kBlock = 4096;       // double partial sums, then long double
constexpr std::int64_t kChunk = 1 << 18;    // terms between progress / cancel checks

// Sum of term(j)^2 over [begin, end): four double accumulators per block of kBlock terms
// (rounding O(kBlock * eps) relative), blocks added in long double.
template <class Term>
long double blockedSquares(std::int64_t begin, std::int64_t end, Term term) {
  long double total = 0.0L;
  for (std::int64_t b = begin; b < end; b += kBlock) {
    const std::int64_t e = std::min(end, b + kBlock);
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
    std::int64_t j = b;
    for (; j + 4 <= e; j += 4) {
      const double t0 = term(j), t1 = term(j + 1), t2 = term(j + 2), t3 = term(j + 3);
      a0 += t0 * t0;
      a1 += t1 * t1;
      a2 += t2 * t2;
      a3 += t3 * t3;
    }
    for (; j < e; ++j) {
      const double t = term(j);
      a0 += t * t;
    }
    total += static_cast<long double>(a0) + a1 + a2 + a3;
  }
  return total;
}

#if defined(__x86_64__) && defined(__GNUC__)
// blockedSquares for the OADEV term x[j+2m] - 2 x[j+m] + x[j] in AVX2: lane k of the one vector
// accumulator is a_k of blockedSquares (terms j + k, j + 4 + k, ...), the same operations in the
// same order and the same tail, so the result is bit-identical to the portable version; only
// the loop carries four terms per instruction instead of two. (No FMA: a fused multiply-add
// would round differently.)
__attribute__((target("avx2"))) long double oadevSquaresAvx2(const double* x, std::int64_t m, std::int64_t begin,
                                                             std::int64_t end) {
  long double total = 0.0L;
  const __m256d two = _mm256_set1_pd(2.0);
  for (std::int64_t b = begin; b < end; b += kBlock) {
    const std::int64_t e = std::min(end, b + kBlock);
    __m256d acc = _mm256_setzero_pd();
    std::int64_t j = b;
    for (; j + 4 <= e; j += 4) {
      const __m256d x0 = _mm256_loadu_pd(x + j);
      const __m256d x1 = _mm256_loadu_pd(x + j + m);
      const __m256d x2 = _mm256_loadu_pd(x + j + 2 * m);
      const __m256d t = _mm256_add_pd(_mm256_sub_pd(x2, _mm256_mul_pd(two, x1)), x0);
      acc = _mm256_add_pd(acc, _mm256_mul_pd(t, t));
    }
    alignas(32) double a[4];
    _mm256_store_pd(a, acc);
    for (; j < e; ++j) {
      const double t = x[j + 2 * m] - 2.0 * x[j + m] + x[j];
      a[0] += t * t;
    }
    total += static_cast<long double>(a[0]) + a[1] + a[2] + a[3];
  }
  return total;
}

// oadevSquaresAvx2 for N factors over the same [begin, end) in one loop: factor k's lanes,
// blocks and tail are exactly those of oadevSquaresAvx2(x, ms[k], begin, end).
template <int N>
__attribute__((target("avx2"))) void oadevGroupAvx2(const double* x, const std::int64_t* ms, std::int64_t begin,
                                                    std::int64_t end, long double* sums) {
  long double total[N];
  const double* p1[N];
  const double* p2[N];
  for (int k = 0; k < N; ++k) {
    total[k] = 0.0L;
    p1[k] = x + ms[k];
    p2[k] = x + 2 * ms[k];
  }
  const __m256d two = _mm256_set1_pd(2.0);
  for (std::int64_t b = begin; b < end; b += kBlock) {
    const std::int64_t e = std::min(end, b + kBlock);
    __m256d acc[N];
    for (int k = 0; k < N; ++k) acc[k] = _mm256_setzero_pd();
    std::int64_t j = b;
    for (; j + 4 <= e; j += 4) {
      const __m256d x0 = _mm256_loadu_pd(x + j);
      for (int k = 0; k < N; ++k) {
        const __m256d x1 = _mm256_loadu_pd(p1[k] + j);
        const __m256d x2 = _mm256_loadu_pd(p2[k] + j);
        const __m256d t = _mm256_add_pd(_mm256_sub_pd(x2, _mm256_mul_pd(two, x1)), x0);
        acc[k] = _mm256_add_pd(acc[k], _mm256_mul_pd(t, t));
      }
    }
    for (int k = 0; k < N; ++k) {
      alignas(32) double a[4];
      _mm256_store_pd(a, acc[k]);
      for (std::int64_t i = j; i < e; ++i) {
        const double t = p2[k][i] - 2.0 * p1[k][i] + x[i];
        a[0] += t * t;
      }
      total[k] += static_cast<long double>(a[0]) + a[1] + a[2] + a[3];
    }
  }
  for (int k = 0; k < N; ++k) sums[k] = total[k];
}

bool haveAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif

// Knuth's TwoSum accumulator: s + c carries about twice the precision of a double.
struct Compensated {
  double s = 0.0, c = 0.0;
  void add(double v) {
    const double t = s + v;
    const double bp = t - s;
    c += (s - (t - bp)) + (v - bp);
    s = t;
  }
  [[nodiscard]] double value() const { return s + c; }
};

// MDEV's window sum s_j = sum_{i=j}^{j+m-1} d2(i) (SP 1065, Mod sigma^2) at term index j.
Compensated mdevWindow(const double* x, std::int64_t m, std::int64_t j) {
  Compensated s;
  for (std::int64_t i = j; i < j + m; ++i) s.add(x[i + 2 * m] - 2.0 * x[i + m] + x[i]);
  return s;
}

// Terms [b, e) of the MDEV numerator. `s` holds the window sum at b and is left at e; it slides
// only while j + 1 < slide_end (the last term of the series reads no point past it). Within the
// block the slide runs in plain double from the compensated start (rounding O(block * eps)),
// which keeps the loop-carried chain to one add.
long double mdevBlock(const double* x, std::int64_t m, std::int64_t b, std::int64_t e, std::int64_t slide_end,
                      Compensated& s) {
  auto d2 = [x, m](std::int64_t i) { return x[i + 2 * m] - 2.0 * x[i + m] + x[i]; };
  const double base = s.value();
  double pre = 0.0, a0 = 0.0, a1 = 0.0;
  const std::int64_t sliding = std::min(e, slide_end - 1);
  std::int64_t j = b;
  for (; j + 2 <= sliding; j += 2) {
    const double v0 = base + pre;
    pre += d2(j + m) - d2(j);
    const double v1 = base + pre;
    pre += d2(j + 1 + m) - d2(j + 1);
    a0 += v0 * v0;
    a1 += v1 * v1;
  }
  for (; j < sliding; ++j) {
    const double v = base + pre;
    a0 += v * v;
    pre += d2(j + m) - d2(j);
  }
  for (; j < e; ++j) {  // the last term: no slide
    const double v = base + pre;
    a0 += v * v;
  }
  s.add(pre);
  return static_cast<long double>(a0) + a1;
}

long double mdevPartial(const double* x, std::int64_t m, std::int64_t begin, std::int64_t end) {
  Compensated s = mdevWindow(x, m, begin);
  long double total = 0.0L;
  for (std::int64_t b = begin; b < end; b += kBlock) total += mdevBlock(x, m, b, std::min(end, b + kBlock), end, s);
  return total;
}

long double totdevPartial(const double* x, std::int64_t n, std::int64_t m, std::int64_t begin,
                          std::int64_t end) {
  // SP 1065 TOTVAR: x extended by reflection, x*_{-j} = 2x_0 - x_j, x*_{n-1+j} = 2x_{n-1} - x_{n-1-j}.
  auto xs = [x, n](std::int64_t i) {
    if (i < 0) return 2.0 * x[0] - x[-i];
    if (i > n - 1) return 2.0 * x[n - 1] - x[2 * (n - 1) - i];
    return x[i];
  };
  auto edge = [&](std::int64_t j) {
    const std::int64_t i = j + 1;
    return xs(i - m) - 2.0 * x[i] + xs(i + m);
  };
  auto inner = [x, m](std::int64_t j) {
    const std::int64_t i = j + 1;
    return x[i - m] - 2.0 * x[i] + x[i + m];
  };
  // Interior terms (no reflection) are j in [m - 1, n - 2 - m].
  const std::int64_t lo = std::clamp<std::int64_t>(m - 1, begin, end);
  const std::int64_t hi = std::clamp<std::int64_t>(n - 1 - m, lo, end);
  return blockedSquares(begin, lo, edge) + blockedSquares(lo, hi, inner) + blockedSquares(hi, end, edge);
}

}  // namespace

SumKind sumKindOf(Statistic stat) {
  switch (stat) {
    case Statistic::Adev: return SumKind::Adev;
    case Statistic::Oadev: return SumKind::Oadev;
    case Statistic::Mdev:
    case Statistic::Tdev: return SumKind::Mdev;
    case Statistic::Hdev: return SumKind::Hdev;
    case Statistic::Ohdev: return SumKind::Ohdev;
    case Statistic::Totdev: return SumKind::Totdev;
  }
  return SumKind::Oadev;
}

void forEachRange(int workers, std::int64_t count, const std::function<void(int, std::int64_t, std::int64_t)>& fn) {
  workers = static_cast<int>(std::clamp<std::int64_t>(workers, 1, std::max<std::int64_t>(count, 1)));
  auto range = [&](int w) { fn(w, count * w / workers, count * (w + 1) / workers); };
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(workers));
  int started = 1;
  for (; started < workers; ++started) {
    try {
      pool.emplace_back([&range, &failed, started] {
        try {
          range(started);
        } catch (...) {
          failed[static_cast<std::size_t>(started)] = std::current_exception();
        }
      });
    } catch (const std::system_error&) {  // no more threads: the rest on this one
      break;
    }
  }
  try {
    range(0);
    for (int w = started; w < workers; ++w) range(w);
  } catch (...) {
    failed[0] = std::current_exception();
  }
  for (auto& t : pool) t.join();
  for (auto& e : failed)
    if (e) std::rethrow_exception(e);
}

namespace {

// Increments per phase block. The phase is integrated block by block from each block's own
// start value (the long double sum of the earlier blocks' increments less the mean), so that
// the blocks can be integrated on any number of threads and the result is the same for all.
constexpr std::int64_t kPhaseBlock = std::int64_t{1} << 16;

template <DataKind Kind>
long double phaseIncrement(const double* s, long double tau0, std::int64_t i) {
  if constexpr (Kind == DataKind::Rate) return tau0 * s[i];
  else if constexpr (Kind == DataKind::Increment) return s[i];
  else return static_cast<long double>(s[i + 1]) - s[i];
}

// The sum of (increment - mean) over [begin, end), the same rounding order for a block whichever
// thread sums it. Rates and increments: four long double accumulators, increment i in
// accumulator i mod 4, four independent add chains instead of one (a long double add waits for
// the one before it). Phase differences keep the one running sum: there it telescopes, nearly
// exactly, to the difference of the block's end values.
template <DataKind Kind>
long double incrementSum(const double* s, long double tau0, std::int64_t begin, std::int64_t end, long double mean) {
  if constexpr (Kind == DataKind::Phase) {
    long double sum = 0.0L;
    for (std::int64_t i = begin; i < end; ++i) sum += phaseIncrement<Kind>(s, tau0, i) - mean;
    return sum;
  }
  long double a0 = 0.0L, a1 = 0.0L, a2 = 0.0L, a3 = 0.0L;
  std::int64_t i = begin;
  for (; i + 4 <= end; i += 4) {
    a0 += phaseIncrement<Kind>(s, tau0, i) - mean;
    a1 += phaseIncrement<Kind>(s, tau0, i + 1) - mean;
    a2 += phaseIncrement<Kind>(s, tau0, i + 2) - mean;
    a3 += phaseIncrement<Kind>(s, tau0, i + 3) - mean;
  }
  for (; i < end; ++i) a0 += phaseIncrement<Kind>(s, tau0, i) - mean;
  return (a0 + a1) + (a2 + a3);
}

template <DataKind Kind>
bool integratePhase(const double* s, double tau0_d, std::int64_t increments, double* x, int workers,
                    ProgressScope* progress) {
  const long double tau0 = tau0_d;
  const std::int64_t blocks = (increments + kPhaseBlock - 1) / kPhaseBlock;
  std::vector<long double> block_sum(static_cast<std::size_t>(blocks));
  std::atomic<bool> stop{false};
  // Worker 0 (this thread) reports for all: a third of the progress per pass.
  auto report = [&](int w, std::int64_t b, std::int64_t lo, std::int64_t hi, double pass) {
    if (w != 0 || !progress) return !stop.load(std::memory_order_relaxed);
    const double in_pass = static_cast<double>(b + 1 - lo) / static_cast<double>(std::max<std::int64_t>(hi - lo, 1));
    if (!progress->report((pass + in_pass) / 3.0)) {
      stop = true;
      return false;
    }
    return true;
  };
  forEachRange(workers, blocks, [&](int w, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t b = lo; b < hi; ++b) {
      const std::int64_t e = std::min(increments, (b + 1) * kPhaseBlock);
      block_sum[static_cast<std::size_t>(b)] = incrementSum<Kind>(s, tau0, b * kPhaseBlock, e, 0.0L);
      if (!report(w, b, lo, hi, 0.0)) return;
    }
  });
  if (stop.load()) return false;
  long double total = 0.0L;
  for (long double v : block_sum) total += v;
  const long double mean = increments > 0 ? total / static_cast<long double>(increments) : 0.0L;
  // Each block's sum of (increment - mean), in the order the integration adds them, so that a
  // constant rate stays a straight line of phase to long double rounding.
  forEachRange(workers, blocks, [&](int w, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t b = lo; b < hi; ++b) {
      const std::int64_t e = std::min(increments, (b + 1) * kPhaseBlock);
      block_sum[static_cast<std::size_t>(b)] = incrementSum<Kind>(s, tau0, b * kPhaseBlock, e, mean);
      if (!report(w, b, lo, hi, 1.0)) return;
    }
  });
  if (stop.load()) return false;
  // block_sum becomes each block's start value
  long double start = 0.0L;
  for (long double& v : block_sum) {
    const long double next = start + v;
    v = start;
    start = next;
  }
  x[0] = 0.0;
  // Each worker writes (and so first touches) its own blocks' pages.
  forEachRange(workers, blocks, [&](int w, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t b = lo; b < hi; ++b) {
      const std::int64_t e = std::min(increments, (b + 1) * kPhaseBlock);
      long double acc = block_sum[static_cast<std::size_t>(b)];
      for (std::int64_t i = b * kPhaseBlock; i < e; ++i) {
        acc += phaseIncrement<Kind>(s, tau0, i) - mean;
        x[i + 1] = static_cast<double>(acc);
      }
      if (!report(w, b, lo, hi, 2.0)) return;
    }
  });
  return !stop.load();
}

}  // namespace

bool buildPhaseInto(std::span<const double> samples, DataKind kind, double tau0, std::span<double> x,
                    ProgressScope* progress, int threads) {
  const auto n = static_cast<std::int64_t>(samples.size());
  const std::int64_t np = phasePointCount(kind, n);
  if (np <= 0 || static_cast<std::int64_t>(x.size()) != np) return true;
  const std::int64_t increments = np - 1;
  // Threads only where they pay for their start (a few blocks each).
  const int workers = increments >= 16 * kPhaseBlock ? workerCount(threads, static_cast<double>(increments)) : 1;
  switch (kind) {
    case DataKind::Rate: return integratePhase<DataKind::Rate>(samples.data(), tau0, increments, x.data(), workers, progress);
    case DataKind::Increment:
      return integratePhase<DataKind::Increment>(samples.data(), tau0, increments, x.data(), workers, progress);
    case DataKind::Phase: return integratePhase<DataKind::Phase>(samples.data(), tau0, increments, x.data(), workers, progress);
  }
  return true;
}

HugeBuffer::HugeBuffer(std::size_t n) : n_(n) {
  if (n == 0) return;
  const std::size_t bytes = n * sizeof(double);
#ifdef __linux__
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (bytes >= 2 * kHuge) {
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    p_ = static_cast<double*>(std::aligned_alloc(kHuge, rounded));
    if (p_) madvise(p_, rounded, MADV_HUGEPAGE);  // a hint: failure is harmless
    return;
  }
#endif
  p_ = static_cast<double*>(std::malloc(bytes));
}

HugeBuffer::~HugeBuffer() { std::free(p_); }

std::int64_t sumTerms(SumKind kind, std::int64_t n, std::int64_t m) {
  if (m < 1 || n < 3) return 0;
  switch (kind) {
    case SumKind::Adev: return (n - 1) / m - 1;
    case SumKind::Oadev: return n - 2 * m;
    case SumKind::Mdev: return n - 3 * m + 1;
    case SumKind::Hdev: return (n - 1) / m - 2;
    case SumKind::Ohdev: return n - 3 * m;
    case SumKind::Totdev: return 2 * m <= n - 1 ? n - 2 : 0;
  }
  return 0;
}

long double partialSum(SumKind kind, const double* x, std::int64_t n, std::int64_t m,
                       std::int64_t begin, std::int64_t end) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (kind == SumKind::Oadev && end > begin && haveAvx2()) return oadevSquaresAvx2(x, m, begin, end);
#endif
  return partialSumPortable(kind, x, n, m, begin, end);
}

long double partialSumPortable(SumKind kind, const double* x, std::int64_t n, std::int64_t m,
                               std::int64_t begin, std::int64_t end) {
  if (end <= begin) return 0.0L;
  switch (kind) {
    case SumKind::Adev:
      return blockedSquares(begin, end, [x, m](std::int64_t j) {
        const double* p = x + j * m;
        return p[2 * m] - 2.0 * p[m] + p[0];
      });
    case SumKind::Oadev:
      return blockedSquares(begin, end, [x, m](std::int64_t j) {
        return x[j + 2 * m] - 2.0 * x[j + m] + x[j];
      });
    case SumKind::Mdev: return mdevPartial(x, m, begin, end);
    case SumKind::Hdev:
      return blockedSquares(begin, end, [x, m](std::int64_t j) {
        const double* p = x + j * m;
        return p[3 * m] - 3.0 * p[2 * m] + 3.0 * p[m] - p[0];
      });
    case SumKind::Ohdev:
      return blockedSquares(begin, end, [x, m](std::int64_t j) {
        return x[j + 3 * m] - 3.0 * x[j + 2 * m] + 3.0 * x[j + m] - x[j];
      });
    case SumKind::Totdev: return totdevPartial(x, n, m, begin, end);
  }
  return 0.0L;
}

void oadevGroupSums(const double* x, std::int64_t n_phase, const std::int64_t* ms, int count, std::int64_t begin,
                    std::int64_t end, long double* sums) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (end > begin && haveAvx2()) {
    switch (count) {
      case 2: return oadevGroupAvx2<2>(x, ms, begin, end, sums);
      case 3: return oadevGroupAvx2<3>(x, ms, begin, end, sums);
      case 4: return oadevGroupAvx2<4>(x, ms, begin, end, sums);
      default: break;
    }
  }
#endif
  for (int k = 0; k < count; ++k) sums[k] = partialSum(SumKind::Oadev, x, n_phase, ms[k], begin, end);
}

double varianceFromSum(Statistic stat, long double sum, std::int64_t terms, std::int64_t m, double tau0) {
  if (terms <= 0) return std::nan("");
  const long double md = static_cast<long double>(m);
  const long double t0 = tau0;
  const long double n = static_cast<long double>(terms);
  switch (stat) {
    case Statistic::Adev:
    case Statistic::Oadev:
    case Statistic::Totdev: return static_cast<double>(sum / (2.0L * n * md * md * t0 * t0));
    case Statistic::Mdev: return static_cast<double>(sum / (2.0L * n * md * md * md * md * t0 * t0));
    case Statistic::Tdev: return static_cast<double>(sum / (6.0L * n * md * md));  // tau^2/3 * mvar
    case Statistic::Hdev:
    case Statistic::Ohdev: return static_cast<double>(sum / (6.0L * n * md * md * t0 * t0));
  }
  return std::nan("");
}

bool ProgressScope::report(double fraction, bool force) {
  if (cancelled()) return false;
  if (!fn_) return true;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(20)) return true;
  last_ = now;
  if (!fn_(base_ + span_ * std::clamp(fraction, 0.0, 1.0))) {
    cancel();
    return false;
  }
  return true;
}

int workerCount(int requested, double work) {
  int hw = static_cast<int>(std::thread::hardware_concurrency());
  if (hw <= 0) hw = 1;
  int n = requested > 0 ? requested : std::min(hw, 8);
  if (work < 2.0e5) n = 1;
  return std::max(1, n);
}

namespace {

// A worker body that cannot throw out of its thread (which would terminate the process): a
// failure sets `failed` and stops the other workers through the cancel flag.
template <class Fn>
auto guarded(Fn& fn, std::atomic<bool>& failed, ProgressScope& progress) {
  return [&fn, &failed, &progress](int w) {
    try {
      fn(w);
    } catch (...) {
      failed = true;
      progress.cancel();
    }
  };
}

// Overlapping estimators over several taus: the term range is walked in blocks and every tau
// is summed over a block before the next, so the phase windows x[i + k m] of neighbouring
// taus are shared in cache instead of each tau streaming the whole array from memory. The
// i range is split between workers so that each gets the same number of terms.
Status blockedOverlapping(SumKind kind, std::span<const double> x, std::span<const std::int64_t> ms,
                          std::vector<long double>& sums, int threads, ProgressScope& progress) {
  const auto n = static_cast<std::int64_t>(x.size());
  constexpr std::int64_t kTermBlock = 16384;
  std::vector<std::int64_t> terms(ms.size());
  std::vector<std::size_t> order(ms.size());
  double total_work = 0.0;
  for (std::size_t k = 0; k < ms.size(); ++k) {
    terms[k] = std::max<std::int64_t>(sumTerms(kind, n, ms[k]), 0);
    total_work += static_cast<double>(terms[k]);
    order[k] = k;
  }
  // Longest term ranges first, so that a block can stop at the first tau it does not reach.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return terms[a] > terms[b]; });
  const std::int64_t span = ms.empty() ? 0 : terms[order.front()];
  const int workers = workerCount(threads, total_work);
  // Work below i: W(s) = sum_k min(s, terms_k); bisect for equal shares.
  auto workBelow = [&](std::int64_t s) {
    double w = 0.0;
    for (auto t : terms) w += static_cast<double>(std::min(s, t));
    return w;
  };
  std::vector<std::int64_t> cut(static_cast<std::size_t>(workers) + 1, span);
  cut[0] = 0;
  for (int w = 1; w < workers; ++w) {
    const double target = total_work * w / workers;
    std::int64_t lo = cut[static_cast<std::size_t>(w) - 1], hi = span;
    while (lo < hi) {
      const std::int64_t mid = lo + (hi - lo) / 2;
      if (workBelow(mid) < target) lo = mid + 1;
      else hi = mid;
    }
    cut[static_cast<std::size_t>(w)] = lo;
  }
  std::vector<std::vector<long double>> partial(static_cast<std::size_t>(workers),
                                                std::vector<long double>(ms.size(), 0.0L));
  auto work = [&](int w) {
    const std::int64_t lo = cut[static_cast<std::size_t>(w)], hi = cut[static_cast<std::size_t>(w) + 1];
    const double my_work = std::max(workBelow(hi) - workBelow(lo), 1.0);
    double done = 0.0;
    auto& acc = partial[static_cast<std::size_t>(w)];
    // MDEV carries each tau's window sum from block to block.
    std::vector<Compensated> window(kind == SumKind::Mdev ? ms.size() : 0);
    std::vector<char> started(window.size(), 0);
    for (std::int64_t b = lo; b < hi; b += kTermBlock) {
      if (progress.cancelled()) return;
      const std::int64_t e = std::min(hi, b + kTermBlock);
      for (std::size_t i = 0; i < order.size(); ++i) {
        const std::size_t k = order[i];
        const std::int64_t te = std::min(e, terms[k]);
        if (te <= b) break;
        if (kind == SumKind::Oadev) {
          // up to kOadevGroup taus that end at the same term in one loop
          std::int64_t gm[kOadevGroup];
          long double gs[kOadevGroup];
          int g = 0;
          while (g < kOadevGroup && i + static_cast<std::size_t>(g) < order.size() &&
                 std::min(e, terms[order[i + static_cast<std::size_t>(g)]]) == te) {
            gm[g] = ms[order[i + static_cast<std::size_t>(g)]];
            ++g;
          }
          oadevGroupSums(x.data(), n, gm, g, b, te, gs);
          for (int q = 0; q < g; ++q) acc[order[i + static_cast<std::size_t>(q)]] += gs[q];
          done += static_cast<double>(g) * static_cast<double>(te - b);
          i += static_cast<std::size_t>(g - 1);
          continue;
        }
        if (kind == SumKind::Mdev) {
          if (!started[k]) {
            window[k] = mdevWindow(x.data(), ms[k], b);
            started[k] = 1;
          }
          acc[k] += mdevBlock(x.data(), ms[k], b, te, terms[k], window[k]);
        } else {
          acc[k] += partialSum(kind, x.data(), n, ms[k], b, te);
        }
        done += static_cast<double>(te - b);
      }
      if (w == 0 && !progress.report(done / my_work)) return;
    }
  };
  std::vector<std::thread> pool;
  std::atomic<bool> failed{false};
  for (int w = 1; w < workers; ++w) pool.emplace_back(guarded(work, failed, progress), w);
  guarded(work, failed, progress)(0);  // a throw here must not skip the joins below
  for (auto& t : pool) t.join();
  if (failed) return Error::computation("out of memory in a worker thread");
  if (progress.cancelled()) return Error::cancelled();
  sums.assign(ms.size(), 0.0L);
  for (std::size_t k = 0; k < ms.size(); ++k)
    for (int w = 0; w < workers; ++w) sums[k] += partial[static_cast<std::size_t>(w)][k];
  return Ok{};
}

}  // namespace

Status sumsForFactors(SumKind kind, std::span<const double> x, std::span<const std::int64_t> ms,
                      std::vector<long double>& sums, int threads, ProgressScope& progress) {
  if (ms.size() > 1 && (kind == SumKind::Oadev || kind == SumKind::Ohdev || kind == SumKind::Mdev))
    return blockedOverlapping(kind, x, ms, sums, threads, progress);
  const auto n = static_cast<std::int64_t>(x.size());
  sums.assign(ms.size(), 0.0L);
  double total_work = 0.0;
  for (auto m : ms) total_work += static_cast<double>(std::max<std::int64_t>(sumTerms(kind, n, m), 0));
  const int workers = workerCount(threads, total_work);
  std::vector<std::vector<long double>> partial(static_cast<std::size_t>(workers),
                                                std::vector<long double>(ms.size(), 0.0L));
  auto work = [&](int w) {
    double done = 0.0;
    for (std::size_t k = 0; k < ms.size(); ++k) {
      const std::int64_t m = ms[k];
      const std::int64_t terms = sumTerms(kind, n, m);
      if (terms <= 0) continue;
      const std::int64_t b = terms * w / workers, e = terms * (w + 1) / workers;
      long double acc = 0.0L;
      // Mdev slides a window: its chunks restart the window sum, so keep them long.
      const std::int64_t chunk = kind == SumKind::Mdev ? std::max<std::int64_t>(kChunk, 8 * m) : kChunk;
      for (std::int64_t c = b; c < e; c += chunk) {
        if (progress.cancelled()) return;
        const std::int64_t ce = std::min(e, c + chunk);
        acc += partialSum(kind, x.data(), n, m, c, ce);
        done += static_cast<double>(ce - c);
        if (w == 0 && !progress.report(done * workers / std::max(total_work, 1.0))) return;
      }
      partial[static_cast<std::size_t>(w)][k] = acc;
    }
  };
  std::vector<std::thread> pool;
  std::atomic<bool> failed{false};
  for (int w = 1; w < workers; ++w) pool.emplace_back(guarded(work, failed, progress), w);
  guarded(work, failed, progress)(0);  // a throw here must not skip the joins below
  for (auto& t : pool) t.join();
  if (failed) return Error::computation("out of memory in a worker thread");
  if (progress.cancelled()) return Error::cancelled();
  for (std::size_t k = 0; k < ms.size(); ++k)
    for (int w = 0; w < workers; ++w) sums[k] += partial[static_cast<std::size_t>(w)][k];
  return Ok{};
}

}  // namespace allanite::detail

// Streaming Allan-family statistics on octave taus: ADEV/HDEV from cluster-sum levels, the
// overlapping ones from a window of the phase and, past the window, from a phase file.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
#include <new>
#include <optional>
#include <system_error>
#include <thread>

#include "allanite/confidence.hpp"
#include "allanite/streaming.hpp"
#include "stat_engine.hpp"
#include "stat_streaming_kernels.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace allanite {
namespace {

constexpr int kMaxLevels = 62;
constexpr std::int64_t kBlock = 4096;       // terms summed in double before a long double add
constexpr int kLevelBits = 12;              // the cluster levels take aligned blocks of 2^12 increments
constexpr std::int64_t kLevelBlock = std::int64_t{1} << kLevelBits;
constexpr std::size_t kMainEvery = 0;       // with the worker, this thread's share of the window octaves
constexpr std::int64_t kRead = 131072;      // phase points per read buffer (1 MB)
constexpr std::int64_t kSlack = 2 * 65536;  // window room beyond 2 * keep (one streamFile chunk and more)

std::size_t idx(Statistic s) { return static_cast<std::size_t>(s); }

// TOTVAR's reflected terms (SP 1065: x*_{-j} = 2x_0 - x_j, x*_{N-1+j} = 2x_{N-1} - x_{N-1-j}) at
// centres i in [1, m-1] and [N-m, N-2]; interior centres are the OADEV terms. view(first, count,
// buffer) gives a pointer to count phase points (into the window, or read into buffer), or
// nullptr; needs N >= 2m + 1.
template <class View>
bool totdevEdges(std::int64_t n, std::int64_t m, View view, long double& sum) {
  std::vector<double> a(static_cast<std::size_t>(kRead)), b(a.size()), c(a.size());
  double x0 = 0.0, xl = 0.0;
  const double* p0 = view(0, 1, &x0);
  const double* pl = view(n - 1, 1, &xl);
  if (!p0 || !pl) return false;
  x0 = *p0;
  xl = *pl;
  // start: (2x_0 - x_{m-i}) - 2x_i + x_{i+m}, i = 1 .. m-1
  for (std::int64_t i0 = 1; i0 < m; i0 += kRead) {
    const std::int64_t len = std::min(kRead, m - i0);
    // x_{m-i} for i = i0 .. i0+len-1 is x_{m-i0-len+1} .. x_{m-i0}, reversed
    const double* pa = view(m - i0 - len + 1, len, a.data());
    const double* pb = view(i0, len, b.data());
    const double* pc = view(i0 + m, len, c.data());
    if (!pa || !pb || !pc) return false;
    double s = 0.0;
    for (std::int64_t k = 0; k < len; ++k) {
      const double t = (2.0 * x0 - pa[len - 1 - k]) - 2.0 * pb[k] + pc[k];
      s += t * t;
    }
    sum += s;
  }
  // end: x_{i-m} - 2x_i + (2x_{N-1} - x_{2N-2-i-m}), i = N-m .. N-2
  for (std::int64_t i0 = n - m; i0 <= n - 2; i0 += kRead) {
    const std::int64_t len = std::min(kRead, n - 1 - i0);
    // x_{2N-2-i-m} for i = i0 .. i0+len-1 runs down from 2N-2-i0-m
    const std::int64_t top = 2 * n - 2 - i0 - m;
    const double* pa = view(i0 - m, len, a.data());
    const double* pb = view(i0, len, b.data());
    const double* pc = view(top - len + 1, len, c.data());
    if (!pa || !pb || !pc) return false;
    double s = 0.0;
    for (std::int64_t k = 0; k < len; ++k) {
      const double t = pa[k] - 2.0 * pb[k] + (2.0 * xl - pc[len - 1 - k]);
      s += t * t;
    }
    sum += s;
  }
  return true;
}

// Four doubles in GCC/Clang vector extensions. The kernels below are written once and compiled
// twice: for AVX2 (one instruction per operation) and for the baseline (two SSE2 halves), both
// without FMA, so each lane does the same operations in the same order on either path and the
// sums are bit-identical whichever the processor takes (test PortableKernelsGiveTheSameBits).
// (An FMA version of the OADEV/OHDEV/MDEV kernel measured no faster: the kernel waits on the
// caches for its four read cursors, not on the adders.)
using V = double __attribute__((vector_size(32)));

[[gnu::always_inline]] inline void loadV(V& v, const double* p) { __builtin_memcpy(&v, p, sizeof(V)); }

// Knuth's TwoSum: s + e == a + b exactly.
[[gnu::always_inline]] inline void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// One block (n <= kBlock) of OADEV terms d = (x_i - x_{i-m}) - (x_{i-m} - x_{i-2m}); p_k[t] is
// x_{i-km} at the t-th newest point i. Returns the sum of d^2 and (kS0) of d.
template <bool kS0>
[[gnu::always_inline]] inline void dBlockImpl(const double* p0, const double* p1, const double* p2, std::int64_t n,
                                              double& dd, double& sd) {
  V a0 = {}, a1 = {}, s = {};
  std::int64_t t = 0;
  for (; t + 8 <= n; t += 8) {
    V x0, x1, x2, y0, y1, y2;
    loadV(x0, p0 + t), loadV(x1, p1 + t), loadV(x2, p2 + t);
    loadV(y0, p0 + t + 4), loadV(y1, p1 + t + 4), loadV(y2, p2 + t + 4);
    const V d = (x0 - x1) - (x1 - x2), e = (y0 - y1) - (y1 - y2);
    a0 += d * d;
    a1 += e * e;
    if constexpr (kS0) s += d + e;
  }
  for (; t + 4 <= n; t += 4) {
    V x0, x1, x2;
    loadV(x0, p0 + t), loadV(x1, p1 + t), loadV(x2, p2 + t);
    const V d = (x0 - x1) - (x1 - x2);
    a0 += d * d;
    if constexpr (kS0) s += d;
  }
  double r = 0.0, rs = 0.0;
  for (; t < n; ++t) {
    const double d = (p0[t] - p1[t]) - (p1[t] - p2[t]);
    r += d * d;
    rs += d;
  }
  const V a = a0 + a1;
  dd = ((a[0] + a[1]) + (a[2] + a[3])) + r;
  sd = kS0 ? ((s[0] + s[1]) + (s[2] + s[3])) + rs : 0.0;
}

// One block of OADEV and OHDEV terms at once (p3[t] = x_{i-3m}): d as above (term i-2m),
// h = d - e with e the d of the point m older (term i-3m, SP 1065 eq. 18), and MDEV's running
// G (the sum of the h of the block up to and with this one): returns the sums of d^2, h^2, G,
// G^2 and the block's last G. G is an inclusive prefix sum, per vector an in-lane shifted add
// and one across the halves (Hillis & Steele), so the one serial dependence is the carry, one
// add per four terms.
[[gnu::always_inline]] inline void dhBlockImpl(const double* p0, const double* p1, const double* p2, const double* p3,
                                               std::int64_t n, double* out) {
  V add = {}, ahh = {}, sg = {}, sg2 = {}, carry = {};
  const V z = {};
  std::int64_t t = 0;
  for (; t + 4 <= n; t += 4) {
    V x0, x1, x2, x3;
    loadV(x0, p0 + t), loadV(x1, p1 + t), loadV(x2, p2 + t), loadV(x3, p3 + t);
    const V b = x1 - x2;
    const V d = (x0 - x1) - b, e = b - (x2 - x3);
    const V h = d - e;
    add += d * d;
    ahh += h * h;
    V p = h + __builtin_shufflevector(z, h, 0, 4, 2, 6);  // h0, h0 + h1, h2, h2 + h3
    p += __builtin_shufflevector(z, p, 0, 1, 5, 5);       // h0, .., h0 + h1 + h2 + h3
    const V G = carry + p;
    sg += G;
    sg2 += G * G;
    carry += __builtin_shufflevector(p, p, 3, 3, 3, 3);
  }
  double rd = 0.0, rh = 0.0, rs = 0.0, rs2 = 0.0, c = carry[0];
  for (; t < n; ++t) {
    const double b = p1[t] - p2[t];
    const double d = (p0[t] - p1[t]) - b, e = b - (p2[t] - p3[t]);
    const double h = d - e;
    rd += d * d;
    rh += h * h;
    c += h;
    rs += c;
    rs2 += c * c;
  }
  out[0] = ((add[0] + add[1]) + (add[2] + add[3])) + rd;
  out[1] = ((ahh[0] + ahh[1]) + (ahh[2] + ahh[3])) + rh;
  out[2] = ((sg[0] + sg[1]) + (sg[2] + sg[3])) + rs;
  out[3] = ((sg2[0] + sg2[1]) + (sg2[2] + sg2[3])) + rs2;
  out[4] = c;
}

template <bool kS0>
void dBlockBase(const double* p0, const double* p1, const double* p2, std::int64_t n, double& dd, double& sd) {
  dBlockImpl<kS0>(p0, p1, p2, n, dd, sd);
}
void dhBlockBase(const double* p0, const double* p1, const double* p2, const double* p3, std::int64_t n, double* out) {
  dhBlockImpl(p0, p1, p2, p3, n, out);
}

std::atomic<bool> vector_kernels{true};

#if defined(__x86_64__) && defined(__GNUC__)
template <bool kS0>
__attribute__((target("avx2"))) void dBlockAvx2(const double* p0, const double* p1, const double* p2, std::int64_t n,
                                                double& dd, double& sd) {
  dBlockImpl<kS0>(p0, p1, p2, n, dd, sd);
}

__attribute__((target("avx2"))) void dhBlockAvx2(const double* p0, const double* p1, const double* p2,
                                                 const double* p3, std::int64_t n, double* out) {
  dhBlockImpl(p0, p1, p2, p3, n, out);
}

bool haveAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes && vector_kernels.load(std::memory_order_relaxed);
}
#endif

template <bool kS0>
void dBlock(const double* p0, const double* p1, const double* p2, std::int64_t n, double& dd, double& sd) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (haveAvx2()) return dBlockAvx2<kS0>(p0, p1, p2, n, dd, sd);
#endif
  dBlockBase<kS0>(p0, p1, p2, n, dd, sd);
}
void dhBlock(const double* p0, const double* p1, const double* p2, const double* p3, std::int64_t n, double* out) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (haveAvx2()) return dhBlockAvx2(p0, p1, p2, p3, n, out);
#endif
  dhBlockBase(p0, p1, p2, p3, n, out);
}

}  // namespace

namespace detail {
void setStreamingVectorKernels(bool on) { vector_kernels.store(on, std::memory_order_relaxed); }
}  // namespace detail

// The overlapping sums of one octave m, taken by the newest phase point i of each term (SP 1065):
//   d_j = x_{j+2m} - 2x_{j+m} + x_j             OADEV (j = i-2m < N-2m); TOTDEV's interior terms
//   h_j = x_{j+3m} - 3x_{j+2m} + 3x_{j+m} - x_j  OHDEV (j = i-3m < N-3m), = d_{j+m} - d_j
//   MDEV's inner sum s_j = sum_{i=j}^{j+m-1} d_i = s_0 + H_j with H_j = sum_{i<j} h_i, so over
//   its T = N-3m+1 terms sum_j s_j^2 = T s_0^2 + 2 s_0 sum_j H_j + sum_j H_j^2, where H_0 = 0 and
//   H_1 .. H_{T-1} are the inclusive prefix sums G of the h's: s_0 (the d of i in [2m, 3m)) need
//   not be known before the h's are summed.
// Each block of kBlock terms is summed in double and added in long double.
struct StreamingAllan::OctaveSums {
  std::int64_t m = 0;
  std::int64_t next = 0;                // newest point of the next term
  long double dd = 0.0L, hh = 0.0L;     // sums of d^2 and h^2
  long double s0 = 0.0L;                // sum of d_j for j < m
  long double G = 0.0L, sum_G = 0.0L, sum_G2 = 0.0L;  // over the h's so far

  explicit OctaveSums(std::int64_t m_) : m(m_), next(2 * m_) {}

  // The terms of the newest points next .. next + count - 1; at(k, i) points at x_{i - k m},
  // contiguous in i (k = 3 only asked for i >= 3m).
  template <class At>
  void take(At at, std::int64_t count, bool want_h) {
    const std::int64_t end = next + count;
    while (next < end) {
      std::int64_t len = std::min(kBlock, end - next);
      double a = 0.0, s = 0.0;
      if (!want_h) {
        dBlock<false>(at(0, next), at(1, next), at(2, next), len, a, s);
        dd += a;
      } else if (next < 3 * m) {  // no h yet: the d of MDEV's s_0
        len = std::min(len, 3 * m - next);
        dBlock<true>(at(0, next), at(1, next), at(2, next), len, a, s);
        dd += a;
        s0 += s;
      } else {
        double r[5];
        dhBlock(at(0, next), at(1, next), at(2, next), at(3, next), len, r);
        const auto l = static_cast<long double>(len);
        dd += r[0];
        hh += r[1];
        sum_G += l * G + r[2];
        sum_G2 += l * G * G + 2.0L * G * r[2] + r[3];
        G += r[4];
      }
      next += len;
    }
  }

  // The MDEV numerator once every h (j < N-3m) is in.
  [[nodiscard]] long double mdevSum(std::int64_t terms) const {
    return static_cast<long double>(terms) * s0 * s0 + 2.0L * s0 * sum_G + sum_G2;
  }
};

// The second thread of push(): runs `job` each time one is posted, until stopped.
struct StreamingAllan::Worker {
  std::mutex mu;
  std::condition_variable cv;
  std::uint64_t posted = 0, done = 0;
  bool stop = false;
  std::function<void()> job;
  std::thread thread;

  void loop() {
    std::unique_lock lock(mu);
    for (;;) {
      cv.wait(lock, [&] { return stop || posted != done; });
      if (stop) return;
      lock.unlock();
      job();
      lock.lock();
      done = posted;
      cv.notify_all();
    }
  }
  void post() {
    {
      std::lock_guard lock(mu);
      ++posted;
    }
    cv.notify_all();
  }
  void wait() {
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return done == posted; });
  }
  // Runs `mine` here and the job on the worker, and returns when both are done.
  template <class Mine>
  void runBeside(Mine mine) {
    post();
    mine();
    wait();
  }
};

std::int64_t StreamingOptions::windowPoints() const {
  int span = 0;
  for (Statistic s : stats) {
    if (s == Statistic::Mdev || s == Statistic::Tdev || s == Statistic::Ohdev) span = 3;
    else if ((s == Statistic::Oadev || s == Statistic::Totdev) && span < 2) span = 2;
  }
  if (span == 0) return 0;
  const std::int64_t m = std::max<std::int64_t>(window_m, 0);
  const bool totdev = std::find(stats.begin(), stats.end(), Statistic::Totdev) != stats.end();
  return 2 * (span * m + 2) + kSlack + (totdev ? 2 * m + 1 : 0);  // TOTDEV also keeps the first 2m + 1
}

const std::vector<DevPoint>* StreamingAllan::Curves::curve(Statistic stat) const {
  for (const auto& c : curves)
    if (c.stat == stat) return &c.points;
  return nullptr;
}

StreamingAllan::PhaseWindow::~PhaseWindow() { std::free(p_); }

void StreamingAllan::PhaseWindow::reserve(std::size_t n) {
  if (n <= cap_) return;
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  const std::size_t bytes = (n * sizeof(double) + kHuge - 1) / kHuge * kHuge;
  auto* p = static_cast<double*>(bytes >= 2 * kHuge ? std::aligned_alloc(kHuge, bytes) : std::malloc(bytes));
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  if (bytes >= 2 * kHuge) ::madvise(p, bytes, MADV_HUGEPAGE);  // a hint: failure is harmless
#endif
  if (size_ > 0) std::memcpy(p, p_, size_ * sizeof(double));
  std::free(p_);
  p_ = p;
  cap_ = bytes / sizeof(double);
}

double* StreamingAllan::PhaseWindow::extend(std::size_t n) {
  if (size_ + n > cap_) reserve(std::max(size_ + n, 2 * cap_));
  double* out = p_ + size_;
  size_ += n;
  return out;
}

StreamingAllan::StreamingAllan(const StreamingOptions& options) : options_(options) {
  levels_.reserve(kMaxLevels);
  lvl_.assign(static_cast<std::size_t>(kLevelBlock), 0.0);
  for (Statistic s : options_.stats) want_[idx(s)] = true;
  want_h_ = want_[idx(Statistic::Ohdev)] || want_[idx(Statistic::Mdev)] || want_[idx(Statistic::Tdev)];
  if (want_h_) span_ = 3;
  else if (want_[idx(Statistic::Oadev)] || want_[idx(Statistic::Totdev)]) span_ = 2;
  if (span_ > 0) {
    for (std::int64_t m = 1; m <= options_.window_m && m <= (std::int64_t{1} << 40); m *= 2) octaves_.emplace_back(m);
    // once, at the bound: growing by doubling would touch up to twice the window (the pages of
    // the reserve are only committed as the window fills them)
    const std::int64_t bound = options_.windowPoints();
    hist_.reserve(static_cast<std::size_t>(bound <= (std::int64_t{1} << 32) ? bound : std::int64_t{1} << 24));
  }
  if (options_.threads >= 2 && octaves_.size() >= 2) {
    auto w = std::make_unique<Worker>();
    w->job = [this] { windowOctaves(1, worker_end_); };
    try {
      w->thread = std::thread([p = w.get()] { p->loop(); });
      worker_ = std::move(w);
    } catch (const std::system_error&) {  // no thread: this one does all
    }
  }
  // The worker (or, without it, this thread after the window moves) takes the window octaves
  // but every kMainEvery-th; the same split for any thread count.
  owner_.assign(octaves_.size(), 1);
  for (std::size_t k = 0; k < owner_.size(); ++k) owner_[k] = kMainEvery > 0 && k % kMainEvery == 0 ? 0 : 1;
}

StreamingAllan::~StreamingAllan() {
  if (worker_) {
    {
      std::lock_guard lock(worker_->mu);
      worker_->stop = true;
    }
    worker_->cv.notify_all();
    worker_->thread.join();
  }
  if (spill_) std::fclose(spill_);
}

void StreamingAllan::push(std::span<const double> samples) {
  if (finished_) return;  // the record has ended
  const auto count = static_cast<std::int64_t>(samples.size());
  samples_ += count;
  if (count == 0 || non_finite_ > 0) {  // finish() fails: nothing more to sum
    for (double v : samples) non_finite_ += !std::isfinite(v);
    return;
  }
  {
    V z = {};  // v * 0 is 0 for finite v and NaN otherwise; counted only then
    std::int64_t t = 0;
    for (; t + 4 <= count; t += 4) {
      V v;
      loadV(v, samples.data() + t);
      z += v * 0.0;
    }
    double r = (z[0] + z[1]) + (z[2] + z[3]);
    for (; t < count; ++t) r += samples[static_cast<std::size_t>(t)] * 0.0;
    if (r != 0.0) {
      for (double v : samples) non_finite_ += !std::isfinite(v);
      return;
    }
  }
  // The worker reads the window while this thread appends to it: it must be idle before the
  // window moves (grows into new memory or is compacted).
  if (worker_ && hist_.size() + static_cast<std::size_t>(count) + 1 > hist_.capacity()) worker_->wait();
  addSamples(samples.data(), count);
  if (span_ == 0) return;
  const std::int64_t end = hist_base_ + static_cast<std::int64_t>(hist_.size());
  const std::int64_t top = octaves_.empty() ? 0 : octaves_.back().m;
  const bool full = static_cast<std::int64_t>(hist_.size()) > 2 * (span_ * top + 2) + kSlack / 2;
  // Pipelined: this thread sums its octaves of this push while the worker may still sum its own
  // of the last one, then hands it this push's. Without the worker this thread does the same
  // steps in the same order (its octaves, the window's move, the others), so each octave sees the
  // same values in the same blocks either way: the same results bit for bit.
  windowOctaves(0, end);
  if (worker_) worker_->wait();
  if (full) compact();
  if (worker_) {
    worker_end_ = end;
    worker_->post();
  } else {
    windowOctaves(1, end);
  }
}

void StreamingAllan::addSamples(const double* v, std::int64_t count) {
  std::int64_t i = 0;
  if (options_.kind == DataKind::Phase && points_ == 0) {  // the first phase point is the origin
    last_phase_sample_ = v[0];
    points_ = 1;
    if (span_ > 0) hist_.push_back(0.0);
    i = 1;
  }
  if (i < count && !have_offset_) {
    // A constant offset is a linear phase trend, which none of the differences sees; removing
    // the first increment keeps the sums at noise size (1 g on 1e-7 noise). It is taken from the
    // sample before scaling: v - v_0 is exact for v within a factor 2 of v_0 (Sterbenz), so the
    // increment tau0 (v - v_0) has the rounding of the noise, not of the offset.
    first_ = options_.kind == DataKind::Phase ? v[i] - last_phase_sample_ : v[i];
    have_offset_ = true;
    if (points_ == 0) {  // rate / increment: the origin x_0 = 0
      points_ = 1;
      if (span_ > 0) hist_.push_back(0.0);
    }
  }
  const double tau0 = options_.tau0, first = first_;
  while (i < count) {
    const std::int64_t len = std::min(count - i, kLevelBlock - lvl_n_);
    double* w = lvl_.data() + lvl_n_;
    const double* in = v + i;
    switch (options_.kind) {
      case DataKind::Rate:
        for (std::int64_t t = 0; t < len; ++t) w[t] = tau0 * (in[t] - first);
        break;
      case DataKind::Increment:
        for (std::int64_t t = 0; t < len; ++t) w[t] = in[t] - first;
        break;
      case DataKind::Phase: {
        double last = last_phase_sample_;
        for (std::int64_t t = 0; t < len; ++t) {
          w[t] = (in[t] - last) - first;
          last = in[t];
        }
        last_phase_sample_ = last;
        break;
      }
    }
    if (span_ > 0) {
      // The running phase as a TwoSum pair (about twice a double's precision, more than the
      // long double it replaces), each point rounded once to double as it is stored.
      double* x = hist_.extend(static_cast<std::size_t>(len));
      double hi = phase_hi_, lo = phase_lo_;
      for (std::int64_t t = 0; t < len; ++t) {
        double e = 0.0;
        twoSum(hi, w[t], hi, e);
        lo += e;
        x[t] = hi + lo;
      }
      phase_hi_ = hi;
      phase_lo_ = lo;
    }
    points_ += len;
    lvl_n_ += len;
    i += len;
    if (lvl_n_ == kLevelBlock) {
      levelBlock(kLevelBlock);
      lvl_n_ = 0;
    }
  }
}

void StreamingAllan::levelBlock(std::int64_t len) {
  // Non-overlapping clusters of an aligned block: level k's clusters are the pair sums of level
  // k-1's (a pairwise summation of the increments, error ~ k eps), the block's one cluster of
  // kLevelBlock increments goes up the cascade. A short block (the record's end) completes
  // floor(len / 2^k) clusters at level k; its rest never completes.
  double* c = lvl_.data();
  for (std::size_t k = 0; len > 0 && k < static_cast<std::size_t>(kMaxLevels); ++k) {
    if (k == levels_.size()) levels_.emplace_back();
    levelTerms(levels_[k], c, len);
    if (k == static_cast<std::size_t>(kLevelBits)) {
      upperLevels(c[0]);  // len == 1: the block was full
      break;
    }
    len /= 2;
    for (std::int64_t t = 0; t < len; ++t) c[t] = c[2 * t] + c[2 * t + 1];
  }
}

void StreamingAllan::upperLevels(double c) {
  for (std::size_t k = kLevelBits + 1; k < static_cast<std::size_t>(kMaxLevels); ++k) {
    if (k == levels_.size()) levels_.emplace_back();
    Level& level = levels_[k];
    if (!level.half) {
      level.partial = c;
      level.half = true;
      return;
    }
    c += level.partial;
    level.half = false;
    levelTerms(level, &c, 1);
  }
}

void StreamingAllan::levelTerms(Level& level, const double* c, std::int64_t len) {
  // ADEV's (S_j - S_{j-1})^2 and HDEV's (S_j - 2S_{j-1} + S_{j-2})^2, S_j the cluster sums.
  double ad = 0.0, ah = 0.0, as = 0.0, aq = 0.0;
  double p1 = level.prev, p2 = level.prev2;
  std::int64_t n = level.clusters, t = 0;
  for (; t < len && t < 2; ++t) {  // the terms that reach back into the last call
    const double cur = c[t];
    if (n >= 1) ad += (cur - p1) * (cur - p1);
    if (n >= 2) {
      const double h = (cur - (p1 + p1)) + p2;
      ah += h * h;
    }
    as += cur;
    aq += cur * cur;
    p2 = p1;
    p1 = cur;
    ++n;
  }
  V vd = {}, vh = {}, vs = {}, vq = {};
  for (; t + 4 <= len; t += 4) {
    V c0, c1, c2;
    loadV(c0, c + t), loadV(c1, c + t - 1), loadV(c2, c + t - 2);
    const V d = c0 - c1, h = (c0 - (c1 + c1)) + c2;
    vd += d * d;
    vh += h * h;
    vs += c0;
    vq += c0 * c0;
  }
  for (; t < len; ++t) {
    const double d = c[t] - c[t - 1], h = (c[t] - (c[t - 1] + c[t - 1])) + c[t - 2];
    ad += d * d;
    ah += h * h;
    as += c[t];
    aq += c[t] * c[t];
  }
  if (len > 2) {
    p1 = c[len - 1];
    p2 = c[len - 2];
  }
  level.prev = p1;
  level.prev2 = p2;
  level.clusters += len;
  level.sum_sq_diff += ((vd[0] + vd[1]) + (vd[2] + vd[3])) + ad;
  level.sum_sq_diff2 += ((vh[0] + vh[1]) + (vh[2] + vh[3])) + ah;
  level.sum += ((vs[0] + vs[1]) + (vs[2] + vs[3])) + as;
  level.sum_sq += ((vq[0] + vq[1]) + (vq[2] + vq[3])) + aq;
}

void StreamingAllan::windowOctaves(int owner, std::int64_t end) {
  // Octave by octave over the push's points (sweeping all octaves tile by tile, so that the
  // newest points and octave m's points 2m back, octave 2m's m back, are read from the first-level
  // cache, measured no faster).
  const double* x = hist_.data();
  const std::int64_t base = hist_base_;
  for (std::size_t k = 0; k < octaves_.size(); ++k) {
    OctaveSums& o = octaves_[k];
    if (owner_[k] != owner || end <= o.next) continue;
    const std::int64_t m = o.m;
    o.take([&](int lag, std::int64_t i) { return x + (i - lag * m - base); }, end - o.next, want_h_);
  }
}

void StreamingAllan::compact() {
  // Keep what the next terms of the longest window octave read (x_{i-3m} .. x_i from the next i),
  // re-basing so that the stored phase stays small (a linear phase drift from the offset
  // estimate would otherwise grow without bound); the dropped points go to the phase file.
  const std::int64_t top = octaves_.empty() ? 0 : octaves_.back().m;
  const std::int64_t end = hist_base_ + static_cast<std::int64_t>(hist_.size());
  std::int64_t from = end - (span_ * top + 2);
  for (const auto& o : octaves_) from = std::min(from, o.next - span_ * o.m);  // the worker's lag one push
  if (from <= hist_base_) return;
  const auto keep = static_cast<std::size_t>(end - from);
  const std::size_t drop = hist_.size() - keep;
  // TOTDEV's start edges of the window octaves read x_0 .. x_{2m}: kept as the window first moves
  // (until then the window is the record).
  if (want_[idx(Statistic::Totdev)] && !octaves_.empty() && hist_base_ == 0)
    head_.assign(hist_.data(), hist_.data() + std::min(static_cast<std::size_t>(2 * octaves_.back().m + 1), hist_.size()));
  if (spill_error_.empty()) {
    if (!spill_) {
      std::error_code ec;
      std::string dir = options_.spill_dir;
      if (dir.empty()) dir = std::filesystem::temp_directory_path(ec).string();
      if (dir.empty()) dir = "/tmp";
      std::string name = dir + "/allanite-phase-XXXXXX";
      const int fd = ::mkstemp(name.data());
      if (fd < 0) {
        spill_error_ = "cannot create the phase file in " + dir + ": " + std::strerror(errno);
      } else {
        ::unlink(name.c_str());  // gone with the process, whatever happens
        spill_ = ::fdopen(fd, "w+b");
        if (!spill_) {
          ::close(fd);
          spill_error_ = "cannot open the phase file in " + dir + ": " + std::strerror(errno);
        }
      }
    }
    if (spill_buf_.empty()) spill_buf_.resize(65536);  // once: reused by every compaction
    for (std::size_t i = 0; spill_ && spill_error_.empty() && i < drop; i += spill_buf_.size()) {
      const std::size_t len = std::min(spill_buf_.size(), drop - i);
      for (std::size_t k = 0; k < len; ++k) spill_buf_[k] = static_cast<double>(hist_[i + k] + shift_);
      if (std::fwrite(spill_buf_.data(), sizeof(double), len, spill_) != len)
        spill_error_ = std::string("cannot write the phase file: ") + std::strerror(errno);
    }
    spilled_ += static_cast<std::int64_t>(drop);
  }
  const double c = hist_[drop];
  for (std::size_t i = 0; i < keep; ++i) hist_[i] = hist_[drop + i] - c;
  hist_.shrink(keep);
  hist_base_ += static_cast<std::int64_t>(drop);
  shift_ += c;
  double e = 0.0;
  twoSum(phase_hi_, -c, phase_hi_, e);
  phase_lo_ += e;
}

bool StreamingAllan::readPhase(std::int64_t first, std::int64_t count, double* out, std::string& error) const {
  if (count <= 0) return true;
  if (first < 0 || first + count > points_) return false;
  if (!spill_) {  // the window never moved: it holds the whole record
    if (hist_base_ != 0) return false;
    std::memcpy(out, hist_.data() + first, static_cast<std::size_t>(count) * sizeof(double));
    return true;
  }
  auto* p = reinterpret_cast<char*>(out);
  std::size_t left = static_cast<std::size_t>(count) * sizeof(double);
  auto at = static_cast<off_t>(first * static_cast<std::int64_t>(sizeof(double)));
  while (left > 0) {
    const ssize_t got = ::pread(::fileno(spill_), p, left, at);
    if (got <= 0) {
      if (got < 0 && errno == EINTR) continue;
      error = std::string("cannot read the phase file: ") + (got < 0 ? std::strerror(errno) : "short read");
      return false;
    }
    p += got;
    left -= static_cast<std::size_t>(got);
    at += got;
  }
  return true;
}

bool StreamingAllan::fileOctave(OctaveSums& o, std::int64_t n, std::string& error) const {
  // One sequential pass with four read cursors m apart: the points i, i-m, i-2m and (for the
  // h terms, i >= 3m) i-3m of the newest points i0 .. i0 + len - 1.
  const std::int64_t m = o.m;
  std::vector<double> b0(static_cast<std::size_t>(kRead)), b1(b0.size()), b2(b0.size()), b3(b0.size());
  for (std::int64_t i0 = o.next; i0 < n; i0 += kRead) {
    const std::int64_t len = std::min(kRead, n - i0);
    if (!readPhase(i0, len, b0.data(), error) || !readPhase(i0 - m, len, b1.data(), error) ||
        !readPhase(i0 - 2 * m, len, b2.data(), error))
      return false;
    const std::int64_t s3 = std::max(i0, 3 * m);
    if (want_h_ && s3 < i0 + len && !readPhase(s3 - 3 * m, i0 + len - s3, b3.data(), error)) return false;
    const double* b[3] = {b0.data(), b1.data(), b2.data()};
    o.take([&](int lag, std::int64_t i) { return lag < 3 ? b[lag] + (i - i0) : b3.data() + (i - s3); }, len, want_h_);
  }
  return true;
}

Result<StreamingAllan::Curves> StreamingAllan::finish() {
  if (finished_) return Error{ErrorCode::Usage, "finish() was called twice", "", 0, 0};
  finished_ = true;
  if (worker_) worker_->wait();  // the last push's octaves
  if (!(options_.tau0 > 0.0) || !std::isfinite(options_.tau0))
    return Error{ErrorCode::Usage, "the sample period must be positive and finite", "", 0, 0};
  if (non_finite_ > 0)
    return Error{ErrorCode::Number, std::to_string(non_finite_) + " samples are not finite", "", 0, 0};
  if (points_ < 3) return Error{ErrorCode::TooShort, "fewer than 3 phase points", "", 0, 0};
  if (lvl_n_ > 0) {  // the record's last, short block
    levelBlock(lvl_n_);
    lvl_n_ = 0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool ci = options_.ci_level > 0.0 && options_.ci_level < 1.0;
  const double t0 = options_.tau0;
  const std::int64_t n = points_;
  auto io = [](const std::string& what) { return Error{ErrorCode::Io, what, "", 0, 0}; };

  // Noise exponent per octave from the B1 ratio of the cluster sums (as identifyNoise: not below
  // 4 clusters, where the previous alpha is carried, and never above the alpha of a shorter tau).
  auto alphas = [&](int dmax) {
    std::vector<std::optional<int>> out;
    std::optional<int> last;
    for (const Level& level : levels_) {
      std::optional<int> alpha = last;
      const std::int64_t terms = level.clusters - 1;
      if (ci && level.clusters >= 4 && terms >= 1) {
        const auto c = static_cast<long double>(level.clusters);
        const long double var = (level.sum_sq - level.sum * level.sum / c) / (c - 1.0L);
        const long double avar = level.sum_sq_diff / (2.0L * terms);
        if (avar > 0.0L) alpha = alphaFromB1(static_cast<double>(var / avar), level.clusters, dmax);
        if (alpha && last && *alpha > *last) alpha = last;
      }
      last = alpha;
      out.push_back(alpha);
    }
    return out;
  };
  const auto alpha2 = alphas(2), alpha3 = alphas(3);
  auto point = [&](Statistic stat, std::int64_t m, long double sum) {
    DevPoint p;
    p.m = m;
    p.tau = static_cast<double>(m) * t0;
    p.n = detail::sumTerms(detail::sumKindOf(stat), n, m);
    p.dev = std::sqrt(detail::varianceFromSum(stat, sum, p.n, m, t0));
    p.dev_lo = p.dev_hi = p.alpha = p.edf = nan;
    const auto k = static_cast<std::size_t>(std::countr_zero(static_cast<std::uint64_t>(m)));
    const auto& alpha = noiseIdMaxDifferences(stat) == 3 ? alpha3 : alpha2;
    if (ci && !alpha.empty()) {
      const std::optional<int> a = alpha[std::min(k, alpha.size() - 1)];
      if (a) {
        p.alpha = *a;
        p.edf = edfFor(stat, *a, m, n);
        const DevInterval iv = chiSquareInterval(p.dev, p.edf, options_.ci_level);
        p.dev_lo = iv.lo;
        p.dev_hi = iv.hi;
      }
    }
    return p;
  };

  Curves out;
  out.samples = samples_;
  for (Statistic stat : options_.stats) out.curves.push_back({stat, {}, {}});
  auto curveOf = [&](Statistic stat) -> std::vector<DevPoint>& {
    for (auto& c : out.curves)
      if (c.stat == stat) return c.points;
    return out.curves.front().points;  // not reached: only requested stats are asked for
  };

  // Non-overlapping ADEV and HDEV from the levels.
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    const Level& level = levels_[k];
    const std::int64_t m = std::int64_t{1} << k;
    if (want_[idx(Statistic::Adev)] && level.clusters >= 2 && m <= maxAveragingFactor(Statistic::Adev, n))
      curveOf(Statistic::Adev).push_back(point(Statistic::Adev, m, level.sum_sq_diff));
    if (want_[idx(Statistic::Hdev)] && level.clusters >= 3 && m <= maxAveragingFactor(Statistic::Hdev, n))
      curveOf(Statistic::Hdev).push_back(point(Statistic::Hdev, m, level.sum_sq_diff2));
  }
  if (span_ == 0) return out;

  // Overlapping ones: the window octaves are summed; longer octaves come from the phase file.
  std::int64_t m_top = 0;
  for (Statistic s : options_.stats)
    if (s != Statistic::Adev && s != Statistic::Hdev) m_top = std::max(m_top, maxAveragingFactor(s, n));
  if (spill_) {  // the file gets the window's points too
    std::vector<double> buf(65536);  // converted piece by piece: a copy of the window would double it
    for (std::size_t i = 0; spill_error_.empty() && i < hist_.size(); i += buf.size()) {
      const std::size_t len = std::min(buf.size(), hist_.size() - i);
      for (std::size_t k = 0; k < len; ++k) buf[k] = static_cast<double>(hist_[i + k] + shift_);
      if (std::fwrite(buf.data(), sizeof(double), len, spill_) != len)
        spill_error_ = std::string("cannot write the phase file: ") + std::strerror(errno);
    }
    if (spill_error_.empty() && std::fflush(spill_) != 0)
      spill_error_ = std::string("cannot write the phase file: ") + std::strerror(errno);
    out.spilled_bytes = n * static_cast<std::int64_t>(sizeof(double));
  }
  if (!spill_error_.empty()) return io(spill_error_);
  const std::size_t first_file = octaves_.size();
  for (std::int64_t m = octaves_.empty() ? 1 : 2 * octaves_.back().m; m <= m_top; m *= 2) octaves_.emplace_back(m);
  {
    // The file octaves, each one pass of its own: with the second thread, every other one there.
    std::string errors[2];
    bool failed[2] = {false, false};
    auto files = [&](std::size_t part, std::size_t step) {
      try {
        for (std::size_t k = first_file + part; k < octaves_.size() && !failed[part]; k += step)
          failed[part] = !fileOctave(octaves_[k], n, errors[part]);
      } catch (const std::bad_alloc&) {
        failed[part] = true;
        errors[part] = "out of memory for the phase file's read buffers";
      }
    };
    if (worker_ && octaves_.size() - first_file >= 2) {
      worker_->job = [&] { files(1, 2); };
      worker_->runBeside([&] { files(0, 2); });
    } else {
      files(0, 1);
    }
    for (int part = 0; part < 2; ++part)
      if (failed[part]) return io(errors[part].empty() ? "cannot read the phase" : errors[part]);
  }
  // TOTDEV's reflected edges, O(m) per octave: split over the threads by size (the longest
  // octave is about all the others together).
  std::vector<long double> edges(octaves_.size(), 0.0L);
  if (want_[idx(Statistic::Totdev)]) {
    std::vector<int> part(octaves_.size(), 0);
    double load[2] = {0.0, 0.0};
    for (std::size_t k = octaves_.size(); k-- > 0;) {
      const int p = worker_ && load[1] < load[0] ? 1 : 0;
      part[k] = p;
      load[p] += static_cast<double>(octaves_[k].m);
    }
    std::string errors[2];
    bool failed[2] = {false, false};
    auto run = [&](int p) {
      try {
        for (std::size_t k = 0; k < octaves_.size() && !failed[p]; ++k) {
          const std::int64_t om = octaves_[k].m;
          if (part[k] != p || om > maxAveragingFactor(Statistic::Totdev, n)) continue;
          const bool window = om <= options_.window_m;
          auto view = [&](std::int64_t first, std::int64_t count, double* buffer) -> const double* {
            if (!window) return readPhase(first, count, buffer, errors[p]) ? buffer : nullptr;
            if (hist_base_ > 0 && first + count <= static_cast<std::int64_t>(head_.size())) return head_.data() + first;
            if (first < hist_base_) return nullptr;
            return hist_.data() + (first - hist_base_);
          };
          failed[p] = !totdevEdges(n, om, view, edges[k]);
        }
      } catch (const std::bad_alloc&) {
        failed[p] = true;
        errors[p] = "out of memory for the phase file's read buffers";
      }
    };
    if (worker_) {
      worker_->job = [&] { run(1); };
      worker_->runBeside([&] { run(0); });
    } else {
      run(0);
    }
    for (int p = 0; p < 2; ++p)
      if (failed[p]) return io(errors[p].empty() ? "cannot read the phase" : errors[p]);
  }
  for (std::size_t k = 0; k < octaves_.size(); ++k) {
    const OctaveSums& o = octaves_[k];
    const std::int64_t om = o.m;
    for (Statistic stat : options_.stats) {
      if (stat == Statistic::Adev || stat == Statistic::Hdev || om > maxAveragingFactor(stat, n)) continue;
      long double sum = 0.0L;
      switch (stat) {
        case Statistic::Oadev: sum = o.dd; break;
        case Statistic::Ohdev: sum = o.hh; break;
        case Statistic::Mdev:
        case Statistic::Tdev: sum = o.mdevSum(detail::sumTerms(detail::SumKind::Mdev, n, om)); break;
        case Statistic::Totdev: sum = o.dd + edges[k]; break;
        default: break;
      }
      curveOf(stat).push_back(point(stat, om, sum));
    }
  }
  return out;
}

}  // namespace allanite

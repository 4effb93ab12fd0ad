// All-tau OADEV through FFT autocorrelation, with an error bound per tau and direct fall-back.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// For M = n - 2m terms, sum_i (x[i+2m] - 2x[i+m] + x[i])^2 expands into
//   Q(m) - 4 sum_{j<n-2m} x_j x_{j+m} - 4 sum_{m<=j<n-m} x_j x_{j+m} + 2 R(2m)
// with Q the squares (prefix sums of x^2), R(k) = sum_j x_j x_{j+k} the full autocorrelation,
// and the two range-restricted lag-m sums equal to R(m) - T(m) and R(m) - H(m), where
// H(m) = sum_{j<m} x_j x_{j+m} (the head) and T(m) the same at the tail. H for all m at once is
// a "triangular" correlation; it is split into dyadic rectangles, each one FFT correlation,
// which costs O(n log^2 n). Every FFT adds at most ~eps*log2(L)*|u|*|v| to a coefficient
// (normwise bound), which is tracked per m; where the bound exceeds rel_tol of the result
// (cancellation: smooth phase, short tau), the sum is recomputed directly.
#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "stat_engine.hpp"
#include "stat_fft.hpp"

namespace allanite::detail {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kBoundFactor = 4.0;  // safety factor on the normwise FFT bound
constexpr std::int64_t kDirectBelow = 32;

// out[b] = sum_{a<b} x[a] x[a+b] for b < s_total (x zero-padded to 2*s_total), with the
// normwise FFT error bound of each out[b] in err[b].
struct HeadSums {
  const double* x;                 // padded, length >= 2 * s_total
  const std::vector<long double>* sq;  // prefix sums of x^2 over the padded x
  std::int64_t b_limit;            // out[b] needed for b <= b_limit only
  long double* out;
  double* err;
  Correlator* corr;
  ProgressScope* progress;         // cancel flag; reports only when `reporter`
  bool reporter = false;
  double base = 0.0, span = 0.0;   // progress range of this recursion
  double done = 0.0;               // out indices finished (leaves), of b_limit
  bool cancelled = false;

  double norm(std::int64_t from, std::int64_t len) const {
    const long double e = (*sq)[static_cast<std::size_t>(from + len)] - (*sq)[static_cast<std::size_t>(from)];
    return std::sqrt(static_cast<double>(std::max(e, 0.0L)));
  }

  void run(std::int64_t j0, std::int64_t L0, std::int64_t s, std::int64_t B0) {
    if (cancelled || B0 > b_limit) return;
    if (progress->cancelled()) {
      cancelled = true;
      return;
    }
    if (s <= kDirectBelow) {
      for (std::int64_t b = 0; b < s; ++b) {
        long double acc = 0.0L;
        for (std::int64_t a = 0; a < b; ++a) acc += static_cast<long double>(x[j0 + a]) * x[j0 + a + L0 + b];
        out[B0 + b] += acc;
      }
      done += static_cast<double>(s);
      if (reporter && !progress->report(base + span * std::min(1.0, done / static_cast<double>(b_limit + 1))))
        cancelled = true;
      return;
    }
    const std::int64_t h = s / 2;
    // The rectangle a < h, b in [h, s): one correlation of size s.
    const double* u = x + j0;
    const double* v = x + j0 + L0 + h;
    corr->correlateAdd(u, h, v, s - 1, h, s, out + B0 + h);
    const double bound = kEps * std::log2(static_cast<double>(s)) * norm(j0, h) * norm(j0 + L0 + h, s - 1);
    for (std::int64_t d = 0; d < h; ++d) err[B0 + h + d] += bound;
    run(j0, L0, h, B0);
    run(j0 + h, L0 + h, h, B0 + h);
  }
};

}  // namespace

std::mutex& fftwPlannerMutex() {
  static std::mutex m;
  return m;
}

Status oadevAllSums(std::span<const double> x_in, std::int64_t m_max, std::vector<long double>& sums,
                    int threads, double rel_tol, ProgressScope& progress, std::int64_t* direct_count,
                    std::vector<double>* error_bounds) {
  const auto n = static_cast<std::int64_t>(x_in.size());
  sums.assign(static_cast<std::size_t>(std::max<std::int64_t>(m_max, 0) + 1), 0.0L);
  if (m_max < 1 || n < 3) return Ok{};
  m_max = std::min(m_max, (n - 1) / 2);
  const std::int64_t s_total = nextPow2(m_max + 1);
  const std::int64_t padded = std::max(2 * s_total, n) + 1;

  // Centre and detrend (least-squares line): second differences do not see it, the
  // products get smaller.
  std::vector<double> xc(static_cast<std::size_t>(padded), 0.0), xr(static_cast<std::size_t>(padded), 0.0);
  {
    long double st = 0, sx = 0, stt = 0, stx = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      st += i;
      sx += x_in[i];
      stt += static_cast<long double>(i) * i;
      stx += static_cast<long double>(i) * x_in[i];
    }
    const long double den = n * stt - st * st;
    const long double slope = den != 0 ? (n * stx - st * sx) / den : 0.0L;
    const long double icpt = (sx - slope * st) / n;
    for (std::int64_t i = 0; i < n; ++i) xc[i] = static_cast<double>(x_in[i] - (icpt + slope * i));
    for (std::int64_t i = 0; i < n; ++i) xr[i] = xc[n - 1 - i];
  }
  auto prefixSquares = [padded](const std::vector<double>& v) {
    std::vector<long double> p(static_cast<std::size_t>(padded) + 1, 0.0L);
    for (std::int64_t i = 0; i < padded; ++i) p[i + 1] = p[i] + static_cast<long double>(v[i]) * v[i];
    return p;
  };
  const std::vector<long double> P = prefixSquares(xc);
  const std::vector<long double> Pr = prefixSquares(xr);
  if (!progress.report(0.05)) return Error::cancelled();

  std::vector<long double> H(static_cast<std::size_t>(s_total), 0.0L), T(static_cast<std::size_t>(s_total), 0.0L);
  std::vector<double> errH(static_cast<std::size_t>(s_total), 0.0), errT(static_cast<std::size_t>(s_total), 0.0);
  std::vector<long double> R(static_cast<std::size_t>(2 * m_max + 1), 0.0L);
  double errR = 0.0;
  std::atomic<bool> alloc_ok{true};

  auto headTask = [&](const std::vector<double>& v, const std::vector<long double>& sq, std::vector<long double>& out,
                      std::vector<double>& err, bool reporter, double base, double span) {
    Correlator corr(s_total);
    if (!corr.ok()) {
      alloc_ok = false;
      return;
    }
    HeadSums hs{v.data(), &sq, m_max, out.data(), err.data(), &corr, &progress, reporter, base, span};
    hs.run(0, 0, s_total, 0);
    if (hs.cancelled) progress.cancel();
  };
  auto autoTask = [&]() {
    // Full autocorrelation R(k), k <= 2 m_max, from one FFT of size >= 2n.
    const std::int64_t L = nextPow2(2 * n);
    Correlator corr(L);
    if (!corr.ok()) {
      alloc_ok = false;
      return;
    }
    corr.correlateAdd(xc.data(), n, xc.data(), n, 2 * m_max + 1, L, R.data());
    errR = kEps * std::log2(static_cast<double>(L)) * static_cast<double>(P[n]);
  };
  const int workers = workerCount(threads, static_cast<double>(n) * 100.0);
  if (workers >= 2) {
    std::thread t1([&] {
      try {
        headTask(xr, Pr, T, errT, false, 0.0, 0.0);
      } catch (...) {  // never let an exception leave the thread
        alloc_ok = false;
        progress.cancel();
      }
    });
    try {
      autoTask();
      if (!progress.report(0.2)) progress.cancel();
      headTask(xc, P, H, errH, true, 0.2, 0.3);
    } catch (...) {  // join first, whatever happened
      alloc_ok = false;
      progress.cancel();
    }
    t1.join();
  } else {
    autoTask();
    if (!progress.report(0.1)) progress.cancel();
    headTask(xc, P, H, errH, true, 0.1, 0.2);
    headTask(xr, Pr, T, errT, true, 0.3, 0.2);
  }
  if (!alloc_ok) return Error::computation("out of memory for the FFT work buffers");
  if (progress.cancelled()) return Error::cancelled();
  if (!progress.report(0.5)) return Error::cancelled();

  std::vector<std::int64_t> direct;
  if (error_bounds) error_bounds->assign(sums.size(), 0.0);
  for (std::int64_t m = 1; m <= m_max; ++m) {
    const std::int64_t M = n - 2 * m;
    const long double q = (P[n] - P[2 * m]) + 4.0L * (P[M + m] - P[m]) + P[M];
    const long double s = q - 8.0L * R[m] + 4.0L * (H[m] + T[m]) + 2.0L * R[2 * m];
    const double bound = kBoundFactor * (10.0 * errR + 4.0 * (errH[m] + errT[m])) +
                         64.0 * std::numeric_limits<long double>::epsilon() * static_cast<double>(q);
    sums[m] = s;
    if (error_bounds) (*error_bounds)[static_cast<std::size_t>(m)] = bound;
    if (bound == 0.0 && s == 0.0L) continue;  // exactly constant (or linear) phase: zero
    if (!(s > 0.0L) || bound > rel_tol * static_cast<double>(s)) direct.push_back(m);
  }
  if (direct_count) *direct_count = static_cast<std::int64_t>(direct.size());
  if (!direct.empty()) {
    std::vector<long double> exact;
    ProgressScope sub = progress.sub(0.5, 0.5);
    Status st = sumsForFactors(SumKind::Oadev, x_in, direct, exact, threads, sub);
    if (!st.ok()) return st;
    for (std::size_t k = 0; k < direct.size(); ++k) sums[direct[k]] = exact[k];
  }
  return Ok{};
}

}  // namespace allanite::detail

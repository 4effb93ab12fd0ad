// All-tau MDEV (and TDEV), OHDEV and TOTDEV numerators through FFT correlations, with an
// error bound per tau and direct fall-back.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A K-tap stride-m difference z_i = sum_a c_a s_{i+am} (sum c_a = 0), squared and summed over
// i < M = n - Km, expands into
//   sum_a c_a^2 Q[am, am + M) + 2 sum_{a<b} c_a c_b (R((b-a)m) - G_{a,b-a}(m) - G~_{K-b,b-a}(m))
// with Q the squares, R(L) = sum_j s_j s_{j+L} the full autocorrelation, the head
// G_{p,q}(m) = sum_{j<pm} s_j s_{j+qm} and G~ the same on the reversed series (the tail).
// OHDEV is the third difference (-1, 3, -3, 1) of the phase x; MDEV the same of its prefix sums
// P_k = sum_{i<k} x_i, since SP 1065's Mod sigma^2 window sum sum_{i=j}^{j+m-1} (x_{i+2m} -
// 2x_{i+m} + x_i) is P_{j+3m} - 3P_{j+2m} + 3P_{j+m} - P_j.
// The series first loses the line through its end points and a parabola that vanishes there
// (no third difference sees either), so that it starts and ends at 0 and the heads and tails, computed in double by FFT
// rectangles, carry small errors bounded by the local norms they multiply. R spans the whole
// record, where the cancellation is worst, so it is computed in long double (FFTW's fftwl,
// rounding 2^-64), and Q with compensated long double sums. Each tau whose error bound exceeds
// rel_tol of its sum is recomputed directly.
// TOTDEV (SP 1065 TOTVAR): the interior terms are OADEV's numerator (oadevAllSums); the m - 1
// reflected terms at either end, with u_k = x_k - x_0, are (u_{m+c} - 2u_c - u_{m-c})^2,
// c = 1..m-1, which expand into squares, the self-convolution of u and the head G_{1,1} of u.
#include <fftw3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "stat_engine.hpp"
#include "stat_fft.hpp"

namespace allanite::detail {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kEpsL = static_cast<double>(std::numeric_limits<long double>::epsilon());
constexpr double kBoundFactor = 4.0;   // safety factor on the normwise FFT bounds
constexpr std::int64_t kDirectArea = 4096;  // boxes of at most this many products: direct

// Prefix sums of squares, compensated (Kahan) in long double.
std::vector<long double> prefixSquares(const std::vector<double>& v) {
  std::vector<long double> p(v.size() + 1, 0.0L);
  long double s = 0.0L, c = 0.0L;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const long double y = static_cast<long double>(v[i]) * v[i] - c;
    const long double t = s + y;
    c = (t - s) - y;
    s = t;
    p[i + 1] = s;
  }
  return p;
}

// out[u] += sum over j with q j < p u (and j + u < n) of s_j s_{j+u}, for u < u_end, by a
// quadtree over the (j, u) plane: boxes inside the region are one FFT correlation each (error
// bound from the norms of the two stretches), boxes on its edge are split, small ones summed
// directly in long double.
struct HeadTriangle {
  const double* s = nullptr;            // zero-padded far enough for every box
  std::int64_t n = 0;                   // length of the series proper
  const std::vector<long double>* sq = nullptr;  // prefix squares of the padded series
  std::int64_t p = 1, q = 1;
  std::int64_t u_end = 0;
  long double* out = nullptr;
  double* err = nullptr;
  Correlator* corr = nullptr;
  ProgressScope* progress = nullptr;
  bool cancelled = false;

  double norm(std::int64_t from, std::int64_t len) const {
    const auto& P = *sq;
    const auto hi = static_cast<std::size_t>(std::min<std::int64_t>(from + len, static_cast<std::int64_t>(P.size()) - 1));
    const auto lo = static_cast<std::size_t>(std::min<std::int64_t>(from, static_cast<std::int64_t>(hi)));
    return std::sqrt(static_cast<double>(std::max(P[hi] - P[lo], 0.0L)));
  }

  void direct(std::int64_t j0, std::int64_t h, std::int64_t u0, std::int64_t w) {
    for (std::int64_t u = u0; u < u0 + w; ++u) {
      const std::int64_t j_end = std::min({j0 + h, (p * u + q - 1) / q, n - u});
      long double acc = 0.0L;
      for (std::int64_t j = j0; j < j_end; ++j) acc += static_cast<long double>(s[j]) * s[j + u];
      out[u] += acc;
    }
  }

  void box(std::int64_t j0, std::int64_t h, std::int64_t u0, std::int64_t w) {
    if (cancelled || h <= 0 || w <= 0 || j0 >= n || u0 >= n) return;
    if (q * j0 >= p * (u0 + w - 1)) return;  // wholly outside
    if (progress->cancelled()) {
      cancelled = true;
      return;
    }
    const bool inside = q * (j0 + h - 1) < p * u0;
    if (h * w <= kDirectArea) {
      direct(j0, h, u0, w);
      return;
    }
    if (inside) {
      const std::int64_t L = nextPow2(h + w - 1);
      corr->correlateAdd(s + j0, h, s + j0 + u0, h + w - 1, w, L, out + u0);
      const double bound = kEps * std::log2(static_cast<double>(L)) * norm(j0, h) * norm(j0 + u0, h + w - 1);
      for (std::int64_t d = 0; d < w; ++d) err[u0 + d] += bound;
      return;
    }
    if (h >= w) {
      const std::int64_t a = h / 2;
      box(j0, a, u0, w);
      box(j0 + a, h - a, u0, w);
    } else {
      const std::int64_t a = w / 2;
      box(j0, h, u0, a);
      box(j0, h, u0 + a, w - a);
    }
  }
};

// Heads G_{p,q}(m) of `v` for m <= m_max (out[m], err[m]); false when cancelled.
bool headSums(const std::vector<double>& v, std::int64_t p, std::int64_t q, std::int64_t m_max,
              std::vector<long double>& out, std::vector<double>& err, ProgressScope& progress) {
  const auto n = static_cast<std::int64_t>(v.size());
  const std::int64_t u_end = std::min(q * m_max + 1, n);
  const std::int64_t j_end = std::min(n, (p * u_end + q - 1) / q + 1);
  // Boxes read up to j + u + (box size): pad with zeros to twice the reach.
  std::vector<double> padded(static_cast<std::size_t>(2 * (j_end + u_end) + 2), 0.0);
  std::copy(v.begin(), v.end(), padded.begin());
  const std::vector<long double> sq = prefixSquares(padded);
  std::vector<long double> lag(static_cast<std::size_t>(u_end), 0.0L);
  std::vector<double> lag_err(static_cast<std::size_t>(u_end), 0.0);
  Correlator corr(nextPow2(j_end + u_end));
  if (!corr.ok()) throw std::bad_alloc();
  HeadTriangle t;
  t.s = padded.data();
  t.n = n;
  t.sq = &sq;
  t.p = p;
  t.q = q;
  t.u_end = u_end;
  t.out = lag.data();
  t.err = lag_err.data();
  t.corr = &corr;
  t.progress = &progress;
  t.box(0, j_end, 0, u_end);
  if (t.cancelled) return false;
  out.assign(static_cast<std::size_t>(m_max + 1), 0.0L);
  err.assign(static_cast<std::size_t>(m_max + 1), 0.0);
  for (std::int64_t m = 1; m <= m_max; ++m) {
    const std::int64_t u = q * m;
    if (u >= u_end) continue;  // past the series: the head is empty
    out[static_cast<std::size_t>(m)] = lag[static_cast<std::size_t>(u)];
    err[static_cast<std::size_t>(m)] = lag_err[static_cast<std::size_t>(u)];
  }
  return true;
}

// Full autocorrelation R(L), L <= l_max, in long double; its normwise error bound in *bound.
std::vector<long double> autocorrelationLong(const std::vector<double>& v, std::int64_t l_max, double* bound) {
  const auto n = static_cast<std::int64_t>(v.size());
  const std::int64_t L = nextPow2(n + l_max + 1);
  long double* a = fftwl_alloc_real(static_cast<std::size_t>(L));
  fftwl_complex* A = fftwl_alloc_complex(static_cast<std::size_t>(L / 2 + 1));
  if (!a || !A) {
    fftwl_free(a);
    fftwl_free(A);
    throw std::bad_alloc();
  }
  fftwl_plan fwd, inv;
  {
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    fwd = fftwl_plan_dft_r2c_1d(static_cast<int>(L), a, A, FFTW_ESTIMATE);
    inv = fftwl_plan_dft_c2r_1d(static_cast<int>(L), A, a, FFTW_ESTIMATE);
  }
  long double energy = 0.0L;
  for (std::int64_t i = 0; i < L; ++i) a[i] = i < n ? static_cast<long double>(v[i]) : 0.0L;
  for (std::int64_t i = 0; i < n; ++i) energy += a[i] * a[i];
  fftwl_execute(fwd);
  for (std::int64_t k = 0; k <= L / 2; ++k) {
    A[k][0] = A[k][0] * A[k][0] + A[k][1] * A[k][1];
    A[k][1] = 0.0L;
  }
  fftwl_execute(inv);
  std::vector<long double> R(static_cast<std::size_t>(l_max + 1));
  for (std::int64_t d = 0; d <= l_max; ++d) R[static_cast<std::size_t>(d)] = a[d] / static_cast<long double>(L);
  {
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    fftwl_destroy_plan(fwd);
    fftwl_destroy_plan(inv);
  }
  fftwl_free(a);
  fftwl_free(A);
  *bound = kEpsL * std::log2(static_cast<double>(L)) * static_cast<double>(energy);
  return R;
}

// The series less the line through its end points and less the least-squares multiple of the
// parabola i (n - 1 - i) that vanishes at both ends, in long double, rounded to double; the
// largest |value| in *max_abs. A third difference annihilates both. The parabola matters: the
// phase loses its frequency offset (a line) before this, so MDEV's prefix sums carry a
// parabola of size ~ n |offset| / 8 that, left in, inflates every error bound by its square
// and sent most taus of a 1e6-sample white-PM record to the direct fall-back.
std::vector<double> lessEndLine(const std::vector<long double>& s, double* max_abs) {
  const auto n = static_cast<std::int64_t>(s.size());
  std::vector<double> out(s.size());
  const long double a = s.front(), slope = n > 1 ? (s.back() - s.front()) / (n - 1) : 0.0L;
  auto bowl = [n](std::int64_t i) { return static_cast<long double>(i) * static_cast<long double>(n - 1 - i); };
  long double rw = 0.0L, ww = 0.0L;
  for (std::int64_t i = 0; i < n; ++i) {
    const long double w = bowl(i);
    rw += (s[static_cast<std::size_t>(i)] - (a + slope * i)) * w;
    ww += w * w;
  }
  const long double c = ww > 0.0L ? rw / ww : 0.0L;
  double mx = 0.0;
  for (std::int64_t i = 0; i < n; ++i) {
    out[static_cast<std::size_t>(i)] = static_cast<double>(s[static_cast<std::size_t>(i)] - (a + slope * i) - c * bowl(i));
    mx = std::max(mx, std::abs(out[static_cast<std::size_t>(i)]));
  }
  *max_abs = mx;
  return out;
}

// Runs f(0) and, on a second thread when `two`, f(1); exceptions become `failed`.
template <class F>
void runPair(bool two, F&& f, std::atomic<bool>& failed) {
  auto guarded = [&f, &failed](int k) {
    try {
      f(k);
    } catch (...) {
      failed = true;
    }
  };
  if (two) {
    std::thread t(guarded, 1);
    guarded(0);
    t.join();
  } else {
    guarded(0);
    guarded(1);
  }
}

Status cancelledError() { return Error::cancelled(); }
Status memoryError() { return Error::computation("out of memory for the FFT work buffers"); }

// The 4-tap third-difference sums over every m of `sraw` (long double series), for OHDEV (the
// phase) and MDEV (its prefix sums), with their error bounds.
Status thirdDifferenceAllSums(const std::vector<long double>& sraw, std::int64_t m_max, std::vector<long double>& sums,
                              std::vector<double>& bounds, int threads, ProgressScope& progress) {
  constexpr int K = 3;
  constexpr double c[K + 1] = {-1.0, 3.0, -3.0, 1.0};
  double max_abs = 0.0;
  const std::vector<double> s = lessEndLine(sraw, &max_abs);
  const auto n = static_cast<std::int64_t>(s.size());
  std::vector<double> rev(s.rbegin(), s.rend());
  const std::vector<long double> Q = prefixSquares(s);
  // Heads (p, q) of s and tails of the reversed series that the expansion needs.
  struct Need {
    std::int64_t p, q;
  };
  const Need heads[3] = {{1, 1}, {1, 2}, {2, 1}};
  std::vector<long double> H[2][3];
  std::vector<double> He[2][3];
  std::vector<long double> R;
  double errR = 0.0;
  std::atomic<bool> failed{false}, stop{false};
  const int workers = workerCount(threads, static_cast<double>(n) * 100.0);
  runPair(workers >= 2, [&](int side) {
    if (side == 0) R = autocorrelationLong(s, K * m_max, &errR);
    const std::vector<double>& v = side == 0 ? s : rev;
    for (int k = 0; k < 3 && !stop; ++k) {
      if (!headSums(v, heads[k].p, heads[k].q, m_max, H[side][k], He[side][k], progress)) stop = true;
      if (side == 0 && !progress.report(0.1 + 0.25 * (k + 1))) stop = true;
    }
  }, failed);
  if (failed) return memoryError();
  if (stop || progress.cancelled()) return cancelledError();
  auto head = [&](int side, std::int64_t p, std::int64_t q, std::int64_t m, double* e) -> long double {
    if (p == 0) return 0.0L;
    for (int k = 0; k < 3; ++k) {
      if (heads[k].p == p && heads[k].q == q) {
        *e += He[side][k][static_cast<std::size_t>(m)];
        return H[side][k][static_cast<std::size_t>(m)];
      }
    }
    return 0.0L;  // not reached: every (p, q) with p + q <= 3 is listed
  };
  sums.assign(static_cast<std::size_t>(m_max + 1), 0.0L);
  bounds.assign(static_cast<std::size_t>(m_max + 1), 0.0);
  const double tap_sum = 8.0;  // sum |c_a|
  for (std::int64_t m = 1; m <= m_max; ++m) {
    const std::int64_t M = n - K * m;
    if (M <= 0) break;
    long double sq = 0.0L, cross = 0.0L;
    double e = 0.0;
    for (int a = 0; a <= K; ++a) {
      const long double qa = Q[static_cast<std::size_t>(a * m + M)] - Q[static_cast<std::size_t>(a * m)];
      sq += static_cast<long double>(c[a] * c[a]) * qa;
    }
    for (int a = 0; a < K; ++a) {
      for (int b = a + 1; b <= K; ++b) {
        const double w = 2.0 * c[a] * c[b];
        double eh = errR;
        const long double g = R[static_cast<std::size_t>((b - a) * m)] - head(0, a, b - a, m, &eh) - head(1, K - b, b - a, m, &eh);
        cross += static_cast<long double>(w) * g;
        e += std::abs(w) * eh;
      }
    }
    const long double total = sq + cross;
    sums[static_cast<std::size_t>(m)] = total;
    // FFT bounds, the rounding of Q, and the rounding of s to double (each z_i off by at most
    // tap_sum * eps * max|s|: sum z^2 off by 2 sqrt(M S) E + M E^2).
    const double E = tap_sum * kEps * max_abs;
    const double S = std::max(static_cast<double>(total), 0.0);
    bounds[static_cast<std::size_t>(m)] = kBoundFactor * e + 64.0 * kEpsL * 20.0 * static_cast<double>(Q.back()) +
                                          2.0 * std::sqrt(static_cast<double>(M) * S) * E + static_cast<double>(M) * E * E;
  }
  return Ok{};
}

// Recomputes directly the m whose bound exceeds rel_tol of the sum.
Status directWhereNeeded(SumKind kind, std::span<const double> x, std::int64_t m_max, std::vector<long double>& sums,
                         const std::vector<double>& bounds, int threads, double rel_tol, ProgressScope& progress,
                         std::int64_t* direct_count) {
  std::vector<std::int64_t> direct;
  for (std::int64_t m = 1; m <= m_max; ++m) {
    const long double s = sums[static_cast<std::size_t>(m)];
    const double b = bounds[static_cast<std::size_t>(m)];
    if (b == 0.0 && s == 0.0L) continue;
    if (!(s > 0.0L) || b > rel_tol * static_cast<double>(s)) direct.push_back(m);
  }
  if (direct_count) *direct_count = static_cast<std::int64_t>(direct.size());
  if (direct.empty()) return Ok{};
  std::vector<long double> exact;
  Status st = sumsForFactors(kind, x, direct, exact, threads, progress);
  if (!st.ok()) return st;
  for (std::size_t k = 0; k < direct.size(); ++k) sums[static_cast<std::size_t>(direct[k])] = exact[k];
  return Ok{};
}

// One end of TOTVAR: sum over c = 1..m-1 of (u_{m+c} - 2u_c - u_{m-c})^2, u_k = v_k - v_0, for
// every m <= m_max, with error bounds; direct evaluation in long double for one m.
long double totdevEdgeDirect(const std::vector<double>& u, std::int64_t m) {
  long double acc = 0.0L;
  for (std::int64_t c = 1; c < m; ++c) {
    const long double t = static_cast<long double>(u[static_cast<std::size_t>(m + c)]) - 2.0L * u[static_cast<std::size_t>(c)] -
                          u[static_cast<std::size_t>(m - c)];
    acc += t * t;
  }
  return acc;
}

bool totdevEdges(const std::vector<double>& u, std::int64_t m_max, std::vector<long double>& out, std::vector<double>& err,
                 ProgressScope& progress) {
  const std::int64_t l = 2 * m_max + 1;  // u_0 .. u_{2 m_max}
  std::vector<long double> G;
  std::vector<double> Ge;
  if (!headSums(u, 1, 1, m_max, G, Ge, progress)) return false;
  // Self-convolution conv(k) = sum_i u_i u_{k-i}, k < l, as the correlation of u with its reverse.
  std::vector<double> head(u.begin(), u.begin() + l), rhead(head.rbegin(), head.rend());
  std::vector<long double> corr_out(static_cast<std::size_t>(l), 0.0L);
  const std::int64_t L = nextPow2(2 * l);
  {
    Correlator corr(L);
    if (!corr.ok()) throw std::bad_alloc();
    corr.correlateAdd(head.data(), l, rhead.data(), l, l, L, corr_out.data());
  }
  const std::vector<long double> Q = prefixSquares(head);
  double max_u = 0.0;
  for (double e : head) max_u = std::max(max_u, std::abs(e));
  const double conv_err = kEps * std::log2(static_cast<double>(L)) * static_cast<double>(Q.back());
  auto conv = [&](std::int64_t k) { return corr_out[static_cast<std::size_t>(l - 1 - k)]; };
  out.assign(static_cast<std::size_t>(m_max + 1), 0.0L);
  err.assign(static_cast<std::size_t>(m_max + 1), 0.0);
  for (std::int64_t m = 2; m <= m_max; ++m) {
    const auto um = static_cast<long double>(u[static_cast<std::size_t>(m)]);
    const long double sq_a = Q[static_cast<std::size_t>(m)] - Q[1];                  // u_1 .. u_{m-1}
    const long double sq_b = Q[static_cast<std::size_t>(2 * m)] - Q[static_cast<std::size_t>(m + 1)];  // u_{m+1} .. u_{2m-1}
    out[static_cast<std::size_t>(m)] = 5.0L * sq_a + sq_b + 4.0L * conv(m) - (conv(2 * m) - um * um) -
                                       4.0L * G[static_cast<std::size_t>(m)];
    // FFT bounds, the rounding of Q, and the rounding of u = v - v_0 to double (each term off
    // by at most 4 eps max|u|).
    const double E = 4.0 * kEps * max_u;
    const double S = std::max(static_cast<double>(out[static_cast<std::size_t>(m)]), 0.0);
    err[static_cast<std::size_t>(m)] = kBoundFactor * (5.0 * conv_err + 4.0 * Ge[static_cast<std::size_t>(m)]) +
                                       64.0 * kEpsL * static_cast<double>(6.0L * Q[static_cast<std::size_t>(2 * m)]) +
                                       2.0 * std::sqrt(static_cast<double>(m) * S) * E + static_cast<double>(m) * E * E;
  }
  return !progress.cancelled();
}

}  // namespace

Status overlappingAllSums(SumKind kind, std::span<const double> x, std::int64_t m_max, std::vector<long double>& sums,
                          int threads, double rel_tol, ProgressScope& progress, std::int64_t* direct_count) {
  const auto n = static_cast<std::int64_t>(x.size());
  sums.assign(static_cast<std::size_t>(std::max<std::int64_t>(m_max, 0) + 1), 0.0L);
  if (direct_count) *direct_count = 0;
  if (m_max < 1 || n < 4) return Ok{};
  try {
    if (kind == SumKind::Ohdev || kind == SumKind::Mdev) {
      std::vector<long double> s;
      if (kind == SumKind::Ohdev) {
        s.assign(x.begin(), x.end());
      } else {  // prefix sums P_0 = 0 .. P_n
        s.resize(static_cast<std::size_t>(n + 1));
        long double acc = 0.0L;
        s[0] = 0.0L;
        for (std::int64_t i = 0; i < n; ++i) s[static_cast<std::size_t>(i + 1)] = acc += x[i];
      }
      const auto ns = static_cast<std::int64_t>(s.size());
      m_max = std::min(m_max, (ns - 1) / 3);
      std::vector<double> bounds;
      ProgressScope fft = progress.sub(0.0, 0.8);
      Status st = thirdDifferenceAllSums(s, m_max, sums, bounds, threads, fft);
      if (!st.ok()) return st;
      ProgressScope rest = progress.sub(0.8, 0.2);
      return directWhereNeeded(kind, x, m_max, sums, bounds, threads, rel_tol, rest, direct_count);
    }
    if (kind == SumKind::Totdev) {
      m_max = std::min(m_max, (n - 1) / 2);
      // Interior: the OADEV numerator (with its own fall-back).
      std::vector<long double> interior;
      ProgressScope inner = progress.sub(0.0, 0.5);
      std::int64_t inner_direct = 0;
      Status st = oadevAllSums(x, m_max, interior, threads, rel_tol / 4.0, inner, &inner_direct);
      if (!st.ok()) return st;
      std::vector<double> left(static_cast<std::size_t>(n)), right(static_cast<std::size_t>(n));
      for (std::int64_t i = 0; i < n; ++i) {
        left[static_cast<std::size_t>(i)] = x[i] - x[0];
        right[static_cast<std::size_t>(i)] = x[n - 1 - i] - x[n - 1];
      }
      std::vector<long double> el, er;
      std::vector<double> eel, eer;
      bool ok_l = true, ok_r = true;
      std::atomic<bool> failed{false};
      ProgressScope edges = progress.sub(0.5, 0.4);
      const int workers = workerCount(threads, static_cast<double>(n) * 100.0);
      runPair(workers >= 2, [&](int side) {
        if (side == 0) ok_l = totdevEdges(left, m_max, el, eel, edges);
        else ok_r = totdevEdges(right, m_max, er, eer, edges);
      }, failed);
      if (failed) return memoryError();
      if (!ok_l || !ok_r || progress.cancelled()) return cancelledError();
      std::int64_t edge_direct = 0;
      for (std::int64_t m = 1; m <= m_max; ++m) {
        const auto k = static_cast<std::size_t>(m);
        const long double total = interior[k] + el[k] + er[k];
        if (m >= 2 && (eel[k] + eer[k] > rel_tol / 2.0 * static_cast<double>(total) || !(el[k] >= 0.0L) || !(er[k] >= 0.0L))) {
          el[k] = totdevEdgeDirect(left, m);
          er[k] = totdevEdgeDirect(right, m);
          ++edge_direct;
        }
        sums[k] = interior[k] + el[k] + er[k];
      }
      if (direct_count) *direct_count = inner_direct + edge_direct;
      return progress.report(1.0) ? Status{Ok{}} : cancelledError();
    }
    return Error::computation("no all-tau FFT path for this statistic");
  } catch (const std::bad_alloc&) {
    return memoryError();
  }
}

}  // namespace allanite::detail

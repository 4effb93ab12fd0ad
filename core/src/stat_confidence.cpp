// Noise identification, Greenhall-Riley EDF and chi-square bounds.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "allanite/confidence.hpp"
#include "stat_engine.hpp"

namespace allanite {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Greenhall & Riley 2003, eq. 7: the generalised autocovariance kernel of alpha.
double sw(double t, int alpha) {
  const double a = std::abs(t);
  switch (alpha) {
    case 2: return -a;
    case 1: return t == 0.0 ? 0.0 : t * t * std::log(a);
    case 0: return a * a * a;
    case -1: return t == 0.0 ? 0.0 : std::pow(t, 4) * std::log(a);
    case -2: return std::pow(a, 5);
    case -3: return t == 0.0 ? 0.0 : std::pow(t, 6) * std::log(a);
    case -4: return std::pow(a, 7);
    default: return kNaN;
  }
}

// Eq. 8: the kernel after the averaging filter of factor F (F = inf: no averaging).
double sx(double t, double F, int alpha) {
  if (std::isinf(F)) return sw(t, alpha + 2);
  return F * F * (2.0 * sw(t, alpha) - sw(t - 1.0 / F, alpha) - sw(t + 1.0 / F, alpha));
}

// Eq. 9: after the d-th difference, sum_k (-1)^k C(2d, d+k) sx(t + k).
double sz(double t, double F, int alpha, int d) {
  static constexpr double kBinom[4][7] = {{1}, {2, -1, 0, 0}, {6, -4, 1, 0}, {20, -15, 6, -1}};
  double s = kBinom[d][0] * sx(t, F, alpha);
  for (int k = 1; k <= d; ++k) s += kBinom[d][k] * (sx(t - k, F, alpha) + sx(t + k, F, alpha));
  return s;
}

// Eq. 10: the basic sum.
double basicSum(double J, double M, double S, double F, int alpha, int d) {
  const double z0 = sz(0.0, F, alpha, d);
  const double zj = sz(J / S, F, alpha, d);
  double s = z0 * z0 + (1.0 - J / M) * zj * zj;
  for (int j = 1; j < static_cast<int>(J); ++j) {
    const double z = sz(j / S, F, alpha, d);
    s += 2.0 * (1.0 - j / M) * z * z;
  }
  return s;
}

// Tables 1-3 of Greenhall & Riley 2003: rows alpha = 2..-4, columns d = 1..3; {a0, a1}.
struct Pair {
  double a0, a1;
};
constexpr Pair kTable1[7][3] = {  // modified variances
    {{2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}, {22.0 / 25, 2.0 / 3}},
    {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},
    {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},
    {{kNaN, kNaN}, {1.048, 0.534}, {1.180, 0.816}},
    {{kNaN, kNaN}, {1.302, 0.535}, {1.175, 0.777}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.194, 0.703}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.489, 0.702}}};
constexpr Pair kTable2[7][3] = {  // unmodified variances
    {{3.0 / 2, 1.0 / 2}, {35.0 / 18, 1.0}, {231.0 / 100, 3.0 / 2}},
    {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},
    {{2.0 / 3, 1.0 / 6}, {2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}},
    {{kNaN, kNaN}, {0.852, 0.375}, {0.997, 0.617}},
    {{kNaN, kNaN}, {1.079, 0.368}, {1.033, 0.607}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.053, 0.553}},
    {{kNaN, kNaN}, {kNaN, kNaN}, {1.302, 0.535}}};
constexpr Pair kTable3[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};  // alpha = 1, {b0, b1}

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// Sums run in double over blocks of kSumBlock terms, added up in long double: the rounding stays
// at ~1e-13 of the result (a long double per term costs several times as much on x86-64, and these
// loops see every sample at the short taus).
constexpr std::int64_t kSumBlock = 4096;

// Below this many points the lag-1 loops run on the calling thread (a thread costs more).
constexpr std::int64_t kParallelPoints = std::int64_t{1} << 20;

std::int64_t blockCount(std::int64_t n) { return (n + kSumBlock - 1) / kSumBlock; }

// Every loop below works in blocks of kSumBlock terms whose double partial sums are added in
// block order in long double: the blocks may be summed on any number of workers (each into its
// own slot) and the result is the same bit for bit.
double lag1Acf(const double* v, std::int64_t n, int workers) {
  const std::int64_t blocks = blockCount(n);
  std::vector<double> part(static_cast<std::size_t>(2 * blocks));
  detail::forEachRange(workers, blocks, [&](int, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t blk = lo; blk < hi; ++blk) {
      const std::int64_t b = blk * kSumBlock, e = std::min(n, b + kSumBlock);
      double s0 = 0.0, s1 = 0.0;
      std::int64_t i = b;
      for (; i + 2 <= e; i += 2) {
        s0 += v[i];
        s1 += v[i + 1];
      }
      if (i < e) s0 += v[i];
      part[static_cast<std::size_t>(2 * blk)] = s0;
      part[static_cast<std::size_t>(2 * blk + 1)] = s1;
    }
  });
  long double total = 0.0L;
  for (std::int64_t blk = 0; blk < blocks; ++blk)
    total += static_cast<long double>(part[static_cast<std::size_t>(2 * blk)]) + part[static_cast<std::size_t>(2 * blk + 1)];
  const double mean = static_cast<double>(total / static_cast<long double>(n));
  detail::forEachRange(workers, blocks, [&](int, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t blk = lo; blk < hi; ++blk) {
      const std::int64_t b = blk * kSumBlock, e = std::min(n, b + kSumBlock);
      double nb = 0.0, db = 0.0;
      for (std::int64_t i = b; i < e; ++i) {
        const double a = v[i] - mean;
        db += a * a;
        if (i + 1 < n) nb += a * (v[i + 1] - mean);
      }
      part[static_cast<std::size_t>(2 * blk)] = nb;
      part[static_cast<std::size_t>(2 * blk + 1)] = db;
    }
  });
  long double num = 0.0L, den = 0.0L;
  for (std::int64_t blk = 0; blk < blocks; ++blk) {
    num += part[static_cast<std::size_t>(2 * blk)];
    den += part[static_cast<std::size_t>(2 * blk + 1)];
  }
  return den > 0.0L ? static_cast<double>(num / den) : 0.0;
}

// Removes the least-squares polynomial of degree 1 (a line) or 2 (a quadratic) from v, on
// the abscissa scaled to [-1, 1] so that the normal equations stay well conditioned.
void removePolynomial(std::vector<double>& v, int degree, int workers) {
  const auto n = static_cast<std::int64_t>(v.size());
  const int k_terms = degree + 1;
  if (n < k_terms) return;
  long double s[5] = {0, 0, 0, 0, 0}, b[3] = {0, 0, 0};
  const double half = static_cast<double>(n - 1) / 2.0;
  const double inv = 1.0 / std::max(half, 1.0);
  struct Part {
    double sb[5], bb[3];
  };
  const std::int64_t blocks = blockCount(n);
  std::vector<Part> parts(static_cast<std::size_t>(blocks));
  detail::forEachRange(workers, blocks, [&](int, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t k = lo; k < hi; ++k) {
      const std::int64_t blk = k * kSumBlock, e = std::min(n, blk + kSumBlock);
      double sb[5] = {0, 0, 0, 0, 0}, bb[3] = {0, 0, 0};
      for (std::int64_t i = blk; i < e; ++i) {
        const double t = (static_cast<double>(i) - half) * inv, t2 = t * t;
        sb[1] += t;
        sb[2] += t2;
        sb[3] += t2 * t;
        sb[4] += t2 * t2;
        bb[0] += v[static_cast<std::size_t>(i)];
        bb[1] += t * v[static_cast<std::size_t>(i)];
        bb[2] += t2 * v[static_cast<std::size_t>(i)];
      }
      Part& p = parts[static_cast<std::size_t>(k)];
      std::copy(sb, sb + 5, p.sb);
      std::copy(bb, bb + 3, p.bb);
    }
  });
  for (std::int64_t k = 0; k < blocks; ++k) {
    const Part& p = parts[static_cast<std::size_t>(k)];
    s[0] += static_cast<long double>(std::min(n, (k + 1) * kSumBlock) - k * kSumBlock);
    for (int j = 1; j < 5; ++j) s[j] += p.sb[j];
    for (int j = 0; j < 3; ++j) b[j] += p.bb[j];
  }
  long double a[3][4] = {};
  for (int r = 0; r < k_terms; ++r) {
    for (int c = 0; c < k_terms; ++c) a[r][c] = s[r + c];
    a[r][3] = b[r];
  }
  for (int c = 0; c < k_terms; ++c) {
    int piv = c;
    for (int r = c + 1; r < k_terms; ++r)
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    for (int k = 0; k < 4; ++k) std::swap(a[c][k], a[piv][k]);
    if (a[c][c] == 0.0L) return;
    for (int r = 0; r < k_terms; ++r) {
      if (r == c) continue;
      const long double f = a[r][c] / a[c][c];
      for (int k = c; k < 4; ++k) a[r][k] -= f * a[c][k];
    }
  }
  long double coef[3] = {0, 0, 0};
  for (int k = 0; k < k_terms; ++k) coef[k] = a[k][3] / a[k][k];
  const double c0 = static_cast<double>(coef[0]), c1 = static_cast<double>(coef[1]), c2 = static_cast<double>(coef[2]);
  detail::forEachRange(workers, n, [&](int, std::int64_t lo, std::int64_t hi) {
    for (std::int64_t i = lo; i < hi; ++i) {
      const double t = (static_cast<double>(i) - half) * inv;
      v[static_cast<std::size_t>(i)] -= c0 + t * (c1 + t * c2);
    }
  });
}

// v[i] = v[i + 1] - v[i] in place, then the last point dropped; each worker's range ends with
// the value its neighbour overwrites, read before any starts.
void differenceInPlace(std::vector<double>& v, int workers) {
  const auto count = static_cast<std::int64_t>(v.size()) - 1;
  if (count < 1) {
    v.clear();
    return;
  }
  workers = static_cast<int>(std::clamp<std::int64_t>(workers, 1, count));
  std::vector<double> next(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) next[static_cast<std::size_t>(w)] = v[static_cast<std::size_t>(count * (w + 1) / workers)];
  detail::forEachRange(workers, count, [&](int w, std::int64_t lo, std::int64_t hi) {
    if (hi <= lo) return;
    for (std::int64_t i = lo; i + 1 < hi; ++i) v[static_cast<std::size_t>(i)] = v[static_cast<std::size_t>(i) + 1] - v[static_cast<std::size_t>(i)];
    v[static_cast<std::size_t>(hi - 1)] = next[static_cast<std::size_t>(w)] - v[static_cast<std::size_t>(hi - 1)];
  });
  v.pop_back();
}

// Barnes' B1 bias function for N clusters and tau exponent mu of the Allan variance.
double b1Theory(double N, int mu) {
  if (mu == 0) return N * std::log(N) / (2.0 * (N - 1.0) * std::log(2.0));
  return N * (1.0 - std::pow(N, mu)) / (2.0 * (N - 1.0) * (1.0 - std::pow(2.0, mu)));
}

std::optional<NoiseId> noiseIdB1(std::span<const double> x, std::int64_t m, int dmax) {
  const auto n = static_cast<std::int64_t>(x.size());
  const std::int64_t clusters = (n - 1) / m;
  // With 2 or 3 clusters B1 cannot tell the noise types apart (for 2 it is 1 for any noise).
  if (clusters < 4) return std::nullopt;
  // Cluster means (scaled by m tau0, which cancels in the ratios).
  long double mean = 0.0L;
  for (std::int64_t k = 0; k < clusters; ++k) mean += x[(k + 1) * m] - x[k * m];
  mean /= clusters;
  long double var = 0.0L, avar = 0.0L;
  for (std::int64_t k = 0; k < clusters; ++k) {
    const long double yk = static_cast<long double>(x[(k + 1) * m]) - x[k * m];
    var += (yk - mean) * (yk - mean);
    if (k + 1 < clusters) {
      const long double d = static_cast<long double>(x[(k + 2) * m]) - 2.0L * x[(k + 1) * m] + x[k * m];
      avar += d * d;
    }
  }
  var /= (clusters - 1);
  avar /= 2.0L * (clusters - 1);
  if (!(avar > 0.0L)) return std::nullopt;
  NoiseId id;
  id.by_b1 = true;
  id.alpha = alphaFromB1(static_cast<double>(var / avar), clusters, dmax);
  if (id.alpha == 2) {
    // White or flicker PM: R(n) = Mod AVAR / AVAR (1/m for white PM). Without the 3m + 1
    // points R(n) needs, the two cannot be split: unknown (m = 1: both agree, say white).
    id.alpha = 2;
    if (m > 1 && n < 3 * m + 1) return std::nullopt;
    if (m > 1) {
      const std::int64_t mterms = n - 3 * m + 1;
      const long double msum = detail::partialSum(detail::SumKind::Mdev, x.data(), n, m, 0, mterms);
      const long double osum = detail::partialSum(detail::SumKind::Oadev, x.data(), n, m, 0, n - 2 * m);
      const double rn = static_cast<double>((msum / (static_cast<long double>(m) * m * mterms)) / (osum / (n - 2 * m)));
      const double pi = 3.14159265358979323846;
      const double rn_white = 1.0 / static_cast<double>(m);
      const double rn_flicker = (3.0 * std::log(256.0 / 27.0) / (8.0 * pi * pi)) /
                                ((1.038 + 3.0 * std::log(pi * static_cast<double>(m))) / (4.0 * pi * pi));
      if (rn > std::sqrt(rn_white * rn_flicker)) id.alpha = 1;
    }
  }
  id.alpha_estimate = id.alpha;
  return id;
}

}  // namespace

int alphaFromB1(double b1, std::int64_t clusters, int dmax) {
  const double N = static_cast<double>(std::max<std::int64_t>(clusters, 2));
  // Nearest theoretical B1 in log terms (boundaries at geometric means).
  const int mu_max = dmax >= 3 ? 3 : 1;
  int best_mu = -2;
  double best = kInf;
  for (int mu = -2; mu <= mu_max; ++mu) {
    const double t = b1Theory(N, mu);
    const double dist = std::abs(std::log(std::max(b1, 1e-300)) - std::log(t));
    if (t > 0.0 && dist < best) {
      best = dist;
      best_mu = mu;
    }
  }
  return best_mu > -2 ? -best_mu - 1 : 2;
}

int noiseIdMaxDifferences(Statistic stat) {
  return stat == Statistic::Hdev || stat == Statistic::Ohdev ? 3 : 2;
}

std::int64_t noiseIdPoints(std::int64_t n_phase, std::int64_t m, NoiseIdInput input) {
  if (m < 1 || n_phase < 2) return 0;
  return input == NoiseIdInput::Phase ? (n_phase - 1) / m + 1 : (n_phase - 1) / m;
}

std::optional<NoiseId> identifyNoise(std::span<const double> x, std::int64_t m, int dmax,
                                     NoiseIdWorkspace* workspace, NoiseIdInput input, bool detrend) {
  const auto n = static_cast<std::int64_t>(x.size());
  if (m < 1 || n < 3) return std::nullopt;
  dmax = std::clamp(dmax, 1, 3);
  const std::int64_t nd = noiseIdPoints(n, m, input);
  if (nd < kLag1MinPoints) return noiseIdB1(x, m, dmax);
  NoiseIdWorkspace local;
  std::vector<double>& v = workspace ? workspace->buf : local.buf;
  v.resize(static_cast<std::size_t>(nd));
  // Riley & Greenhall 2004 (and NIST SP 1065 5.6): phase data are decimated by m and lose a
  // quadratic (frequency offset and drift); frequency data are averaged over m and lose a line
  // (drift). The frequency average is the phase difference over m (the 1/(m tau0) scale does
  // not change an autocorrelation).
  const int workers = nd >= kParallelPoints ? detail::workerCount(workspace ? workspace->threads : 1, static_cast<double>(nd)) : 1;
  detail::forEachRange(workers, nd, [&](int, std::int64_t lo, std::int64_t hi) {
    if (input == NoiseIdInput::Phase) {
      for (std::int64_t i = lo; i < hi; ++i) v[i] = x[i * m];
    } else {
      for (std::int64_t i = lo; i < hi; ++i) v[i] = x[(i + 1) * m] - x[i * m];
    }
  });
  if (detrend) removePolynomial(v, input == NoiseIdInput::Phase ? 2 : 1, workers);
  // Difference until delta = r1/(1+r1) < 0.25 (or dmax differences); p = -2(delta + d), and
  // alpha = p + 2 for phase data, p for frequency data.
  const int phase_add = input == NoiseIdInput::Phase ? 2 : 0;
  NoiseId id;
  for (int d = 0;; ++d) {
    const double r1 = lag1Acf(v.data(), static_cast<std::int64_t>(v.size()), workers);
    const double rho = r1 / (1.0 + r1);
    if (rho < 0.25 || d >= dmax || v.size() < 4) {
      id.d = d;
      id.rho = rho;
      id.alpha_estimate = -2.0 * (rho + d) + phase_add;
      id.alpha = static_cast<int>(-std::lround(2.0 * rho)) - 2 * d + phase_add;
      break;
    }
    differenceInPlace(v, workers);
  }
  id.alpha = std::clamp(id.alpha, 2 - 2 * dmax, 2);
  return id;
}

double edfGreenhallRiley(int alpha, int d, std::int64_t m_int, std::int64_t n_phase, bool overlapping,
                         bool modified) {
  if (d < 1 || d > 3 || alpha > 2 || alpha < -4 || alpha + 2 * d <= 1 || m_int < 1) return kNaN;
  const double m = static_cast<double>(m_int);
  const double N = static_cast<double>(n_phase);
  const double F = modified ? 1.0 : m;       // filter factor
  const double S = overlapping ? m : 1.0;    // stride factor
  const double L = m / F + m * d;            // filter length in phase samples
  if (N < L) return kNaN;
  const double M = 1.0 + std::floor(S * (N - L) / m);
  const double J = std::min(M, (d + 1) * S);
  constexpr double kJmax = 100.0;
  const double r = M / S;
  const int row = 2 - alpha;
  double inv = kNaN;
  if (modified) {  // case 1
    if (J <= kJmax) {
      inv = basicSum(J, M, S, 1.0, alpha, d) / (std::pow(sz(0.0, 1.0, alpha, d), 2) * M);
    } else if (r > d + 1) {
      const Pair p = kTable1[row][d - 1];
      inv = (p.a0 - p.a1 / r) / r;
    } else {
      const double mp = kJmax / r;
      inv = basicSum(kJmax, kJmax, mp, 1.0, alpha, d) / (std::pow(sz(0.0, 1.0, alpha, d), 2) * kJmax);
    }
  } else if (alpha <= 0) {  // case 2
    if (J <= kJmax) {
      const double mp = m * (d + 1) <= kJmax ? m : kInf;
      inv = basicSum(J, M, S, mp, alpha, d) / (std::pow(sz(0.0, mp, alpha, d), 2) * M);
    } else if (r > d + 1) {
      const Pair p = kTable2[row][d - 1];
      inv = (p.a0 - p.a1 / r) / r;
    } else {
      const double mp = kJmax / r;
      inv = basicSum(kJmax, kJmax, mp, kInf, alpha, d) / (std::pow(sz(0.0, kInf, alpha, d), 2) * kJmax);
    }
  } else if (alpha == 1) {  // case 3
    const Pair b = kTable3[d - 1];
    const double bl = b.a0 + b.a1 * std::log(m);
    if (J <= kJmax) {
      inv = basicSum(J, M, S, m, 1, d) / (std::pow(sz(0.0, m, 1, d), 2) * M);
    } else if (r > d + 1) {
      const Pair p = kTable2[row][d - 1];
      inv = (p.a0 - p.a1 / r) / (bl * bl * r);
    } else {
      const double mp = kJmax / r;
      inv = basicSum(kJmax, kJmax, mp, mp, 1, d) / (bl * bl * kJmax);
    }
  } else {  // case 4, alpha = 2, unmodified
    const double K = std::ceil(r);
    if (K > d) {
      const double a0 = binomial(4 * d, 2 * d) / std::pow(binomial(2 * d, d), 2);
      const double a1 = d / 2.0;
      inv = (a0 - a1 / r) / M;
    } else {
      // Few terms: the exact basic sum (eq. 10) with the full filter.
      inv = basicSum(J, M, S, m, alpha, d) / (std::pow(sz(0.0, m, alpha, d), 2) * M);
    }
  }
  if (!(inv > 0.0) || !std::isfinite(inv)) return kNaN;
  return 1.0 / inv;
}

double edfTotdev(int alpha, std::int64_t m, std::int64_t n_phase) {
  if (m < 1 || n_phase < 3) return kNaN;
  // At m = 1 TOTVAR is the overlapping AVAR (no reflected term is used), so it has its EDF;
  // elsewhere it has at least that many degrees of freedom.
  const double oadev_edf = edfGreenhallRiley(std::clamp(alpha, -2, 2), 2, m, n_phase, true, false);
  if (m == 1) return oadev_edf;
  const double t_over_tau = static_cast<double>(n_phase - 1) / static_cast<double>(m);
  double table = kNaN;
  switch (alpha) {
    case 0: table = 1.50 * t_over_tau; break;
    case -1: table = 1.17 * t_over_tau - 0.22; break;
    case -2: table = 0.93 * t_over_tau - 0.36; break;
    default: return oadev_edf;
  }
  return std::isfinite(oadev_edf) ? std::max(table, oadev_edf) : table;
}

double edfFor(Statistic stat, int alpha, std::int64_t m, std::int64_t n) {
  switch (stat) {
    case Statistic::Adev: return edfGreenhallRiley(alpha, 2, m, n, false, false);
    case Statistic::Oadev: return edfGreenhallRiley(alpha, 2, m, n, true, false);
    case Statistic::Mdev:
    case Statistic::Tdev: return edfGreenhallRiley(alpha, 2, m, n, true, true);
    case Statistic::Hdev: return edfGreenhallRiley(alpha, 3, m, n, false, false);
    case Statistic::Ohdev: return edfGreenhallRiley(alpha, 3, m, n, true, false);
    case Statistic::Totdev: return edfTotdev(alpha, m, n);
  }
  return kNaN;
}

DevInterval chiSquareInterval(double dev, double edf, double level) {
  if (!(edf > 0.0) || !std::isfinite(edf) || !(level > 0.0 && level < 1.0) || !std::isfinite(dev))
    return {kNaN, kNaN};
  try {
    const boost::math::chi_squared_distribution<double> chi2(edf);
    const double p = (1.0 - level) / 2.0;
    const double q_lo = boost::math::quantile(chi2, p);
    const double q_hi = boost::math::quantile(chi2, 1.0 - p);
    return {dev * std::sqrt(edf / q_hi), q_lo > 0.0 ? dev * std::sqrt(edf / q_lo) : kInf};
  } catch (const std::exception&) {
    return {kNaN, kNaN};
  }
}

double chiSquarePValue(double chi2, int dof) {
  if (dof <= 0) return 1.0;
  if (!(chi2 < std::numeric_limits<double>::max())) return 0.0;
  if (chi2 > dof + 60.0 * std::sqrt(2.0 * dof) + 200.0) return 0.0;  // far in the tail (and boost's series gives up)
  try {
    return boost::math::gamma_q(0.5 * dof, 0.5 * chi2);
  } catch (const std::exception&) {
    return chi2 > dof ? 0.0 : 1.0;
  }
}

}  // namespace allanite

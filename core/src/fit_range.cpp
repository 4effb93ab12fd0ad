// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/fit_range.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "allanite/text_format.hpp"

namespace allanite {
namespace {

bool usable(const DevPoint& p) { return std::isfinite(p.tau) && p.tau > 0.0 && std::isfinite(p.dev) && p.dev > 0.0; }

double edfOf(const DevPoint& p) {
  if (std::isfinite(p.edf) && p.edf > 0.0) return p.edf;
  return p.n > 0 ? static_cast<double>(p.n) : 1.0;
}

}  // namespace

FitRange detectFitRange(std::span<const DevPoint> curve, const FitRangeOptions& options) {
  FitRange out;
  std::vector<DevPoint> pts;
  for (const auto& p : curve)
    if (usable(p)) pts.push_back(p);
  std::sort(pts.begin(), pts.end(), [](const DevPoint& a, const DevPoint& b) { return a.tau < b.tau; });
  auto countOutside = [&](const FitRange& r) {
    int c = 0;
    for (const auto& p : curve)
      if (!usable(p) || p.tau < r.tau_min || p.tau > r.tau_max) ++c;
    return c;
  };
  if (options.tau_min || options.tau_max) {
    out.automatic = false;
    if (options.tau_min) out.tau_min = *options.tau_min;
    if (options.tau_max) out.tau_max = *options.tau_max;
    out.reason = "set by the user";
    out.points_left_out = countOutside(out);
    return out;
  }
  if (pts.size() < 6) {
    out.reason = "too few points to judge the short-tau end: every point is used";
    return out;
  }
  const double tau0 = pts.front().m > 0 ? pts.front().tau / static_cast<double>(pts.front().m) : pts.front().tau;
  const std::size_t n = pts.size();
  std::vector<double> lt(n), lh(n), sd(n);
  for (std::size_t i = 0; i < n; ++i) {
    lt[i] = std::log(pts[i].tau);
    lh[i] = std::log(pts[i].dev) + 0.5 * lt[i];  // log of sigma sqrt(tau): flat for white noise
    sd[i] = std::sqrt(0.5 / edfOf(pts[i]));     // sd of log sigma (chi-square marginal)
  }
  // 1. The first flat decade: weighted least-squares slope of log(sigma sqrt(tau)) over [tau_a, 10 tau_a].
  std::size_t start = n;
  double plateau = 0.0;
  for (std::size_t a = 0; a < n && pts[a].tau <= options.max_cut_tau0 * tau0 * 1.0000001; ++a) {
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    std::size_t b = a;
    for (; b < n && pts[b].tau <= 10.0 * pts[a].tau * 1.0000001; ++b) {
      const double w = 1.0 / (sd[b] * sd[b]);
      sw += w;
      sx += w * lt[b];
      sy += w * lh[b];
      sxx += w * lt[b] * lt[b];
      sxy += w * lt[b] * lh[b];
    }
    if (b - a < 4 || pts[b - 1].tau < 5.0 * pts[a].tau) break;  // the curve ends before a decade
    const double det = sw * sxx - sx * sx;
    if (!(det > 0.0)) continue;
    const double slope = (sw * sxy - sx * sy) / det;
    // Neighbouring estimates are correlated: the slope's sd is taken as if the decade held only
    // its end points' information, sqrt(sd_a^2 + sd_b^2) / ln 10 (conservative).
    const double u = std::sqrt(sd[a] * sd[a] + sd[b - 1] * sd[b - 1]) / std::log(10.0);
    if (std::abs(slope) <= options.flat_tolerance + options.sigmas * u) {
      start = a;
      plateau = sy / sw;
      break;
    }
  }
  if (start == n) {
    out.reason = "no flat white-noise decade (slope -1/2) within " + formatNumber(options.max_cut_tau0 * tau0, 3) +
                 " s: every point is used";
    return out;
  }
  // 2. The plateau level from the upper half of that decade (a gradual bend, e.g. a first-order
  //    filter's 1/tau deficit, still pulls the lower half down); walk down from there while the
  //    points stay on it.
  std::size_t upper = start;
  while (upper + 1 < n && pts[upper].tau < std::sqrt(10.0) * pts[start].tau) ++upper;
  {
    double sw = 0.0, sy = 0.0;
    for (std::size_t b = upper; b < n && pts[b].tau <= 10.0 * pts[start].tau * 1.0000001; ++b) {
      const double w = 1.0 / (sd[b] * sd[b]);
      sw += w;
      sy += w * lh[b];
    }
    if (sw > 0.0) plateau = sy / sw;
  }
  std::size_t cut = upper;
  while (cut > 0) {
    const std::size_t i = cut - 1;
    if (lh[i] < plateau - options.level_tolerance - options.sigmas * sd[i]) break;
    cut = i;
  }
  if (cut == 0) {
    out.reason = "the short-tau end follows the white-noise level (slope -1/2) or lies above it: every point is used";
    return out;
  }
  const double first_slope = n > 1 ? (std::log(pts[1].dev) - std::log(pts[0].dev)) / (lt[1] - lt[0]) : 0.0;
  out.tau_min = pts[cut].tau;
  out.reason = "band-limited short-tau end (the sensor's filter): slope " + formatNumber(first_slope, 2) +
               " at tau0 instead of -1/2, below the white level by " +
               formatNumber(100.0 * (1.0 - std::exp(lh[0] - plateau)), 2) + " %; points below " +
               formatNumber(out.tau_min, 3) + " s are left out";
  out.points_left_out = countOutside(out);
  return out;
}

std::optional<double> estimateLsb(std::span<const double> samples, std::size_t max_samples) {
  constexpr std::size_t kMaxLevels = 4096;
  const std::size_t n = std::min(samples.size(), max_samples);
  // The distinct levels in an open-addressing set of bit patterns (+0 and -0 as one, as ==
  // counts them), given up at the first level past kMaxLevels: a sensor's noise has far more
  // levels than that or few, and sorting every sample only to count them cost more than the rest
  // of the axis's record.
  constexpr std::size_t kSlots = 4 * kMaxLevels;  // a power of two, at most 1/4 full
  constexpr std::uint64_t kEmpty = 0x7FF8000000000001ULL;  // a NaN: never a finite sample's bits
  thread_local std::vector<std::uint64_t> table;
  table.assign(kSlots, kEmpty);
  std::vector<double> v;
  v.reserve(kMaxLevels + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = samples[i];
    if (!std::isfinite(x)) continue;
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x == 0.0 ? 0.0 : x);
    std::size_t slot = static_cast<std::size_t>((bits * 0x9E3779B97F4A7C15ULL) >> 50);  // top 14 bits
    while (table[slot] != kEmpty && table[slot] != bits) slot = (slot + 1) & (kSlots - 1);
    if (table[slot] == bits) continue;
    table[slot] = bits;
    v.push_back(x == 0.0 ? 0.0 : x);
    if (v.size() > kMaxLevels) return std::nullopt;
  }
  static_assert(kSlots == std::size_t{1} << 14);
  std::sort(v.begin(), v.end());
  if (v.size() < 2) return std::nullopt;
  double step = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < v.size(); ++i) step = std::min(step, v[i] - v[i - 1]);
  const double scale = std::max(std::abs(v.front()), std::abs(v.back()));
  if (!(step > 1e-12 * scale)) return std::nullopt;
  // Every level must be a whole number of steps from the lowest (printed decimals may round
  // each level by a little: allow 10 % of a step), then the step is refined by least squares.
  double skk = 0.0, skd = 0.0;
  for (double x : v) {
    const double d = x - v.front();
    const double k = std::nearbyint(d / step);
    if (std::abs(d - k * step) > 0.1 * step) return std::nullopt;
    skk += k * k;
    skd += k * d;
  }
  return skk > 0.0 ? skd / skk : step;
}

QuantisationCheck checkQuantisation(double lsb, double tau0, std::span<const DevPoint> curve, double fitted_n,
                                    double fitted_q) {
  QuantisationCheck c;
  if (!(lsb > 0.0) || !(tau0 > 0.0)) return c;
  c.lsb = lsb;
  c.n_floor = lsb * std::sqrt(tau0 / 12.0);
  c.q_seed = lsb * tau0 / std::sqrt(12.0);
  const DevPoint* first = nullptr;
  for (const auto& p : curve)
    if (usable(p) && (!first || p.tau < first->tau)) first = &p;
  if (!first) return c;
  // For white samples the overlapping deviation at m = 1 equals the samples' SD.
  c.noise_lsb = first->dev / lsb;
  c.coarse = c.noise_lsb < 0.5;
  if (c.coarse)
    c.note = "the noise spans only " + formatNumber(c.noise_lsb, 2) + " LSB (" + formatNumber(lsb, 4) +
             "): the rounding error is not white and the short-tau end is dominated by quantisation";
  if (fitted_n > 0.0 && fitted_n < 0.95 * c.n_floor)
    c.note += std::string(c.note.empty() ? "" : "; ") + "N = " + formatNumber(fitted_n, 4) +
              " lies below the quantisation floor " + formatNumber(c.n_floor, 4) + " of the LSB";
  if (fitted_q > 3.0 * c.q_seed && c.q_seed > 0.0)
    c.note += std::string(c.note.empty() ? "" : "; ") + "Q = " + formatNumber(fitted_q, 4) +
              " is more than 3x what the LSB explains (" + formatNumber(c.q_seed, 4) + ")";
  return c;
}

}  // namespace allanite

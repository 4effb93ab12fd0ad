// Robust Allan variance and the per-tau Gaussianity flag.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Why two steps. An M-estimator on the Allan differences (the Haar coefficients) resists a
// fraction of contaminated differences below its breakdown point (beta / c^2 = 0.156 at
// c = 2.5), but a difference at averaging factor m spans 2m samples: with 5 % of the samples
// replaced by outliers, most differences are contaminated from m = 4 on and the contamination
// looks Gaussian at long tau. So outliers of the sample increments (beyond reject_k robust SD
// of their running median, spikes.hpp) are first replaced by that median; the M-estimator
// then handles what is left per tau (heavy-tailed noise, moderate outliers). On Gaussian data
// the first step replaces next to nothing (2 * Phi(-5) = 5.7e-7 of the samples).
//
// The interval. For the mean of squares (the classic estimator) the relative variance of
// avar is 2 / EDF (Greenhall & Riley 2003). For the M-estimator the delta method gives a
// relative variance 4 Var(chi) / (E[Z chi'(Z)])^2 per independent term, chi(z) = min(z^2, c^2),
// against 2 for the mean of squares; the correlation between overlapping differences enters
// both through the same factor n / EDF (exactly for z^2, and at most that for chi, whose
// Hermite expansion starts at order 2 too). So the robust EDF is EDF * (E[Z chi'])^2 / (2
// Var(chi)), both moments taken from the standardised differences themselves (not the
// Gaussian values: heavy tails raise Var(chi) and widen the interval). Below 30 classic
// degrees of freedom the sample moments are too noisy and the Gaussian efficiency is used.
#include "allanite/robust_allan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <utility>
#include <vector>

#include "allanite/confidence.hpp"
#include "allanite/spikes.hpp"
#include "allanite/text_format.hpp"
#include "stat_engine.hpp"

namespace allanite {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct HuberMoments {
  double beta = 0.0;   // E[min(Z^2, c^2)]
  double eff = 0.0;    // Gaussian efficiency
};

HuberMoments huberMoments(double c) {
  const double phi = std::exp(-0.5 * c * c) / std::sqrt(2.0 * std::acos(-1.0));
  const double inside = std::erf(c / std::sqrt(2.0));         // P(|Z| < c)
  const double outside = 1.0 - inside;
  const double z2 = inside - 2.0 * c * phi;                   // E[Z^2; |Z| < c]
  const double z4 = 3.0 * z2 - 2.0 * c * c * c * phi;         // E[Z^4; |Z| < c]
  HuberMoments h;
  h.beta = z2 + c * c * outside;
  const double m2 = z4 + c * c * c * c * outside;
  const double d = 2.0 * z2;
  h.eff = d * d / (2.0 * (m2 - h.beta * h.beta));
  return h;
}

// Allan differences d_k = x[k+2m] - 2x[k+m] + x[k], k = 0, stride, ..., squared into d2.
void squaredDifferences(std::span<const double> x, std::int64_t m, std::int64_t stride, std::vector<double>& d2) {
  const auto np = static_cast<std::int64_t>(x.size());
  d2.clear();
  for (std::int64_t k = 0; k + 2 * m < np; k += stride) {
    const double d = x[static_cast<std::size_t>(k + 2 * m)] - 2.0 * x[static_cast<std::size_t>(k + m)] +
                     x[static_cast<std::size_t>(k)];
    d2.push_back(d * d);
  }
}

// The Huber scale^2 of the differences: t = 1/s^2 solves mean(min(d2 t, c^2)) = beta. f(t) is
// concave and nondecreasing, so Newton's method lands left of the root after one step and then
// climbs to it monotonically.
struct ScaleFit {
  double s2 = 0.0;
  double ratio = kNaN;   // (E[Z chi'])^2 / (2 Var(chi)) at the solution
};

ScaleFit huberScale(const std::vector<double>& d2, double c, double beta) {
  ScaleFit out;
  const double n = static_cast<double>(d2.size());
  if (d2.empty()) return out;
  double mean = 0.0;
  for (double v : d2) mean += v;
  mean /= n;
  if (!(mean > 0.0)) return out;
  const double c2 = c * c;
  double t = 1.0 / mean;
  for (int it = 0; it < 100; ++it) {
    double s1 = 0.0, s2 = 0.0;
    for (double v : d2) {
      const double u = v * t;
      const bool in = u < c2;
      s1 += in ? u : c2;
      s2 += in ? v : 0.0;
    }
    const double f = s1 / n - beta;
    if (s2 <= 0.0) {  // every difference clipped: t is far too large
      t *= 0.01;
      continue;
    }
    const double step = f / (s2 / n);
    t -= step;
    if (std::abs(step) <= 1e-13 * t) break;
  }
  out.s2 = 1.0 / t;
  double m1 = 0.0, m2 = 0.0, dz = 0.0;
  for (double v : d2) {
    const double u = v * t;
    const double chi = std::min(u, c2);
    m1 += chi;
    m2 += chi * chi;
    dz += u < c2 ? 2.0 * u : 0.0;
  }
  m1 /= n;
  const double var = m2 / n - m1 * m1;
  dz /= n;
  if (var > 0.0) out.ratio = dz * dz / (2.0 * var);
  return out;
}

// Replaces outlying increments of the phase by their running median and re-integrates. The
// replacement biases the white part of the Allan variance in a way that depends on m: the
// median of the w = 2h + 1 values around increment i has variance eps sigma_w^2,
// eps = pi / (2 w), and covariance sigma_w^2 / w with each neighbour (its influence function,
// sign(x) / (2 phi(0))), while the clean increment it stands for was independent of them. Per
// replaced increment the difference d = S_B - S_A of two m-sums then changes its mean square by
// sigma_w^2 (eps - 1 + 2 g / w), g = (neighbours in the same m-block) - (neighbours in the other
// one), averaged over positions (whiteCorrection). `lost_white` is f sigma_w^2, f the replaced
// fraction, sigma_w = 1.4826 MAD / sqrt(2) of the differences of the cleaned increments (white
// noise dominates them); avar(m) gets lost_white * whiteCorrection(m, h) / (m tau0^2) back.
struct Rejection {
  std::int64_t samples = 0;
  double lost_white = 0.0;
};

Rejection rejectOutlyingIncrements(std::vector<double>& x, const RobustOptions& robust) {
  Rejection out;
  if (robust.reject_k <= 0.0 || x.size() < 4) return out;
  std::vector<double> inc(x.size() - 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) inc[i] = x[i + 1] - x[i];
  SpikeOptions so;
  so.k = robust.reject_k;
  so.half_window = robust.half_window;
  const SignalShape shape = scanSignal(inc, so);
  if (shape.spikes.empty()) return out;
  for (const SpikeSample& s : shape.spikes) inc[static_cast<std::size_t>(s.index)] = s.median;
  long double acc = 0.0L;
  x[0] = 0.0;
  for (std::size_t i = 0; i < inc.size(); ++i) {
    acc += inc[i];
    x[i + 1] = static_cast<double>(acc);
  }
  out.samples = static_cast<std::int64_t>(shape.spikes.size());
  std::vector<double> dd(inc.size() - 1);
  for (std::size_t i = 0; i + 1 < inc.size(); ++i) dd[i] = inc[i + 1] - inc[i];
  auto mid = dd.begin() + static_cast<std::ptrdiff_t>(dd.size() / 2);
  std::nth_element(dd.begin(), mid, dd.end());
  const double center = *mid;
  for (double& v : dd) v = std::abs(v - center);
  std::nth_element(dd.begin(), mid, dd.end());
  const double sw = kMadToSd * *mid / std::sqrt(2.0);
  const double f = static_cast<double>(out.samples) / static_cast<double>(inc.size());
  out.lost_white = f * sw * sw;
  return out;
}

// 1 - eps - 2 g(m) / w of the comment above; g in closed form once m >= h (then only the next
// block is within reach): g = 2h - 1.5 h (h + 1) / m.
double whiteCorrection(std::int64_t m, int h) {
  const double w = 2.0 * h + 1.0, eps = std::acos(-1.0) / (2.0 * w);
  double g = 0.0;
  if (m >= h) {
    g = 2.0 * h - 1.5 * h * (h + 1.0) / static_cast<double>(m);
  } else {
    std::int64_t sum = 0;
    for (std::int64_t p = 0; p < m; ++p) {  // block A = [0, m), block B = [m, 2m); B is A mirrored
      for (std::int64_t j = p - h; j <= p + h; ++j) {
        if (j == p) continue;
        if (j >= 0 && j < m) ++sum;
        else if (j >= m && j < 2 * m) --sum;
      }
    }
    g = static_cast<double>(sum) / static_cast<double>(m);
  }
  return 1.0 - eps - 2.0 * g / w;
}

bool isAllan(Statistic stat) { return stat == Statistic::Adev || stat == Statistic::Oadev; }

}  // namespace

double huberGaussianEfficiency(double c) { return huberMoments(c).eff; }

Result<RobustCurve> computeRobustAllan(std::span<const double> samples, DataKind kind, double tau0,
                                       const StatOptions& options, const RobustOptions& robust,
                                       const ProgressFn& progress) {
  if (!isAllan(options.stat))
    return Error::usage("the robust estimator is defined for adev and oadev only");
  if (!std::isfinite(robust.huber_c) || robust.huber_c < 1.0 || robust.huber_c > 10.0)
    return Error::usage("the robust clip c must be in [1, 10]");
  if (!(tau0 > 0.0) || !std::isfinite(tau0)) return Error::usage("tau0 must be positive");
  for (double v : samples)
    if (!std::isfinite(v)) return Error::number("the series has a non-finite sample");

  std::vector<double> x;
  detail::buildPhase(samples, kind, tau0, x);
  RobustCurve curve;
  curve.stat = options.stat;
  const Rejection rejection = rejectOutlyingIncrements(x, robust);
  curve.rejected_samples = rejection.samples;
  if (!reportProgress(progress, 0.1)) return Error::cancelled();

  // The grid, the noise identification and the classic EDF come from the classic estimator on
  // the cleaned series (its increments, read as increments, rebuild the same phase).
  std::vector<double> inc(x.size() > 0 ? x.size() - 1 : 0);
  for (std::size_t i = 0; i < inc.size(); ++i) inc[i] = x[i + 1] - x[i];
  auto classic = computeStatistic(inc, DataKind::Increment, tau0, options, [&](double f) {
    return reportProgress(progress, 0.1 + 0.4 * f);
  });
  if (!classic) return classic.error();
  curve.warnings.clear();
  if (curve.rejected_samples > 0)
    curve.warnings.push_back(std::to_string(curve.rejected_samples) + " sample(s) beyond " +
                             formatNumber(robust.reject_k, 6) + " robust SD of the running median were replaced by it");

  const HuberMoments hm = huberMoments(robust.huber_c);
  const bool intervals = options.ci_level > 0.0 && options.ci_level < 1.0;
  std::vector<double> d2;
  d2.reserve(x.size());
  curve.points = std::move(*classic);
  for (std::size_t p = 0; p < curve.points.size(); ++p) {
    DevPoint& pt = curve.points[p];
    const std::int64_t stride = options.stat == Statistic::Adev ? pt.m : 1;
    squaredDifferences(x, pt.m, stride, d2);
    const ScaleFit fit = huberScale(d2, robust.huber_c, hm.beta);
    const double tau = static_cast<double>(pt.m) * tau0;
    const double avar = fit.s2 / (2.0 * tau * tau);
    const double back = rejection.lost_white * whiteCorrection(pt.m, robust.half_window) /
                        (static_cast<double>(pt.m) * tau0 * tau0);
    pt.dev = std::sqrt(std::max(avar + back, 0.25 * avar));
    pt.non_gaussian = false;
    if (intervals && std::isfinite(pt.edf) && pt.edf > 0.0) {
      double ratio = pt.edf >= 30.0 && std::isfinite(fit.ratio) ? fit.ratio : hm.eff;
      ratio = std::clamp(ratio, 0.05, 1.5);
      pt.edf *= ratio;
      const DevInterval ci = chiSquareInterval(pt.dev, pt.edf, options.ci_level);
      pt.dev_lo = ci.lo;
      pt.dev_hi = ci.hi;
    } else {
      pt.dev_lo = pt.dev_hi = kNaN;
    }
    if (!reportProgress(progress, 0.5 + 0.5 * static_cast<double>(p + 1) / static_cast<double>(curve.points.size())))
      return Error::cancelled();
  }
  return curve;
}

std::int64_t flagNonGaussianPoints(std::span<const double> samples, DataKind kind, double tau0, Statistic stat,
                                   std::vector<DevPoint>& points, int threads) {
  if (!isAllan(stat) || points.empty()) return 0;
  // An uninitialised (huge-page) buffer: a vector's resize would zero every page first.
  detail::HugeBuffer phase(static_cast<std::size_t>(std::max<std::int64_t>(phasePointCount(kind, static_cast<std::int64_t>(samples.size())), 0)));
  if (!phase.ok()) throw std::bad_alloc();
  detail::buildPhaseInto(samples, kind, tau0, phase.span(), nullptr, threads);
  return flagNonGaussianPointsOfPhase(std::as_const(phase).span(), stat, points, threads);
}

namespace {

// Sums of d^2 and d^4 of the Allan differences d = x[k+2m] - 2 x[k+m] + x[k], k = 0, stride,
// ... (k + 2m < n), for G factors at once: each factor's sums are added in squaredDifferences'
// order (the same bits as one factor alone), the G independent chains hide the adds' latency.
struct DifferenceMoments {
  double s2 = 0.0, s4 = 0.0;
  std::int64_t count = 0;
};

template <int G>
void differenceMoments(const double* p, std::int64_t n, const std::int64_t* ms, std::int64_t stride,
                       DifferenceMoments* out) {
  std::int64_t counts[G];
  std::int64_t common = std::numeric_limits<std::int64_t>::max();
  for (int g = 0; g < G; ++g) {
    counts[g] = n - 2 * ms[g] > 0 ? (n - 2 * ms[g] + stride - 1) / stride : 0;
    common = std::min(common, counts[g]);
  }
  double s2[G], s4[G];
  for (int g = 0; g < G; ++g) s2[g] = s4[g] = 0.0;
  for (std::int64_t j = 0; j < common; ++j) {
    const double* q = p + j * stride;
    for (int g = 0; g < G; ++g) {
      const double d = q[2 * ms[g]] - 2.0 * q[ms[g]] + q[0];
      const double v = d * d;
      s2[g] += v;
      s4[g] += v * v;
    }
  }
  for (int g = 0; g < G; ++g) {
    for (std::int64_t j = common; j < counts[g]; ++j) {
      const double* q = p + j * stride;
      const double d = q[2 * ms[g]] - 2.0 * q[ms[g]] + q[0];
      const double v = d * d;
      s2[g] += v;
      s4[g] += v * v;
    }
    out[g] = {s2[g], s4[g], counts[g]};
  }
}

}  // namespace

std::int64_t flagNonGaussianPointsOfPhase(std::span<const double> x, Statistic stat, std::vector<DevPoint>& points,
                                          int threads) {
  if (!isAllan(stat) || points.empty()) return 0;
  // Long grids ("all") are checked at about 200 log-spaced points; the others take the flag of
  // the nearest checked one. Long series use at most ~2^18 differences per point.
  const std::size_t np = points.size();
  const std::size_t checks = std::min<std::size_t>(np, 200);
  std::vector<std::size_t> checked;
  for (std::size_t j = 0; j < checks; ++j) {
    const double f = checks == 1 ? 0.0 : static_cast<double>(j) / static_cast<double>(checks - 1);
    const auto idx = static_cast<std::size_t>(std::llround(std::pow(static_cast<double>(np), f) - 1.0));
    const std::size_t i = std::min(idx, np - 1);
    if (checked.empty() || i > checked.back()) checked.push_back(i);
  }
  const auto n_phase = static_cast<std::int64_t>(x.size());
  // The checked points with differences, in groups of up to four of one stride (a strided walk
  // over the whole phase for each group).
  struct Check {
    std::size_t point;
    std::int64_t stride;
  };
  std::vector<std::vector<Check>> groups;
  for (const std::size_t i : checked) {
    const std::int64_t terms = n_phase - 2 * points[i].m;
    if (terms <= 0) continue;
    std::int64_t stride = stat == Statistic::Adev ? points[i].m : 1;
    stride = std::max(stride, terms / (std::int64_t{1} << 18));
    if (groups.empty() || groups.back().size() == 4 || groups.back().front().stride != stride) groups.emplace_back();
    groups.back().push_back({i, stride});
  }
  std::vector<char> flag(np, 0);
  // The workers take every workers-th group; the flags are the same for any count.
  const int workers = n_phase >= (std::int64_t{1} << 20) && !groups.empty()
                          ? std::min<int>(detail::workerCount(threads, static_cast<double>(x.size())), static_cast<int>(groups.size()))
                          : 1;
  detail::forEachRange(workers, workers, [&](int w, std::int64_t, std::int64_t) {
    for (std::size_t c = static_cast<std::size_t>(w); c < groups.size(); c += static_cast<std::size_t>(workers)) {
      const std::vector<Check>& group = groups[c];
      std::int64_t ms[4];
      DifferenceMoments moments[4];
      for (std::size_t g = 0; g < group.size(); ++g) ms[g] = points[group[g].point].m;
      const std::int64_t stride = group.front().stride;
      switch (group.size()) {
        case 4: differenceMoments<4>(x.data(), n_phase, ms, stride, moments); break;
        case 3: differenceMoments<3>(x.data(), n_phase, ms, stride, moments); break;
        case 2: differenceMoments<2>(x.data(), n_phase, ms, stride, moments); break;
        default: differenceMoments<1>(x.data(), n_phase, ms, stride, moments); break;
      }
      for (std::size_t g = 0; g < group.size(); ++g) {
        const std::size_t i = group[g].point;
        const DevPoint& pt = points[i];
        const auto [s2, s4, count] = moments[g];
        const double n = static_cast<double>(count);
        if (count < 8 || !(s2 > 0.0)) continue;
        const double kurt = n * s4 / (s2 * s2) - 3.0;
        // Effective number of independent differences: the EDF when known, else one per 2m.
        const std::int64_t terms = n_phase - 2 * pt.m;
        double eff_n = std::isfinite(pt.edf) && pt.edf > 0.0 ? pt.edf
                                                             : static_cast<double>(terms) / static_cast<double>(2 * pt.m);
        eff_n = std::min(eff_n, n);
        flag[i] = kurt > kurtosisThreshold(static_cast<std::int64_t>(std::max(1.0, eff_n))) ? 1 : 0;
      }
    }
  });
  std::int64_t count = 0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < np; ++i) {
    auto dist = [i](std::size_t j) { return j > i ? j - i : i - j; };
    while (c + 1 < checked.size() && dist(checked[c + 1]) <= dist(checked[c])) ++c;
    points[i].non_gaussian = flag[checked[c]] != 0;
    count += points[i].non_gaussian;
  }
  return count;
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/bias.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "allanite/simulate.hpp"
#include "allanite/text_format.hpp"
#include "model_error.hpp"

namespace allanite {
namespace {

constexpr double kFlickerFactor = 2.0 * std::numbers::ln2 / std::numbers::pi;
using Params = std::array<double, kNumFitParams>;

// The model's parameters in the fit's covariance order (the sinusoid is left out: see
// sinusoidNote).
Params paramsOf(const NoiseModel& m) {
  Params p{};
  for (int j = 0; j < kNumTerms; ++j) p[static_cast<std::size_t>(j)] = m.enabled[static_cast<std::size_t>(j)] ? m.coef[static_cast<std::size_t>(j)] : 0.0;
  const std::vector<GaussMarkov> gms = m.markovTerms();
  for (std::size_t j = 0; j < gms.size() && j < static_cast<std::size_t>(kMaxMarkov); ++j) {
    p[static_cast<std::size_t>(markovSigmaParam(static_cast<int>(j)))] = gms[j].sigma;
    p[static_cast<std::size_t>(markovTimeParam(static_cast<int>(j)))] = gms[j].correlation;
  }
  return p;
}

// The model of `gm` Gauss-Markov terms from parameters in the fit's order.
NoiseModel modelOf(const Params& p, int gm) {
  NoiseModel m = makeNoiseModel(p[0], p[1], p[2], p[3], p[4]);
  for (int j = 0; j < gm; ++j) {
    const GaussMarkov g{p[static_cast<std::size_t>(markovSigmaParam(j))], p[static_cast<std::size_t>(markovTimeParam(j))]};
    if (j == 0) m.gauss_markov = g;
    else m.more_markov.push_back(g);
  }
  return m;
}

Status validateModel(const NoiseModel& m) {
  for (int j = 0; j < kNumTerms; ++j) {
    const double c = m.coef[static_cast<std::size_t>(j)];
    if (m.enabled[static_cast<std::size_t>(j)] && (!std::isfinite(c) || c < 0.0))
      return detail::modelError(ErrorCode::Usage, "noise coefficients must be finite and non-negative");
  }
  if (m.markovTerms().size() > static_cast<std::size_t>(kMaxMarkov))
    return detail::modelError(ErrorCode::Usage, "at most " + std::to_string(kMaxMarkov) + " Gauss-Markov terms");
  for (const GaussMarkov& g : m.markovTerms())
    if (!std::isfinite(g.sigma) || g.sigma < 0.0 || !std::isfinite(g.correlation) || g.correlation <= 0.0)
      return detail::modelError(ErrorCode::Usage, "the Gauss-Markov term needs sigma >= 0 and T > 0");
  return Ok{};
}

bool anyMarkov(const NoiseModel& m) {
  for (const GaussMarkov& g : m.markovTerms())
    if (g.sigma > 0.0) return true;
  return false;
}

struct Minimum {
  bool found = false;
  double tau = std::numeric_limits<double>::infinity();
  double var = 0.0;
};

constexpr double kTauLo = 1e-9, kTauHi = 1e12;

// The interior minimum of sigma^2(tau): log grid, then golden section in log tau.
Minimum minimumOf(const NoiseModel& m) {
  Minimum out;
  const Params p = paramsOf(m);
  const bool gm = anyMarkov(m);
  const bool rising = p[3] > 0.0 || p[4] > 0.0 || gm;
  const bool falling = p[0] > 0.0 || p[1] > 0.0 || gm;
  out.var = kFlickerFactor * p[2] * p[2];  // the floor as tau grows without rising terms
  if (!rising || !falling) {
    if (!falling && rising) out.tau = 0.0;
    return out;
  }
  constexpr int kGrid = 421;
  const double llo = std::log(kTauLo), lhi = std::log(kTauHi);
  auto f = [&](double lt) { return m.avar(std::exp(lt)); };
  int best = 0;
  double best_v = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kGrid; ++k) {
    const double v = f(llo + (lhi - llo) * k / (kGrid - 1));
    if (v < best_v) {
      best_v = v;
      best = k;
    }
  }
  if (best == 0 || best == kGrid - 1) return out;
  double a = llo + (lhi - llo) * (best - 1) / (kGrid - 1), b = llo + (lhi - llo) * (best + 1) / (kGrid - 1);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 120 && b - a > 1e-13; ++it) {
    if (f1 < f2) {
      b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = f(x1);
    } else {
      a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = f(x2);
    }
  }
  out.found = true;
  out.tau = std::exp(0.5 * (a + b));
  out.var = m.avar(out.tau);
  return out;
}

bool isClosedForm(const NoiseModel& m) {
  const Params p = paramsOf(m);
  const bool gm = anyMarkov(m);
  return p[1] > 0.0 && p[3] > 0.0 && p[0] == 0.0 && p[4] == 0.0 && !gm;
}

}  // namespace

Result<BiasAccuracy> biasAccuracy(const NoiseModel& model, const Eigen::Matrix<double, kNumFitParams, kNumFitParams>* covariance) {
  auto st = validateModel(model);
  if (!st.ok()) return st.error();
  BiasAccuracy out;
  const Params p = paramsOf(model);
  const int gm = static_cast<int>(model.markovTerms().size());
  if (isClosedForm(model)) {
    // Rudyk eq. 11.
    out.closed_form = true;
    out.has_minimum = true;
    out.tau_opt = std::numbers::sqrt3 * p[1] / p[3];
    out.var_min = 2.0 * p[1] * p[3] / std::numbers::sqrt3 + kFlickerFactor * p[2] * p[2];
  } else {
    const Minimum mn = minimumOf(model);
    out.has_minimum = mn.found;
    out.tau_opt = mn.tau;
    out.var_min = mn.var;
  }
  out.sigma_min = std::sqrt(out.var_min);
  if (covariance) {
    // Gradients of (tau_opt, var_min) by central differences, then J C J^T.
    Eigen::Matrix<double, 2, kNumFitParams> J = Eigen::Matrix<double, 2, kNumFitParams>::Zero();
    for (int j = 0; j < kNumFitParams; ++j) {
      if (!((*covariance)(j, j) > 0.0) || p[static_cast<std::size_t>(j)] <= 0.0) continue;
      if (j >= markovSigmaParam(gm)) continue;  // no such Gauss-Markov term (or the sinusoid)
      if (out.closed_form && (j == 1 || j == 2 || j == 3)) {
        const double N = p[1], B = p[2], K = p[3];
        if (j == 1) J.col(j) << std::numbers::sqrt3 / K, 2.0 * K / std::numbers::sqrt3;
        if (j == 2) J.col(j) << 0.0, 2.0 * kFlickerFactor * B;
        if (j == 3) J.col(j) << -std::numbers::sqrt3 * N / (K * K), 2.0 * N / std::numbers::sqrt3;
        continue;
      }
      const double h = 1e-4 * p[static_cast<std::size_t>(j)];
      Params up = p, dn = p;
      up[static_cast<std::size_t>(j)] += h;
      dn[static_cast<std::size_t>(j)] -= h;
      const Minimum a = minimumOf(modelOf(up, gm)), b = minimumOf(modelOf(dn, gm));
      if (out.has_minimum && a.found && b.found) J(0, j) = (a.tau - b.tau) / (2.0 * h);
      J(1, j) = (a.var - b.var) / (2.0 * h);
    }
    const Eigen::Matrix2d C = J * (*covariance) * J.transpose();
    out.tau_opt_sigma = out.has_minimum ? std::sqrt(std::max(0.0, C(0, 0))) : 0.0;
    out.var_min_sigma = std::sqrt(std::max(0.0, C(1, 1)));
    out.sigma_min_sigma = out.sigma_min > 0.0 ? out.var_min_sigma / (2.0 * out.sigma_min) : 0.0;
    // Positive quantities: +/- 2 sigma on the log scale (delta method), never below zero.
    auto logInterval = [](double v, double sd, double& lo, double& hi) {
      if (!(v > 0.0) || !std::isfinite(v)) return;
      const double s = std::isfinite(sd) ? sd / v : 0.0;
      lo = v * std::exp(-2.0 * s);
      hi = v * std::exp(2.0 * s);
    };
    if (out.has_minimum) logInterval(out.tau_opt, out.tau_opt_sigma, out.tau_opt_lo, out.tau_opt_hi);
    logInterval(out.var_min, out.var_min_sigma, out.var_min_lo, out.var_min_hi);
    logInterval(out.sigma_min, out.sigma_min_sigma, out.sigma_min_lo, out.sigma_min_hi);
  }
  if (!out.has_minimum) {
    const bool rising = p[3] > 0.0 || p[4] > 0.0 || anyMarkov(model);
    out.reason = rising ? "no falling term (Q, N or Gauss-Markov): the model rises from the shortest tau"
                        : "no rising term (K, R or Gauss-Markov): the model keeps falling, sigma_min is only the "
                          "floor it approaches (a lower bound)";
  }
  return out;
}

Result<BiasAccuracy> biasAccuracy(const FitResult& fit) {
  auto r = biasAccuracy(fit.model, &fit.covariance);
  if (!r.ok()) return r;
  const Coefficient& K = fit.coefficient(Term::K);
  if (!r->has_minimum && K.requested && !K.identified && K.upper_bound > 0.0) {
    NoiseModel bound = fit.model;
    bound.set(Term::K, K.upper_bound);
    const Minimum mn = minimumOf(bound);
    if (mn.found) {
      r->tau_opt_lower_bound = mn.tau;  // a larger K can only shorten tau_opt
      r->reason += "; K < " + formatNumber(K.upper_bound, 3) + " gives tau_opt > " + formatNumber(mn.tau, 3) + " s";
    }
  }
  r->floor = fit.floor;
  r->minimum_in_data = r->has_minimum && r->tau_opt >= fit.tau_first && r->tau_opt <= fit.tau_last;
  if (fit.floor.found) {
    // Without a minimum sigma_min is a lower bound: it agrees when it does not exceed the floor.
    const double v = r->sigma_min;
    r->agrees_with_floor = r->has_minimum ? (v >= fit.floor.dev_lo && v <= fit.floor.dev_hi) : v <= fit.floor.dev_hi;
    const std::string empirical = "the data's own minimum sigma = " + formatNumber(fit.floor.dev, 3) + " [" +
                                  formatNumber(fit.floor.dev_lo, 3) + ", " + formatNumber(fit.floor.dev_hi, 3) +
                                  "] (95 %) at tau = " + formatNumber(fit.floor.tau, 3) + " s is the empirical answer";
    if (!r->minimum_in_data)
      r->note = (r->has_minimum ? "the model's minimum (tau_opt = " + formatNumber(r->tau_opt, 3) +
                                      " s) lies outside the fitted data (" + formatNumber(fit.tau_first, 3) + "-" +
                                      formatNumber(fit.tau_last, 3) + " s): "
                                : "the model has no minimum within the data: ") +
                empirical;
    else if (!r->agrees_with_floor)
      r->note = "sigma_min = " + formatNumber(r->sigma_min, 3) + " lies outside the 95 % interval of the measured floor; " +
                empirical;
  }
  if (const auto& sin = fit.model.sinusoid; sin && sin->amplitude > 0.0 && sin->frequency > 0.0) {
    // tau_opt and sigma_min are those of the noise: a sinusoid's Allan variance has nulls at
    // tau = k/f, which are no optimum to average to, and its envelope (A / (pi f tau))^2 bounds
    // what it adds at tau_opt.
    std::string said = "the sinusoid (A = " + formatNumber(sin->amplitude, 3) + ", f = " + formatNumber(sin->frequency, 4) +
                       " Hz) is left out of tau_opt and sigma_min";
    if (r->has_minimum && r->tau_opt > 0.0 && r->var_min > 0.0) {
      const double env = sin->amplitude / (std::numbers::pi * sin->frequency * r->tau_opt);
      said += ": at tau_opt it adds at most (A / (pi f tau_opt))^2 = " + formatNumber(env * env, 3) + ", " +
              formatNumber(100.0 * env * env / r->var_min, 2) + " % of sigma^2_min";
    } else {
      said += ": its Allan variance falls as (A / (pi f tau))^2 beyond tau = 1/f = " + formatNumber(1.0 / sin->frequency, 3) + " s";
    }
    r->note += (r->note.empty() ? "" : "; ") + said;
  }
  return r;
}

Result<AveragingTime> averagingTimeFor(const NoiseModel& model, double epsilon) {
  if (!std::isfinite(epsilon) || epsilon <= 0.0)
    return detail::modelError(ErrorCode::Usage, "the target accuracy must be a positive number");
  auto acc = biasAccuracy(model);
  if (!acc.ok()) return acc.error();
  AveragingTime out;
  out.floor_sigma = acc->sigma_min;
  const double target = epsilon * epsilon;
  if (acc->var_min > target) return out;  // unreachable: the floor is sigma_min
  // Without a minimum the floor is only approached: reachable when strictly above it.
  if (!acc->has_minimum && acc->var_min == target && acc->tau_opt != 0.0) return out;
  out.reachable = true;
  const double hi = acc->has_minimum ? acc->tau_opt : kTauHi;
  if (model.avar(kTauLo) <= target || acc->tau_opt == 0.0) {
    out.tau = 0.0;  // any averaging time will do
    return out;
  }
  // sigma^2 decreases on (0, tau_opt]: bisection in log tau for the first crossing.
  double a = std::log(kTauLo), b = std::log(hi);
  if (model.avar(hi) > target) {
    out.reachable = false;  // numerically at the floor
    return out;
  }
  for (int it = 0; it < 200 && b - a > 1e-14 * std::max(1.0, std::abs(b)); ++it) {
    const double mid = 0.5 * (a + b);
    if (model.avar(std::exp(mid)) <= target)
      b = mid;
    else
      a = mid;
  }
  out.tau = std::exp(b);
  return out;
}

Result<std::vector<MonteCarloPoint>> monteCarloBiasVariance(const NoiseModel& model, const MonteCarloOptions& options,
                                                            const ProgressFn& progress) {
  auto st = validateModel(model);
  if (!st.ok()) return st.error();
  if (options.realisations < 2) return detail::modelError(ErrorCode::Usage, "at least 2 realisations are needed");
  if (!std::isfinite(options.tau0) || options.tau0 <= 0.0)
    return detail::modelError(ErrorCode::Usage, "tau0 must be a positive number");
  if (options.taus.empty()) return detail::modelError(ErrorCode::Usage, "no averaging time given");
  std::vector<MonteCarloPoint> out;
  std::int64_t max_m = 1;
  for (double tau : options.taus) {
    if (!std::isfinite(tau) || tau <= 0.0) return detail::modelError(ErrorCode::Usage, "averaging times must be positive");
    MonteCarloPoint p;
    p.m = std::max<std::int64_t>(1, std::llround(tau / options.tau0));
    if (p.m > (std::int64_t{1} << 27)) return detail::modelError(ErrorCode::Usage, "an averaging time needs too many samples");
    p.tau = static_cast<double>(p.m) * options.tau0;
    p.model_avar = model.avar(p.tau);
    max_m = std::max(max_m, p.m);
    out.push_back(p);
  }
  SimulationSpec spec;
  spec.rate_hz = 1.0 / options.tau0;
  spec.duration_s = static_cast<double>(max_m) * options.tau0;
  if (max_m < 2) spec.duration_s = 2.0 * options.tau0;
  AxisNoise noise;
  const Params p = paramsOf(model);
  noise.Q = p[0]; noise.N = p[1]; noise.B = p[2]; noise.K = p[3]; noise.R = p[4];
  noise.gauss_markov = model.gauss_markov;
  noise.more_markov = model.more_markov;
  spec.noise = {noise};
  std::vector<double> sum2(out.size(), 0.0), sum4(out.size(), 0.0);
  std::vector<std::size_t> order(out.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return out[a].m < out[b].m; });
  for (int r = 0; r < options.realisations; ++r) {
    if (!reportProgress(progress, static_cast<double>(r) / options.realisations))
      return detail::modelError(ErrorCode::Cancelled, "Monte Carlo cancelled");
    spec.seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(r);
    auto run = simulateRun(spec);
    if (!run.ok()) return run.error();
    const auto& x = run->axes.front().data;
    // One pass of running sums serves every m (order sorts the points by m).
    double s = 0.0;
    std::int64_t i = 0;
    for (std::size_t k : order) {
      for (; i < out[k].m; ++i) s += x[static_cast<std::size_t>(i)];
      const double e = s / static_cast<double>(out[k].m);  // the true bias is 0
      sum2[k] += e * e;
      sum4[k] += e * e * e * e;
    }
  }
  const double R = options.realisations;
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].variance = sum2[k] / R;
    const double var_of_sq = std::max(0.0, sum4[k] / R - out[k].variance * out[k].variance);
    out[k].variance_sigma = std::sqrt(var_of_sq / R);
  }
  if (!reportProgress(progress, 1.0)) return detail::modelError(ErrorCode::Cancelled, "Monte Carlo cancelled");
  return out;
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/simulate.hpp"

#include <fftw3.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <atomic>
#include <mutex>
#include <numbers>
#include <thread>

#include "model_error.hpp"
#include "stat_engine.hpp"
#include "simulate_kasdin.hpp"

namespace allanite {
namespace detail {
namespace {
// Plans are made and destroyed under the FFTW planner lock shared with the statistics engine
// (stat_engine.hpp): the planner is not thread-safe, fftw_execute is.

// The smallest 2^a 3^b 5^c 7^d >= n (FFTW is fast on 7-smooth sizes).
std::size_t smoothSize(std::size_t n) {
  std::size_t best = std::bit_ceil(n);
  for (std::size_t p7 = 1; p7 < best; p7 *= 7)
    for (std::size_t p5 = p7; p5 < best; p5 *= 5)
      for (std::size_t p3 = p5; p3 < best; p3 *= 3) {
        std::size_t v = p3;
        while (v < n) v *= 2;
        best = std::min(best, v);
      }
  return best;
}
}  // namespace

KasdinConvolver::~KasdinConvolver() { release(); }

void KasdinConvolver::release() {
  std::lock_guard lock(fftwPlannerMutex());
  if (forward_) fftw_destroy_plan(static_cast<fftw_plan>(forward_));
  if (backward_) fftw_destroy_plan(static_cast<fftw_plan>(backward_));
  fftw_free(real_);
  fftw_free(spec_);
  fftw_free(filter_);
  forward_ = backward_ = nullptr;
  real_ = nullptr;
  spec_ = filter_ = nullptr;
  n_ = fft_size_ = 0;
}

void KasdinConvolver::prepare(double alpha, std::size_t n) {
  if (n == n_ && alpha == alpha_ && forward_) return;
  const std::size_t size = smoothSize(std::max<std::size_t>(2 * n - 1, 16));
  if (size != fft_size_) {
    release();
    std::lock_guard lock(fftwPlannerMutex());
    fft_size_ = size;
    real_ = fftw_alloc_real(size);
    spec_ = fftw_alloc_complex(size / 2 + 1);
    filter_ = fftw_alloc_complex(size / 2 + 1);
    forward_ = fftw_plan_dft_r2c_1d(static_cast<int>(size), real_, static_cast<fftw_complex*>(spec_), FFTW_ESTIMATE);
    backward_ = fftw_plan_dft_c2r_1d(static_cast<int>(size), static_cast<fftw_complex*>(spec_), real_, FFTW_ESTIMATE);
  }
  n_ = n;
  alpha_ = alpha;
  // Kasdin (1995) eq. 116: h_0 = 1, h_k = h_{k-1} (alpha/2 + k - 1) / k.
  double h = 1.0;
  real_[0] = 1.0;
  for (std::size_t k = 1; k < n; ++k) {
    h *= (0.5 * alpha + static_cast<double>(k) - 1.0) / static_cast<double>(k);
    real_[k] = h;
  }
  std::fill(real_ + n, real_ + fft_size_, 0.0);
  fftw_execute(static_cast<fftw_plan>(forward_));
  auto* f = static_cast<fftw_complex*>(filter_);
  const auto* s = static_cast<fftw_complex*>(spec_);
  const double scale = 1.0 / static_cast<double>(fft_size_);
  for (std::size_t i = 0; i < fft_size_ / 2 + 1; ++i) {
    f[i][0] = s[i][0] * scale;
    f[i][1] = s[i][1] * scale;
  }
}

void KasdinConvolver::apply(double alpha, std::span<double> inout) {
  if (inout.empty() || alpha == 0.0) return;
  prepare(alpha, inout.size());
  std::copy(inout.begin(), inout.end(), real_);
  std::fill(real_ + inout.size(), real_ + fft_size_, 0.0);
  fftw_execute(static_cast<fftw_plan>(forward_));
  auto* s = static_cast<fftw_complex*>(spec_);
  const auto* f = static_cast<const fftw_complex*>(filter_);
  for (std::size_t i = 0; i < fft_size_ / 2 + 1; ++i) {
    const double re = s[i][0] * f[i][0] - s[i][1] * f[i][1];
    const double im = s[i][0] * f[i][1] + s[i][1] * f[i][0];
    s[i][0] = re;
    s[i][1] = im;
  }
  fftw_execute(static_cast<fftw_plan>(backward_));
  std::copy(real_, real_ + inout.size(), inout.begin());
}

}  // namespace detail

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Independent streams per axis and per noise component, so that switching one term on or
// off leaves the realisations of the others unchanged.
enum Stream : std::uint64_t { kWhite = 1, kFlicker = 2, kWalk = 3, kQuant = 4, kMarkov = 5, kSine = 6,
                              kMoreMarkov = 16, kFlickerSum = 64 };
std::uint64_t streamId(std::size_t axis, Stream s) { return (static_cast<std::uint64_t>(axis) << 8) | s; }

bool validNoise(const AxisNoise& n) {
  for (double v : {n.Q, n.N, n.B, n.K, n.R})
    if (!std::isfinite(v) || v < 0.0) return false;
  if (!std::isfinite(n.offset)) return false;
  auto badMarkov = [](const GaussMarkov& g) {
    return !std::isfinite(g.sigma) || g.sigma < 0.0 || !std::isfinite(g.correlation) || g.correlation <= 0.0;
  };
  if (n.gauss_markov && badMarkov(*n.gauss_markov)) return false;
  if (n.more_markov.size() > 32) return false;
  for (const auto& g : n.more_markov)
    if (badMarkov(g)) return false;
  if (n.sinusoid && (!std::isfinite(n.sinusoid->amplitude) || n.sinusoid->amplitude < 0.0 ||
                     !std::isfinite(n.sinusoid->frequency) || n.sinusoid->frequency < 0.0))
    return false;
  for (double v : {n.sensor.lowpass_hz, n.sensor.lsb})
    if (!std::isfinite(v) || v < 0.0) return false;
  return true;
}

// Adds a first-order Gauss-Markov process (exact AR(1) discretisation, stationary start).
void addMarkov(const GaussMarkov& gm, double tau0, NormalGenerator& g, std::vector<double>& out) {
  if (!(gm.sigma > 0.0)) return;
  const double a = std::exp(-tau0 / gm.correlation);
  const double drive = gm.sigma * std::sqrt(std::max(0.0, 1.0 - a * a));
  double x = gm.sigma * g.next();
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (k > 0) x = a * x + drive * g.next();
    out[k] += x;
  }
}

// Flicker as a sum of Gauss-Markov processes with correlation times three per decade from tau0
// to 10 T. A GM of variance s^2 has PSD 2 s^2 T / (1 + (2 pi f T)^2); summed over T_k = T_0 r^k
// this approaches s^2 / (2 f ln r) (integral over log T), so s^2 = B^2 ln r / pi gives B^2/(2 pi f).
void addFlickerSum(double B, double tau0, std::uint64_t seed, std::size_t axis_index, std::vector<double>& out) {
  const double r = std::pow(10.0, 1.0 / 3.0);
  const double s = B * std::sqrt(std::log(r) / std::numbers::pi);
  const double t_max = 10.0 * tau0 * static_cast<double>(out.size());
  int k = 0;
  for (double t = tau0; t <= t_max * 1.0001; t *= r, ++k) {
    NormalGenerator g(seed, streamId(axis_index, kFlickerSum) + (static_cast<std::uint64_t>(k) << 16));
    addMarkov(GaussMarkov{s, t}, tau0, g, out);
  }
}

// Work buffers shared by all axes of all runs of one call.
struct Workspace {
  std::vector<double> noise;
  detail::KasdinConvolver kasdin;
};

// `go_on` is asked between the noise components (each well under 100 ms for 10^6 samples);
// false stops the axis early (the caller then reports Cancelled).
template <class GoOn>
void simulateAxis(const AxisNoise& p, double tau0, std::uint64_t seed, std::size_t axis_index,
                  std::vector<double>& out, Workspace& ws, GoOn&& go_on) {
  const std::size_t n = out.size();
  for (std::size_t k = 0; k < n; ++k) out[k] = p.offset + p.R * tau0 * static_cast<double>(k);
  auto& w = ws.noise;
  w.resize(n + 1);
  if (p.N > 0.0) {  // white rate noise, two-sided PSD N^2
    NormalGenerator g(seed, streamId(axis_index, kWhite));
    const double s = p.N / std::sqrt(tau0);
    for (std::size_t k = 0; k < n; ++k) out[k] += s * g.next();
  }
  if (!go_on()) return;
  if (p.Q > 0.0) {  // white phase noise of sd Q: AVAR 3 Q^2 / tau^2
    NormalGenerator g(seed, streamId(axis_index, kQuant));
    g.fill(w);
    const double s = p.Q / tau0;
    for (std::size_t k = 0; k < n; ++k) out[k] += s * (w[k + 1] - w[k]);
  }
  if (!go_on()) return;
  if (p.K > 0.0) {  // random walk, PSD K^2/(2 pi f)^2
    NormalGenerator g(seed, streamId(axis_index, kWalk));
    const double s = p.K * std::sqrt(tau0);
    double acc = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      acc += s * g.next();
      out[k] += acc;
    }
  }
  if (!go_on()) return;
  if (p.B > 0.0 && p.flicker == FlickerGenerator::MarkovSum) {
    addFlickerSum(p.B, tau0, seed, axis_index, out);
  } else if (p.B > 0.0) {  // flicker, PSD B^2/(2 pi f): Kasdin's filter with alpha = 1 on N(0, B^2)
    NormalGenerator g(seed, streamId(axis_index, kFlicker));
    std::span<double> f(w.data(), n);
    g.fill(f);
    ws.kasdin.apply(1.0, f);
    for (std::size_t k = 0; k < n; ++k) out[k] += p.B * f[k];
  }
  if (!go_on()) return;
  if (p.gauss_markov && p.gauss_markov->sigma > 0.0) {
    NormalGenerator g(seed, streamId(axis_index, kMarkov));
    addMarkov(*p.gauss_markov, tau0, g, out);
  }
  for (std::size_t j = 0; j < p.more_markov.size(); ++j) {
    if (!go_on()) return;
    NormalGenerator g(seed, streamId(axis_index, kMoreMarkov) + (static_cast<std::uint64_t>(j) << 16));
    addMarkov(p.more_markov[j], tau0, g, out);
  }
  if (!go_on()) return;
  if (p.sensor.lowpass_hz > 0.0) {
    // y_k = y_{k-1} + b (x_k - y_{k-1}): the matched-pole first-order low-pass, unit DC gain,
    // started at the first sample so that the bias causes no transient.
    const double b = -std::expm1(-2.0 * std::numbers::pi * p.sensor.lowpass_hz * tau0);
    double y = out.empty() ? 0.0 : out[0];
    for (std::size_t k = 0; k < n; ++k) {
      y += b * (out[k] - y);
      out[k] = y;
    }
  }
  if (p.sinusoid && p.sinusoid->amplitude > 0.0) {
    NormalGenerator g(seed, streamId(axis_index, kSine));
    const double u = g.next(), v = g.next();
    const double phase = std::atan2(v, u);  // uniform on (-pi, pi]
    const double w = 2.0 * std::numbers::pi * p.sinusoid->frequency * tau0;
    for (std::size_t k = 0; k < n; ++k) out[k] += p.sinusoid->amplitude * std::sin(w * static_cast<double>(k) + phase);
  }
  if (p.sensor.lsb > 0.0) {
    const double q = p.sensor.lsb;
    for (std::size_t k = 0; k < n; ++k) out[k] = q * std::nearbyint(out[k] / q);
  }
}

Status validateSpec(const SimulationSpec& spec) {
  if (!std::isfinite(spec.rate_hz) || spec.rate_hz <= 0.0)
    return detail::modelError(ErrorCode::Usage, "the sample rate must be a positive number");
  if (!std::isfinite(spec.duration_s) || spec.duration_s <= 0.0)
    return detail::modelError(ErrorCode::Usage, "the duration must be a positive number");
  if (spec.axes.empty()) return detail::modelError(ErrorCode::Usage, "at least one axis is needed");
  if (spec.noise.size() != 1 && spec.noise.size() != spec.axes.size())
    return detail::modelError(ErrorCode::Usage, "give the noise for one axis (all alike) or for each axis");
  for (const auto& n : spec.noise)
    if (!validNoise(n))
      return detail::modelError(ErrorCode::Usage,
                                "noise coefficients must be finite and non-negative (Markov time > 0)");
  const double samples = std::floor(spec.duration_s * spec.rate_hz + 1e-9);
  if (samples < 2.0) return detail::modelError(ErrorCode::Usage, "the log would have fewer than 2 samples");
  if (samples > 2147483648.0)
    return detail::modelError(ErrorCode::Usage, "the log would exceed 2^31 samples per axis");
  return Ok{};
}

std::size_t sampleCount(const SimulationSpec& spec) {
  return static_cast<std::size_t>(std::floor(spec.duration_s * spec.rate_hz + 1e-9));
}

// Simulates every axis of every run; axes are spread over two threads (each with its own
// work buffers). Progress is reported from the calling thread only.
Result<Session> simulateAll(std::string name, std::span<const SimulationSpec> runs, const ProgressFn& progress) {
  for (const auto& spec : runs) {
    auto st = validateSpec(spec);
    if (!st.ok()) return st.error();
  }
  Session session;
  session.name = std::move(name);
  struct Job {
    std::size_t run, axis;
  };
  std::vector<Job> jobs;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const auto& spec = runs[r];
    Run run;
    run.name = spec.run_name;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      Axis axis;
      axis.name = spec.axes[a];
      axis.unit = spec.unit;
      axis.tau0 = 1.0 / spec.rate_hz;
      axis.kind = DataKind::Rate;
      run.axes.push_back(std::move(axis));
      jobs.push_back({r, a});
    }
    session.runs.push_back(std::move(run));
  }
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  auto work = [&](Workspace& ws, bool report) {
    for (;;) {
      if (cancelled.load()) return;
      const std::size_t j = next.fetch_add(1);
      if (j >= jobs.size()) return;
      const auto& spec = runs[jobs[j].run];
      const std::size_t a = jobs[j].axis;
      Axis& axis = session.runs[jobs[j].run].axes[a];
      axis.data.resize(sampleCount(spec));
      const double base = static_cast<double>(done.load()) / static_cast<double>(jobs.size() + 1);
      auto go_on = [&] {
        if (report && !reportProgress(progress, base)) cancelled.store(true);
        return !cancelled.load();
      };
      simulateAxis(spec.noise.size() == 1 ? spec.noise[0] : spec.noise[a], axis.tau0, spec.seed, a, axis.data, ws, go_on);
      const std::size_t d = done.fetch_add(1) + 1;
      if (report && !reportProgress(progress, static_cast<double>(d) / static_cast<double>(jobs.size() + 1)))
        cancelled.store(true);
    }
  };
  if (!reportProgress(progress, 0.0)) return detail::modelError(ErrorCode::Cancelled, "simulation cancelled");
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  if (jobs.size() > 1 && hw > 1) {
    std::thread helper([&] {
      Workspace ws;
      work(ws, false);
    });
    Workspace ws;
    work(ws, true);
    helper.join();
  } else {
    Workspace ws;
    work(ws, true);
  }
  if (cancelled.load() || !reportProgress(progress, 1.0))
    return detail::modelError(ErrorCode::Cancelled, "simulation cancelled");
  return session;
}

}  // namespace

NoiseModel AxisNoise::model() const {
  NoiseModel m = makeNoiseModel(Q, N, B, K, R);
  m.gauss_markov = gauss_markov;
  m.more_markov = more_markov;
  m.sinusoid = sinusoid;
  if (!m.gauss_markov && !m.more_markov.empty()) {
    m.gauss_markov = m.more_markov.front();
    m.more_markov.erase(m.more_markov.begin());
  }
  return m;
}

double quantisationWhite(double lsb, double tau0) {
  return lsb > 0.0 && tau0 > 0.0 ? lsb * std::sqrt(tau0 / 12.0) : 0.0;
}

NormalGenerator::NormalGenerator(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t x = seed ^ (stream * 0xd1342543de82ef95ULL + 0x2545f4914f6cdd1dULL);
  for (auto& s : s_) s = splitmix64(x);
}

std::uint64_t NormalGenerator::nextU64() {  // xoshiro256** (Blackman & Vigna 2018)
  const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = std::rotl(s_[3], 45);
  return result;
}

double NormalGenerator::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Marsaglia polar method: exact N(0,1) from two uniforms on (-1, 1).
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = static_cast<double>(nextU64() >> 11) * 0x1.0p-52 - 1.0;
    v = static_cast<double>(nextU64() >> 11) * 0x1.0p-52 - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

void NormalGenerator::fill(std::span<double> out) {
  for (double& x : out) x = next();
}

void kasdinFilter(double alpha, std::span<double> inout) {
  detail::KasdinConvolver c;
  c.apply(alpha, inout);
}

Result<Run> simulateRun(const SimulationSpec& spec, const ProgressFn& progress) {
  auto r = simulateAll(spec.run_name, std::span<const SimulationSpec>(&spec, 1), progress);
  if (!r.ok()) return r.error();
  return std::move(r->runs.front());
}

Result<Session> simulateSession(std::string name, std::span<const SimulationSpec> runs, const ProgressFn& progress) {
  return simulateAll(std::move(name), runs, progress);
}

}  // namespace allanite

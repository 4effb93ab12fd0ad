// Static-sensor simulator: logs with known Q, N, B, K, R (+ Gauss-Markov) noise.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "allanite/error.hpp"
#include "allanite/noise_model.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"

namespace allanite {

// The noise of one simulated axis, SI units of the output U (see noise_model.hpp).
// Q: white phase (quantisation), N: white rate, B: flicker (Kasdin 1995 fractional
// integration, two-sided PSD B^2/(2 pi f)), K: random walk, R: deterministic rate ramp R*t.
// How the flicker (B) term is generated.
enum class FlickerGenerator {
  Kasdin,     // Kasdin (1995) fractional integration of white noise (exact 1/f over the record)
  MarkovSum,  // a sum of first-order Gauss-Markov processes, three per decade from tau0 to 10 T
              // (Keshner 1982): 1/f within ~3% between 1/(2 pi 10 T) and 1/(2 pi tau0); a generator
              // independent of the fit's own B term
};

// What a real sensor adds on top of the textbook terms (all off by default).
//  - lowpass_hz: the sensor's internal filter, a first-order low-pass (unit DC gain) at this
//    -3 dB frequency applied to the whole noise before the sinusoid and quantisation; it bends the
//    short-tau end of the curve and leaves tau >> 1/(2 pi f_c) unchanged.
//  - lsb: the output is rounded to multiples of this step (U). The rounding error is white with
//    variance lsb^2/12 per sample when the noise spans several steps: it adds lsb^2 tau0/12 to N^2.
struct SensorEffects {
  double lowpass_hz = 0.0;  // 0: none
  double lsb = 0.0;         // 0: none
};

struct AxisNoise {
  double Q = 0.0, N = 0.0, B = 0.0, K = 0.0, R = 0.0;
  double offset = 0.0;                    // constant bias, U
  std::optional<GaussMarkov> gauss_markov;
  std::vector<GaussMarkov> more_markov;   // further Gauss-Markov processes (GM2, GM3, ...)
  std::optional<Sinusoid> sinusoid;       // A sin(2 pi f t + phi), phi drawn from the seed
  FlickerGenerator flicker = FlickerGenerator::Kasdin;
  SensorEffects sensor;

  // The matching noise model (all five terms on, every GM and the sinusoid). The sensor effects
  // are not in it: the low-pass only changes tau near tau0, quantisation adds lsb^2 tau0/12 to
  // N^2 (see quantisationWhite).
  [[nodiscard]] NoiseModel model() const;
};

// The white rate noise that rounding to `lsb` adds, as an N coefficient: lsb sqrt(tau0/12).
double quantisationWhite(double lsb, double tau0);

// A static log: `axes.size()` channels at `rate_hz` for `duration_s`.
struct SimulationSpec {
  double rate_hz = 100.0;
  double duration_s = 60.0;
  std::vector<std::string> axes{"x"};
  std::vector<AxisNoise> noise{AxisNoise{}};  // one entry for all axes, or one per axis
  std::uint64_t seed = 1;                     // the same seed gives the same log on every platform
  std::string unit = "m/s^2";
  std::string run_name = "simulated";
};

// Simulates one run. Fails (Usage) on rate <= 0, non-finite or negative coefficients, a noise
// list whose size is neither 1 nor axes.size(), fewer than 2 samples, or more than 2^31
// samples per axis; Cancelled when progress returns false.
Result<Run> simulateRun(const SimulationSpec& spec, const ProgressFn& progress = {});

// Simulates several runs into one session, reusing the work buffers (faster than one call each).
Result<Session> simulateSession(std::string name, std::span<const SimulationSpec> runs,
                                const ProgressFn& progress = {});

// Kasdin (1995) power-law noise: filters `inout` (white, unit variance per sample) in place
// with the fractional-integration filter h_0 = 1, h_k = h_{k-1} (alpha/2 + k - 1)/k, started
// from rest, so the result has two-sided PSD ~ tau0 / (2 sin(pi f tau0))^alpha.
// alpha = 1 is flicker, 2 random walk. Done by FFT convolution (exact, not truncated).
void kasdinFilter(double alpha, std::span<double> inout);

// The deterministic normal generator used by the simulator (xoshiro256** + Marsaglia polar),
// exposed for tests and Monte Carlo: fills `out` with N(0, 1) values.
class NormalGenerator {
 public:
  explicit NormalGenerator(std::uint64_t seed, std::uint64_t stream = 0);
  double next();
  void fill(std::span<double> out);

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
  std::uint64_t nextU64();
};

}  // namespace allanite

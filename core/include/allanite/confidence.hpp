// Confidence intervals of stability variances: power-law noise identification, equivalent
// degrees of freedom, chi-square bounds.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "allanite/statistics.hpp"

namespace allanite {

// The dominant power-law noise S_y(f) ~ f^alpha of the rate data at one averaging factor.
struct NoiseId {
  int alpha = 0;              // integer exponent: 2 white PM, 1 flicker PM, 0 white FM, -1 flicker FM, -2 RW FM, ...
  double alpha_estimate = 0;  // the unrounded estimate (lag-1 method), or alpha itself (B1)
  int d = 0;                  // differences taken by the lag-1 method
  double rho = 0;             // lag-1 autocorrelation r1 / (1 + r1) at the last step
  bool by_b1 = false;         // true: B1 ratio (and R(n)) used because the series was short
};

// Reusable buffers for identifyNoise (a fresh vector per tau is slow on long series).
struct NoiseIdWorkspace {
  std::vector<double> buf;
  // Workers for series of 2^20 points and more (0: the hardware's); the result is the same for any count.
  int threads = 1;
};

// How the lag-1 method treats the series (Riley & Greenhall 2004): phase data are decimated
// by m and lose a quadratic, frequency (rate or increment) data are averaged over m and lose a
// line. Either way identifyNoise is given the phase x; Frequency reads the averages from it.
enum class NoiseIdInput { Phase, Frequency };

// The lag-1 method needs this many decimated (phase) or averaged (frequency) points; below
// it the B1 ratio is used. With N phase points (N - 1 frequency samples) the crossover is at
// m > (N - 1) / 29 for phase input and m > (N - 1) / 30 for frequency input.
inline constexpr std::int64_t kLag1MinPoints = 30;
// The number of points the lag-1 method sees at m over n_phase phase points.
std::int64_t noiseIdPoints(std::int64_t n_phase, std::int64_t m, NoiseIdInput input);

// Identifies the noise at averaging factor m from phase x (n >= 3 points) by the lag-1
// autocorrelation method of W. J. Riley & C. A. Greenhall, "Power law noise identification
// using the lag 1 autocorrelation" (EFTF 2004; NIST SP 1065 5.6) as Stable32 does it: the
// decimated (phase) or averaged (frequency) series, detrended as NoiseIdInput says, differenced
// until r1/(1 + r1) < 0.25 or dmax times (2 for Allan-type, 3 for Hadamard statistics). Below
// kLag1MinPoints points: Barnes' B1 ratio with R(n) to split white from flicker PM. nullopt when
// the B1 ratio has fewer than 4 clusters, or finds PM noise where R(n) cannot split white from
// flicker (fewer than 3m + 1 points): callers then carry the alpha of a shorter tau.
// `detrend` = false skips the trend removal (for tests that show why it is there).
std::optional<NoiseId> identifyNoise(std::span<const double> phase, std::int64_t m, int dmax,
                                     NoiseIdWorkspace* workspace = nullptr,
                                     NoiseIdInput input = NoiseIdInput::Phase, bool detrend = true);

// Noise exponent alpha from Barnes' B1 ratio (standard variance / Allan variance of `clusters`
// cluster means): the theoretical B1 nearest in log terms, mu = -1..1 (2, 3 with dmax = 3)
// mapped to alpha = -mu - 1; mu = -2 (white or flicker PM, which B1 cannot split) gives 2.
int alphaFromB1(double b1, std::int64_t clusters, int dmax);

// Equivalent degrees of freedom by C. A. Greenhall & W. J. Riley, "Uncertainty of stability
// variances based on finite differences" (35th PTTI, 2003) for a variance of difference order
// d (1 first difference, 2 Allan, 3 Hadamard) at averaging factor m over n_phase phase points,
// noise alpha (needs alpha + 2d > 1), overlapping (stride 1) or not, modified or not.
// NaN when the inputs are outside the method's range.
double edfGreenhallRiley(int alpha, int d, std::int64_t m, std::int64_t n_phase, bool overlapping,
                         bool modified);

// EDF of TOTVAR, NIST SP 1065 Table 7: b * T/tau - c (T/tau = (n_phase - 1)/m) for white,
// flicker and random-walk FM, but never below the overlapping Allan EDF, and equal to it at
// m = 1 where the two estimators coincide. SP 1065 (W. J. Riley, Handbook of Frequency Stability
// Analysis, 2008, Table 7) gives TOTVAR EDFs for FM noise only; for white and flicker PM
// (alpha = 2, 1) this returns the overlapping-ADEV EDF (Greenhall-Riley), as Stable32 does.
double edfTotdev(int alpha, std::int64_t m, std::int64_t n_phase);

// EDF of `stat` at m (dispatches to the two above; tdev uses mdev's).
double edfFor(Statistic stat, int alpha, std::int64_t m, std::int64_t n_phase);

// Difference order of the noise identification a statistic needs (3 for Hadamard, else 2).
int noiseIdMaxDifferences(Statistic stat);

// Two-sided chi-square interval of a deviation at confidence `level` in (0, 1):
// dev_lo = dev * sqrt(edf / chi2(1 - p)), dev_hi = dev * sqrt(edf / chi2(p)), p = (1 - level)/2
// (SP 1065 eq. 45, Boost.Math quantiles). NaN bounds for edf <= 0 or an invalid level.
struct DevInterval {
  double lo = 0.0;
  double hi = 0.0;
};
DevInterval chiSquareInterval(double dev, double edf, double level);

// P(X >= chi2) for X chi-square with `dof` degrees of freedom: 1 for dof <= 0, 0 far in the tail
// (where Boost's series gives up) and for non-finite chi2. Never throws.
double chiSquarePValue(double chi2, int dof);

}  // namespace allanite

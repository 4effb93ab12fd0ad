// A simulated axis's noise from its five coefficients and offset (the other AxisNoise members at
// their defaults), for tests: braced lists would have to name every later member.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "allanite/simulate.hpp"

namespace allanite::test {

inline AxisNoise axisNoise(double Q, double N, double B, double K, double R = 0.0, double offset = 0.0) {
  AxisNoise n;
  n.Q = Q;
  n.N = N;
  n.B = B;
  n.K = K;
  n.R = R;
  n.offset = offset;
  return n;
}

}  // namespace allanite::test

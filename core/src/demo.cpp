// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/demo.hpp"

#include <string>

namespace allanite {
namespace {

// Rudyk, Table 2 (K in 1e-6 m/s^2/sqrt(s), B in 1e-4 m/s^2, N in 1e-4 m/s/sqrt(s)).
constexpr double kTable2[kDemoRuns][kDemoAxes][3] = {
    // {K, B, N} for x, y, z
    {{6.1142, 4.3377, 10.7204}, {7.9181, 4.5401, 10.5583}, {8.1712, 4.2586, 18.3385}},
    {{6.9514, 4.8673, 9.8734}, {8.6153, 4.3827, 10.3597}, {7.4924, 5.0473, 15.8756}},
    {{6.5474, 4.2198, 11.0257}, {7.7456, 4.8908, 11.2375}, {8.8347, 4.7804, 17.9375}},
};
// A level sensor at rest: gravity on z, small tilts on x and y (m/s^2).
constexpr double kOffsets[kDemoAxes] = {0.0123, -0.0217, 9.80665};

}  // namespace

const std::array<std::array<AxisNoise, kDemoAxes>, kDemoRuns>& demoNoise() {
  static const auto table = [] {
    std::array<std::array<AxisNoise, kDemoAxes>, kDemoRuns> t{};
    for (int r = 0; r < kDemoRuns; ++r)
      for (int a = 0; a < kDemoAxes; ++a) {
        AxisNoise& n = t[r][a];
        n.K = kTable2[r][a][0] * 1e-6;
        n.B = kTable2[r][a][1] * 1e-4;
        n.N = kTable2[r][a][2] * 1e-4;
        n.offset = kOffsets[a];
      }
    return t;
  }();
  return table;
}

std::vector<SimulationSpec> demoSpecs() {
  std::vector<SimulationSpec> specs;
  for (int r = 0; r < kDemoRuns; ++r) {
    SimulationSpec s;
    s.rate_hz = kDemoRateHz;
    s.duration_s = kDemoDurationS;
    s.axes = {"x", "y", "z"};
    s.noise.assign(demoNoise()[r].begin(), demoNoise()[r].end());
    s.seed = 20260101u + static_cast<unsigned>(r);
    s.unit = "m/s^2";
    s.run_name = "run " + std::to_string(r + 1);
    specs.push_back(std::move(s));
  }
  return specs;
}

Result<Session> makeDemoSession(const ProgressFn& progress) {
  const auto specs = demoSpecs();
  return simulateSession(std::string(kDemoSessionName), specs, progress);
}

}  // namespace allanite

// SPDX-License-Identifier: GPL-3.0-or-later
// The full calibration study: 50 seeds per case (ctest label soak; about 4 minutes on 2 cores).
// For every identified term the truth must lie inside the reported 2 sigma in 90-98 % of the runs
// where it is identified, and a term the truth does not have may be claimed in at most 5 %.
#include <cstdlib>

#include "calibration_study.hpp"

using namespace allanite;
using namespace allanite::test;

TEST(SoakCalibration, CoverageAndFalseClaims) {
  // ALLANITE_CALIBRATION_SEEDS overrides the 50 seeds per case (a quicker look while developing).
  const char* env = std::getenv("ALLANITE_CALIBRATION_SEEDS");
  const int seeds = env ? std::max(1, std::atoi(env)) : 50;
  // ALLANITE_CALIBRATION_CASE runs only the cases whose name contains it.
  const char* only = std::getenv("ALLANITE_CALIBRATION_CASE");
  for (const auto& c : calibrationCases()) {
    if (only && c.name.find(only) == std::string::npos) continue;
    CaseTally t;
    runCase(c, seeds, t);
    printCase(c, t);
    for (const auto& [name, x] : t.terms) {
      if (present(c, name)) {
        if (x.identified >= 10) {
          const double cover = static_cast<double>(x.inside) / x.identified;
          EXPECT_GE(cover, 0.90) << c.name << " " << name;
          EXPECT_LE(cover, 0.98 + 1e-9) << c.name << " " << name;
        }
      } else {
        EXPECT_LE(x.identified, t.runs * 5 / 100) << c.name << " " << name << " claimed though absent";
      }
    }
  }
}

// SPDX-License-Identifier: GPL-3.0-or-later
// Coefficient recovery on simulated 3-hour 100 Hz logs over 20 seeds (ctest label soak, ~1 min):
// the true N, B, K inside the weighted fit's reported 2 sigma in >= 80 % of fits.
#include "core/fit_recovery.hpp"

TEST(FitRecoverySoak, WeightedFitCoversTheTruthFiftySeeds) { allanite::test::checkWeightedCoverage(50, 0.9); }
TEST(FitRecoverySoak, WhiteNoiseClaimsNoBFiftySeeds) { allanite::test::checkWhiteOnly(50, 0.05); }
TEST(FitRecoverySoak, PaperFitIsAccurateTwentySeeds) { allanite::test::checkPaperAccuracy(20); }

// SPDX-License-Identifier: GPL-3.0-or-later
// Coefficient recovery on simulated 3-hour 100 Hz logs, 5 seeds (the long 50-seed versions run in
// test_soak_fit_recovery, label soak).
#include "core/fit_recovery.hpp"

TEST(FitRecovery, WeightedFitCoversTheTruthFiveSeeds) { allanite::test::checkWeightedCoverage(5); }
TEST(FitRecovery, PaperFitIsAccurateFiveSeeds) { allanite::test::checkPaperAccuracy(5); }
TEST(FitRecovery, WhiteNoiseClaimsNoBFiveSeeds) { allanite::test::checkWhiteOnly(5, 0.2); }

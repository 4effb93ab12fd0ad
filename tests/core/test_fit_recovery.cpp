// SPDX-License-Identifier: GPL-3.0-or-later
// Coefficient recovery on simulated 3-hour 100 Hz logs, 5 seeds (the full 20 seeds run in
// test_soak_fit_recovery, label soak).
#include "core/fit_recovery.hpp"

TEST(FitRecovery, WeightedFitCoversTheTruthFiveSeeds) { allanite::test::checkWeightedCoverage(5); }
TEST(FitRecovery, PaperFitIsAccurateFiveSeeds) { allanite::test::checkPaperAccuracy(5); }

// The short calibration study (default suite): two seeds per case of the study in
// calibration_study.hpp through the default analysis. The long one (50 seeds per case, the
// coverage figures) is test_soak_calibration, ctest label soak.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration_study.hpp"

using namespace allanite;
using namespace allanite::test;

namespace {

constexpr int kSeeds = 2;

CaseTally tallied(const std::string& name) {
  CaseTally t;
  for (const auto& c : calibrationCases())
    if (c.name == name) {
      runCase(c, kSeeds, t);
      printCase(c, t);
    }
  return t;
}

}  // namespace

TEST(Calibration, WhiteNoiseIsWhiteAndOnTruth) {
  const CaseTally t = tallied("white only");
  ASSERT_EQ(t.runs, kSeeds);
  EXPECT_EQ(t.chosen.count("N"), 1u);
  EXPECT_EQ(t.terms.at("N").identified, kSeeds);
  EXPECT_LT(t.terms.at("N").z2 / kSeeds, 9.0);
  for (const char* absent : {"Q", "B", "K", "R", "SIN_amplitude"}) EXPECT_EQ(t.terms.at(absent).identified, 0) << absent;
}

TEST(Calibration, PaperLevelsKeepNAndBOnTruthAndClaimNoQOrR) {
  const CaseTally t = tallied("N+B+K (paper)");
  ASSERT_EQ(t.runs, kSeeds);
  for (const char* present : {"N", "B"}) {
    EXPECT_EQ(t.terms.at(present).identified, kSeeds) << present;
    EXPECT_LT(t.terms.at(present).z2 / kSeeds, 9.0) << present;
  }
  EXPECT_EQ(t.terms.at("Q").identified, 0);
  EXPECT_EQ(t.terms.at("R").identified, 0);
  EXPECT_EQ(t.terms.at("SIN_amplitude").identified, 0);
  // K, identified or not: the truth is inside the interval or under the bound.
  const TermTally& k = t.terms.at("K");
  EXPECT_EQ(k.inside + k.bound_holds, kSeeds);
}

TEST(Calibration, QuantisationNoiseIsFoundBesideWhiteNoise) {
  const CaseTally t = tallied("Q+N+R");
  ASSERT_EQ(t.runs, kSeeds);
  EXPECT_EQ(t.adequate, kSeeds);
  for (const char* present : {"Q", "N"}) {
    EXPECT_EQ(t.terms.at(present).identified, kSeeds) << present;
    EXPECT_LT(t.terms.at(present).z2 / kSeeds, 9.0) << present;
  }
}

TEST(Calibration, AGaussMarkovHumpIsModelledNotCalledFlicker) {
  const CaseTally t = tallied("N+B+K+GM");
  ASSERT_EQ(t.runs, kSeeds);
  int with_gm = 0;
  for (const auto& [set, count] : t.chosen) with_gm += set.find("GM1") != std::string::npos ? count : 0;
  EXPECT_GE(with_gm, 1);
  EXPECT_EQ(t.terms.at("N").identified, kSeeds);
}

TEST(Calibration, AnOscillationIsModelledAsASinusoidOnTruth) {
  const CaseTally t = tallied("N+B+K+SIN");
  ASSERT_EQ(t.runs, kSeeds);
  EXPECT_EQ(t.adequate, kSeeds);
  for (const char* present : {"N", "B", "SIN_amplitude", "SIN_frequency"}) {
    EXPECT_EQ(t.terms.at(present).identified, kSeeds) << present;
    EXPECT_LT(t.terms.at(present).z2 / kSeeds, 9.0) << present;
  }
  for (const char* absent : {"Q", "R", "GM_sigma"}) EXPECT_EQ(t.terms.at(absent).identified, 0) << absent;
}


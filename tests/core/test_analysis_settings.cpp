// The one settings type: tau-grid and region texts round-trip, validate() catches each bad
// setting, and equality sees every field.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "allanite/analysis_settings.hpp"

using namespace allanite;

TEST(AnalysisSettings, FormatTauGridRoundTrips) {
  for (const char* text : {"octave", "decade", "many", "many:7", "many:1000", "all", "0.1,1,10", "0.30000000000000004,2.5e-05,1e+300"}) {
    auto g = parseTauGrid(text);
    ASSERT_TRUE(g.has_value()) << text;
    const std::string back = formatTauGrid(*g);
    auto again = parseTauGrid(back);
    ASSERT_TRUE(again.has_value()) << back;
    EXPECT_EQ(again->kind, g->kind) << text;
    EXPECT_EQ(again->per_decade, g->per_decade) << text;
    EXPECT_EQ(again->taus, g->taus) << text;  // exact doubles, not rounded
  }
  EXPECT_EQ(formatTauGrid(*parseTauGrid("many:20")), "many");  // the default density
  TauGrid g;
  g.kind = TauGridKind::Explicit;
  g.taus = {0.1 + 0.2, 1.0 / 3.0, 7e-9};
  EXPECT_EQ(parseTauGrid(formatTauGrid(g))->taus, g.taus);
}

TEST(AnalysisSettings, RegionSpecsRoundTripWithOpenBounds) {
  auto k = parseRegionSpec("K=200:end");
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(k->first, Term::K);
  EXPECT_EQ(k->second.tau_min, 200.0);
  EXPECT_TRUE(std::isinf(k->second.tau_max));
  EXPECT_EQ(formatRegionSpec(k->first, k->second), "K=200:end");
  auto b = parseRegionSpec("B=start:100");
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->second.tau_min, 0.0);
  EXPECT_EQ(formatRegionSpec(b->first, b->second), "B=start:100");
  auto n = parseRegionSpec("N=0.01:1");
  ASSERT_TRUE(n.has_value());
  auto back = parseRegionSpec(formatRegionSpec(n->first, n->second));
  EXPECT_EQ(back->second.tau_min, 0.01);
  EXPECT_EQ(back->second.tau_max, 1.0);
  for (const char* bad : {"K=5:1", "Z=1:5", "K", "K=1", "K=-1:5", "K=a:5", "K=1:1"}) EXPECT_FALSE(parseRegionSpec(bad)) << bad;
}

TEST(AnalysisSettings, ValidateNamesEachBadSetting) {
  EXPECT_TRUE(AnalysisSettings{}.validate().ok());
  auto bad = [](auto change, const char* needle) {
    AnalysisSettings s;
    change(s);
    auto st = s.validate();
    ASSERT_FALSE(st.ok()) << needle;
    EXPECT_EQ(st.error().code, ErrorCode::Usage);
    EXPECT_NE(st.error().message.find(needle), std::string::npos) << st.error().message;
  };
  bad([](AnalysisSettings& s) { s.curves.grid.per_decade = 0; }, "per decade");
  bad([](AnalysisSettings& s) { s.curves.grid = TauGrid{TauGridKind::Explicit, 20, {}}; }, "at least one tau");
  bad([](AnalysisSettings& s) { s.curves.grid = TauGrid{TauGridKind::Explicit, 20, {1.0, -2.0}}; }, "positive");
  bad([](AnalysisSettings& s) { s.curves.ci_level = 1.5; }, "confidence level");
  bad([](AnalysisSettings& s) { s.curves.ci_level = std::nan(""); }, "confidence level");
  bad([](AnalysisSettings& s) { s.alpha = 0.0; }, "alpha");
  bad([](AnalysisSettings& s) { s.fit.terms.fill(false); }, "no noise term");
  bad([](AnalysisSettings& s) { s.fit.regions[termIndex(Term::R)] = TauRange{1.0, 5.0}; }, "not fitted");
  bad([](AnalysisSettings& s) { s.fit.regions[termIndex(Term::K)] = TauRange{5.0, 1.0}; }, "tau_min < tau_max");
  bad([](AnalysisSettings& s) { s.fit.regions[termIndex(Term::K)] = TauRange{std::nan(""), 1.0}; }, "tau_min < tau_max");
  bad([](AnalysisSettings& s) { s.fit.tolerance = 0.0; }, "tolerance");
  bad([](AnalysisSettings& s) { s.fit.bound_sigmas = -1.0; }, "sigmas");
  // Without a fit the fit settings do not matter; Gauss-Markov alone is a model.
  AnalysisSettings curves_only;
  curves_only.do_fit = false;
  curves_only.fit.terms.fill(false);
  EXPECT_TRUE(curves_only.validate().ok());
  AnalysisSettings gm;
  gm.fit.terms.fill(false);
  gm.fit.gauss_markov = true;
  EXPECT_TRUE(gm.validate().ok());
}

TEST(AnalysisSettings, FitsOnlyAllanTypeStatistics) {
  AnalysisSettings s;
  for (Statistic st : kAllStatistics) {
    s.curves.stat = st;
    EXPECT_EQ(s.fits(), st == Statistic::Adev || st == Statistic::Oadev || st == Statistic::Totdev) << statisticName(st);
  }
  // Without intervals a fit still gets each point's edf.
  s.curves.stat = Statistic::Oadev;
  s.curves.ci_level = 0.0;
  EXPECT_GT(s.statOptionsForFit().ci_level, 0.0);
  s.do_fit = false;
  EXPECT_EQ(s.statOptionsForFit().ci_level, 0.0);
}

TEST(AnalysisSettings, EqualitySeesEveryField) {
  const AnalysisSettings a;
  std::vector<void (*)(AnalysisSettings&)> changes = {
      [](AnalysisSettings& s) { s.curves.stat = Statistic::Adev; },
      [](AnalysisSettings& s) { s.curves.grid.kind = TauGridKind::Octave; },
      [](AnalysisSettings& s) { s.curves.grid.per_decade = 7; },
      [](AnalysisSettings& s) { s.curves.grid = TauGrid{TauGridKind::Explicit, 20, {1.0}}; },
      [](AnalysisSettings& s) { s.curves.ci_level = 0.95; },
      [](AnalysisSettings& s) { s.fit.terms[0] = true; },
      [](AnalysisSettings& s) { s.fit.gauss_markov = true; },
      [](AnalysisSettings& s) { s.fit.method = FitMethod::Paper; },
      [](AnalysisSettings& s) { s.fit.regions[termIndex(Term::K)] = TauRange{200.0, std::numeric_limits<double>::infinity()}; },
      [](AnalysisSettings& s) { s.fit.max_iterations = 7; },
      [](AnalysisSettings& s) { s.fit.tolerance = 1e-6; },
      [](AnalysisSettings& s) { s.fit.identify_sigmas = 3.0; },
      [](AnalysisSettings& s) { s.fit.bound_sigmas = 3.0; },
      [](AnalysisSettings& s) { s.do_fit = false; },
      [](AnalysisSettings& s) { s.alpha = 0.1; },
      [](AnalysisSettings& s) { s.display_units["accel"] = "mg"; },
      [](AnalysisSettings& s) { s.scoped_regions["gyro"][termIndex(Term::N)] = TauRange{0.1, 2.0}; },
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    AnalysisSettings b;
    changes[i](b);
    EXPECT_FALSE(a == b) << "change " << i;
  }
  EXPECT_TRUE(a == AnalysisSettings{});
}

TEST(AnalysisSettings, ScopedRegionsResolvePerAxis) {
  AnalysisSettings s;
  const auto n = static_cast<std::size_t>(termIndex(Term::N));
  const auto k = static_cast<std::size_t>(termIndex(Term::K));
  s.fit.regions[n] = TauRange{0.01, 1.0};                   // every curve
  s.scoped_regions["gyro"][n] = TauRange{0.1, 2.0};         // the gyros
  s.scoped_regions["gyro"][k] = TauRange{50.0, 500.0};
  s.scoped_regions[axisRegionKey("gz")][k] = TauRange{100.0, 1000.0};  // gz in every run
  EXPECT_EQ(quantityKey("rad/s"), "gyro");
  EXPECT_EQ(quantityKey("m/s^2"), "accel");
  EXPECT_EQ(quantityKey("V"), "unit:V");
  const FitOptions gx = s.fitOptionsFor("gx", "rad/s");
  EXPECT_EQ(gx.regions[n]->tau_min, 0.1);
  EXPECT_EQ(gx.regions[k]->tau_min, 50.0);
  const FitOptions gz = s.fitOptionsFor("gz", "rad/s");
  EXPECT_EQ(gz.regions[n]->tau_min, 0.1);
  EXPECT_EQ(gz.regions[k]->tau_min, 100.0);  // its own beats its quantity's
  const FitOptions ax = s.fitOptionsFor("ax", "m/s^2");
  EXPECT_EQ(ax.regions[n]->tau_min, 0.01);   // only the region of every curve
  EXPECT_FALSE(ax.regions[k].has_value());
  // Which scope each came from, in the same order.
  EXPECT_EQ(s.regionScopeFor("gz", "rad/s", Term::K), std::optional<std::string>(axisRegionKey("gz")));
  EXPECT_EQ(s.regionScopeFor("gx", "rad/s", Term::K), std::optional<std::string>("gyro"));
  EXPECT_EQ(s.regionScopeFor("ax", "m/s^2", Term::N), std::optional<std::string>(""));
  EXPECT_FALSE(s.regionScopeFor("ax", "m/s^2", Term::K).has_value());
  EXPECT_TRUE(s.validate().ok());
  s.scoped_regions["gyro"][static_cast<std::size_t>(termIndex(Term::Q))] = TauRange{1.0, 2.0};  // Q is not fitted
  const Status bad = s.validate();
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("'gyro'"), std::string::npos) << bad.error().message;
}

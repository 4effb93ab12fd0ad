// A realistic AnalysisRecord for project and report tests: three accelerometer axes whose curves
// follow a known noise model (with χ² intervals), fitted terms, bias-accuracy optima and a
// run-to-run table.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <string>

#include "allanite/analysis_record.hpp"

namespace allanite::test {

inline AnalysisRecord makeRecordFixture() {
  AnalysisRecord r;
  r.title = "Allan-variance analysis";
  r.session = "bench IMU, static, 3 h";
  r.created_utc = "2026-12-12T05:00:00Z";
  SourceRecord src;
  src.path = "/data/imu_static.csv";
  src.sha256 = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
  src.bytes = 123456789;
  src.rows = 1080000;
  src.rate_hz = 100.0;
  src.duration_s = 10800.0;
  src.warnings = {"line 5123: gap of 0.03 s", "constant-signal: none"};
  r.sources.push_back(src);
  r.settings.curves.stat = Statistic::Oadev;
  r.settings.curves.grid = *parseTauGrid("octave");
  r.settings.curves.ci_level = 0.683;
  r.settings.fit.method = FitMethod::Weighted;
  r.settings.fit.terms = {false, true, true, true, false};
  ImportOptions import;
  import.rate_hz = 100.0;
  import.columns = {"ax", "ay", "az"};
  import.units = {"m/s^2"};
  r.import = import;
  const char* names[3] = {"ax", "ay", "az"};
  for (int i = 0; i < 3; ++i) {
    AxisRecord a;
    a.run = "run 1";
    a.axis = names[i];
    a.unit = "m/s^2";
    a.tau0 = 0.01;
    a.samples = 1080000;
    const double n = 1.0e-4 * (1 + i), b = 2.0e-5 * (1 + 0.5 * i), k = 3.0e-7 * (1 + i);
    const NoiseModel model = makeNoiseModel(0.0, n, b, k, 0.0);
    for (std::int64_t m = 1; m <= 540000; m *= 2) {
      const double tau = 0.01 * static_cast<double>(m);
      const double dev = model.adev(tau) * (1.0 + 0.02 * std::sin(static_cast<double>(m)));
      const double edf = std::max(1.0, 1080000.0 / static_cast<double>(m) / 2.0);
      const double rel = 1.0 / std::sqrt(2.0 * edf);
      a.curve.push_back(DevPoint{tau, m, 1080000 - 2 * m, dev, dev * (1 - rel), dev * (1 + rel), 0.0, edf});
    }
    a.curve.back().alpha = kNaN;
    a.has_fit = true;
    a.fit_method = "weighted least squares";
    a.fit_chi2 = 1.07 + 0.1 * i;
    auto term = [](Term t, Estimate e, bool determined, std::optional<std::pair<double, double>> region) {
      TermRecord tr;
      tr.term = t;
      tr.coefficient = e;
      tr.determined = determined;
      tr.region = region;
      return tr;
    };
    a.terms = {term(Term::N, {n, n * 0.98, n * 1.02}, true, std::make_pair(0.01, 1.0)),
               term(Term::B, {b, b * 0.9, b * 1.1}, true, std::nullopt),
               term(Term::K, {k, k * 0.7, k * 1.3}, i != 2, std::make_pair(100.0, 5000.0))};
    a.bias.found = true;
    a.bias.tau_opt = {200.0 * (1 + i), 150.0 * (1 + i), 260.0 * (1 + i)};
    a.bias.avar_min = {4e-10 * (1 + i), 3e-10 * (1 + i), 5e-10 * (1 + i)};
    a.bias.sigma_min = {std::sqrt(4e-10 * (1 + i)), std::sqrt(3e-10 * (1 + i)), std::sqrt(5e-10 * (1 + i))};
    r.axes.push_back(a);
  }
  StatsTable t;
  t.title = "Run-to-run statistics (3 runs)";
  t.columns = {"ax", "ay", "az"};
  t.rows = {{"N (VRW)", "m/s/sqrt(s)", {{1e-4, 0.9e-4, 1.1e-4}, {2e-4, 1.9e-4, 2.1e-4}, {3e-4, kNaN, kNaN}}},
            {"B (bias instability)", "m/s^2", {{2e-5, kNaN, kNaN}, {3e-5, kNaN, kNaN}, {4e-5, kNaN, kNaN}}}};
  r.tables.push_back(t);
  r.notes = {"K of az is not resolved by the record."};
  return r;
}

}  // namespace allanite::test

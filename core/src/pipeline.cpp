// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/pipeline.hpp"

#include <algorithm>

#include "allanite/bias.hpp"
#include "allanite/fit.hpp"
#include "allanite/record_builder.hpp"
#include "allanite/robust_allan.hpp"

namespace allanite {

Result<AnalysisRecord> computeCurves(const Session& session, const AnalysisSettings& settings,
                                     AnalysisProvenance provenance, const ProgressFn& progress) {
  if (auto ok = settings.validate(); !ok) return ok.error();
  AnalysisRecord rec;
  rec.session = session.name;
  rec.created_utc = utcNowIso8601();
  rec.sources = std::move(provenance.sources);
  rec.import = std::move(provenance.import);
  rec.settings = settings;
  const StatOptions stat = settings.statOptionsForFit();
  const bool blank_intervals = !settings.showsIntervals();
  std::size_t total = 0;
  for (const auto& r : session.runs) total += r.axes.size();
  const double span = 1.0 / static_cast<double>(std::max<std::size_t>(1, total));
  std::size_t done = 0;
  for (const auto& run : session.runs) {
    for (const auto& axis : run.axes) {
      const double base = static_cast<double>(done) * span;
      auto sub = [&](double f) { return reportProgress(progress, base + span * f); };
      Result<std::vector<DevPoint>> curve = Error::cancelled();
      if (settings.robust) {
        auto robust = computeRobustAllan(axis.data, axis.kind, axis.tau0, stat, {}, sub);
        if (robust) curve = std::move(robust->points);
        else curve = robust.error();
      } else {
        curve = computeStatistic(axis, stat, sub);
        if (curve) flagNonGaussianPoints(axis.data, axis.kind, axis.tau0, stat.stat, *curve);
      }
      if (!curve) {
        Error e = curve.error();
        if (e.path.empty()) e.path = run.source_path;
        if (e.message.find(axis.name) == std::string::npos) e.message = run.name + " / " + axis.name + ": " + e.message;
        return e;
      }
      if (blank_intervals)
        for (auto& p : *curve) p.dev_lo = p.dev_hi = kNaN;
      rec.axes.push_back(makeAxisRecord(run, axis, std::move(*curve)));
      ++done;
      if (!reportProgress(progress, static_cast<double>(done) * span)) return Error::cancelled();
    }
  }
  return rec;
}

Status fitRecord(AnalysisRecord& rec, const AnalysisSettings& settings, const ProgressFn& progress) {
  AnalysisSettings s = settings;
  s.curves = rec.settings.curves;  // the curves were computed with these
  if (auto ok = s.validate(); !ok) return ok;
  rec.settings = s;
  rec.notes.clear();
  rec.summary.clear();
  rec.tables.clear();
  const std::size_t total = std::max<std::size_t>(1, rec.axes.size());
  for (std::size_t i = 0; i < rec.axes.size(); ++i) {
    AxisRecord& a = rec.axes[i];
    clearAxisFit(a);
    if (!s.fits()) {
      if (s.do_fit) a.fit_error = "the noise model needs ADEV, OADEV or TOTDEV";
      continue;
    }
    const std::string who = a.run + " / " + a.axis + ": ";
    const FitOptions fo = s.fitOptionsFor(a.axis, a.unit);  // with the regions of its quantity or axis
    auto fit = fitNoiseModel(a.curve, fo);
    if (!fit) {
      if (fit.error().code == ErrorCode::Cancelled) return fit.error();
      a.fit_error = fit.error().message;
      rec.notes.push_back(who + "fit failed: " + fit.error().message);
      continue;
    }
    auto bias = biasAccuracy(*fit);
    if (!bias) rec.notes.push_back(who + "bias accuracy: " + bias.error().message);
    setAxisFit(a, *fit, bias ? &*bias : nullptr, fo);
    for (const auto& w : fit->warnings) rec.notes.push_back(who + w);
    if (!reportProgress(progress, static_cast<double>(i + 1) / static_cast<double>(total))) return Error::cancelled();
  }
  if (!s.fits()) {
    if (s.do_fit) rec.notes.push_back("no noise-model fit: the noise model needs ADEV, OADEV or TOTDEV");
    return Ok{};
  }
  rec.summary = runToRunSummary(rec.axes, s.fit, s.alpha);
  // One run-to-run table per quantity: gyro and accel axes never share a row's unit.
  std::vector<std::string> units;
  for (const auto& sm : rec.summary)
    if (std::find(units.begin(), units.end(), sm.unit) == units.end()) units.push_back(sm.unit);
  for (const std::string& unit : units) {
    std::vector<AxisSummary> part;
    for (const auto& sm : rec.summary)
      if (sm.unit == unit) part.push_back(sm);
    StatsTable t = runToRunTable(rec.axes, part);
    if (t.rows.empty()) continue;
    if (units.size() > 1) t.title += " — " + unit;
    rec.tables.push_back(std::move(t));
  }
  return Ok{};
}

Result<AnalysisRecord> analyze(const Session& session, const AnalysisSettings& settings, AnalysisProvenance provenance,
                               const ProgressFn& progress) {
  // Curves take nearly all the time; the fits the last few percent.
  auto rec = computeCurves(session, settings, std::move(provenance),
                           [&](double f) { return reportProgress(progress, 0.95 * f); });
  if (!rec) return rec;
  if (auto st = fitRecord(*rec, settings, [&](double f) { return reportProgress(progress, 0.95 + 0.05 * f); }); !st)
    return st.error();
  return rec;
}

}  // namespace allanite

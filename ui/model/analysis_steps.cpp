// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/analysis_steps.hpp"

#include <QCoreApplication>

#include "allanite/robust_allan.hpp"

namespace allanite::ui {

Result<CurveGrid> computeCurves(const Session& session, const AnalysisSettings& settings,
                                const ProgressFn& progress) {
  CurveGrid grid;
  std::size_t total = 0, done = 0;
  for (const Run& run : session.runs) total += run.axes.size();
  const StatOptions options = settings.statOptions();
  for (const Run& run : session.runs) {
    QVector<std::vector<DevPoint>> row;
    for (const Axis& axis : run.axes) {
      const double base = total ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
      const double span = total ? 1.0 / static_cast<double>(total) : 1.0;
      auto sub = [&](double f) { return reportProgress(progress, base + span * f); };
      const bool robust = settings.robust && (options.stat == Statistic::Adev || options.stat == Statistic::Oadev);
      Result<std::vector<DevPoint>> points = Error::cancelled();
      if (robust) {
        auto r = computeRobustAllan(axis.data, axis.kind, axis.tau0, options, {}, sub);
        if (r) points = std::move(r->points);
        else points = r.error();
      } else {
        points = computeStatistic(axis, options, sub);
        if (points) flagNonGaussianPoints(axis.data, axis.kind, axis.tau0, options.stat, *points);
      }
      if (!points) {
        Error e = points.error();
        if (e.message.find(axis.name) == std::string::npos)
          e.message = run.name + " / " + axis.name + ": " + e.message;
        return e;
      }
      row.push_back(std::move(points.value()));
      ++done;
    }
    grid.push_back(std::move(row));
  }
  if (!reportProgress(progress, 1.0)) return Error{ErrorCode::Cancelled, "cancelled", {}, 0, 0};
  return grid;
}

FitOptions fitOptions(const AnalysisSettings& settings) {
  FitOptions o;
  o.method = settings.weighted_fit ? FitMethod::Weighted : FitMethod::Paper;
  o.terms = settings.terms;
  for (auto it = settings.regions.cbegin(); it != settings.regions.cend(); ++it) {
    const auto term = parseTerm(it.key().toStdString());
    if (term) o.regions[termIndex(*term)] = TauRange{it.value().first, it.value().second};
  }
  return o;
}

FitGrid fitCurves(const CurveGrid& curves, const AnalysisSettings& settings) {
  FitGrid fits;
  const FitOptions options = fitOptions(settings);
  const bool fittable = statisticIsFittable(settings.stat);
  for (const auto& run : curves) {
    QVector<AxisFit> row;
    for (const auto& curve : run) {
      AxisFit f;
      if (!fittable) {
        f.error = QCoreApplication::translate("AnalysisSteps", "the noise model needs ADEV, OADEV or TOTDEV");
      } else {
        auto r = fitNoiseModel(curve, options);
        if (r) f.fit = std::move(r.value());
        else f.error = QString::fromStdString(r.error().message);
      }
      row.push_back(std::move(f));
    }
    fits.push_back(std::move(row));
  }
  return fits;
}

}  // namespace allanite::ui

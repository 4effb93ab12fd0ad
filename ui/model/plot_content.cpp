// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/plot_content.hpp"

#include <QCoreApplication>

#include "model/region_proposal.hpp"


namespace allanite::ui {
QString statisticShortName(Statistic stat) {
  return QString::fromLatin1(statisticName(stat).data(), static_cast<qsizetype>(statisticName(stat).size()))
      .toUpper();
}

QString statisticAxisLabel(Statistic stat, const QString& unit) {
  QString name;
  switch (stat) {
    case Statistic::Adev: name = QCoreApplication::translate("PlotContent", "Allan deviation σ(τ)"); break;
    case Statistic::Oadev: name = QCoreApplication::translate("PlotContent", "Overlapping Allan deviation σ(τ)"); break;
    case Statistic::Mdev: name = QCoreApplication::translate("PlotContent", "Modified Allan deviation mod σ(τ)"); break;
    case Statistic::Tdev: name = QCoreApplication::translate("PlotContent", "Time deviation x(τ)"); break;
    case Statistic::Hdev: name = QCoreApplication::translate("PlotContent", "Hadamard deviation H(τ)"); break;
    case Statistic::Ohdev: name = QCoreApplication::translate("PlotContent", "Overlapping Hadamard deviation H(τ)"); break;
    case Statistic::Totdev: name = QCoreApplication::translate("PlotContent", "Total deviation σ_tot(τ)"); break;
  }
  if (unit.isEmpty()) return name;
  return QStringLiteral("%1 (%2)").arg(name, stat == Statistic::Tdev ? unit + QStringLiteral("·s") : unit);
}

const AxisRecord* proposalRecord(const AnalysisDocument& doc, const QVector<int>& axes) {
  const auto usable = [&](int run, int axis) -> const AxisRecord* {
    if (!axes.isEmpty() && !axes.contains(axis)) return nullptr;
    const AxisRecord* rec = doc.axisRecord(run, axis);
    return rec && rec->has_fit && doc.isShown(run, axis) ? rec : nullptr;
  };
  if (const AxisRecord* focus = usable(doc.focusRun(), doc.focusAxis())) return focus;
  for (int r = 0; r < doc.runCount(); ++r)
    for (int a = 0; a < doc.axisCount(); ++a)
      if (const AxisRecord* rec = usable(r, a)) return rec;
  return nullptr;
}

AllanPlotContent buildPlotContent(const AnalysisDocument& doc, const QVector<int>& axes, bool all_components,
                                  bool proposals) {
  AllanPlotContent content;
  const Session* session = doc.session();
  if (!session) return content;
  for (int r = 0; r < static_cast<int>(session->runs.size()); ++r) {
    const Run& run = session->runs[r];
    for (int a = 0; a < static_cast<int>(run.axes.size()); ++a) {
      if (!axes.isEmpty() && !axes.contains(a)) continue;
      const auto* points = doc.curve(r, a);
      if (!points) continue;
      const QString label = QStringLiteral("%1 · %2").arg(QString::fromStdString(run.name),
                                                          QString::fromStdString(run.axes[a].name));
      PlotCurve c = curveFromPoints(*points, label, a, r);
      c.run_name = QString::fromStdString(run.name);
      c.axis_name = QString::fromStdString(run.axes[a].name);
      c.visible = doc.isShown(r, a);
      // The classic curve first, so that the robust one is drawn over it.
      if (const auto* classic = doc.showClassic() ? doc.classicCurve(r, a) : nullptr) {
        PlotCurve behind = curveFromPoints(*classic, QCoreApplication::translate("PlotContent", "%1 (classic)").arg(label), a, r);
        behind.visible = c.visible;
        behind.faded = true;
        content.curves.push_back(behind);
      }
      content.curves.push_back(c);
      const AxisRecord* rec = doc.axisRecord(r, a);
      if (rec && !points->empty()) {
        const bool focus = r == doc.focusRun() && a == doc.focusAxis();
        if (PlotFit* pf = appendRecordFit(content, *rec, points->front().tau, points->back().tau, label, a, r,
                                          focus && c.visible)) {
          pf->visible = c.visible;
          pf->show_components = all_components || focus;
        }
      }
    }
  }
  if (const AxisRecord* rec = proposals ? proposalRecord(doc, axes) : nullptr)
    for (const ProposedBand& b : proposedBands(*rec)) content.proposals.push_back(PlotRegion{b.term, b.tau_min, b.tau_max});
  const RegionMap bands = doc.groupBands(axes.isEmpty() ? -1 : doc.groupOfAxis(axes.front()));
  for (auto it = bands.cbegin(); it != bands.cend(); ++it)
    content.regions.push_back(PlotRegion{it.key(), it.value().first, it.value().second});
  return content;
}

}  // namespace allanite::ui

// SPDX-License-Identifier: GPL-3.0-or-later
#include "export/record_plot.hpp"

#include <qcustomplot.h>

#include <QCoreApplication>
#include <cmath>

namespace allanite::ui {
namespace {

// Translation context of the plot texts.
struct RecordPlot {
  Q_DECLARE_TR_FUNCTIONS(RecordPlot)
};

// Stable colour index per axis name within the record.
int axisIndexOf(const AnalysisRecord& r, const std::string& axis) {
  std::vector<std::string> names;
  for (const auto& a : r.axes) {
    if (std::find(names.begin(), names.end(), a.axis) == names.end()) names.push_back(a.axis);
  }
  return static_cast<int>(std::find(names.begin(), names.end(), axis) - names.begin());
}

int runIndexOf(const AnalysisRecord& r, const std::string& run) {
  std::vector<std::string> names;
  for (const auto& a : r.axes) {
    if (std::find(names.begin(), names.end(), a.run) == names.end()) names.push_back(a.run);
  }
  return static_cast<int>(std::find(names.begin(), names.end(), run) - names.begin());
}

QString axisLabel(const AnalysisRecord& r, const AxisRecord& a) {
  bool multi_run = false;
  for (const auto& x : r.axes) multi_run = multi_run || x.run != r.axes.front().run;
  return multi_run ? QStringLiteral("%1 · %2").arg(QString::fromStdString(a.run), QString::fromStdString(a.axis))
                   : QString::fromStdString(a.axis);
}

}  // namespace

QString reportUnit(const QString& unit) {
  QString u = unit;
  // √ without parentheses where they hold a single unit, then the shared superscripts.
  u.replace(QLatin1String("sqrt(Hz)"), QStringLiteral("√Hz"));
  u.replace(QLatin1String("sqrt(s)"), QStringLiteral("√s"));
  u.replace(QLatin1Char('*'), QStringLiteral("·"));
  return prettyUnit(u);
}

QString deviationLabel(const AnalysisRecord& record, const QString& unit) {
  QString name;
  switch (record.settings.curves.stat) {
    case Statistic::Adev: name = RecordPlot::tr("Allan deviation"); break;
    case Statistic::Oadev: name = RecordPlot::tr("Overlapping Allan deviation"); break;
    case Statistic::Mdev: name = RecordPlot::tr("Modified Allan deviation"); break;
    case Statistic::Tdev: name = RecordPlot::tr("Time deviation"); break;
    case Statistic::Hdev: name = RecordPlot::tr("Hadamard deviation"); break;
    case Statistic::Ohdev: name = RecordPlot::tr("Overlapping Hadamard deviation"); break;
    case Statistic::Totdev: name = RecordPlot::tr("Total deviation"); break;
  }
  return unit.isEmpty() ? name : QStringLiteral("%1 (%2)").arg(name, reportUnit(unit));
}

AllanPlotContent plotContentForAxis(const AnalysisRecord& record, int axis_index) {
  AllanPlotContent c;
  if (axis_index < 0 || axis_index >= static_cast<int>(record.axes.size())) return c;
  const AxisRecord& a = record.axes[static_cast<std::size_t>(axis_index)];
  const QString label = axisLabel(record, a);
  c.curves.push_back(curveFromPoints(a.curve, label, axisIndexOf(record, a.axis), runIndexOf(record, a.run)));
  // The report's plot of one axis is its focus: misfit bands shaded as on screen.
  if (!a.curve.empty())
    appendRecordFit(c, a, a.curve.front().tau, a.curve.back().tau, label, axisIndexOf(record, a.axis), runIndexOf(record, a.run), true);
  for (const auto& t : a.terms) {
    if (t.region)
      c.regions.push_back(PlotRegion{QString::fromStdString(std::string(termName(t.term))), t.region->first, t.region->second});
  }
  return c;
}

AllanPlotContent plotContentForRecord(const AnalysisRecord& record) {
  AllanPlotContent c;
  for (const auto& a : record.axes) {
    const QString label = axisLabel(record, a);
    c.curves.push_back(curveFromPoints(a.curve, label, axisIndexOf(record, a.axis), runIndexOf(record, a.run)));
    c.curves.back().run_name = QString::fromStdString(a.run);  // many curves: the run × axis grid legend
    c.curves.back().axis_name = QString::fromStdString(a.axis);
    // One curve is the focus (components, misfit bands); several draw their fits only.
    const bool one = record.axes.size() == 1;
    if (!a.curve.empty())
      if (PlotFit* f = appendRecordFit(c, a, a.curve.front().tau, a.curve.back().tau, label, axisIndexOf(record, a.axis),
                                       runIndexOf(record, a.run), one))
        f->show_components = one;
  }
  return c;
}

void fillResidualPlot(QCustomPlot* plot, const AnalysisRecord& record, int axis_index) {
  plot->clearGraphs();
  plot->clearItems();
  if (axis_index < 0 || axis_index >= static_cast<int>(record.axes.size())) return;
  const AxisRecord& a = record.axes[static_cast<std::size_t>(axis_index)];
  const auto res = a.residuals();
  QVector<double> x, y;
  double ymax = 1.0;
  for (std::size_t i = 0; i < res.size(); ++i) {
    if (!std::isfinite(res[i]) || !(a.curve[i].tau > 0.0)) continue;
    x.push_back(a.curve[i].tau);
    y.push_back(100.0 * res[i]);
    ymax = std::max(ymax, std::abs(100.0 * res[i]));
  }
  setupLogAxis(plot->xAxis);
  setupLinearAxis(plot->yAxis);
  plot->xAxis->setLabel(RecordPlot::tr("Averaging time τ (s)"));
  plot->yAxis->setLabel(RecordPlot::tr("Residual (%)"));
  QCPGraph* g = plot->addGraph();
  g->setData(x, y);
  g->setLineStyle(QCPGraph::lsImpulse);
  g->setPen(QPen(axisColor(axisIndexOf(record, a.axis)), 1.2));
  g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 4));
  if (!x.isEmpty()) {
    plot->xAxis->setRange(x.front() / 1.5, x.back() * 1.5);
    auto* zero = new QCPItemStraightLine(plot);
    zero->point1->setCoords(1, 0);
    zero->point2->setCoords(10, 0);
    zero->setPen(QPen(QColor(120, 120, 120), 0.8, Qt::DashLine));
  }
  plot->yAxis->setRange(-1.15 * ymax, 1.15 * ymax);
}

}  // namespace allanite::ui

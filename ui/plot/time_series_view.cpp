// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/time_series_view.hpp"

#include <qcustomplot.h>

#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace allanite::ui {

void decimateMinMax(std::span<const double> samples, double tau0, double t0, std::int64_t first,
                    std::int64_t last, int columns, QVector<double>* keys, QVector<double>* values) {
  keys->clear();
  values->clear();
  first = std::clamp<std::int64_t>(first, 0, static_cast<std::int64_t>(samples.size()));
  last = std::clamp<std::int64_t>(last, first, static_cast<std::int64_t>(samples.size()));
  const std::int64_t n = last - first;
  if (n <= 0 || columns <= 0) return;
  if (n <= 2 * static_cast<std::int64_t>(columns)) {  // few enough: every sample
    keys->reserve(n);
    values->reserve(n);
    for (std::int64_t i = first; i < last; ++i) {
      keys->push_back(t0 + static_cast<double>(i) * tau0);
      values->push_back(samples[static_cast<std::size_t>(i)]);
    }
    return;
  }
  keys->reserve(2 * columns);
  values->reserve(2 * columns);
  for (int c = 0; c < columns; ++c) {
    const std::int64_t b = first + n * c / columns;
    const std::int64_t e = first + n * (c + 1) / columns;
    if (e <= b) continue;
    const auto [lo, hi] = std::minmax_element(samples.begin() + b, samples.begin() + e);
    const double t = t0 + static_cast<double>(b) * tau0;
    // Keep the order in which the extremes occur, so the envelope is drawn left to right.
    const bool lo_first = lo < hi;
    keys->push_back(t);
    values->push_back(lo_first ? *lo : *hi);
    keys->push_back(t + 0.5 * static_cast<double>(e - b) * tau0);
    values->push_back(lo_first ? *hi : *lo);
  }
}

TimeSeriesView::TimeSeriesView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  plot_ = new QCustomPlot(this);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->axisRect()->setRangeDrag(Qt::Horizontal);
  plot_->axisRect()->setRangeZoom(Qt::Horizontal);
  plot_->xAxis->setLabel(tr("Time (s)"));
  plot_->yAxis->setLabel(tr("Sample (SI)"));
  plot_->legend->setVisible(true);
  layout->addWidget(plot_);
  connect(plot_->xAxis, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this, [this]() {
    if (!updating_) redecimate();
  });
  applyPlotTheme(plot_, theme_);
}

void TimeSeriesView::setRun(const Run* run, int run_index) {
  Q_UNUSED(run_index);
  run_ = run;
  plot_->clearGraphs();
  visible_.clear();
  if (!run_ || run_->axes.empty()) {
    plot_->replot();
    return;
  }
  for (std::size_t a = 0; a < run_->axes.size(); ++a) {
    QCPGraph* g = plot_->addGraph();
    g->setName(QString::fromStdString(run_->axes[a].name));
    QColor c = axisColor(static_cast<int>(a));
    g->setPen(QPen(c, 1));
    g->setAdaptiveSampling(false);  // already decimated
    visible_.push_back(true);
  }
  const Axis& first = run_->axes.front();
  plot_->yAxis->setLabel(tr("Sample (%1)").arg(QString::fromStdString(first.unit)));
  updating_ = true;
  plot_->xAxis->setRange(run_->start_time, run_->start_time + first.duration());
  updating_ = false;
  redecimate();
  plot_->yAxis->rescale();
  plot_->replot();
}

void TimeSeriesView::setTheme(PlotTheme theme) {
  theme_ = theme;
  applyPlotTheme(plot_, theme);
  plot_->replot();
}

void TimeSeriesView::redecimate() {
  if (!run_) return;
  const QCPRange r = plot_->xAxis->range();
  const int columns = std::max(100, plot_->axisRect()->width());
  QVector<double> keys, values;
  for (std::size_t a = 0; a < run_->axes.size() && static_cast<int>(a) < plot_->graphCount(); ++a) {
    const Axis& axis = run_->axes[a];
    if (!(axis.tau0 > 0.0)) continue;
    const auto first = static_cast<std::int64_t>(std::floor((r.lower - run_->start_time) / axis.tau0));
    const auto last = static_cast<std::int64_t>(std::ceil((r.upper - run_->start_time) / axis.tau0)) + 1;
    decimateMinMax(axis.data, axis.tau0, run_->start_time, first, last, columns, &keys, &values);
    plot_->graph(static_cast<int>(a))->setData(keys, values, true);
  }
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

}  // namespace allanite::ui

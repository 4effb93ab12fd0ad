// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/time_series_view.hpp"

#include <qcustomplot.h>

#include <QEvent>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <utility>

#include "model/curve_groups.hpp"

namespace allanite::ui {

void decimateMinMax(std::span<const double> samples, double tau0, double t0, std::int64_t first,
                    std::int64_t last, int columns, QVector<double>* keys, QVector<double>* values,
                    const EnvelopeIndex* index) {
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
    EnvelopeIndex::Extremes x;
    if (index && index->size() == static_cast<std::int64_t>(samples.size())) {
      x = index->extremes(samples, b, e);
    } else {
      const auto [lo, hi] = std::minmax_element(samples.begin() + b, samples.begin() + e);
      x = {lo - samples.begin(), hi - samples.begin(), *lo, *hi};
    }
    const double t = t0 + static_cast<double>(b) * tau0;
    // Keep the order in which the extremes occur, so the envelope is drawn left to right.
    const bool lo_first = x.lo < x.hi;
    keys->push_back(t);
    values->push_back(lo_first ? x.lo_value : x.hi_value);
    keys->push_back(t + 0.5 * static_cast<double>(e - b) * tau0);
    values->push_back(lo_first ? x.hi_value : x.lo_value);
  }
}

TimeSeriesView::TimeSeriesView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  plot_ = new QCustomPlot(this);
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->axisRect()->setRangeDrag(Qt::Horizontal);
  plot_->axisRect()->setRangeZoom(Qt::Horizontal);
  relabel();
  plot_->legend->setVisible(true);
  legends_ = {plot_->legend};
  layout->addWidget(plot_);
  connect(plot_->xAxis, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this, [this](const QCPRange& r) {
    // The panes share the time axis.
    for (int i = 1; i < paneCount(); ++i) {
      const QSignalBlocker block(pane(i)->axis(QCPAxis::atBottom));
      pane(i)->axis(QCPAxis::atBottom)->setRange(r);
    }
    if (!updating_) redecimate();
  });
  applyPlotTheme(plot_, theme_);
  connect(plot_, &QCustomPlot::afterReplot, this, [this] { draw_pending_ = false; });
  plot_->installEventFilter(this);
}

void TimeSeriesView::requestReplot() {
  draw_pending_ = true;
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

bool TimeSeriesView::eventFilter(QObject* watched, QEvent* event) {
  // A paint before the queued replot ran (grab(), a first show) draws the layers now: the
  // plot's buffers would otherwise show what it held before.
  if (watched == plot_ && event->type() == QEvent::Paint && draw_pending_) plot_->replot(QCustomPlot::rpQueuedRefresh);
  return QWidget::eventFilter(watched, event);
}

int TimeSeriesView::paneCount() const { return plot_->axisRectCount(); }

QCPAxisRect* TimeSeriesView::pane(int index) const { return plot_->axisRect(index); }

void TimeSeriesView::setPaneCount(int count) {
  count = std::max(count, 1);
  while (plot_->axisRectCount() > count) {
    QCPAxisRect* rect = plot_->axisRect(plot_->axisRectCount() - 1);
    plot_->plotLayout()->remove(rect);  // deletes its axes and legend
    legends_.removeLast();
  }
  plot_->plotLayout()->simplify();
  while (plot_->axisRectCount() < count) {
    auto* rect = new QCPAxisRect(plot_);
    plot_->plotLayout()->addElement(plot_->plotLayout()->rowCount(), 0, rect);
    rect->setRangeDrag(Qt::Horizontal);
    rect->setRangeZoom(Qt::Horizontal);
    rect->axis(QCPAxis::atBottom)->setLabel(tr("Time (s)"));
    auto* legend = new QCPLegend;
    rect->insetLayout()->addElement(legend, Qt::AlignRight | Qt::AlignTop);
    legend->setLayer(QStringLiteral("legend"));
    legends_.push_back(legend);
    QCPAxis* x = rect->axis(QCPAxis::atBottom);
    connect(x, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this, [this](const QCPRange& r) {
      plot_->xAxis->setRange(r);  // pane 0 propagates to the others and redecimates
    });
  }
}

void TimeSeriesView::setRun(const Run* run, int run_index, RunEnvelopes envelopes) {
  Q_UNUSED(run_index);
  run_ = run;
  // clearGraphs removes legend items from the plot's own legend only: the panes' legends would
  // keep items of deleted graphs (a crash at the next replot).
  for (QCPLegend* legend : std::as_const(legends_))
    if (legend) legend->clearItems();
  plot_->clearGraphs();
  graphs_.clear();
  useEnvelopes(std::move(envelopes));
  if (!run_ || run_->axes.empty()) {
    setPaneCount(1);
    requestReplot();
    return;
  }
  const QVector<CurveGroup> groups = curveGroups(*run_);
  setPaneCount(static_cast<int>(groups.size()));
  graphs_.resize(static_cast<int>(run_->axes.size()));
  relabel();
  for (int g = 0; g < groups.size(); ++g) {
    QCPAxisRect* rect = pane(g);
    for (int a : groups[g].axes) {
      QCPGraph* graph = plot_->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
      graph->setName(QString::fromStdString(run_->axes[static_cast<std::size_t>(a)].name));
      graph->setPen(QPen(axisColor(a), 1));
      graph->setAdaptiveSampling(false);  // already decimated
      graph->removeFromLegend();
      graph->addToLegend(legends_.value(g));
      graphs_[a] = graph;
    }
  }
  const Axis& first = run_->axes.front();
  updating_ = true;
  plot_->xAxis->setRange(run_->start_time, run_->start_time + first.duration());
  updating_ = false;
  redecimate();
  for (int g = 0; g < paneCount(); ++g) pane(g)->axis(QCPAxis::atLeft)->rescale();
  applyPlotTheme(plot_, theme_);
  // Queued: the caller's replot or the event loop's draws the run once (a direct replot here
  // plus the caller's drew it twice).
  requestReplot();
}

void TimeSeriesView::useEnvelopes(RunEnvelopes envelopes) {
  envelopes_.reset();
  if (!run_) return;
  bool fits = envelopes && envelopes->size() == run_->axes.size();
  for (std::size_t a = 0; fits && a < run_->axes.size(); ++a)
    fits = (*envelopes)[a].size() == static_cast<std::int64_t>(run_->axes[a].data.size());
  if (fits) {
    envelopes_ = std::move(envelopes);
    return;
  }
  // Not built with the load (a test's run, the demo): here, once.
  std::vector<EnvelopeIndex> built;
  for (const Axis& axis : run_->axes) built.emplace_back(axis.data);
  envelopes_ = std::make_shared<const std::vector<EnvelopeIndex>>(std::move(built));
}

void TimeSeriesView::relabel() {
  plot_->xAxis->setLabel(tr("Time (s)"));
  if (!run_ || run_->axes.empty()) {
    plot_->yAxis->setLabel(tr("Sample (SI)"));
    return;
  }
  const QVector<CurveGroup> groups = curveGroups(*run_);
  for (int g = 0; g < groups.size() && g < paneCount(); ++g)
    pane(g)->axis(QCPAxis::atLeft)->setLabel(tr("Sample (%1)").arg(prettyUnit(groups[g].unit)));
}

void TimeSeriesView::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) {
    relabel();
    applyPlotTheme(plot_, theme_);  // and the new locale's tick labels
    requestReplot();
  }
  QWidget::changeEvent(event);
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
  for (std::size_t a = 0; a < run_->axes.size() && static_cast<int>(a) < graphs_.size(); ++a) {
    const Axis& axis = run_->axes[a];
    if (!(axis.tau0 > 0.0) || !graphs_[static_cast<int>(a)]) continue;
    const auto first = static_cast<std::int64_t>(std::floor((r.lower - run_->start_time) / axis.tau0));
    const auto last = static_cast<std::int64_t>(std::ceil((r.upper - run_->start_time) / axis.tau0)) + 1;
    decimateMinMax(axis.data, axis.tau0, run_->start_time, first, last, columns, &keys, &values,
                   envelopes_ && a < envelopes_->size() ? &(*envelopes_)[a] : nullptr);
    graphs_[static_cast<int>(a)]->setData(keys, values, true);
  }
  requestReplot();
}

}  // namespace allanite::ui

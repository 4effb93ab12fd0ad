// The raw time-series view: each axis decimated to a min/max envelope per pixel column, so 10⁸
// samples draw as fast as a few thousand. One stacked pane (axis rect) per quantity, with its own
// unit and legend, sharing the time axis: gyro and accel traces never share a y axis.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QVector>
#include <QWidget>
#include <span>

#include "allanite/series.hpp"
#include "model/envelope_index.hpp"
#include "plot/allan_plot.hpp"

class QCustomPlot;
class QCPAxisRect;
class QCPGraph;
class QCPLegend;

namespace allanite::ui {

// Min/max envelope of samples[first, last) in `columns` buckets: keys are bucket start times
// (t0 + i·tau0), each bucket contributes two points (min, max) at its time. With the samples'
// index (optional) the buckets read its blocks; the envelope is the same.
void decimateMinMax(std::span<const double> samples, double tau0, double t0, std::int64_t first,
                    std::int64_t last, int columns, QVector<double>* keys, QVector<double>* values,
                    const EnvelopeIndex* index = nullptr);

class TimeSeriesView : public QWidget {
  Q_OBJECT

 public:
  explicit TimeSeriesView(QWidget* parent = nullptr);

  QCustomPlot* plot() const { return plot_; }
  // Shows run `run_index` of the session (axes in colour order); the session must outlive the view's use.
  // `envelopes`: the run's indexes built with the load (AnalysisDocument::envelopes); without
  // them (or for other data) the view scans the run here.
  // The plot is drawn at the next replot (the caller's or the event loop's queued one), once; a
  // paint before that (grab()) draws it first.
  void setRun(const Run* run, int run_index, RunEnvelopes envelopes = {});
  void setTheme(PlotTheme theme);
  // The panes (axis rects) of the current run, one per quantity.
  [[nodiscard]] int paneCount() const;
  [[nodiscard]] QCPAxisRect* pane(int index) const;

 protected:
  void changeEvent(QEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void relabel();
  void useEnvelopes(RunEnvelopes envelopes);
  void redecimate();
  void setPaneCount(int count);
  void requestReplot();

  QCustomPlot* plot_;
  const Run* run_ = nullptr;
  QVector<QCPGraph*> graphs_;    // one per axis of the run
  RunEnvelopes envelopes_;       // one index per axis of the run
  QVector<QCPLegend*> legends_;  // one per pane (pane 0: the plot's own legend)
  PlotTheme theme_ = PlotTheme::Light;
  bool updating_ = false;
  bool draw_pending_ = false;  // a queued replot has not drawn yet
};

}  // namespace allanite::ui

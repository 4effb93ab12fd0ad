// Interactive weighting regions on an Allan plot: drag to create a term's τ band, drag its edges to
// resize, drag inside to move. Emits live edits while dragging and one commit on release.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QMap>
#include <QObject>
#include <QPair>
#include <QString>

#include "model/analysis_settings.hpp"
#include "plot/allan_plot.hpp"

class QCustomPlot;

namespace allanite::ui {

// RegionMap comes from model/analysis_settings.hpp

class RegionEditor : public QObject {
  Q_OBJECT

 public:
  explicit RegionEditor(QCustomPlot* plot, QObject* parent = nullptr);

  // The term new drags create; empty = editing off (the plot pans and zooms).
  [[nodiscard]] QString activeTerm() const { return active_term_; }
  void setActiveTerm(const QString& term);

  // Keyed "N" or "N@gx" (a band of one axis); signals carry the key.
  [[nodiscard]] const RegionMap& regions() const { return regions_; }
  void setRegions(const RegionMap& regions);   // does not emit
  void setTheme(PlotTheme theme) { theme_ = theme; }

  [[nodiscard]] bool isDragging() const { return mode_ != Mode::None; }

  // Re-creates the band items (call after the plot's items were cleared). Does not replot.
  void rebuild();

 signals:
  void regionEdited(const QString& term, double tau_min, double tau_max);     // live, while dragging
  // On release; old_min/old_max are 0 when the region did not exist before.
  void regionCommitted(const QString& term, double tau_min, double tau_max, double old_min, double old_max);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  enum class Mode { None, Create, Move, ResizeMin, ResizeMax };
  void updateBand(const QString& term);
  double tauAt(double pixel_x) const;

  QCustomPlot* plot_;
  QString active_term_;
  RegionMap regions_;
  AllanPlotItems items_;
  PlotTheme theme_ = PlotTheme::Light;
  Mode mode_ = Mode::None;
  QString drag_term_;
  double press_tau_ = 0.0;
  QPair<double, double> before_{0.0, 0.0};
  bool existed_ = false;
};

}  // namespace allanite::ui

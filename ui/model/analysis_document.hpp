// The workbench document: the loaded session, its stability curves, the analysis settings
// (with undo/redo) and which runs × axes are shown. No widgets; the main window observes it.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QString>
#include <QVector>
#include <memory>
#include <vector>

#include "allanite/series.hpp"
#include "allanite/statistics.hpp"
#include "model/analysis_settings.hpp"

class QUndoStack;

namespace allanite::ui {

using CurveGrid = QVector<QVector<std::vector<DevPoint>>>;  // [run][axis]

class AnalysisDocument : public QObject {
  Q_OBJECT

 public:
  explicit AnalysisDocument(QObject* parent = nullptr);

  [[nodiscard]] const Session* session() const { return session_.get(); }
  [[nodiscard]] std::shared_ptr<const Session> sharedSession() const { return session_; }
  [[nodiscard]] QString sourceName() const { return source_; }
  [[nodiscard]] int runCount() const;
  [[nodiscard]] int axisCount() const;  // of the first run (all runs share their axes)

  // Replaces the session and its curves (computed with `computed_with`'s statistic, grid, level).
  // Clears the regions and the undo history.
  void setSession(std::shared_ptr<const Session> session, CurveGrid curves,
                  const AnalysisSettings& computed_with, const QString& source);
  [[nodiscard]] const CurveGrid& curves() const { return curves_; }
  [[nodiscard]] const std::vector<DevPoint>* curve(int run, int axis) const;
  // Replaces the curves after a recomputation; takes over their statistic, grid and level.
  void setCurves(CurveGrid curves, const AnalysisSettings& computed_with);

  [[nodiscard]] const AnalysisSettings& settings() const { return settings_; }
  // Records an undoable change of the fit settings: terms, method, regions (a no-op when nothing
  // changed). Statistic, τ grid and CI level change only with new curves (setCurves).
  void changeSettings(const AnalysisSettings& settings, const QString& description);
  // Applies settings without an undo entry (used by the undo commands).
  void applySettings(const AnalysisSettings& settings);
  [[nodiscard]] QUndoStack* undoStack() const { return undo_; }

  [[nodiscard]] bool isShown(int run, int axis) const;
  void setShown(int run, int axis, bool shown);
  // The run × axis whose fit components are drawn.
  [[nodiscard]] int focusRun() const { return focus_run_; }
  [[nodiscard]] int focusAxis() const { return focus_axis_; }
  void setFocus(int run, int axis);

 signals:
  void sessionChanged();
  void curvesChanged();
  // `previous` lets observers decide between a recomputation (statistic, grid, CI) and a refit.
  void settingsChanged(const allanite::ui::AnalysisSettings& previous);
  void visibilityChanged();

 private:
  std::shared_ptr<const Session> session_;
  QString source_;
  CurveGrid curves_;
  AnalysisSettings settings_;
  QVector<QVector<bool>> shown_;
  int focus_run_ = 0;
  int focus_axis_ = 0;
  QUndoStack* undo_;
};

}  // namespace allanite::ui

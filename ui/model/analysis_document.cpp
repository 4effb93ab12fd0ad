// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/analysis_document.hpp"

#include <QUndoStack>

#include "model/settings_command.hpp"

namespace allanite::ui {

AnalysisDocument::AnalysisDocument(QObject* parent) : QObject(parent), undo_(new QUndoStack(this)) {}

int AnalysisDocument::runCount() const { return session_ ? static_cast<int>(session_->runs.size()) : 0; }

int AnalysisDocument::axisCount() const {
  return runCount() > 0 ? static_cast<int>(session_->runs.front().axes.size()) : 0;
}

void AnalysisDocument::setSession(std::shared_ptr<const Session> session, CurveGrid curves,
                                  const AnalysisSettings& computed_with, const QString& source) {
  settings_.stat = computed_with.stat;
  settings_.grid = computed_with.grid;
  settings_.ci_level = computed_with.ci_level;
  session_ = std::move(session);
  source_ = source;
  curves_ = std::move(curves);
  shown_.clear();
  for (int r = 0; r < runCount(); ++r)
    shown_.push_back(QVector<bool>(static_cast<int>(session_->runs[r].axes.size()), true));
  focus_run_ = 0;
  focus_axis_ = 0;
  // Regions belong to the data they were drawn on.
  settings_.regions.clear();
  undo_->clear();
  emit sessionChanged();
  emit curvesChanged();
}

const std::vector<DevPoint>* AnalysisDocument::curve(int run, int axis) const {
  if (run < 0 || run >= curves_.size() || axis < 0 || axis >= curves_[run].size()) return nullptr;
  return &curves_[run][axis];
}

void AnalysisDocument::setCurves(CurveGrid curves, const AnalysisSettings& computed_with) {
  curves_ = std::move(curves);
  settings_.stat = computed_with.stat;
  settings_.grid = computed_with.grid;
  settings_.ci_level = computed_with.ci_level;
  emit curvesChanged();
}

void AnalysisDocument::changeSettings(const AnalysisSettings& settings, const QString& description) {
  AnalysisSettings fit_only = settings_;
  fit_only.terms = settings.terms;
  fit_only.weighted_fit = settings.weighted_fit;
  fit_only.regions = settings.regions;
  if (fit_only == settings_) return;
  undo_->push(new SettingsCommand(this, settings_, fit_only, description));
}

void AnalysisDocument::applySettings(const AnalysisSettings& settings) {
  const AnalysisSettings previous = settings_;
  // Statistic, grid and level follow the curves (set by setCurves); undo covers the fit choices.
  settings_.terms = settings.terms;
  settings_.weighted_fit = settings.weighted_fit;
  settings_.regions = settings.regions;
  emit settingsChanged(previous);
}

bool AnalysisDocument::isShown(int run, int axis) const {
  return run >= 0 && run < shown_.size() && axis >= 0 && axis < shown_[run].size() && shown_[run][axis];
}

void AnalysisDocument::setShown(int run, int axis, bool shown) {
  if (run < 0 || run >= shown_.size() || axis < 0 || axis >= shown_[run].size()) return;
  if (shown_[run][axis] == shown) return;
  shown_[run][axis] = shown;
  emit visibilityChanged();
}

void AnalysisDocument::setFocus(int run, int axis) {
  if (run == focus_run_ && axis == focus_axis_) return;
  focus_run_ = run;
  focus_axis_ = axis;
  emit visibilityChanged();
}

}  // namespace allanite::ui

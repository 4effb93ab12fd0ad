// Undo command for a change of the analysis settings (regions, terms, statistic, ...).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QUndoCommand>

#include "model/analysis_settings.hpp"

namespace allanite::ui {

class AnalysisDocument;

class SettingsCommand : public QUndoCommand {
 public:
  SettingsCommand(AnalysisDocument* doc, AnalysisSettings before, AnalysisSettings after, const QString& text);
  void undo() override;
  void redo() override;

 private:
  AnalysisDocument* doc_;
  AnalysisSettings before_, after_;
};

}  // namespace allanite::ui

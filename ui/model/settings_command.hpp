// Undo command for a change of the analysis settings (regions, terms, statistic, ...).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QUndoCommand>
#include <memory>

#include "allanite/analysis_record.hpp"

#include "model/analysis_settings.hpp"

namespace allanite::ui {

class AnalysisDocument;

class SettingsCommand : public QUndoCommand {
 public:
  // `fitted`: the results of `after`, fitted already (AnalysisDocument::adoptFit): the first redo
  // takes them instead of refitting; later ones refit.
  SettingsCommand(AnalysisDocument* doc, AnalysisSettings before, AnalysisSettings after, const QString& text,
                  std::shared_ptr<AnalysisRecord> fitted = {}, double fit_ms = 0.0);
  void undo() override;
  void redo() override;

 private:
  AnalysisDocument* doc_;
  AnalysisSettings before_, after_;
  std::shared_ptr<AnalysisRecord> fitted_;
  double fit_ms_ = 0.0;
};

}  // namespace allanite::ui

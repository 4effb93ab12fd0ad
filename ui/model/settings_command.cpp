// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/settings_command.hpp"

#include "model/analysis_document.hpp"

namespace allanite::ui {

SettingsCommand::SettingsCommand(AnalysisDocument* doc, AnalysisSettings before, AnalysisSettings after,
                                 const QString& text, std::shared_ptr<AnalysisRecord> fitted, double fit_ms)
    : QUndoCommand(text),
      doc_(doc),
      before_(std::move(before)),
      after_(std::move(after)),
      fitted_(std::move(fitted)),
      fit_ms_(fit_ms) {}

void SettingsCommand::undo() { doc_->applySettings(before_); }
void SettingsCommand::redo() {
  if (fitted_) {
    auto fitted = std::move(fitted_);
    doc_->adoptResults(after_, std::move(*fitted), fit_ms_);
    return;
  }
  doc_->applySettings(after_);
}

}  // namespace allanite::ui

// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/settings_command.hpp"

#include "model/analysis_document.hpp"

namespace allanite::ui {

SettingsCommand::SettingsCommand(AnalysisDocument* doc, AnalysisSettings before, AnalysisSettings after,
                                 const QString& text)
    : QUndoCommand(text), doc_(doc), before_(std::move(before)), after_(std::move(after)) {}

void SettingsCommand::undo() { doc_->applySettings(before_); }
void SettingsCommand::redo() { doc_->applySettings(after_); }

}  // namespace allanite::ui

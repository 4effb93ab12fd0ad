// Replaying a project headless: the project's import options and its stored settings through
// the core pipeline (pipeline.hpp), so `allanite-cli run` gives the numbers that were saved.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QStringList>

#include "allanite/analysis_settings.hpp"
#include "allanite/progress.hpp"
#include "model/analysis_settings.hpp"
#include "project/project_file.hpp"

namespace allanite::ui {

// Re-imports the project's data (after verifyProjectData) or re-simulates the demo session, and
// recomputes every result with allanite::analyze. Fails like verifyProjectData, the importer or
// the pipeline.
Result<AnalysisRecord> replayProject(const Project& project, const QString& project_path,
                                     const ProgressFn& progress = {});

// Differences between two records' numbers (core's compareRecords, as QStrings).
QStringList compareRecords(const AnalysisRecord& stored, const AnalysisRecord& fresh, int limit = 10);

}  // namespace allanite::ui

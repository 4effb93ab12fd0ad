// Replaying a project headless: the same import, statistic and fit options the workbench uses
// (AnalysisSettings::statOptions, fitOptions), so `allanite-cli run` gives the GUI's numbers.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QStringList>

#include "allanite/record_builder.hpp"
#include "model/analysis_settings.hpp"
#include "project/project_file.hpp"

namespace allanite::ui {

// The pipeline options of the workbench settings (no fit for statistics the model does not apply to).
PipelineOptions pipelineOptions(const AnalysisSettings& settings);

// Re-imports the project's data (after verifyProjectData) or re-simulates the demo session, and
// recomputes every result. Fails like verifyProjectData, the importer or analyzeSession.
Result<AnalysisRecord> replayProject(const Project& project, const QString& project_path,
                                     const ProgressFn& progress = {});

// Differences between two records' numbers (curves, coefficients, bias accuracy), one line each
// (at most `limit`); empty when every number is identical.
QStringList compareRecords(const AnalysisRecord& stored, const AnalysisRecord& fresh, int limit = 10);

}  // namespace allanite::ui

// The analysis steps the workbench runs on a session: curves for every run × axis, then a noise
// model fit of each curve. Plain functions (thread-safe), called from jobs or the GUI thread.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QVector>
#include <optional>

#include "allanite/analysis_settings.hpp"
#include "allanite/fit.hpp"
#include "allanite/series.hpp"
#include "model/analysis_document.hpp"

namespace allanite::ui {

// The statistic of every axis of every run. Fails on the first error (TooShort, Cancelled, ...).
Result<CurveGrid> computeCurves(const Session& session, const AnalysisSettings& settings,
                                const ProgressFn& progress = {});

// Whether the noise model applies to the statistic: core's (analysis_settings.hpp).
using allanite::statisticIsFittable;

FitOptions fitOptions(const AnalysisSettings& settings);

// Fits every curve (a fit of ~100 points takes about a millisecond: run on the GUI thread).
FitGrid fitCurves(const CurveGrid& curves, const AnalysisSettings& settings);

}  // namespace allanite::ui

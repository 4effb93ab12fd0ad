// What the fitted models are made of, in words, for the workbench and the report alike: the
// requested terms, whether and how model selection applies (AnalysisSettings::select_terms) and
// which term sets it chose.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QStringList>

#include "allanite/analysis_record.hpp"

namespace allanite::ui {

// The requested terms, "N, B, K" (then "GM", "SIN"), enabledTermNames' order.
QString requestedTermsText(const AnalysisSettings& settings);
// Whether model selection is on and what it does with these settings (off; on but not applied with
// the paper's method; on, with curves that have a region fitted as given), translated.
QString modelSelectionText(const AnalysisSettings& settings);
// The term sets the fits ended with and on how many curves: "N,B,K (6), N,B,K,GM1 (3)", most
// frequent first; "" without a fit.
QString chosenSetsText(const AnalysisRecord& record);
// One line per fitted run × axis: "run 1 · gx: N,B,K — <model_selection>" (the selection's
// moves, or the set alone when the terms were given).
QStringList chosenSetLines(const AnalysisRecord& record);

}  // namespace allanite::ui

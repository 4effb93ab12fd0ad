// The region proposal of a fit (core proposeRegions, model_select.hpp) as the workbench shows and
// adopts it: each fitted term's τ band where it dominates the model, edges between the curve's
// points so that the bands tile the fitted range, and the settings that take the power-law terms'
// bands as weighting regions (the paper's per-term regions) to be dragged further.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QVector>

#include "allanite/analysis_record.hpp"

namespace allanite::ui {

struct ProposedBand {
  QString term;          // "N", "B", "GM1", "SIN1", ... (modelTermNames)
  double tau_min = 0.0;  // s
  double tau_max = 0.0;  // s
};

// Where each term of the record's model dominates over its fitted points (fit_range), in τ
// order; a band's edges lie at the geometric midpoints to its neighbours' points (a band of one
// point keeps a visible width). Empty without a fit.
QVector<ProposedBand> proposedBands(const AxisRecord& record);

// `settings` with the proposal of `record` adopted under `scope` (as AnalysisSettings'
// scoped_regions; "" = every curve): each power-law term's band becomes its region (a term that
// dominates in two stretches takes its widest), every term of the model is fitted (the chosen
// Gauss–Markov or sinusoid term included, as fit.gauss_markov / fit.sinusoid). Terms that leave
// the model lose their regions in that scope. Unchanged without a fit or a band.
AnalysisSettings adoptProposal(AnalysisSettings settings, const QString& scope, const AxisRecord& record);

}  // namespace allanite::ui

// Turns the document (curves, its fits, regions, visibility) into AllanPlotContent.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>

#include "model/analysis_document.hpp"
#include "plot/allan_plot.hpp"

namespace allanite::ui {

// Components are drawn for the focus run × axis only (all runs at once would hide the data); pass
// all_components = true for a report plot of a single run or to draw every run's components.
// `axes`: only these axes (one curve group's pane); empty = every axis.
// `proposals`: with the region proposal of proposalRecord(doc, axes).
AllanPlotContent buildPlotContent(const AnalysisDocument& doc, const QVector<int>& axes = {},
                                  bool all_components = false, bool proposals = false);

// The run × axis whose region proposal a pane of `axes` shows: the focus curve when it is one of
// them and shown, else the first shown fitted one (run-major); nullptr when none is fitted.
const AxisRecord* proposalRecord(const AnalysisDocument& doc, const QVector<int>& axes);

// The y-axis label of a statistic with the unit of the data, e.g. "Allan deviation σ(τ) (m/s^2)".
QString statisticAxisLabel(Statistic stat, const QString& unit);
// Short display name: "ADEV", "OADEV", ...
QString statisticShortName(Statistic stat);

}  // namespace allanite::ui

// Plot content for an AnalysisRecord: the measured curves with CIs, the fitted model, its
// components and the τ_opt marker, ready for fillAllanPlot / exportAllanPlot.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>

#include "allanite/analysis_record.hpp"
#include "plot/allan_plot.hpp"

class QCustomPlot;

namespace allanite::ui {

// One axis record (curve, fit, components, regions).
AllanPlotContent plotContentForAxis(const AnalysisRecord& record, int axis_index);
// Every axis record of the record in one plot (components left out when there are several curves).
AllanPlotContent plotContentForRecord(const AnalysisRecord& record);
// The y-axis label for the record's statistic and unit, e.g. "Overlapping Allan deviation (m/s²)".
QString deviationLabel(const AnalysisRecord& record, const QString& unit);

// A unit for display: "m/s^2*sqrt(s)" -> "m/s²·√s".
QString reportUnit(const QString& unit);

// Fills `plot` with the relative fit residuals (dev − model)/model in % of one axis record, log τ.
void fillResidualPlot(QCustomPlot* plot, const AnalysisRecord& record, int axis_index);

}  // namespace allanite::ui

// Saves a QCustomPlot as PNG (with a scale factor), SVG (QSvgGenerator + QCPPainter) or PDF.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QSize>
#include <QString>
#include <QVector>

#include "plot/allan_plot.hpp"

class QCustomPlot;

namespace allanite::ui {

enum class PlotFormat { Png, Svg, Pdf };

// From the file suffix (png, svg, pdf; case-insensitive); nullopt-like false when unknown.
bool plotFormatFromPath(const QString& path, PlotFormat* format);

// Writes the plot at `size` logical pixels (0×0: the widget's size); PNG pixels = size × scale.
// Returns false and sets *error when the file cannot be written.
bool exportPlot(QCustomPlot* plot, const QString& path, PlotFormat format, QSize size, double scale = 1.0,
                QString* error = nullptr);

// Writes several plots side by side (one pane per quantity) into one file of `size`; each plot
// gets an equal share of the width. One plot: exportPlot.
bool exportPlots(const QVector<QCustomPlot*>& plots, const QString& path, PlotFormat format, QSize size,
                 double scale = 1.0, QString* error = nullptr);

// Renders `content` into a fresh off-screen plot (light theme unless options say otherwise) and
// writes it; works headless (reports, CLI). x/y ranges are kept from options when rescale is off.
bool exportAllanPlot(const AllanPlotContent& content, const AllanPlotOptions& options, const QString& path,
                     PlotFormat format, QSize size, double scale = 1.0, QString* error = nullptr);

}  // namespace allanite::ui

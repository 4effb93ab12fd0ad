// Fills any QCustomPlot with Allan-deviation curves, fits, components, regions and τ_opt markers.
// Independent of the main window, so reports can render the same plot headless.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QColor>
#include <QHash>
#include <QString>
#include <QVector>
#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/noise_model.hpp"
#include "allanite/statistics.hpp"

class QCustomPlot;
class QCPAbstractLegendItem;
class QCPAxis;
class QCPGraph;
class QCPLegend;
class QCPItemRect;
class QCPItemText;

namespace allanite::ui {

enum class PlotTheme { Light, Dark };
enum class CiStyle { None, Bars, Band };

// One measured stability curve (one run × one axis). lo/hi may be empty or NaN per point.
struct PlotCurve {
  QString label;                 // legend text, e.g. "run 1 · X"
  QVector<double> tau, dev, lo, hi;
  QVector<bool> non_gaussian;    // per point: DevPoint::non_gaussian (its interval is unreliable)
  int axis_index = 0;            // picks the colour
  int run_index = 0;             // picks the line style and marker
  QString run_name, axis_name;   // the grid legend's row and column ("": the curve is listed alone)
  bool visible = true;
  bool faded = false;            // drawn lighter and thinner, without intervals or markers (the
                                 // classic curve behind a robust one)
};

// A per-term component of a fitted model (drawn dashed).
struct PlotComponent {
  QString term;                  // "Q", "N", "B", "K", "R", "GM1".."GM3", "SIN1" (modelTermNames)
  QVector<double> tau, dev;
};

// A fitted model curve for one run × axis, with its components and bias-accuracy optimum.
struct PlotFit {
  QString label;
  QVector<double> tau, dev;
  QVector<PlotComponent> components;
  int axis_index = 0;
  int run_index = 0;
  double tau_opt = 0.0;          // s; <= 0 or NaN: no marker
  double sigma_min = 0.0;        // deviation at tau_opt
  bool show_components = true;
  bool visible = true;
};

// A weighting region for one noise term: a labelled translucent band over [tau_min, tau_max].
struct PlotRegion {
  QString term;                  // "N", or "N@gx" for a band of one axis
  double tau_min = 0.0;
  double tau_max = 0.0;
};

// A tau band where the focus fit's residuals leave the model's 95 % band (fit_quality.misfit_bands).
struct PlotMisfit {
  double tau_min = 0.0;
  double tau_max = 0.0;
  QString tooltip;               // who and why, for the readout
};

struct AllanPlotContent {
  QVector<PlotCurve> curves;
  QVector<PlotFit> fits;
  QVector<PlotRegion> regions;
  QVector<PlotMisfit> misfits;   // shaded behind the curves
  // A fit's region proposal (where each term dominates; term "N", "GM1", ...): dotted bands
  // labelled at the bottom, behind the curves.
  QVector<PlotRegion> proposals;
};

struct AllanPlotOptions {
  PlotTheme theme = PlotTheme::Light;
  CiStyle ci = CiStyle::Bars;
  bool show_fits = true;
  bool show_components = true;
  bool show_tau_opt = true;
  bool show_legend = true;       // in its own column right of the axes, never over the data
  // From this many curves (the classic ones behind robust curves not counted) the curves' legend is
  // a run × axis grid: a row per run (its marker and dash), a column per axis (its colour), a cell
  // per curve (greyed when hidden). 0: never.
  int grid_legend_from = 10;
  bool rescale = true;           // fit the axis ranges to the content
  QString title;                 // empty: no title row
  QString x_label;               // empty: the default "Averaging time τ (s)"
  QString y_label;               // empty: the default "Allan deviation σ(τ)"
};

// What fillAllanPlot created, for callers that make items interactive.
struct AllanPlotItems {
  QVector<QCPGraph*> curve_graphs;               // parallel to content.curves
  QVector<QCPGraph*> non_gaussian_graphs;        // open-square markers of the non-Gaussian points
  QVector<QCPGraph*> fit_graphs;                 // parallel to content.fits
  QVector<QCPGraph*> band_graphs;                // CiStyle::Band: each curve's solid band (upper edge; NaN at
                                                 // its non-Gaussian points)
  QVector<QCPGraph*> non_gaussian_band_graphs;   // the hatched, dashed band over its non-Gaussian points
  QVector<QCPGraph*> component_graphs;           // dashed per-term lines of the drawn fits
  QHash<QString, QCPItemRect*> region_rects;     // by term
  QHash<QString, QCPItemText*> region_labels;    // by term
  QVector<QCPItemRect*> misfit_rects;            // parallel to content.misfits
  QVector<QCPItemRect*> proposal_rects;          // parallel to content.proposals
  QVector<QCPItemText*> proposal_labels;         // parallel to content.proposals
  QCPLegend* curve_grid = nullptr;               // the grid legend (options.grid_legend_from), or nullptr
  // The grid legend's cells and its run and axis headers: the content.curves indices each shows or
  // hides when clicked.
  QHash<QCPAbstractLegendItem*, QVector<int>> legend_curves;
};

// Legend text of the non-Gaussian markers ("non-Gaussian: interval unreliable").
QString nonGaussianLegend();

// "m/s^2" -> "m/s²" for labels.
QString prettyUnit(const QString& unit);

// Colours and styles shared by every Allanite plot.
QColor axisColor(int axis_index);
QColor termColor(const QString& term);
Qt::PenStyle runPenStyle(int run_index);

// A log axis with "10ⁿ" tick labels (formatDecade: superscript digits in every language).
void setupLogAxis(QCPAxis* axis);
// A linear axis whose tick labels are formatValue's (the tables' number format).
void setupLinearAxis(QCPAxis* axis);
// Sets log axes with 10ⁿ labels on x and y.
void setupLogAxes(QCustomPlot* plot);
// Backgrounds, axis pens, grid and legend for the theme; tick labels in the display locale (a
// linear axis with QCustomPlot's default ticker gets formatValue's labels, as in the tables).
void applyPlotTheme(QCustomPlot* plot, PlotTheme theme);

// Clears the plot's graphs and items and fills it; returns the created objects. Does not replot.
AllanPlotItems fillAllanPlot(QCustomPlot* plot, const AllanPlotContent& content,
                             const AllanPlotOptions& options);

// Adds one region band (rectangle spanning the full height plus a label at its top). Does not replot.
void addRegionBand(QCustomPlot* plot, const PlotRegion& region, PlotTheme theme, AllanPlotItems* items);

// Builds a plot curve from core points (dev_lo/dev_hi NaN stay NaN; the plot skips them).
PlotCurve curveFromPoints(const std::vector<DevPoint>& points, const QString& label, int axis_index,
                          int run_index);

// Samples a noise model as a deviation curve over [tau_lo, tau_hi] (log-spaced points), with one
// dashed component per enabled term with a positive coefficient, each Gauss–Markov term (GM1..GM3)
// and the sinusoid (SIN1).
PlotFit fitFromModel(const NoiseModel& model, double tau_lo, double tau_hi, const QString& label,
                     int axis_index, int run_index, int points = 160);
// The fit of one run × axis record appended to `content` the one way every plot draws it (the
// workbench's panes and exports, reports, the CLI's --plot): fitFromModel over [tau_lo, tau_hi]
// with the legend naming the chosen terms, the τ_opt marker, and with `shade_misfits` (the focus
// curve) the bands where the data leave an inadequate model's 95 % band. Returns the fit; nullptr
// (nothing appended) without a fit.
PlotFit* appendRecordFit(AllanPlotContent& content, const AxisRecord& rec, double tau_lo, double tau_hi,
                         const QString& curve_label, int axis_index, int run_index, bool shade_misfits);
// The legend text of a curve's fit: "gx fit (N,B,K)" naming the chosen term set, or `curve_label`
// without one.
QString fitLegendLabel(const QString& curve_label, const std::string& model_terms);

}  // namespace allanite::ui

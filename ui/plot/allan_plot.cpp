// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/allan_plot.hpp"

#include <qcustomplot.h>

#include <QCoreApplication>
#include <cmath>
#include <typeinfo>

#include "model/analysis_settings.hpp"
#include "model/number_format.hpp"
#include <limits>

namespace allanite::ui {
namespace {

constexpr const char* kRegionLayer = "regions";

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

QCPScatterStyle::ScatterShape runShape(int run_index) {
  static const QCPScatterStyle::ScatterShape kShapes[] = {
      QCPScatterStyle::ssDisc, QCPScatterStyle::ssSquare, QCPScatterStyle::ssTriangle,
      QCPScatterStyle::ssDiamond, QCPScatterStyle::ssCross, QCPScatterStyle::ssStar};
  return kShapes[static_cast<unsigned>(run_index) % std::size(kShapes)];
}

QCPLayer* regionLayer(QCustomPlot* plot) {
  if (QCPLayer* layer = plot->layer(QString::fromLatin1(kRegionLayer))) return layer;
  plot->addLayer(QString::fromLatin1(kRegionLayer), plot->layer(QStringLiteral("grid")), QCustomPlot::limAbove);
  return plot->layer(QString::fromLatin1(kRegionLayer));
}

// A full-height band over [tau_lo, tau_hi] on the region layer (behind the data), not selectable.
QCPItemRect* tauBand(QCustomPlot* plot, double tau_lo, double tau_hi, const QBrush& brush, const QPen& pen) {
  auto* rect = new QCPItemRect(plot);
  rect->setLayer(regionLayer(plot));
  for (QCPItemPosition* pos : {rect->topLeft, rect->bottomRight}) {
    pos->setTypeX(QCPItemPosition::ptPlotCoords);
    pos->setTypeY(QCPItemPosition::ptAxisRectRatio);
  }
  rect->topLeft->setCoords(tau_lo, 0.0);
  rect->bottomRight->setCoords(tau_hi, 1.0);
  rect->setBrush(brush);
  rect->setPen(pen);
  rect->setSelectable(false);
  rect->setClipToAxisRect(true);
  return rect;
}

struct Bounds {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = 0.0;
  double y_lo = std::numeric_limits<double>::infinity(), y_hi = 0.0;
  void add(double x, double y) {
    if (!positive(x) || !positive(y)) return;
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  }
  [[nodiscard]] bool valid() const { return x_hi > 0.0 && y_hi > 0.0; }
};

// Decade labels as text, "10⁻³" (QCustomPlot's "eb" powers look for a Latin 'e' in the label:
// in Ukrainian, whose exponent symbol is "Е", every tick read "1Е-03").
class DecadeTicker : public QCPAxisTickerLog {
 protected:
  QString getTickLabel(double tick, const QLocale&, QChar, int) override { return formatDecade(tick); }
};

// Linear tick labels in the tables' number format (formatValue: the locale's decimal separator,
// no grouping, a plain "e").
class NumberTicker : public QCPAxisTicker {
 protected:
  QString getTickLabel(double tick, const QLocale&, QChar, int precision) override { return formatValue(tick, precision); }
};

// The legend column right of the axis rect (beside the title row's axis row), never over the
// data: with a few curves an inset covered a corner, with 18 it covered the plot. The column is a
// grid of its own: row 0 the curves' grid legend when there is one, row 1 the legend, both as tall
// as their entries, and an empty element below that takes the rest of the height (a legend
// stretched to the axis rect's height spread its entries over it). Its right and bottom margins
// keep the legends' frames inside the widget (a frame on the last pixel column was cut off at the
// splitter between panes).
QCPLayoutGrid* legendColumn(QCustomPlot* plot) {
  QCPLegend* legend = plot->legend;
  QCPLayoutGrid* grid = plot->plotLayout();
  if (legend->layout() && legend->layout()->layout() == grid) return static_cast<QCPLayoutGrid*>(legend->layout());
  if (QCPLayout* inset = legend->layout()) inset->take(legend);
  auto* column = new QCPLayoutGrid;
  const int row = grid->rowCount() - 1;  // the axis rect's row (a title row may sit above)
  grid->addElement(row, 1, column);
  grid->setColumnStretchFactor(1, 0.001);  // as narrow as its entries
  column->addElement(1, 0, legend);
  column->addElement(2, 0, new QCPLayoutElement(plot));
  column->setRowStretchFactor(0, 0.001);
  column->setRowStretchFactor(1, 0.001);
  column->setRowStretchFactor(2, 1.0);
  column->setRowSpacing(0);  // 4 px between the grid legend and the legend when there is a grid
  column->setMargins(QMargins(0, 0, 3, 2));
  legend->setMargins(QMargins(4, 4, 4, 4));
  return column;
}

// A text cell of the grid legend: a run's or an axis's name, or the empty corner.
class LegendTextCell : public QCPAbstractLegendItem {
 public:
  LegendTextCell(QCPLegend* parent, const QString& text, Qt::Alignment align)
      : QCPAbstractLegendItem(parent), text_(text), align_(align) {}

 protected:
  void draw(QCPPainter* painter) override {
    painter->setFont(font());
    painter->setPen(QPen(textColor()));
    painter->drawText(rect(), static_cast<int>(align_ | Qt::AlignVCenter), text_);
  }
  QSize minimumOuterSizeHint() const override {
    const QFontMetrics metrics(font());
    return QSize(metrics.horizontalAdvance(text_) + mMargins.left() + mMargins.right(),
                 metrics.height() + mMargins.top() + mMargins.bottom());
  }

 private:
  QString text_;
  Qt::Alignment align_;
};

// A curve's cell of the grid legend: a stroke in its pen with its marker; grey when hidden.
class LegendCurveCell : public QCPAbstractLegendItem {
 public:
  LegendCurveCell(QCPLegend* parent, const QCPGraph* graph, bool shown)
      : QCPAbstractLegendItem(parent), pen_(graph->pen()), marker_(graph->scatterStyle()), shown_(shown) {}

 protected:
  void draw(QCPPainter* painter) override {
    QPen pen = pen_;
    QCPScatterStyle marker = marker_;
    if (!shown_) {
      const QColor grey(150, 150, 150, 160);
      pen.setColor(grey);
      marker.setPen(QPen(grey));
      marker.setBrush(Qt::NoBrush);
    }
    const QRectF r = rect();
    const double y = r.center().y();
    painter->setPen(pen);
    painter->drawLine(QLineF(r.left() + 2, y, r.right() - 2, y));
    marker.applyTo(painter, pen);
    marker.drawShape(painter, r.center());
  }
  QSize minimumOuterSizeHint() const override {
    return QSize(28 + mMargins.left() + mMargins.right(), QFontMetrics(font()).height() + mMargins.top() + mMargins.bottom());
  }

 private:
  QPen pen_;
  QCPScatterStyle marker_;
  bool shown_;
};

// The curves' legend as a run × axis grid (AllanPlotOptions::grid_legend_from) in row 0 of the
// legend column: the curves leave the flat legend, which keeps the fits, terms and markers.
void placeCurveGrid(QCustomPlot* plot, const AllanPlotContent& content, const AllanPlotOptions& options,
                    AllanPlotItems& items) {
  QCPLayoutGrid* column = legendColumn(plot);
  // (element() on an empty cell prints a warning: ask hasElement first.)
  if (column->hasElement(0, 0))
    if (QCPLayoutElement* old = column->element(0, 0)) column->remove(old);  // deletes its cells
  column->setRowSpacing(0);
  QVector<int> runs, axes;  // run_index / axis_index in order of appearance
  QStringList run_names, axis_names;
  QHash<QPair<int, int>, int> cell;  // (run, axis) -> content.curves index
  int curves = 0;
  for (int k = 0; k < content.curves.size(); ++k) {
    const PlotCurve& c = content.curves[k];
    if (c.faded) continue;
    ++curves;
    if (c.run_name.isEmpty() || c.axis_name.isEmpty()) return;  // a curve without a row or column
    if (!runs.contains(c.run_index)) {
      runs << c.run_index;
      run_names << c.run_name;
    }
    if (!axes.contains(c.axis_index)) {
      axes << c.axis_index;
      axis_names << c.axis_name;
    }
    cell.insert({c.run_index, c.axis_index}, k);
  }
  if (!options.show_legend || options.grid_legend_from <= 0 || curves < options.grid_legend_from) return;
  auto* grid = new QCPLegend;
  column->addElement(0, 0, grid);
  grid->setLayer(QStringLiteral("legend"));
  grid->setFont(plot->legend->font());
  grid->setMargins(QMargins(4, 4, 4, 4));
  grid->setRowSpacing(-2);
  grid->setColumnSpacing(2);
  grid->setSelectableParts(QCPLegend::spItems);
  const auto add = [&](int row, int col, QCPAbstractLegendItem* item, QVector<int> shows) {
    grid->addElement(row, col, item);
    if (!shows.isEmpty()) items.legend_curves.insert(item, std::move(shows));
  };
  add(0, 0, new LegendTextCell(grid, QString(), Qt::AlignLeft), {});
  for (int j = 0; j < axes.size(); ++j) {
    QVector<int> column_curves;
    for (int r : std::as_const(runs))
      if (cell.contains({r, axes[j]})) column_curves << cell.value({r, axes[j]});
    add(0, 1 + j, new LegendTextCell(grid, axis_names[j], Qt::AlignHCenter), column_curves);
  }
  for (int i = 0; i < runs.size(); ++i) {
    QVector<int> row_curves;
    for (int a : std::as_const(axes))
      if (cell.contains({runs[i], a})) row_curves << cell.value({runs[i], a});
    add(1 + i, 0, new LegendTextCell(grid, run_names[i], Qt::AlignLeft), row_curves);
    for (int j = 0; j < axes.size(); ++j) {
      const int k = cell.value({runs[i], axes[j]}, -1);
      if (k < 0) {
        add(1 + i, 1 + j, new LegendTextCell(grid, QString(), Qt::AlignLeft), {});
        continue;
      }
      QCPGraph* g = items.curve_graphs[k];
      g->removeFromLegend();
      add(1 + i, 1 + j, new LegendCurveCell(grid, g, content.curves[k].visible), {k});
    }
  }
  column->setRowSpacing(4);
  items.curve_grid = grid;
}

}  // namespace

QString prettyUnit(const QString& unit) {
  QString u = unit;
  u.replace(QLatin1String("^2"), QStringLiteral("²"));
  u.replace(QLatin1String("^3"), QStringLiteral("³"));
  u.replace(QLatin1String("sqrt("), QStringLiteral("√("));
  return u;
}

QColor axisColor(int axis_index) {
  // Colour-blind-safe (Okabe–Ito): blue, vermilion, bluish green, then purple, orange, sky blue.
  static const QColor kColors[] = {QColor(0, 114, 178), QColor(213, 94, 0), QColor(0, 158, 115),
                                   QColor(204, 121, 167), QColor(230, 159, 0), QColor(86, 180, 233)};
  return kColors[static_cast<unsigned>(axis_index) % std::size(kColors)];
}

QColor termColor(const QString& term) {
  if (term == QLatin1String("Q")) return QColor(148, 103, 189);
  if (term == QLatin1String("N")) return QColor(31, 119, 180);
  if (term == QLatin1String("B")) return QColor(44, 160, 44);
  if (term == QLatin1String("K")) return QColor(255, 127, 14);
  if (term == QLatin1String("R")) return QColor(214, 39, 40);
  // The extra terms (model_terms names): brown, pink, olive for GM1..GM3, cyan for the sinusoid.
  if (term == QLatin1String("GM1") || term == QLatin1String("GM")) return QColor(140, 86, 75);
  if (term == QLatin1String("GM2")) return QColor(227, 119, 194);
  if (term == QLatin1String("GM3")) return QColor(188, 189, 34);
  if (term.startsWith(QLatin1String("SIN"))) return QColor(23, 190, 207);
  return QColor(127, 127, 127);
}

Qt::PenStyle runPenStyle(int run_index) {
  static const Qt::PenStyle kStyles[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine,
                                         Qt::DashDotDotLine};
  return kStyles[static_cast<unsigned>(run_index) % std::size(kStyles)];
}

void setupLogAxis(QCPAxis* axis) {
  auto ticker = QSharedPointer<DecadeTicker>::create();
  ticker->setSubTickCount(8);
  axis->setScaleType(QCPAxis::stLogarithmic);
  axis->setTicker(ticker);
  axis->setNumberFormat(QStringLiteral("g"));  // no "b": the ticker writes the powers itself
}

void setupLinearAxis(QCPAxis* axis) {
  axis->setScaleType(QCPAxis::stLinear);
  axis->setTicker(QSharedPointer<NumberTicker>::create());
  axis->setNumberFormat(QStringLiteral("g"));
}

void setupLogAxes(QCustomPlot* plot) {
  for (QCPAxis* axis : {plot->xAxis, plot->yAxis}) setupLogAxis(axis);
  plot->xAxis->grid()->setSubGridVisible(true);
  plot->yAxis->grid()->setSubGridVisible(true);
}

void applyPlotTheme(QCustomPlot* plot, PlotTheme theme) {
  const bool dark = theme == PlotTheme::Dark;
  const QColor bg = dark ? QColor(35, 38, 41) : QColor(Qt::white);
  const QColor fg = dark ? QColor(220, 220, 220) : QColor(30, 30, 30);
  const QColor grid = dark ? QColor(80, 84, 88) : QColor(200, 200, 200);
  const QColor sub_grid = dark ? QColor(55, 58, 62) : QColor(232, 232, 232);
  plot->setBackground(bg);
  // Tick labels in the display locale, as every table (QCustomPlot keeps the locale it was created
  // with, so a language switch would leave "0.5" on the axis beside "0,5" in the tables).
  plot->setLocale(displayLocale());
  // Every axis rect (stacked panes too) and every legend.
  QList<QCPAxis*> axes;
  QList<QCPLegend*> legends;
  for (QCPAxisRect* rect : plot->axisRects()) {
    rect->setBackground(bg);
    axes << rect->axes();
    for (int i = 0; i < rect->insetLayout()->elementCount(); ++i)
      if (auto* l = qobject_cast<QCPLegend*>(rect->insetLayout()->elementAt(i))) legends << l;
  }
  if (plot->legend && !legends.contains(plot->legend)) legends << plot->legend;
  if (plot->legend && plot->legend->layout())  // the legend column's grid legend
    for (QCPLayoutElement* e : plot->legend->layout()->elements(false))
      if (auto* l = qobject_cast<QCPLegend*>(e); l && !legends.contains(l)) legends << l;
  for (QCPAxis* axis : axes) {
    // A linear axis with QCustomPlot's own ticker gets the number format of the tables.
    if (axis->scaleType() == QCPAxis::stLinear && axis->ticker() && typeid(*axis->ticker()) == typeid(QCPAxisTicker))
      setupLinearAxis(axis);
    axis->setBasePen(QPen(fg, 1));
    axis->setTickPen(QPen(fg, 1));
    axis->setSubTickPen(QPen(fg, 1));
    axis->setTickLabelColor(fg);
    axis->setLabelColor(fg);
    axis->grid()->setPen(QPen(grid, 1, Qt::SolidLine));
    axis->grid()->setSubGridPen(QPen(sub_grid, 1, Qt::DotLine));
    axis->grid()->setZeroLinePen(Qt::NoPen);
  }
  for (QCPLegend* legend : legends) {
    legend->setBrush(QBrush(dark ? QColor(45, 48, 52, 230) : QColor(255, 255, 255, 230)));
    legend->setBorderPen(QPen(grid));
    legend->setTextColor(fg);
  }
  if (plot->plotLayout()->rowCount() > 1) {
    if (auto* title = qobject_cast<QCPTextElement*>(plot->plotLayout()->element(0, 0))) title->setTextColor(fg);
  }
}

void addRegionBand(QCustomPlot* plot, const PlotRegion& region, PlotTheme theme, AllanPlotItems* items) {
  QCPLayer* layer = regionLayer(plot);
  // "N@gx": the N band of axis gx only.
  const auto key = parseBandKey(region.term);
  const QString term = key ? termText(key->term) : region.term;
  const QString only = key ? key->axis : QString();
  const QColor c = termColor(term);
  QColor fill = c;
  fill.setAlpha(theme == PlotTheme::Dark ? 60 : 40);
  QColor edge = c;
  edge.setAlpha(160);
  QCPItemRect* rect = tauBand(plot, region.tau_min, region.tau_max, QBrush(fill), QPen(edge, 1, Qt::DashLine));

  auto* label = new QCPItemText(plot);
  label->setLayer(layer);
  label->position->setParentAnchorX(rect->top);
  label->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
  label->position->setCoords(0.0, 0.01);
  label->setPositionAlignment(Qt::AlignTop | Qt::AlignHCenter);
  label->setText(only.isEmpty() ? QCoreApplication::translate("AllanPlot", "%1 region").arg(term)
                                 : QCoreApplication::translate("AllanPlot", "%1 region · %2").arg(term, only));
  label->setColor(c.darker(theme == PlotTheme::Dark ? 60 : 130));
  label->setFont(QFont(plot->font().family(), 9, QFont::Bold));
  label->setSelectable(false);
  if (items) {
    items->region_rects.insert(region.term, rect);
    items->region_labels.insert(region.term, label);
  }
}

QString nonGaussianLegend() {
  return QCoreApplication::translate("AllanPlot", "non-Gaussian: interval unreliable");
}

PlotCurve curveFromPoints(const std::vector<DevPoint>& points, const QString& label, int axis_index,
                          int run_index) {
  PlotCurve c;
  c.label = label;
  c.axis_index = axis_index;
  c.run_index = run_index;
  c.tau.reserve(static_cast<qsizetype>(points.size()));
  for (const DevPoint& p : points) {
    c.tau.push_back(p.tau);
    c.dev.push_back(p.dev);
    c.lo.push_back(p.dev_lo);
    c.hi.push_back(p.dev_hi);
    c.non_gaussian.push_back(p.non_gaussian);
  }
  return c;
}

PlotFit fitFromModel(const NoiseModel& model, double tau_lo, double tau_hi, const QString& label,
                     int axis_index, int run_index, int points) {
  PlotFit f;
  f.label = label;
  f.axis_index = axis_index;
  f.run_index = run_index;
  if (!positive(tau_lo) || !positive(tau_hi) || tau_hi <= tau_lo || points < 2) return f;
  const double l0 = std::log10(tau_lo), l1 = std::log10(tau_hi);
  QVector<double> taus;
  for (int i = 0; i < points; ++i) taus.push_back(std::pow(10.0, l0 + (l1 - l0) * i / (points - 1)));
  for (double t : taus) {
    f.tau.push_back(t);
    f.dev.push_back(model.adev(t));
  }
  for (Term term : kAllTerms) {
    if (!model.isEnabled(term) || !(model.coefficient(term) > 0.0)) continue;
    PlotComponent c;
    c.term = QString::fromLatin1(termName(term).data(), static_cast<qsizetype>(termName(term).size()));
    for (double t : taus) {
      c.tau.push_back(t);
      c.dev.push_back(std::sqrt(model.termAvar(term, t)));
    }
    f.components.push_back(std::move(c));
  }
  // Every Gauss-Markov term on its own (GM1, GM2, GM3: each its own hump) and the sinusoid, named
  // as in the record's model_terms.
  const auto addComponent = [&](const QString& term, const auto& avar) {
    PlotComponent c;
    c.term = term;
    for (double t : taus) {
      c.tau.push_back(t);
      c.dev.push_back(std::sqrt(avar(t)));
    }
    f.components.push_back(std::move(c));
  };
  const std::vector<GaussMarkov> markov = model.markovTerms();
  for (std::size_t k = 0; k < markov.size(); ++k)
    if (markov[k].sigma > 0.0 && markov[k].correlation > 0.0)
      addComponent(QStringLiteral("GM%1").arg(k + 1),
                   [g = markov[k]](double t) { return gaussMarkovAvar(g.sigma, g.correlation, t); });
  if (model.sinusoid && model.sinusoid->amplitude > 0.0 && model.sinusoid->frequency > 0.0)
    addComponent(QStringLiteral("SIN1"), [s = *model.sinusoid](double t) { return sinusoidAvar(s.amplitude, s.frequency, t); });
  return f;
}

PlotFit* appendRecordFit(AllanPlotContent& content, const AxisRecord& rec, double tau_lo, double tau_hi,
                         const QString& curve_label, int axis_index, int run_index, bool shade_misfits) {
  if (!rec.has_fit || !(tau_hi > 0.0)) return nullptr;
  PlotFit f = fitFromModel(rec.model(), tau_lo, tau_hi, fitLegendLabel(curve_label, rec.model_terms), axis_index, run_index);
  // τ_opt marker: the minimum of the fitted model (Rudyk eq. 10–11, core/bias.hpp).
  if (rec.bias.found) {
    f.tau_opt = rec.bias.tau_opt.value;
    f.sigma_min = rec.bias.sigma_min.value;
  }
  if (shade_misfits && !rec.fit_quality.adequate)
    for (const TauRange& band : rec.fit_quality.misfit_bands)
      content.misfits.push_back(PlotMisfit{
          band.tau_min, band.tau_max,
          QCoreApplication::translate("AllanPlot", "%1: the data leave the model's 95 % band here").arg(curve_label)});
  content.fits.push_back(std::move(f));
  return &content.fits.back();
}

QString fitLegendLabel(const QString& curve_label, const std::string& model_terms) {
  return model_terms.empty() ? curve_label
                             : QCoreApplication::translate("AllanPlot", "%1 fit (%2)")
                                   .arg(curve_label, QString::fromStdString(model_terms));
}

AllanPlotItems fillAllanPlot(QCustomPlot* plot, const AllanPlotContent& content,
                             const AllanPlotOptions& options) {
  AllanPlotItems items;
  plot->clearPlottables();
  plot->clearItems();
  setupLogAxes(plot);
  plot->xAxis->setLabel(options.x_label.isEmpty() ? QCoreApplication::translate("AllanPlot", "Averaging time τ (s)") : options.x_label);
  plot->yAxis->setLabel(options.y_label.isEmpty() ? QCoreApplication::translate("AllanPlot", "Allan deviation σ(τ)") : options.y_label);

  // Title row: present only when asked for.
  if (!options.title.isEmpty()) {
    if (plot->plotLayout()->rowCount() < 2) {
      plot->plotLayout()->insertRow(0);
      plot->plotLayout()->addElement(0, 0, new QCPTextElement(plot, options.title, QFont(plot->font().family(), 11, QFont::Bold)));
    } else if (auto* title = qobject_cast<QCPTextElement*>(plot->plotLayout()->element(0, 0))) {
      title->setText(options.title);
    }
  }
  const bool dark = options.theme == PlotTheme::Dark;
  Bounds bounds;

  // Misfit bands: a light red hatch over the full height, on the region layer (behind the data).
  for (const PlotMisfit& m : content.misfits) {
    // A single-point band gets a visible width (a factor 1.06 either side on the log axis).
    const bool point = !(m.tau_max > m.tau_min * 1.0001);
    const QColor fill(220, 40, 40, options.theme == PlotTheme::Dark ? 55 : 35);
    QCPItemRect* rect = tauBand(plot, point ? m.tau_min / 1.06 : m.tau_min, point ? m.tau_max * 1.06 : m.tau_max,
                                QBrush(fill, Qt::BDiagPattern), Qt::NoPen);
    items.misfit_rects.push_back(rect);
  }
  // Proposed regions: each term's colour, very light, dotted edges, the name at the bottom (the
  // regions' labels sit at the top).
  for (const PlotRegion& r : content.proposals) {
    if (!positive(r.tau_min) || !(r.tau_max > r.tau_min)) continue;
    const QColor c = termColor(r.term);
    QColor fill = c;
    fill.setAlpha(dark ? 30 : 20);
    QColor edge = c;
    edge.setAlpha(200);
    QCPItemRect* rect = tauBand(plot, r.tau_min, r.tau_max, QBrush(fill), QPen(edge, 1.2, Qt::DotLine));
    auto* label = new QCPItemText(plot);
    label->setLayer(regionLayer(plot));
    label->position->setParentAnchorX(rect->bottom);
    label->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
    label->position->setCoords(0.0, 0.99);
    label->setPositionAlignment(Qt::AlignBottom | Qt::AlignHCenter);
    label->setText(QCoreApplication::translate("AllanPlot", "%1 proposed").arg(r.term));
    label->setColor(c.darker(dark ? 60 : 140));
    label->setFont(QFont(plot->font().family(), 8));
    label->setClipToAxisRect(true);
    label->setSelectable(false);
    items.proposal_rects.push_back(rect);
    items.proposal_labels.push_back(label);
  }
  for (const PlotRegion& r : content.regions) {
    if (positive(r.tau_min) && positive(r.tau_max) && r.tau_max > r.tau_min)
      addRegionBand(plot, r, options.theme, &items);
  }

  bool legend_non_gaussian = false;  // one legend entry for every curve's non-Gaussian markers
  for (const PlotCurve& c : content.curves) {
    QCPGraph* g = plot->addGraph();
    g->setName(c.label);
    QColor color = axisColor(c.axis_index);
    if (dark) color = color.lighter(125);
    if (c.faded) color.setAlpha(90);
    g->setPen(QPen(color, c.faded ? 1.0 : 1.4, runPenStyle(c.run_index)));
    g->setScatterStyle(c.faded ? QCPScatterStyle(QCPScatterStyle::ssNone)
                               : QCPScatterStyle(runShape(c.run_index), color, color, 5));
    g->setLineStyle(QCPGraph::lsLine);
    if (c.faded) g->setSelectable(QCP::stNone);
    QVector<double> keys, values, lo_err, hi_err, band_lo, band_hi;
    // Non-Gaussian points: their own marker graph, and their intervals drawn grey and dashed.
    QVector<double> ng_keys, ng_values, ng_lo_err, ng_hi_err;
    for (qsizetype i = 0; i < c.tau.size() && i < c.dev.size(); ++i) {
      if (!positive(c.tau[i]) || !positive(c.dev[i])) continue;
      keys.push_back(c.tau[i]);
      values.push_back(c.dev[i]);
      bounds.add(c.tau[i], c.dev[i]);
      const double lo = i < c.lo.size() ? c.lo[i] : std::nan("");
      const double hi = i < c.hi.size() ? c.hi[i] : std::nan("");
      const bool has = positive(lo) && positive(hi);
      const bool ng = !c.faded && i < c.non_gaussian.size() && c.non_gaussian[i];
      if (ng) {
        ng_keys.push_back(c.tau[i]);
        ng_values.push_back(c.dev[i]);
        ng_lo_err.push_back(has ? c.dev[i] - lo : std::nan(""));
        ng_hi_err.push_back(has ? hi - c.dev[i] : std::nan(""));
      }
      lo_err.push_back(has && !ng ? c.dev[i] - lo : std::nan(""));
      hi_err.push_back(has && !ng ? hi - c.dev[i] : std::nan(""));
      band_lo.push_back(has ? lo : c.dev[i]);
      band_hi.push_back(has ? hi : c.dev[i]);
      if (has) {
        bounds.add(c.tau[i], lo);
        bounds.add(c.tau[i], hi);
      }
    }
    g->setData(keys, values, true);
    g->setVisible(c.visible);
    if (!c.visible) g->removeFromLegend();  // the legend lists what is drawn (screen and exports)
    items.curve_graphs.push_back(g);
    if (c.faded) continue;  // the curve behind: no intervals, no markers
    if (options.ci == CiStyle::Bars && !keys.isEmpty()) {
      auto* bars = new QCPErrorBars(plot->xAxis, plot->yAxis);
      bars->setDataPlottable(g);
      bars->setData(lo_err, hi_err);
      QColor bc = color;
      bc.setAlpha(150);
      bars->setPen(QPen(bc, 1));
      bars->setWhiskerWidth(4);
      bars->removeFromLegend();
      bars->setVisible(c.visible);
      bars->setSelectable(QCP::stNone);
    } else if (options.ci == CiStyle::Band && !keys.isEmpty()) {
      QColor fill = color;
      fill.setAlpha(dark ? 55 : 40);
      // The band is solid between Gaussian points; every segment that touches a non-Gaussian point
      // is drawn hatched with dashed edges instead (its interval is unreliable). NaN splits a band.
      const double gap = std::nan("");
      QVector<double> solid_lo = band_lo, solid_hi = band_hi;
      QVector<double> ng_band_keys, ng_band_lo, ng_band_hi;
      QVector<bool> flagged(keys.size(), false);
      for (qsizetype k = 0, j = 0; k < c.tau.size() && k < c.dev.size(); ++k) {
        if (!positive(c.tau[k]) || !positive(c.dev[k])) continue;
        flagged[j++] = !c.faded && k < c.non_gaussian.size() && c.non_gaussian[k];
      }
      for (qsizetype k = 0; k < keys.size(); ++k)
        if (flagged[k]) solid_lo[k] = solid_hi[k] = gap;
      for (qsizetype k = 0; k + 1 < keys.size(); ++k) {
        if (!flagged[k] && !flagged[k + 1]) continue;
        if (ng_band_keys.isEmpty() || ng_band_keys.back() != keys[k]) {
          if (!ng_band_keys.isEmpty()) {  // a break between separate hatched stretches
            ng_band_keys.push_back(std::sqrt(ng_band_keys.back() * keys[k]));
            ng_band_lo.push_back(gap);
            ng_band_hi.push_back(gap);
          }
          ng_band_keys.push_back(keys[k]);
          ng_band_lo.push_back(band_lo[k]);
          ng_band_hi.push_back(band_hi[k]);
        }
        ng_band_keys.push_back(keys[k + 1]);
        ng_band_lo.push_back(band_lo[k + 1]);
        ng_band_hi.push_back(band_hi[k + 1]);
      }
      const auto addBand = [&](const QVector<double>& k, const QVector<double>& lo, const QVector<double>& hi,
                               const QBrush& brush, const QPen& edge) {
        QCPGraph* lo_g = plot->addGraph();
        QCPGraph* hi_g = plot->addGraph();
        lo_g->setData(k, lo, true);
        hi_g->setData(k, hi, true);
        lo_g->setPen(edge);
        hi_g->setPen(edge);
        hi_g->setBrush(brush);
        hi_g->setChannelFillGraph(lo_g);
        for (QCPGraph* b : {lo_g, hi_g}) {
          b->removeFromLegend();
          b->setVisible(c.visible);
          b->setSelectable(QCP::stNone);
        }
        return hi_g;
      };
      items.band_graphs.push_back(addBand(keys, solid_lo, solid_hi, QBrush(fill), Qt::NoPen));
      if (!ng_band_keys.isEmpty()) {
        const QColor grey = dark ? QColor(190, 190, 190) : QColor(110, 110, 110);
        QColor hatch = grey;
        hatch.setAlpha(150);
        items.non_gaussian_band_graphs.push_back(
            addBand(ng_band_keys, ng_band_lo, ng_band_hi, QBrush(hatch, Qt::BDiagPattern), QPen(grey, 1, Qt::DashLine)));
      }
    }
    if (!ng_keys.isEmpty()) {
      QCPGraph* ng = plot->addGraph();
      ng->setName(nonGaussianLegend());
      ng->setData(ng_keys, ng_values, true);
      ng->setLineStyle(QCPGraph::lsNone);
      const QColor grey = dark ? QColor(190, 190, 190) : QColor(110, 110, 110);
      ng->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssSquare, QPen(grey, 1.5), Qt::NoBrush, 10));
      ng->setSelectable(QCP::stNone);
      ng->setVisible(c.visible);
      if (!c.visible || legend_non_gaussian) ng->removeFromLegend();
      else legend_non_gaussian = true;
      items.non_gaussian_graphs.push_back(ng);
      if (options.ci != CiStyle::None) {
        auto* bars = new QCPErrorBars(plot->xAxis, plot->yAxis);
        bars->setDataPlottable(ng);
        bars->setData(ng_lo_err, ng_hi_err);
        bars->setPen(QPen(grey, 1, Qt::DashLine));
        bars->setWhiskerWidth(4);
        bars->removeFromLegend();
        bars->setVisible(c.visible);
        bars->setSelectable(QCP::stNone);
      }
    }
  }

  if (options.show_fits) {
    bool first_fit = true, first_opt = true;
    QSet<QString> legend_terms;  // one legend entry per component term
    for (const PlotFit& f : content.fits) {
      QColor color = axisColor(f.axis_index);
      color = dark ? color.lighter(150) : color.darker(130);
      QCPGraph* g = plot->addGraph();
      g->setName(f.label.isEmpty() ? QCoreApplication::translate("AllanPlot", "fitted model") : f.label);
      g->setPen(QPen(color, 2.2));
      QVector<double> keys, values;
      for (qsizetype i = 0; i < f.tau.size() && i < f.dev.size(); ++i) {
        if (positive(f.tau[i]) && positive(f.dev[i])) {
          keys.push_back(f.tau[i]);
          values.push_back(f.dev[i]);
        }
      }
      g->setData(keys, values, true);
      g->setVisible(f.visible);
      if (first_fit && f.visible) {
        g->setName(QCoreApplication::translate("AllanPlot", "fitted model"));
        first_fit = false;
      } else {
        g->removeFromLegend();
      }
      items.fit_graphs.push_back(g);
      if (options.show_components && f.show_components && f.visible) {
        for (const PlotComponent& comp : f.components) {
          QCPGraph* cg = plot->addGraph();
          QColor cc = termColor(comp.term);
          cg->setPen(QPen(cc, 1.3, Qt::DashLine));
          QVector<double> ck, cv;
          for (qsizetype i = 0; i < comp.tau.size() && i < comp.dev.size(); ++i) {
            if (positive(comp.tau[i]) && positive(comp.dev[i])) {
              ck.push_back(comp.tau[i]);
              cv.push_back(comp.dev[i]);
            }
          }
          cg->setData(ck, cv, true);
          cg->setName(QCoreApplication::translate("AllanPlot", "%1 term").arg(comp.term));
          cg->setSelectable(QCP::stNone);
          if (legend_terms.contains(comp.term)) cg->removeFromLegend(); else legend_terms.insert(comp.term);
          items.component_graphs.push_back(cg);
        }
      }
      if (options.show_tau_opt && positive(f.tau_opt) && positive(f.sigma_min) && f.visible) {
        QCPGraph* m = plot->addGraph();
        m->setData(QVector<double>{f.tau_opt}, QVector<double>{f.sigma_min}, true);
        m->setLineStyle(QCPGraph::lsNone);
        m->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDiamond, QPen(color, 1.5),
                                           QBrush(dark ? QColor(35, 38, 41) : QColor(Qt::white)), 10));
        m->setName(QCoreApplication::translate("AllanPlot", "τ_opt (minimum)"));
        m->setSelectable(QCP::stNone);
        if (first_opt) first_opt = false; else m->removeFromLegend();
        bounds.add(f.tau_opt, f.sigma_min);
      }
    }
  }

  plot->legend->setFont(QFont(plot->font().family(), 8));
  plot->legend->setRowSpacing(-2);
  placeCurveGrid(plot, content, options, items);
  plot->legend->setVisible(options.show_legend && plot->legend->itemCount() > 0);
  applyPlotTheme(plot, options.theme);

  if (options.rescale && bounds.valid()) {
    // Whole decades around the data, so the 10ⁿ labels frame the curve.
    const double x_lo = std::pow(10.0, std::floor(std::log10(bounds.x_lo)));
    const double x_hi = std::pow(10.0, std::ceil(std::log10(bounds.x_hi)));
    const double y_lo = std::pow(10.0, std::floor(std::log10(bounds.y_lo)));
    const double y_hi = std::pow(10.0, std::ceil(std::log10(bounds.y_hi)));
    plot->xAxis->setRange(x_lo, x_hi > x_lo ? x_hi : x_lo * 10.0);
    plot->yAxis->setRange(y_lo, y_hi > y_lo ? y_hi : y_lo * 10.0);
  }
  return items;
}

}  // namespace allanite::ui

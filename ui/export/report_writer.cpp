// SPDX-License-Identifier: GPL-3.0-or-later
// PDF layout notes: QPdfWriter defaults to 1200 dpi, and QCustomPlot sizes its fonts in points
// but its geometry in pixels, so scaling a plot into a high-resolution page scales its fonts
// twice (the "shrinking/ballooning fonts" trap). The writer therefore sets the resolution
// explicitly to 96 dpi, the resolution QCustomPlot's pixel geometry assumes; all report fonts
// are sized in points, so 9 pt is 9 pt on paper. Output stays vector (coordinates are reals).
#include "export/report_writer.hpp"

#include <qcustomplot.h>

#include <QBuffer>
#include <QFileInfo>
#include <QPageLayout>
#include <QPageSize>
#include <QPdfWriter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <algorithm>
#include <cmath>

#include "allanite/text_format.hpp"
#include "allanite/units.hpp"
#include "export/record_plot.hpp"
#include "model/model_summary.hpp"
#include "plot/allan_plot.hpp"

namespace allanite::ui {
namespace {

constexpr int kDpi = 96;
const char* kSans = "DejaVu Sans";
const char* kMono = "DejaVu Sans Mono";

QString qs(const std::string& s) { return QString::fromStdString(s); }
QString unitOf(const std::string& s) { return reportUnit(qs(s)); }

QString termLabel(Term t) {
  switch (t) {
    case Term::Q: return ReportWriter::tr("Q (quantisation)");
    case Term::N: return ReportWriter::tr("N (white noise)");
    case Term::B: return ReportWriter::tr("B (bias instability)");
    case Term::K: return ReportWriter::tr("K (rate random walk)");
    case Term::R: return ReportWriter::tr("R (rate ramp)");
  }
  return {};
}

QString statisticLabel(Statistic s) {
  switch (s) {
    case Statistic::Adev: return ReportWriter::tr("Allan deviation (ADEV)");
    case Statistic::Oadev: return ReportWriter::tr("overlapping Allan deviation (OADEV)");
    case Statistic::Mdev: return ReportWriter::tr("modified Allan deviation (MDEV)");
    case Statistic::Tdev: return ReportWriter::tr("time deviation (TDEV)");
    case Statistic::Hdev: return ReportWriter::tr("Hadamard deviation (HDEV)");
    case Statistic::Ohdev: return ReportWriter::tr("overlapping Hadamard deviation (OHDEV)");
    case Statistic::Totdev: return ReportWriter::tr("total deviation (TOTDEV)");
  }
  return {};
}

QString axisTitle(const AnalysisRecord& r, const AxisRecord& a) {
  bool multi_run = false;
  for (const auto& x : r.axes) multi_run = multi_run || x.run != r.axes.front().run;
  QString t = multi_run ? QStringLiteral("%1 · %2").arg(qs(a.run), qs(a.axis)) : qs(a.axis);
  if (!a.unit.empty()) t += QStringLiteral(" [%1]").arg(unitOf(a.unit));
  return t;
}

QString coefficientCell(const TermRecord& t) {
  if (t.determined) return reportEstimate(t.coefficient);
  if (std::isfinite(t.coefficient.hi)) return ReportWriter::tr("< %1 (not resolved)").arg(reportNumber(t.coefficient.hi));
  return ReportWriter::tr("not resolved");
}

// "m/s^2" -> "(m/s²)²", "rad/s" -> "(rad/s)²", "V" -> "V²".
QString squaredUnit(const std::string& unit) {
  const QString u = unitOf(unit);
  if (u.isEmpty()) return QStringLiteral("U²");
  return u.contains(QLatin1Char('/')) || u.contains(QStringLiteral("·")) ? QStringLiteral("(%1)²").arg(u) : u + QStringLiteral("²");
}

// The customary datasheet unit of a term (IEEE 952 / vendor practice): gyro °/√h, °/h, °/h/√h;
// accelerometer µg/√Hz, µg, µg/√h. Nothing for other sensors and terms.
std::optional<DisplayUnit> datasheetUnit(const std::string& unit, Term t) {
  const SensorKind kind = sensorKindForUnit(unit);
  const char* label = nullptr;
  if (kind == SensorKind::Gyro) {
    label = t == Term::N ? "°/√h" : t == Term::B ? "°/h" : t == Term::K ? "°/h/√h" : t == Term::R ? "°/h²" : "µrad";
  } else if (kind == SensorKind::Accelerometer) {
    label = t == Term::N ? "µg/√Hz" : t == Term::B ? "µg" : t == Term::K ? "µg/√h" : t == Term::R ? "µg/h" : "µg·s";
  }
  if (!label) return std::nullopt;
  return findDisplayUnit(kind, quantityOf(t), label);
}

QString datasheetCell(const TermRecord& t, const std::string& unit) {
  const auto du = datasheetUnit(unit, t.term);
  if (!du) return QStringLiteral("—");
  const QString label = QString::fromUtf8(du->label.data(), static_cast<qsizetype>(du->label.size()));
  if (!t.determined) {
    return std::isfinite(t.coefficient.hi)
               ? ReportWriter::tr("< %1 %2 (not resolved)").arg(reportNumber(toDisplay(t.coefficient.hi, *du)), label)
               : ReportWriter::tr("not resolved");
  }
  const Estimate e{toDisplay(t.coefficient.value, *du), toDisplay(t.coefficient.lo, *du), toDisplay(t.coefficient.hi, *du)};
  return QStringLiteral("%1 %2").arg(reportEstimate(e), label);
}

const TermRecord* findTerm(const AxisRecord& a, Term t) {
  for (const auto& x : a.terms)
    if (x.term == t) return &x;
  return nullptr;
}

// ---- plots -----------------------------------------------------------------------------------

void styleAxes(QCustomPlot& plot) {
  const QFont tick(QString::fromLatin1(kSans), 8);
  const QFont label(QString::fromLatin1(kSans), 9);
  plot.setFont(tick);
  for (QCPAxis* ax : {plot.xAxis, plot.yAxis, plot.xAxis2, plot.yAxis2}) {
    ax->setTickLabelFont(tick);
    ax->setLabelFont(label);
  }
  plot.legend->setFont(QFont(QString::fromLatin1(kSans), 7.5));
}

void renderPlot(QCPPainter* painter, const QRectF& rect, const AnalysisRecord& rec, int axis, bool residuals) {
  QCustomPlot plot;
  plot.resize(rect.size().toSize());
  styleAxes(plot);
  if (residuals) {
    fillResidualPlot(&plot, rec, axis);
  } else {
    AllanPlotOptions o;
    o.ci = CiStyle::Band;
    o.y_label = deviationLabel(rec, unitOf(rec.axes[static_cast<std::size_t>(axis)].unit));
    fillAllanPlot(&plot, plotContentForAxis(rec, axis), o);
    styleAxes(plot);
  }
  plot.replot(QCustomPlot::rpImmediateRefresh);
  painter->save();
  painter->translate(rect.topLeft());
  painter->setMode(QCPPainter::pmVectorized);
  painter->setMode(QCPPainter::pmNoCaching);
  plot.toPainter(painter, static_cast<int>(rect.width()), static_cast<int>(rect.height()));
  painter->restore();
}

QString svgPlot(const AnalysisRecord& rec, int axis, bool residuals, QSize size) {
  QBuffer buffer;
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator gen;
  gen.setOutputDevice(&buffer);
  gen.setSize(size);
  gen.setViewBox(QRect(QPoint(0, 0), size));
  gen.setResolution(kDpi);
  gen.setTitle(residuals ? ReportWriter::tr("Fit residuals") : ReportWriter::tr("Allan deviation"));
  QCPPainter painter;
  if (!painter.begin(&gen)) return {};
  renderPlot(&painter, QRectF(QPointF(0, 0), QSizeF(size)), rec, axis, residuals);
  painter.end();
  QString svg = QString::fromUtf8(buffer.data());
  const auto start = svg.indexOf(QLatin1String("<svg"));
  return start >= 0 ? svg.mid(start) : svg;
}

// ---- PDF layout ------------------------------------------------------------------------------

class PdfLayout {
 public:
  PdfLayout(QPdfWriter* writer, QCPPainter* painter, QString footer)
      : writer_(writer), p_(painter), footer_(std::move(footer)) {
    page_ = QRectF(0, 0, writer->width(), writer->height());
    page_.setBottom(page_.bottom() - 24);  // room for the footer
    y_ = page_.top();
    drawFooter();
  }

  [[nodiscard]] double width() const { return page_.width(); }
  [[nodiscard]] double remaining() const { return page_.bottom() - y_; }

  void newPage() {
    writer_->newPage();
    ++page_number_;
    y_ = page_.top();
    drawFooter();
  }
  void ensure(double h) {
    if (h > remaining() && y_ > page_.top()) newPage();
  }
  void space(double h) { y_ += h; }

  void text(const QString& s, const QFont& font, const QColor& color = QColor(20, 20, 20), double after = 4) {
    p_->setFont(font);
    p_->setPen(color);
    const QRectF box = p_->boundingRect(QRectF(page_.left(), 0, width(), 1e6), Qt::TextWordWrap, s);
    ensure(box.height());
    p_->drawText(QRectF(page_.left(), y_, width(), box.height() + 2), Qt::TextWordWrap, s);
    y_ += box.height() + after;
  }

  void rule(const QColor& color = QColor(0, 90, 150)) {
    p_->setPen(QPen(color, 1.2));
    p_->drawLine(QPointF(page_.left(), y_), QPointF(page_.right(), y_));
    y_ += 6;
  }

  void bullets(const QVector<QStringList>& items, const QFont& font) {
    for (const auto& it : items) text(QStringLiteral("•  ") + it.value(0), font, QColor(60, 60, 60), 1);
    y_ += 4;
  }

  void table(const ReportBlock& b) {
    const QFont body(QString::fromLatin1(kSans), 8);
    QFont head = body;
    head.setBold(true);
    const QFont mono(QString::fromLatin1(kMono), 7);
    const int cols = static_cast<int>(b.header.size());
    if (cols == 0) return;
    const double pad = 4;
    auto fontFor = [&](int c, bool header) -> const QFont& {
      if (header) return head;
      return c < b.wrap_anywhere.size() && b.wrap_anywhere[c] ? mono : body;
    };
    // Natural widths, then cap the widest columns so the table fits the page.
    QVector<double> w(cols, 0.0);
    for (int c = 0; c < cols; ++c) {
      w[c] = QFontMetricsF(head).horizontalAdvance(b.header[c]) + 2 * pad;
      for (const auto& r : b.rows) w[c] = std::max(w[c], QFontMetricsF(fontFor(c, false)).horizontalAdvance(r.value(c)) + 2 * pad);
    }
    double sum = 0;
    for (double x : w) sum += x;
    if (sum > width()) {
      double lo = 0, hi = width();
      for (int it = 0; it < 50; ++it) {
        const double cap = 0.5 * (lo + hi);
        double s = 0;
        for (double x : w) s += std::min(x, cap);
        (s > width() ? hi : lo) = cap;
      }
      for (double& x : w) x = std::min(x, lo);
    } else {
      for (double& x : w) x *= width() / sum;
    }
    auto rowHeight = [&](const QStringList& cells, bool header) {
      double h = 0;
      for (int c = 0; c < cols; ++c) {
        p_->setFont(fontFor(c, header));
        const int flags = (c < b.wrap_anywhere.size() && b.wrap_anywhere[c] && !header) ? Qt::TextWrapAnywhere : Qt::TextWordWrap;
        h = std::max(h, p_->boundingRect(QRectF(0, 0, w[c] - 2 * pad, 1e6), flags, cells.value(c)).height());
      }
      return h + 2 * pad - 1;
    };
    auto drawRow = [&](const QStringList& cells, bool header, int index) {
      const double h = rowHeight(cells, header);
      if (h > remaining() && y_ > page_.top()) {
        newPage();
        if (!header) drawRowNoBreak(b.header, true, -1, w, b.wrap_anywhere, pad, fontFor, rowHeight(b.header, true));
      }
      drawRowNoBreak(cells, header, index, w, b.wrap_anywhere, pad, fontFor, h);
    };
    ensure(rowHeight(b.header, true) + (b.rows.isEmpty() ? 0 : rowHeight(b.rows[0], false)));
    drawRow(b.header, true, -1);
    for (int i = 0; i < b.rows.size(); ++i) drawRow(b.rows[i], false, i);
    p_->setPen(QPen(QColor(0, 90, 150), 0.8));
    p_->drawLine(QPointF(page_.left(), y_), QPointF(page_.left() + width(), y_));
    y_ += 10;
  }

  // A plot recorded at width() x aspect * width() (ReportWriter::prepare).
  void plot(const QPicture& picture, double aspect) {
    const double h = width() * aspect;
    ensure(h);
    p_->save();
    p_->translate(page_.left(), y_);
    p_->drawPicture(QPointF(0, 0), picture);
    p_->restore();
    y_ += h + 6;
  }

 private:
  template <class FontFor>
  void drawRowNoBreak(const QStringList& cells, bool header, int index, const QVector<double>& w,
                      const QVector<bool>& wrap_anywhere, double pad, FontFor fontFor, double h) {
    const int cols = static_cast<int>(w.size());
    double x = page_.left();
    if (header) p_->fillRect(QRectF(x, y_, width(), h), QColor(226, 236, 245));
    else if (index % 2 == 1) p_->fillRect(QRectF(x, y_, width(), h), QColor(246, 248, 250));
    for (int c = 0; c < cols; ++c) {
      p_->setFont(fontFor(c, header));
      p_->setPen(QColor(20, 20, 20));
      const bool anywhere = !header && c < static_cast<int>(wrap_anywhere.size()) && wrap_anywhere[c];
      p_->drawText(QRectF(x + pad, y_ + pad, w[c] - 2 * pad, h), (anywhere ? Qt::TextWrapAnywhere : Qt::TextWordWrap),
                   cells.value(c));
      x += w[c];
    }
    y_ += h;
  }

  void drawFooter() {
    p_->save();
    p_->setFont(QFont(QString::fromLatin1(kSans), 7));
    p_->setPen(QColor(110, 110, 110));
    const QRectF r(page_.left(), page_.bottom() + 8, width(), 14);
    p_->drawText(r, Qt::AlignLeft | Qt::AlignVCenter, footer_);
    p_->drawText(r, Qt::AlignRight | Qt::AlignVCenter, ReportWriter::tr("page %1").arg(page_number_));
    p_->restore();
  }

 private:
  QPdfWriter* writer_;
  QCPPainter* p_;
  QString footer_;
  QRectF page_;
  double y_ = 0;
  int page_number_ = 1;
};

Status ioError(const QString& message, const QString& path) {
  return Error{ErrorCode::Io, message.toStdString(), path.toStdString(), 0, 0};
}

}  // namespace

QString reportNumber(double value, int digits) {
  if (!std::isfinite(value)) return QStringLiteral("—");
  // e-notation for small and large values: what engineers paste into scripts.
  return QString::fromStdString(formatNumber(value, digits));
}

QString reportEstimate(const Estimate& e, int digits) {
  if (!std::isfinite(e.value)) return QStringLiteral("—");
  if (!std::isfinite(e.lo) || !std::isfinite(e.hi)) return reportNumber(e.value, digits);
  const double up = e.hi - e.value, down = e.value - e.lo;
  if (std::abs(up - down) <= 1e-6 * std::max(std::abs(up), std::abs(down)))
    return QStringLiteral("%1 ± %2").arg(reportNumber(e.value, digits), reportNumber(up, 2));
  return QStringLiteral("%1 [%2, %3]").arg(reportNumber(e.value, digits), reportNumber(e.lo, digits), reportNumber(e.hi, digits));
}

void ReportWriter::addSpikeQa(const std::vector<SourceRecord>& sources, QVector<ReportBlock>& out) {
  // Per axis, not the general warnings list (which stops at 20 per file): every axis's spike count,
  // its first lines and the excess kurtosis, whether or not anything was found.
  constexpr std::size_t kLinesShown = 8;
  QVector<QStringList> rows;
  for (const SourceRecord& s : sources)
    for (const AxisSignalShape& a : s.signal_shape) {
      QStringList lines;
      for (std::size_t i = 0; i < a.spike_lines.size() && i < kLinesShown; ++i) lines << QString::number(a.spike_lines[i]);
      if (a.spikes > static_cast<std::int64_t>(lines.size()) && !lines.isEmpty()) lines << QStringLiteral("…");
      rows.push_back({QFileInfo(qs(s.path)).fileName(), qs(a.axis), QString::number(a.spikes),
                      lines.isEmpty() ? QStringLiteral("—") : lines.join(QStringLiteral(", ")),
                      reportNumber(a.excess_kurtosis, 3), reportNumber(100.0 * a.tail_fraction, 3),
                      a.non_gaussian ? tr("heavy-tailed: χ² intervals unreliable") : tr("close to Gaussian")});
    }
  if (rows.isEmpty()) return;
  ReportBlock heading;
  heading.kind = ReportBlock::Kind::Subheading;
  heading.text = tr("Spikes and heavy tails (per axis)");
  out.push_back(heading);
  ReportBlock table;
  table.kind = ReportBlock::Kind::Table;
  table.header = {tr("File"), tr("Axis"), tr("Spikes"), tr("First lines"), tr("Excess kurtosis"), tr("Beyond 5 robust SD (%)"),
                  tr("Verdict")};
  table.wrap_anywhere = {true, false, false, true, false, false, false};
  table.rows = rows;
  out.push_back(table);
}

QVector<ReportBlock> ReportWriter::blocks(const AnalysisRecord& r, const ReportOptions& options) {
  using K = ReportBlock::Kind;
  QVector<ReportBlock> out;
  auto add = [&](K kind, const QString& text = {}) {
    ReportBlock b;
    b.kind = kind;
    b.text = text;
    out.push_back(b);
    return &out.back();
  };
  add(K::Title, qs(r.title));
  add(K::Subtitle, tr("%1 — created %2 — %3")
                       .arg(r.session.empty() ? tr("session") : qs(r.session), qs(r.created_utc), qs(r.software)));

  // Provenance.
  add(K::Heading, tr("Data provenance"));
  if (r.sources.empty()) {
    add(K::Paragraph, tr("Simulated data (no input files)."));
  } else {
    ReportBlock* t = add(K::Table);
    t->header = {tr("#"), tr("File"), tr("Rows"), tr("Rate (Hz)"), tr("Duration (s)"), tr("Size (bytes)")};
    t->wrap_anywhere = {false, true, false, false, false, false};
    QVector<QStringList> warnings;
    QVector<QStringList> hashes;
    int n = 0;
    for (const auto& s : r.sources) {
      ++n;
      out.back().rows.push_back({QString::number(n), qs(s.path), QString::number(s.rows), reportNumber(s.rate_hz, 8),
                                 reportNumber(s.duration_s, 8), QString::number(s.bytes)});
      hashes.push_back({QString::number(n), s.sha256.empty() ? tr("not recorded") : qs(s.sha256)});
      for (std::size_t i = 0; i < s.warnings.size() && i < 20; ++i)
        warnings.push_back({QStringLiteral("%1: %2").arg(QFileInfo(qs(s.path)).fileName(), qs(s.warnings[i]))});
    }
    ReportBlock* h = add(K::Table);
    h->header = {tr("#"), tr("SHA-256 of the file")};
    h->wrap_anywhere = {false, true};
    h->rows = hashes;
    if (!warnings.isEmpty()) {
      add(K::Subheading, tr("Import warnings"));
      add(K::Bullets)->rows = warnings;
    } else {
      add(K::Paragraph, tr("The importer reported no warnings."));
    }
  }
  addSpikeQa(r.sources, out);

  // Settings.
  add(K::Heading, tr("Settings"));
  {
    ReportBlock* t = add(K::Table);
    t->header = {tr("Setting"), tr("Value")};
    QStringList regions;
    for (const auto& a : r.axes)
      for (const auto& tr_ : a.terms)
        if (tr_.region) {
          const QString s = QStringLiteral("%1: %2–%3 s")
                                .arg(qs(std::string(termName(tr_.term))), reportNumber(tr_.region->first),
                                     reportNumber(tr_.region->second));
          if (!regions.contains(s)) regions << s;
        }
    const QString selection = modelSelectionText(r.settings);
    const double ci = r.settings.curves.ci_level;
    t->rows = {{tr("Statistic"), statisticLabel(r.settings.curves.stat)},
               {tr("τ grid"), qs(formatTauGrid(r.settings.curves.grid))},
               {tr("Estimator"), r.settings.robust ? tr("robust (M-estimator, its own intervals)") : tr("classic")},
               {tr("Confidence level"), ci > 0 ? QStringLiteral("%1 %").arg(reportNumber(100 * ci, 4)) : tr("no intervals")},
               {tr("Fit method"), qs(std::string(fitMethodName(r.settings.fit.method)))},
               {tr("Requested terms"), requestedTermsText(r.settings)},
               {tr("Model selection"), selection},
               {tr("Regions"), regions.isEmpty() ? tr("none (every term fitted to the whole curve)") : regions.join(QStringLiteral("; "))}};
    for (const auto& [k, v] : describeImport(r.import)) t->rows.push_back({tr("Import: %1").arg(qs(k)), qs(v)});
  }

  // Table 2: per run × axis noise coefficients.
  bool any_fit = false;
  for (const auto& a : r.axes) any_fit = any_fit || a.has_fit;
  // One Table 2 and one bias table per quantity (unit): gyro and accel rows never share a unit column.
  std::vector<std::string> units;
  for (const auto& a : r.axes)
    if (std::find(units.begin(), units.end(), a.unit) == units.end()) units.push_back(a.unit);
  const auto quantityTitle = [&](const std::string& unit) {
    switch (sensorKindForUnit(unit)) {
      case SensorKind::Gyro: return tr("angular rate (%1)").arg(unitOf(unit));
      case SensorKind::Accelerometer: return tr("acceleration (%1)").arg(unitOf(unit));
      case SensorKind::Generic: break;
    }
    return unitOf(unit);
  };
  if (any_fit) {
    add(K::Heading, tr("Noise coefficients (Table 2)"));
    add(K::Paragraph, tr("Fitted noise-model coefficients in SI units with 1σ uncertainties. A term marked "
                         "“not resolved” is not determined by the data; its bound is shown instead."));
  }
  for (const std::string& unit0 : units) {
    if (!any_fit) break;
    if (units.size() > 1) add(K::Subheading, tr("Table 2: %1").arg(quantityTitle(unit0)));
    std::vector<Term> used;
    for (const auto& a : r.axes)
      if (a.unit == unit0)
        for (const auto& t : a.terms)
          if (std::find(used.begin(), used.end(), t.term) == used.end()) used.push_back(t.term);
    std::sort(used.begin(), used.end(), [](Term x, Term y) { return termIndex(x) < termIndex(y); });
    ReportBlock* t = add(K::Table);
    t->header = {tr("Run · axis")};
    for (Term term : used) t->header << QStringLiteral("%1 (%2)").arg(termLabel(term), unitOf(termUnit(term, unit0)));
    t->header << tr("χ²/dof");
    for (const auto& a : r.axes) {
      if (!a.has_fit || a.unit != unit0) continue;
      QStringList row{QStringLiteral("%1 · %2").arg(qs(a.run), qs(a.axis))};
      for (Term term : used) row << (findTerm(a, term) ? coefficientCell(*findTerm(a, term)) : QStringLiteral("—"));
      row << reportNumber(a.fit_chi2, 3);
      out.back().rows.push_back(row);
    }
  }
  if (any_fit) {
    add(K::Heading, tr("Bias-estimation accuracy"));
    add(K::Paragraph, tr("τ_opt is the averaging time with the smallest Allan variance of the model; σ²_min is that "
                         "variance, the best accuracy of a bias estimated by averaging (Rudyk, eq. 10–11). 1σ uncertainties."));
  }
  for (const std::string& unit0 : units) {
    if (!any_fit) break;
    if (units.size() > 1) add(K::Subheading, tr("Bias accuracy: %1").arg(quantityTitle(unit0)));
    // Without a minimum the model's floor is only a lower bound of sigma_min: never shown as a value.
    const auto floorOrEstimate = [](bool found, const auto& e) {
      if (found) return reportEstimate(e);
      return e.value > 0 ? QStringLiteral("≥ %1").arg(reportEstimate(e)) : QStringLiteral("—");
    };
    ReportBlock* b = add(K::Table);
    b->header = {tr("Run · axis"), tr("τ_opt (s)"), tr("σ²_min (%1)").arg(squaredUnit(unit0)),
                 tr("σ_min (%1)").arg(unitOf(unit0)), tr("Note")};
    for (const auto& a : r.axes) {
      if (!a.has_fit || a.unit != unit0) continue;
      out.back().rows.push_back({QStringLiteral("%1 · %2").arg(qs(a.run), qs(a.axis)),
                                 a.bias.found ? reportEstimate(a.bias.tau_opt) : tr("no minimum"),
                                 floorOrEstimate(a.bias.found, a.bias.avar_min),
                                 floorOrEstimate(a.bias.found, a.bias.sigma_min), qs(a.bias.note)});
    }
  }

  for (const auto& t : r.tables) {
    add(K::Heading, qs(t.title));
    ReportBlock* b = add(K::Table);
    b->header = {tr("Quantity"), tr("Unit")};
    for (const auto& c : t.columns) b->header << qs(c);
    for (const auto& row : t.rows) {
      QStringList cells{qs(row.quantity), unitOf(row.unit)};
      for (const auto& c : row.cells) cells << reportEstimate(c);
      out.back().rows.push_back(cells);
    }
  }

  // Per axis: plot, coefficients, residuals.
  for (int i = 0; i < static_cast<int>(r.axes.size()); ++i) {
    const AxisRecord& a = r.axes[static_cast<std::size_t>(i)];
    add(K::Heading, axisTitle(r, a));
    add(K::Paragraph, tr("%1 samples of %2, τ₀ = %3 s, %4 points on the curve.")
                          .arg(a.samples)
                          .arg(qs(a.kind))
                          .arg(reportNumber(a.tau0, 6))
                          .arg(a.curve.size()));
    add(K::Plot)->axis = i;
    const auto non_gaussian = std::count_if(a.curve.begin(), a.curve.end(), [](const DevPoint& p) { return p.non_gaussian; });
    if (non_gaussian > 0)
      add(K::Paragraph, tr("□ %1 of the %2 points (open squares, dashed intervals) are fed by clearly non-Gaussian "
                           "differences: their intervals are unreliable.")
                            .arg(non_gaussian)
                            .arg(a.curve.size()));
    if (a.has_fit) {
      ReportBlock* t = add(K::Table);
      t->header = {tr("Term"), tr("Coefficient ± 1σ"), tr("Unit"), tr("Datasheet units"), tr("Region (s)")};
      for (const auto& term : a.terms) {
        out.back().rows.push_back({termLabel(term.term), coefficientCell(term), unitOf(termUnit(term.term, a.unit)),
                                   datasheetCell(term, a.unit),
                                   term.region ? QStringLiteral("%1 – %2").arg(reportNumber(term.region->first),
                                                                               reportNumber(term.region->second))
                                               : tr("whole curve")});
      }
      const std::vector<GaussMarkov> markov = a.model().markovTerms();
      for (std::size_t j = 0; j < markov.size(); ++j)
        out.back().rows.push_back({markov.size() == 1 ? tr("Gauss–Markov σ, T") : tr("Gauss–Markov %1 σ, T").arg(j + 1),
                                   QStringLiteral("%1, %2 s").arg(reportNumber(markov[j].sigma), reportNumber(markov[j].correlation)),
                                   unitOf(a.unit), QString(), tr("whole curve")});
      if (a.sinusoid)
        out.back().rows.push_back({tr("Sinusoid A, f"),
                                   QStringLiteral("%1, %2 Hz").arg(reportNumber(a.sinusoid->amplitude), reportNumber(a.sinusoid->frequency)),
                                   unitOf(a.unit), QString(), tr("whole curve")});
      if (a.model_selection.empty())
        add(K::Paragraph, tr("Model %1, fitted over τ from %2 s (%3).")
                              .arg(qs(a.model_terms), reportNumber(a.fit_range.tau_min, 3), qs(a.fit_range.reason)));
      else
        add(K::Paragraph, tr("Model %1, fitted over τ from %2 s (%3). Selection: %4.")
                              .arg(qs(a.model_terms), reportNumber(a.fit_range.tau_min, 3), qs(a.fit_range.reason),
                                   qs(a.model_selection)));
      if (!a.fit_quality.adequate) {
        QStringList bands;
        for (const TauRange& band : a.fit_quality.misfit_bands)
          bands << tr("%1–%2 s").arg(reportNumber(band.tau_min, 3), reportNumber(band.tau_max, 3));
        add(K::Paragraph, tr("The model does not describe this curve (χ²/dof %1, p = %2; %3 % of the fitted points inside "
                             "its 95 % band): the curve has structure the model lacks, its σ are inflated by √(χ²/dof) = %4, "
                             "and the numbers above are to be read with care. Misfit at τ: %5.")
                              .arg(reportNumber(a.fit_quality.reduced_chi2, 3), reportNumber(a.fit_quality.p_value, 2),
                                   reportNumber(100.0 * a.fit_quality.fraction_inside, 3),
                                   reportNumber(a.fit_quality.sigma_inflation, 3),
                                   bands.isEmpty() ? tr("none named") : bands.join(QStringLiteral(", "))));
      }
      if (options.residuals) {
        add(K::Subheading, tr("Fit residuals (σ − model)/model, χ²/dof = %1").arg(reportNumber(a.fit_chi2, 3)));
        add(K::ResidualPlot)->axis = i;
      }
    } else {
      add(K::Paragraph, tr("No noise model was fitted to this axis."));
    }
  }

  if (!r.notes.empty()) {
    add(K::Heading, tr("Notes"));
    ReportBlock* b = add(K::Bullets);
    for (const auto& n : r.notes) b->rows.push_back({qs(n)});
  }
  return out;
}

namespace {

constexpr QSize kHtmlPlot(900, 520), kHtmlResiduals(900, 240);
constexpr double kPdfPlotAspect = 0.58, kPdfResidualAspect = 0.26;  // plot height / page width

QPageLayout pdfPageLayout(ReportPageSize page) {
  return QPageLayout(QPageSize(page == ReportPageSize::Letter ? QPageSize::Letter : QPageSize::A4), QPageLayout::Portrait,
                     QMarginsF(16, 16, 16, 14), QPageLayout::Millimeter);
}

// One plot drawn into a QPicture of the size the PDF page gives it (recorded, played in the job).
QPicture recordPlot(const AnalysisRecord& rec, int axis, bool residuals, QSizeF size) {
  QPicture picture;
  QCPPainter painter;
  if (!painter.begin(&picture)) return picture;
  renderPlot(&painter, QRectF(QPointF(0, 0), size), rec, axis, residuals);
  painter.end();
  return picture;
}

QString htmlOf(const PreparedReport& p) {
  using K = ReportBlock::Kind;
  QString h;
  h += QStringLiteral("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
  h += QStringLiteral("<meta name=\"generator\" content=\"%1\">\n").arg(qs(p.software).toHtmlEscaped());
  h += QStringLiteral("<title>%1</title>\n").arg(qs(p.title).toHtmlEscaped());
  h += QStringLiteral(
      "<style>\n"
      "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;font-size:10pt;color:#141414;max-width:60em;margin:2em auto;padding:0 1em}\n"
      "h1{font-size:18pt;margin-bottom:0.2em}h2{font-size:13pt;color:#005a96;border-bottom:1.5px solid #005a96;margin-top:1.6em}\n"
      "h3{font-size:11pt}.subtitle{color:#555}\n"
      "table{border-collapse:collapse;width:100%;font-size:9pt;margin:0.6em 0 1em}\n"
      "th{background:#e2ecf5;text-align:left}th,td{padding:3px 6px;vertical-align:top}\n"
      "tr:nth-child(even) td{background:#f6f8fa}td.mono{font-family:'DejaVu Sans Mono',monospace;font-size:8pt;word-break:break-all}\n"
      "figure{margin:0.5em 0}svg{width:100%;height:auto}\n"
      "footer{margin-top:3em;color:#777;font-size:8pt}\n"
      "</style>\n</head>\n<body>\n");
  for (qsizetype i = 0; i < p.blocks.size(); ++i) {
    const ReportBlock& b = p.blocks[i];
    switch (b.kind) {
      case K::Title: h += QStringLiteral("<h1>%1</h1>\n").arg(b.text.toHtmlEscaped()); break;
      case K::Subtitle: h += QStringLiteral("<p class=\"subtitle\">%1</p>\n").arg(b.text.toHtmlEscaped()); break;
      case K::Heading: h += QStringLiteral("<h2>%1</h2>\n").arg(b.text.toHtmlEscaped()); break;
      case K::Subheading: h += QStringLiteral("<h3>%1</h3>\n").arg(b.text.toHtmlEscaped()); break;
      case K::Paragraph: h += QStringLiteral("<p>%1</p>\n").arg(b.text.toHtmlEscaped()); break;
      case K::Bullets:
        h += QStringLiteral("<ul>\n");
        for (const auto& row : b.rows) h += QStringLiteral("<li>%1</li>\n").arg(row.value(0).toHtmlEscaped());
        h += QStringLiteral("</ul>\n");
        break;
      case K::Table:
        h += QStringLiteral("<table>\n<tr>");
        for (const auto& c : b.header) h += QStringLiteral("<th>%1</th>").arg(c.toHtmlEscaped());
        h += QStringLiteral("</tr>\n");
        for (const auto& row : b.rows) {
          h += QStringLiteral("<tr>");
          for (int c = 0; c < row.size(); ++c) {
            const bool mono = c < b.wrap_anywhere.size() && b.wrap_anywhere[c];
            h += (mono ? QStringLiteral("<td class=\"mono\">%1</td>") : QStringLiteral("<td>%1</td>")).arg(row[c].toHtmlEscaped());
          }
          h += QStringLiteral("</tr>\n");
        }
        h += QStringLiteral("</table>\n");
        break;
      case K::Plot:
      case K::ResidualPlot:
        h += QStringLiteral("<figure>%1</figure>\n").arg(p.svgs.value(i));
        break;
    }
  }
  h += QStringLiteral("<footer>%1</footer>\n</body>\n</html>\n")
           .arg(ReportWriter::tr("Generated by %1 on %2.").arg(qs(p.software), qs(p.created_utc)).toHtmlEscaped());
  return h;
}

// The blocks and every plot of the report: a QPicture of the size its PDF page gives it, or SVG.
PreparedReport prepareAs(const AnalysisRecord& r, const QString& path, const ReportOptions& options, bool pdf) {
  PreparedReport p;
  p.title = r.title;
  p.software = r.software;
  p.created_utc = r.created_utc;
  p.path = path;
  p.pdf = pdf;
  p.page = options.page;
  p.blocks = ReportWriter::blocks(r, options);
  const double width = pdfPageLayout(options.page).paintRectPixels(kDpi).width();
  if (pdf) p.pictures.resize(p.blocks.size());
  else p.svgs.resize(p.blocks.size());
  for (qsizetype i = 0; i < p.blocks.size(); ++i) {
    const ReportBlock& b = p.blocks[i];
    if (b.kind != ReportBlock::Kind::Plot && b.kind != ReportBlock::Kind::ResidualPlot) continue;
    const bool residuals = b.kind == ReportBlock::Kind::ResidualPlot;
    if (pdf)
      p.pictures[i] = recordPlot(r, b.axis, residuals, QSizeF(width, width * (residuals ? kPdfResidualAspect : kPdfPlotAspect)));
    else
      p.svgs[i] = svgPlot(r, b.axis, residuals, residuals ? kHtmlResiduals : kHtmlPlot);
  }
  return p;
}

}  // namespace

Result<PreparedReport> ReportWriter::prepare(const AnalysisRecord& r, const QString& path, const ReportOptions& options) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  const bool pdf = suffix == QLatin1String("pdf");
  if (!pdf && suffix != QLatin1String("html") && suffix != QLatin1String("htm"))
    return Error::usage(tr("the report file must end in .pdf or .html: %1").arg(path).toStdString());
  return prepareAs(r, path, options, pdf);
}

Status ReportWriter::writePrepared(const PreparedReport& p, const ProgressFn& progress) {
  const QString& path = p.path;
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) return ioError(tr("cannot write the report: %1").arg(file.errorString()), path);
  if (!p.pdf) {
    const QByteArray bytes = htmlOf(p).toUtf8();
    if (!reportProgress(progress, 0.5)) {
      file.cancelWriting();
      return Error::cancelled();
    }
    if (file.write(bytes) != bytes.size() || !file.commit())
      return ioError(tr("cannot write the report: %1").arg(file.errorString()), path);
    return Ok{};
  }
  bool cancelled = false;
  {
    QPdfWriter writer(&file);
    writer.setResolution(kDpi);
    writer.setPageLayout(pdfPageLayout(p.page));
    writer.setTitle(qs(p.title));
    writer.setCreator(qs(p.software));
    QCPPainter painter;
    if (!painter.begin(&writer)) {
      file.cancelWriting();
      return ioError(tr("cannot start the PDF writer"), path);
    }
    painter.setRenderHint(QPainter::Antialiasing);
    PdfLayout layout(&writer, &painter, QStringLiteral("%1 · %2").arg(qs(p.software), qs(p.title)));
    const QFont title(QString::fromLatin1(kSans), 18, QFont::Bold);
    const QFont subtitle(QString::fromLatin1(kSans), 10);
    const QFont heading(QString::fromLatin1(kSans), 13, QFont::Bold);
    const QFont subheading(QString::fromLatin1(kSans), 10, QFont::Bold);
    const QFont body(QString::fromLatin1(kSans), 9);
    const auto& list = p.blocks;
    for (qsizetype i = 0; i < list.size(); ++i) {
      using K = ReportBlock::Kind;
      const ReportBlock& b = list[i];
      if (!reportProgress(progress, static_cast<double>(i) / static_cast<double>(list.size()))) {
        cancelled = true;
        break;
      }
      // An axis section starts on the page that can hold its heading, caption and plot.
      if (b.kind == K::Heading && i + 2 < list.size() && list[i + 2].kind == K::Plot)
        layout.ensure(layout.width() * kPdfPlotAspect + 90);
      switch (b.kind) {
        case K::Title: layout.text(b.text, title, QColor(0, 60, 110), 2); break;
        case K::Subtitle:
          layout.text(b.text, subtitle, QColor(90, 90, 90), 4);
          layout.rule();
          break;
        case K::Heading:
          // Keep a heading with what follows it.
          layout.ensure(layout.width() * (b.text.isEmpty() ? 0.1 : 0.22));
          layout.space(6);
          layout.text(b.text, heading, QColor(0, 90, 150), 2);
          layout.rule();
          break;
        case K::Subheading: layout.text(b.text, subheading, QColor(30, 30, 30), 2); break;
        case K::Paragraph: layout.text(b.text, body); break;
        case K::Bullets: layout.bullets(b.rows, QFont(QString::fromLatin1(kSans), 8)); break;
        case K::Table: layout.table(b); break;
        case K::Plot: layout.plot(p.pictures.value(i), kPdfPlotAspect); break;
        case K::ResidualPlot: layout.plot(p.pictures.value(i), kPdfResidualAspect); break;
      }
    }
    painter.end();
  }
  if (cancelled) {
    file.cancelWriting();
    return Error::cancelled();
  }
  if (!file.commit()) return ioError(tr("cannot write the report: %1").arg(file.errorString()), path);
  return Ok{};
}

Status ReportWriter::write(const AnalysisRecord& r, const QString& path, const ReportOptions& options) {
  auto p = prepare(r, path, options);
  if (!p) return p.error();
  return writePrepared(*p);
}

}  // namespace allanite::ui

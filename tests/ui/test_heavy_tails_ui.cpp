// Issue 15's GUI leg: a heavy-tailed log (Gaussian noise, 5 % of its samples replaced by large
// outliers) opened in the real window. The points whose differences are far from Gaussian
// (DevPoint::non_gaussian) are drawn with their own marker and a dashed interval, the legend and the
// readout say their interval is unreliable, and the report counts them per axis and names the
// estimator (classic or robust) in its settings. With robust curves the classic curve (computed
// in the same job) is drawn lighter behind each robust one, by a View toggle, and is never fitted.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QAction>
#include <QFile>
#include <QLabel>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QComboBox>
#include <QtTest>
#include <charconv>
#include <qcustomplot.h>
#include <random>
#include <string>

#include "allanite/pipeline.hpp"
#include "allanite/statistics.hpp"
#include "export/export_controller.hpp"
#include "export/report_writer.hpp"
#include "main_window.hpp"
#include "model/analysis_document.hpp"
#include "plot/allan_plot.hpp"
#include "ui_test_main.hpp"
#include "ui_fixture.hpp"

using namespace allanite;
using namespace allanite::ui;
using namespace allanite::ui::test;

namespace {

// 50 Hz, 400 s of unit Gaussian noise in which every 20th sample (on average) is an outlier of SD 12.
void writeContaminatedLog(const QString& path) {
  std::mt19937_64 rng(15);
  std::normal_distribution<double> clean(0.0, 1.0), outlier(0.0, 12.0);
  std::bernoulli_distribution hit(0.05);
  allanite::test::CsvText csv("time,gx");
  for (int i = 0; i < 20000; ++i) {
    csv.put(i / 50.0).put(hit(rng) ? outlier(rng) : clean(rng));
    csv.endRow();
  }
  if (!csv.save(path)) qFatal("cannot write the contaminated log");
}

const ReportBlock* findParagraph(const QVector<ReportBlock>& blocks, const QString& start) {
  for (const ReportBlock& b : blocks)
    if (b.kind == ReportBlock::Kind::Paragraph && b.text.startsWith(start)) return &b;
  return nullptr;
}

QString settingValue(const QVector<ReportBlock>& blocks, const QString& name) {
  for (const ReportBlock& b : blocks)
    if (b.kind == ReportBlock::Kind::Table)
      for (const QStringList& row : b.rows)
        if (row.size() == 2 && row[0] == name) return row[1];
  return {};
}

}  // namespace

class TestHeavyTailsUi : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    path_ = dir_.filePath(QStringLiteral("heavy.csv"));
    writeContaminatedLog(path_);
    w_ = openTestWindow(QSize(1200, 800));
    QVERIFY(w_);
    w_->openFiles({path_});
    QVERIFY(waitIdle(*w_));
    QVERIFY(w_->document()->curve(0, 0));
  }
  void cleanupTestCase() { delete w_; }

  void nonGaussianPointsHaveTheirOwnMarker() {
    const auto& c = *w_->document()->curve(0, 0);
    int flagged = 0;
    for (const DevPoint& p : c) flagged += p.non_gaussian ? 1 : 0;
    QVERIFY2(flagged > 0, "the contaminated log must flag some points");
    QVERIFY(flagged < static_cast<int>(c.size()));
    QCPGraph* markers = nullptr;
    for (int i = 0; i < w_->plot()->graphCount(); ++i)
      if (w_->plot()->graph(i)->name() == nonGaussianLegend()) markers = w_->plot()->graph(i);
    QVERIFY(markers);
    QCOMPARE(markers->dataCount(), flagged);
    QCOMPARE(markers->scatterStyle().shape(), QCPScatterStyle::ssSquare);
    QVERIFY(w_->plot()->legend->hasItemWithPlottable(markers));
    // Their intervals: dashed bars on the marker graph, none on the curve's own bars.
    bool dashed = false;
    for (int i = 0; i < w_->plot()->plottableCount(); ++i)
      if (auto* bars = qobject_cast<QCPErrorBars*>(w_->plot()->plottable(i)))
        if (bars->dataPlottable() == markers) dashed = bars->pen().style() == Qt::DashLine;
    QVERIFY(dashed);
  }

  void theReadoutSaysTheIntervalIsUnreliable() {
    w_->setRegionTerm(QString());
    w_->plot()->replot(QCustomPlot::rpImmediateRefresh);
    const auto& c = *w_->document()->curve(0, 0);
    std::size_t flagged = 0, clean = 0;
    while (flagged < c.size() && !c[flagged].non_gaussian) ++flagged;
    while (clean < c.size() && c[clean].non_gaussian) ++clean;
    QVERIFY(flagged < c.size() && clean < c.size());
    QLabel* readout = nullptr;
    const auto hover = [&](std::size_t i) {
      const QPoint p(static_cast<int>(w_->plot()->xAxis->coordToPixel(c[i].tau)),
                     static_cast<int>(w_->plot()->yAxis->coordToPixel(c[i].dev)));
      QTest::mouseMove(w_->plot(), p);
      for (QLabel* l : w_->statusBar()->findChildren<QLabel*>())
        if (l->text().startsWith(QStringLiteral("τ = "))) readout = l;
      return readout ? readout->text() : QString();
    };
    QVERIFY2(hover(flagged).contains(QStringLiteral("unreliable")), qPrintable(hover(flagged)));
    QVERIFY2(!hover(clean).contains(QStringLiteral("unreliable")), qPrintable(hover(clean)));
  }

  void theReportHasAPerAxisSpikeSection() {
    // Before: the spikes reached the report only through the import-warnings list (20 per file).
    const ImportSummary& summary = w_->document()->provenance().summaries.front();
    QCOMPARE(summary.signal_shape.size(), std::size_t{1});
    const AxisSignalShape& shape = summary.signal_shape.front();
    QVERIFY(shape.spikes > 20);
    const QString html_path = dir_.filePath(QStringLiteral("report.html"));
    QVERIFY(w_->exportController()->exportReport(html_path).ok());  // the window's own report
    QFile f(html_path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QString html = QString::fromUtf8(f.readAll());
    QVERIFY(html.contains(ReportWriter::tr("Spikes and heavy tails (per axis)")));
    // From the record alone (what `report` and `run` have too).
    const QVector<ReportBlock> blocks = ReportWriter::blocks(w_->document()->record(), {});
    const ReportBlock* table = nullptr;
    for (int i = 0; i + 1 < blocks.size(); ++i)
      if (blocks[i].kind == ReportBlock::Kind::Subheading && blocks[i].text == ReportWriter::tr("Spikes and heavy tails (per axis)"))
        table = &blocks[i + 1];
    QVERIFY(table && table->kind == ReportBlock::Kind::Table);
    QCOMPARE(table->rows.size(), 1);
    const QStringList& row = table->rows.front();
    QCOMPARE(row[1], QStringLiteral("gx"));
    QCOMPARE(row[2], QString::number(shape.spikes));
    QVERIFY2(row[3].startsWith(QStringLiteral("%1, %2").arg(shape.spike_lines[0]).arg(shape.spike_lines[1])), qPrintable(row[3]));
    QVERIFY(row[3].endsWith(QStringLiteral("…")));
    QCOMPARE(row[4], reportNumber(shape.excess_kurtosis, 3));
    QVERIFY(shape.non_gaussian);
    QCOMPARE(row[6], ReportWriter::tr("heavy-tailed: χ² intervals unreliable"));
    QVERIFY(ReportWriter::write(w_->document()->record(), dir_.filePath(QStringLiteral("qa.pdf")), {}).ok());
  }

  void theBandIsHatchedOverNonGaussianPoints() {
    QComboBox* style = w_->ciStyleBox();
    style->setCurrentIndex(2);
    emit style->activated(2);  // as a user's choice of "Band"
    const auto& items = w_->plotItems();
    QCOMPARE(items.band_graphs.size(), 1);  // one classic curve (robust is still off)
    QVERIFY(!items.non_gaussian_band_graphs.isEmpty());
    QCPGraph* hatched = items.non_gaussian_band_graphs.front();
    QCOMPARE(hatched->brush().style(), Qt::BDiagPattern);
    QCOMPARE(hatched->pen().style(), Qt::DashLine);
    QCPGraph* solid = items.band_graphs.back();
    QCOMPARE(solid->brush().style(), Qt::SolidPattern);
    // Every non-Gaussian τ lies on the hatched band and has a gap in the solid one.
    const auto& c = *w_->document()->curve(0, 0);
    int checked = 0;
    for (const DevPoint& p : c) {
      if (!p.non_gaussian || !(p.dev_hi > 0.0)) continue;
      bool on_hatched = false, on_solid = false;
      for (auto it = hatched->data()->constBegin(); it != hatched->data()->constEnd(); ++it)
        on_hatched = on_hatched || (it->key == p.tau && std::isfinite(it->value));
      for (auto it = solid->data()->constBegin(); it != solid->data()->constEnd(); ++it)
        on_solid = on_solid || (it->key == p.tau && std::isfinite(it->value));
      QVERIFY(on_hatched);
      QVERIFY(!on_solid);
      ++checked;
    }
    QVERIFY(checked > 0);
    style->setCurrentIndex(1);
    emit style->activated(1);
    QVERIFY(w_->plotItems().non_gaussian_band_graphs.isEmpty());
  }

  void theReportCountsThemAndNamesTheEstimator() {
    const AnalysisRecord& rec = w_->document()->record();
    QCOMPARE(rec.axes.size(), std::size_t{1});
    int flagged = 0;
    for (const DevPoint& p : rec.axes.front().curve) flagged += p.non_gaussian ? 1 : 0;
    const QVector<ReportBlock> blocks = ReportWriter::blocks(rec, {});
    const ReportBlock* note = findParagraph(blocks, QStringLiteral("□ %1 of the %2 points").arg(flagged).arg(rec.axes.front().curve.size()));
    QVERIFY(note);
    QVERIFY(note->text.contains(QStringLiteral("unreliable")));
    QCOMPARE(settingValue(blocks, ReportWriter::tr("Estimator")), ReportWriter::tr("classic"));
    const QString pdf = dir_.filePath(QStringLiteral("report.pdf"));
    QVERIFY(ReportWriter::write(rec, pdf, {}).ok());
    QVERIFY(QFileInfo(pdf).size() > 1000);

    w_->robustAction()->setChecked(true);
    QVERIFY(waitIdle(*w_));
    QVERIFY(w_->document()->record().settings.robust);
    QCOMPARE(settingValue(ReportWriter::blocks(w_->document()->record(), {}), ReportWriter::tr("Estimator")),
             ReportWriter::tr("robust (M-estimator, its own intervals)"));
  }

  void theClassicCurveIsDrawnBehindTheRobustOne() {
    // The previous test left robust on: the document holds both curves, the record only the robust one.
    QVERIFY(w_->document()->record().settings.robust);
    const auto* robust = w_->document()->curve(0, 0);
    const auto* classic = w_->document()->classicCurve(0, 0);
    QVERIFY(robust && classic);
    QCOMPARE(classic->size(), robust->size());
    auto reference = computeStatistic(w_->document()->session()->runs[0].axes[0],
                                      w_->document()->settings().statOptionsForFit());
    QVERIFY(reference.ok());
    for (std::size_t i = 0; i < classic->size(); ++i) QCOMPARE((*classic)[i].dev, (*reference)[i].dev);
    // The classic curves are core computeCurves' with robust off (one pipeline): every point's
    // deviation, interval and non-Gaussian flag.
    AnalysisSettings plain = w_->document()->settings();
    plain.robust = false;
    auto core = allanite::computeCurves(*w_->document()->session(), plain);
    QVERIFY(core.ok());
    QCOMPARE(core->axes.size(), std::size_t{1});
    const std::vector<DevPoint>& same = core->axes[0].curve;
    QCOMPARE(same.size(), classic->size());
    for (std::size_t i = 0; i < same.size(); ++i) {
      QCOMPARE((*classic)[i].tau, same[i].tau);
      QCOMPARE((*classic)[i].dev, same[i].dev);
      QCOMPARE((*classic)[i].dev_lo, same[i].dev_lo);
      QCOMPARE((*classic)[i].dev_hi, same[i].dev_hi);
      QCOMPARE((*classic)[i].non_gaussian, same[i].non_gaussian);
    }
    // 5 % outliers of 12 SD inflate the classic deviation at τ0; the robust one stays near 1.
    QVERIFY2(classic->front().dev > 1.5 * robust->front().dev,
             qPrintable(QStringLiteral("%1 vs %2").arg(classic->front().dev).arg(robust->front().dev)));
    QVERIFY(w_->document()->axisRecord(0, 0)->has_fit);
    QCOMPARE(w_->document()->axisRecord(0, 0)->curve.front().dev, robust->front().dev);  // the fit's curve

    QVERIFY(w_->classicCurveAction()->isChecked());
    QCOMPARE(w_->plotItems().curve_graphs.size(), 2);
    QCPGraph* behind = w_->plotItems().curve_graphs[0];
    QVERIFY2(behind->name().contains(QStringLiteral("classic")), qPrintable(behind->name()));
    QVERIFY(behind->pen().color().alpha() < 255);
    QCOMPARE(behind->dataCount(), static_cast<int>(classic->size()));
    QCOMPARE(w_->plotItems().curve_graphs[1]->pen().color().alpha(), 255);
    w_->classicCurveAction()->setChecked(false);
    QCOMPARE(w_->plotItems().curve_graphs.size(), 1);
    w_->classicCurveAction()->setChecked(true);
    QCOMPARE(w_->plotItems().curve_graphs.size(), 2);

    // Back to classic curves: nothing behind them.
    w_->robustAction()->setChecked(false);
    QVERIFY(waitIdle(*w_));
    QVERIFY(!w_->document()->record().settings.robust);
    QVERIFY(!w_->document()->classicCurve(0, 0));
    QCOMPARE(w_->plotItems().curve_graphs.size(), 1);
  }

 private:
  QTemporaryDir dir_;
  QString path_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestHeavyTailsUi)
#include "test_heavy_tails_ui.moc"

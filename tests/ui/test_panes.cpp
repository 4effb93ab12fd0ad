// A 3-run, 6-axis IMU session (gyro in deg/s, accel in g) in the real window, offscreen: one Allan
// pane per quantity with its own unit and legend (issue 13.2), a legend that lists only visible
// curves and hides every artist of a clicked curve, also while a region tool is active (13.8),
// per-quantity Table 2 in the report and exports of both panes.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QDir>
#include <QImage>
#include <cmath>
#include <memory>
#include <QTemporaryDir>
#include <QtTest>

#include "ui_test_main.hpp"

#include <qcustomplot.h>

#include "export/export_controller.hpp"
#include "export/report_writer.hpp"
#include "imu_fixture.hpp"
#include "jobs/job_runner.hpp"
#include "main_window.hpp"
#include "ui_fixture.hpp"
#include "model/analysis_document.hpp"
#include "plot/allan_plot.hpp"
#include "plot/slope_guides.hpp"
#include "model/unit_choice.hpp"
#include "plot/time_series_view.hpp"
#include "widgets/result_table.hpp"

using namespace allanite;
using namespace allanite::ui;
using allanite::ui::test::waitIdle;

namespace {

// The legend entry of `graph` in its plot, or nullptr.
QCPPlottableLegendItem* legendItem(QCustomPlot* plot, QCPGraph* graph) {
  for (int i = 0; i < plot->legend->itemCount(); ++i)
    if (auto* pli = qobject_cast<QCPPlottableLegendItem*>(plot->legend->item(i)); pli && pli->plottable() == graph)
      return pli;
  return nullptr;
}

}  // namespace

class TestPanes : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QStringList paths;
    for (int i = 1; i <= 3; ++i) {
      paths << dir_.filePath(QStringLiteral("imu_day%1.csv").arg(i));
      allanite::test::writeImuLog(paths.back(), 40 + static_cast<std::uint64_t>(i));
    }
    w_ = allanite::ui::test::openTestWindow(QSize(1500, 950));
    QVERIFY(w_);
    w_->openFiles(paths, allanite::test::imuImportOptions());
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->runCount(), 3);
    QCOMPARE(w_->document()->axisCount(), 6);
  }

  void eachQuantityHasItsOwnPane() {
    // Today's single plot put 18 curves of rad/s and m/s² on one axis labelled "(rad/s)".
    QCOMPARE(w_->paneCount(), 2);
    QCustomPlot* gyro = w_->panePlot(0);
    QCustomPlot* accel = w_->panePlot(1);
    QVERIFY2(gyro->yAxis->label().contains(QStringLiteral("rad/s")), qPrintable(gyro->yAxis->label()));
    QVERIFY2(accel->yAxis->label().contains(QStringLiteral("m/s²")), qPrintable(accel->yAxis->label()));
    QVERIFY(!accel->yAxis->label().contains(QStringLiteral("rad")));
    QCOMPARE(w_->paneItems(0).curve_graphs.size(), 9);  // 3 runs × 3 gyro axes
    QCOMPARE(w_->paneItems(1).curve_graphs.size(), 9);
    for (QCPGraph* g : w_->paneItems(0).curve_graphs) QVERIFY2(g->name().contains(QStringLiteral(" · g")), qPrintable(g->name()));
    for (QCPGraph* g : w_->paneItems(1).curve_graphs) QVERIFY2(g->name().contains(QStringLiteral(" · a")), qPrintable(g->name()));
    // The gyro (1e-4 rad/s scale) and accel (1e-3 m/s² scale) curves get ranges of their own.
    QVERIFY(gyro->yAxis->range().upper != accel->yAxis->range().upper || gyro->yAxis->range().lower != accel->yAxis->range().lower);
    // Table 2 tabs carry each axis's own unit.
    QVERIFY(w_->table2Count() == 6);
    QVERIFY2(w_->table2(0)->horizontalHeaderItem(1)->text().contains(QStringLiteral("rad")),
             qPrintable(w_->table2(0)->horizontalHeaderItem(1)->text()));
    QVERIFY2(w_->table2(3)->horizontalHeaderItem(1)->text().contains(QStringLiteral("m/s")),
             qPrintable(w_->table2(3)->horizontalHeaderItem(1)->text()));
  }

  void manyCurvesPutTheLegendBesideThePlot() {
    QCustomPlot* gyro = w_->panePlot(0);
    QVERIFY(gyro->legend->visible());
    // Not inside the axis rect (it would cover data): its own layout column.
    QVERIFY(gyro->legend->layout() != gyro->axisRect()->insetLayout());
    QVERIFY(!gyro->axisRect()->rect().intersects(gyro->legend->outerRect()));
    // Its frame inside the widget on both panes (before: the last pixel column, cut off at the
    // splitter and at the window's edge).
    for (int i = 0; i < w_->paneCount(); ++i) {
      QCustomPlot* plot = w_->panePlot(i);
      plot->replot(QCustomPlot::rpImmediateRefresh);
      const QRect frame = plot->legend->outerRect();
      QVERIFY2(frame.right() + 1 < plot->width() && frame.bottom() + 1 < plot->height(),
               qPrintable(QStringLiteral("%1 of %2").arg(frame.right()).arg(plot->width())));
    }
  }

  void aFourthRunMakesTheLegendAGridWhoseHeadersHideRowsAndColumns() {
    // Before: 12 curves in a pane were 12 entries; hiding one axis in every run took 4 clicks.
    QTemporaryDir dir;
    QStringList paths;
    for (int i = 1; i <= 4; ++i) {
      paths << dir.filePath(QStringLiteral("imu%1.csv").arg(i));
      allanite::test::writeImuLog(paths.back(), 70 + static_cast<std::uint64_t>(i), 20.0, 300.0);
    }
    std::unique_ptr<MainWindow> w(allanite::ui::test::openTestWindow(QSize(1500, 950)));
    QVERIFY(w);
    w->openFiles(paths, allanite::test::imuImportOptions());
    QVERIFY(waitIdle(*w));
    QCustomPlot* gyro = w->panePlot(0);
    gyro->replot(QCustomPlot::rpImmediateRefresh);
    QCPLegend* grid = w->paneItems(0).curve_grid;
    QVERIFY(grid);
    QCOMPARE(grid->rowCount(), 1 + 4);
    QCOMPARE(grid->columnCount(), 1 + 3);
    // ALLANITE_SCREENSHOT_DIR (the closing notes): the two panes with their grid legends.
    if (const QString shots = qEnvironmentVariable("ALLANITE_SCREENSHOT_DIR"); !shots.isEmpty())
      QVERIFY(w->grab().save(QDir(shots).filePath(QStringLiteral("legend-grid.png"))));
    // Each axis's Table 2 has a column for a term only when one of its runs has it (before: the
    // terms of every axis, so the gyros got the Q and GM columns of an accelerometer's model, all "—").
    for (int a = 0; a < w->table2Count(); ++a) {
      ResultTable* t = w->table2(a);
      for (int c = 1; c < t->columnCount(); ++c) {
        const QString header = t->horizontalHeaderItem(c)->text();
        if (header.startsWith(QStringLiteral("τ_opt"))) break;  // past the coefficients
        const bool gm = header.startsWith(QStringLiteral("GM"));
        bool some_run = false;
        for (int r = 0; r < 4; ++r) {
          const AxisRecord* rec = w->document()->axisRecord(r, a);
          if (!rec || !rec->has_fit) continue;
          if (gm)
            for (const ParamRecord& p : rec->params) some_run = some_run || p.name == "GM_sigma";
          for (const TermRecord& term : rec->terms) some_run = some_run || header.startsWith(termText(term.term) + QStringLiteral(" ("));
        }
        QVERIFY2(some_run, qPrintable(QStringLiteral("axis %1, column “%2”").arg(a).arg(header)));
      }
    }
    // The "gy" header: every run's gy goes, with its fit; a second click brings them back.
    auto* gy = qobject_cast<QCPAbstractLegendItem*>(grid->element(0, 2));
    QVERIFY(gy);
    QTest::mouseClick(gyro, Qt::LeftButton, Qt::NoModifier, gy->outerRect().center());
    QTRY_VERIFY(!w->document()->isShown(0, 1));
    for (int r = 0; r < 4; ++r) {
      QVERIFY(!w->document()->isShown(r, 1));
      QVERIFY(w->document()->isShown(r, 0));
    }
    QVERIFY(!w->paneItems(0).fit_graphs[1]->visible());
    grid = w->paneItems(0).curve_grid;  // rebuilt by the refresh
    QVERIFY(grid);
    gyro->replot(QCustomPlot::rpImmediateRefresh);
    QTest::mouseClick(gyro, Qt::LeftButton, Qt::NoModifier, grid->element(0, 2)->outerRect().center());
    QTRY_VERIFY(w->document()->isShown(0, 1));
    for (int r = 0; r < 4; ++r) QVERIFY(w->document()->isShown(r, 1));
    // One cell: run 3 · gz alone.
    grid = w->paneItems(0).curve_grid;
    gyro->replot(QCustomPlot::rpImmediateRefresh);
    QTest::mouseClick(gyro, Qt::LeftButton, Qt::NoModifier, grid->element(3, 3)->outerRect().center());
    QTRY_VERIFY(!w->document()->isShown(2, 2));
    QVERIFY(w->document()->isShown(1, 2) && w->document()->isShown(3, 2) && w->document()->isShown(2, 1));
  }

  void theLegendListsOnlyVisibleCurvesAndAClickHidesEveryArtist() {
    QCustomPlot* gyro = w_->panePlot(0);
    const auto& items = w_->paneItems(0);
    QCPGraph* first = items.curve_graphs.front();
    const int entries = gyro->legend->itemCount();
    QCPPlottableLegendItem* item = legendItem(gyro, first);
    QVERIFY(item);
    // A click on the legend entry, with a region tool active (its press must not be eaten).
    w_->setRegionTerm(QStringLiteral("N"));
    gyro->replot();
    QTest::mouseClick(gyro, Qt::LeftButton, Qt::NoModifier, item->outerRect().center());
    QTRY_VERIFY(!w_->document()->isShown(0, 0));
    QVERIFY(!ui::hasRegions(w_->document()->settings()));  // the click drew no region
    w_->setRegionTerm(QString());
    const auto& after = w_->paneItems(0);
    QVERIFY(!after.curve_graphs.front()->visible());
    QVERIFY(!after.fit_graphs.front()->visible());        // its model goes with it
    QVERIFY(legendItem(gyro, after.curve_graphs.front()) == nullptr);  // and its legend entry
    QVERIFY(gyro->legend->itemCount() < entries);
    // Its components went too: the focus (run 0, axis 0) is hidden, so no component is drawn.
    QVERIFY(after.component_graphs.isEmpty());
    // The other pane is untouched.
    QVERIFY(w_->paneItems(1).curve_graphs.front()->visible());
    w_->document()->setShown(0, 0, true);
    QVERIFY(w_->paneItems(0).curve_graphs.front()->visible());
    QVERIFY(legendItem(gyro, w_->paneItems(0).curve_graphs.front()) != nullptr);
  }

  void theTimeSeriesHasAPanePerQuantity() {
    // Today's single axis read "Sample (rad/s)" with the accel traces on it.
    TimeSeriesView* ts = w_->timeSeriesView();
    QCOMPARE(ts->paneCount(), 2);
    QVERIFY2(ts->pane(0)->axis(QCPAxis::atLeft)->label().contains(QStringLiteral("rad/s")),
             qPrintable(ts->pane(0)->axis(QCPAxis::atLeft)->label()));
    QVERIFY2(ts->pane(1)->axis(QCPAxis::atLeft)->label().contains(QStringLiteral("m/s²")),
             qPrintable(ts->pane(1)->axis(QCPAxis::atLeft)->label()));
    QCOMPARE(ts->pane(0)->graphs().size(), 3);
    QCOMPARE(ts->pane(1)->graphs().size(), 3);
    // The accel pane's range fits g-sized samples (az ≈ 9.8 m/s²), the gyro one stays small.
    QVERIFY(ts->pane(1)->axis(QCPAxis::atLeft)->range().upper > 5.0);
    QVERIFY(ts->pane(0)->axis(QCPAxis::atLeft)->range().upper < 1.0);
    // Zooming the time axis of one pane moves the other.
    ts->pane(1)->axis(QCPAxis::atBottom)->setRange(10.0, 20.0);
    QCOMPARE(ts->pane(0)->axis(QCPAxis::atBottom)->range().lower, 10.0);
  }

  void exportsHoldBothPanes() {
    const QString png = dir_.filePath(QStringLiteral("both.png"));
    QString error;
    QVERIFY2(w_->exportPlotTo(png, QSize(1600, 600), 1.0, &error), qPrintable(error));
    QImage image(png);
    QCOMPARE(image.size(), QSize(1600, 600));
    QVERIFY(w_->exportPlotTo(dir_.filePath(QStringLiteral("both.svg")), QSize(1600, 600), 1.0, &error));
    QVERIFY(w_->exportPlotTo(dir_.filePath(QStringLiteral("both.pdf")), QSize(1600, 600), 1.0, &error));
    QFile pdf(dir_.filePath(QStringLiteral("both.pdf")));
    QVERIFY(pdf.open(QIODevice::ReadOnly));
    QVERIFY(pdf.read(5) == "%PDF-");
  }

  void theReportHasOneTable2PerQuantity() {
    const AnalysisRecord rec = w_->exportController()->record();
    // Run-to-run statistics per quantity: two tables, each in its own unit.
    QCOMPARE(rec.tables.size(), 2u);
    for (const auto& t : rec.tables) {
      const bool gyro = QString::fromStdString(t.title).contains(QStringLiteral("rad/s"));
      for (const auto& row : t.rows) {
        const QString unit = QString::fromStdString(row.unit);
        if (unit == QLatin1String("s")) continue;
        QVERIFY2(gyro ? unit.contains(QStringLiteral("rad")) : !unit.contains(QStringLiteral("rad")),
                 qPrintable(QString::fromStdString(t.title) + QStringLiteral(": ") + unit));
      }
    }
    const auto blocks = ReportWriter::blocks(rec, {});
    int tables2 = 0;
    for (int i = 0; i + 1 < blocks.size(); ++i) {
      if (blocks[i].kind != ReportBlock::Kind::Subheading || !blocks[i].text.startsWith(QStringLiteral("Table 2"))) continue;
      ++tables2;
      const ReportBlock& t = blocks[i + 1];
      const bool gyro = blocks[i].text.contains(QStringLiteral("rad/s"));
      QVERIFY2(t.header.join(QLatin1Char('|')).contains(gyro ? QStringLiteral("rad") : QStringLiteral("m/s")),
               qPrintable(t.header.join(QLatin1Char('|'))));
      if (!gyro) QVERIFY2(!t.header.join(QLatin1Char('|')).contains(QStringLiteral("rad")), qPrintable(t.header.join(QLatin1Char('|'))));
      QCOMPARE(t.rows.size(), 9);  // 3 runs × 3 axes of that quantity
    }
    QCOMPARE(tables2, 2);
  }

  void aHiddenCurveIsNotInTheLegendOfAnyPlot() {
    // fillAllanPlot itself (what exports render): hidden curves leave the legend.
    QCustomPlot plot;
    AllanPlotContent content;
    PlotCurve shown, hidden;
    shown.label = QStringLiteral("shown");
    hidden.label = QStringLiteral("hidden");
    hidden.visible = false;
    for (double t : {1.0, 10.0, 100.0}) {
      shown.tau << t;
      shown.dev << 1e-3 / std::sqrt(t);
      hidden.tau << t;
      hidden.dev << 2e-3 / std::sqrt(t);
    }
    content.curves = {shown, hidden};
    fillAllanPlot(&plot, content, {});
    QCOMPARE(plot.legend->itemCount(), 1);
    QVERIFY(legendItem(&plot, plot.graph(0)) != nullptr);
    QVERIFY(legendItem(&plot, plot.graph(1)) == nullptr);
  }

  void slopeGuideLabelsCarryUnitsAndStayOffTheirCurve() {
    // Before: "−½ N = 0.0031" (no unit), set above the guide, where the curve it touches runs.
    w_->slopeGuidesAction()->setChecked(true);
    for (int pane = 0; pane < w_->paneCount(); ++pane) {
      QCustomPlot* plot = w_->panePlot(pane);
      SlopeGuides* guides = w_->paneGuides(pane);
      plot->replot(QCustomPlot::rpImmediateRefresh);
      const int axis = pane == 0 ? 0 : 3;  // the guides anchor on run 1's first axis of the pane
      const std::string si = w_->document()->session()->runs.front().axes[axis].unit;
      const auto* curve = w_->document()->curve(0, axis);
      QVERIFY(curve && curve->size() > 3);
      int labels_on_plot = 0;
      for (int k = 0; k < SlopeGuides::kCount; ++k) {
        const QString unit = displayUnitFor(si, quantityOf(static_cast<Term>(k)), false).label;
        QVERIFY2(guides->labelText(k).endsWith(QLatin1Char(' ') + unit), qPrintable(guides->labelText(k)));
        const QRectF box = guides->labelRect(k);
        QVERIFY(!box.isEmpty());
        if (!QRectF(plot->axisRect()->rect()).intersects(box)) continue;  // clipped away
        ++labels_on_plot;
        // Neither a point of the curve nor its line between points (sampled) falls in the label.
        for (std::size_t i = 0; i + 1 < curve->size(); ++i)
          for (int step = 0; step <= 10; ++step) {
            const double f = step / 10.0;
            const double tau = std::exp((1 - f) * std::log((*curve)[i].tau) + f * std::log((*curve)[i + 1].tau));
            const double dev = std::exp((1 - f) * std::log((*curve)[i].dev) + f * std::log((*curve)[i + 1].dev));
            const QPointF px(plot->xAxis->coordToPixel(tau), plot->yAxis->coordToPixel(dev));
            QVERIFY2(!box.contains(px), qPrintable(QStringLiteral("pane %1: the label “%2” covers its curve at τ = %3 s")
                                                       .arg(pane)
                                                       .arg(guides->labelText(k))
                                                       .arg(tau)));
          }
      }
      QVERIFY(labels_on_plot >= 3);
    }
    w_->slopeGuidesAction()->setChecked(false);
  }

  void screenshotWhenAsked() {
    // scripts/screenshot.sh sets ALLANITE_SCREENSHOT_DIR: the README's picture of a real-shaped
    // session. Otherwise the grab is only checked for content.
    w_->setRegionTerm(QString());
    w_->document()->setFocus(0, 0);
    QTest::qWait(50);
    const QImage shot = w_->grab().toImage();
    QVERIFY(!shot.isNull() && shot.width() >= 1000);
    QVERIFY(allanite::ui::test::saveScreenshot(w_, QStringLiteral("screenshot-imu.png")));
  }

  void cleanupTestCase() { delete w_; }

 private:
  QTemporaryDir dir_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestPanes)
#include "test_panes.moc"

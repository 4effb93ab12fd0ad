// Drives the real main window: demo session, fixture import, region drag and refit, slope guides,
// cancel, exports, Ukrainian, fonts.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QAction>
#include <QComboBox>
#include <QPlainTextEdit>
#include <QLabel>
#include <QStatusBar>
#include <QDialogButtonBox>
#include <QPushButton>
#include <QFile>
#include <QFontDatabase>
#include <QFontInfo>
#include <QImage>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QXmlStreamReader>
#include <QtTest>

#include "ui_test_main.hpp"
#include <charconv>
#include <ctime>

#include <qcustomplot.h>

#include "axis_noise.hpp"
#include "allanite/simulate.hpp"
#include "dialogs/import_dialog.hpp"
#include "jobs/job_runner.hpp"
#include "export/export_controller.hpp"
#include "main_window.hpp"
#include "ui_fixture.hpp"
#include "model/analysis_document.hpp"
#include "plot/region_editor.hpp"
#include "plot/slope_guides.hpp"
#include "plot/time_series_view.hpp"
#include "widgets/bias_panel.hpp"
#include "widgets/job_status_widget.hpp"
#include "widgets/region_panel.hpp"
#include "widgets/result_table.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

using allanite::ui::test::openTestWindow;
using allanite::ui::test::waitIdle;

void appendNumber(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// A 3-axis 100 Hz log with a time column (white + random-walk noise), written with to_chars.
QString writeFixture(const QTemporaryDir& dir, const QString& name = QStringLiteral("static_log.csv"),
                     std::uint64_t seed = 7, const AxisNoise& noise = allanite::test::axisNoise(0.0, 1e-3, 1e-4, 2e-5, 0.0, 0.1)) {
  SimulationSpec spec;
  spec.rate_hz = 100.0;
  spec.duration_s = 600.0;
  spec.axes = {"ax", "ay", "az"};
  spec.noise = {noise};
  spec.seed = seed;
  auto run = simulateRun(spec);
  if (!run) qFatal("simulateRun failed: %s", run.error().message.c_str());
  std::string text = "time,ax,ay,az\n";
  for (std::int64_t i = 0; i < run->axes[0].size(); ++i) {
    appendNumber(text, static_cast<double>(i) * 0.01);
    for (const Axis& a : run->axes) {
      text += ',';
      appendNumber(text, a.data[static_cast<std::size_t>(i)]);
    }
    text += '\n';
  }
  const QString path = dir.filePath(name);
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) qFatal("cannot write the fixture");
  f.write(text.data(), static_cast<qint64>(text.size()));
  return path;
}

double coefficientN(const MainWindow& w, int run, int axis) {
  const AxisRecord* f = w.document()->axisRecord(run, axis);
  if (!f || !f->has_fit) return -1.0;
  for (const TermRecord& t : f->terms)
    if (t.term == Term::N) return t.coefficient.value;
  return -1.0;
}

}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(QStandardPaths::isTestModeEnabled());  // ALLANITE_UI_TEST_MAIN: QSettings in a test location
    // Opening into a loaded session replaces it here (test_session_ui covers the question).
    w_ = openTestWindow(QSize(1400, 900), [this](const QString&, const QString& text) { prompts_ << text; });
    QVERIFY(w_);
    QElapsedTimer t;
    t.start();
    w_->loadDemo();
    QVERIFY(w_->jobs()->isBusy());
    QVERIFY(waitIdle(*w_));
    qInfo("demo session loaded (simulated + OADEV of 9 axes) in %lld ms", static_cast<long long>(t.elapsed()));
  }

  void cleanupTestCase() { delete w_; }

  void opensWithLogAxes() {
    QCOMPARE(w_->plot()->xAxis->scaleType(), QCPAxis::stLogarithmic);
    QCOMPARE(w_->plot()->yAxis->scaleType(), QCPAxis::stLogarithmic);
    QVERIFY(!w_->plot()->xAxis->ticker().dynamicCast<QCPAxisTickerLog>().isNull());
    QVERIFY(!w_->plot()->yAxis->ticker().dynamicCast<QCPAxisTickerLog>().isNull());
    // Decades as "10⁻³" text in every language (QCustomPlot's "eb" powers were lost in Ukrainian).
    w_->plot()->replot(QCustomPlot::rpImmediateRefresh);
    const QVector<QString> labels = w_->plot()->xAxis->tickVectorLabels();
    QVERIFY(!labels.isEmpty());
    for (const QString& label : labels) QVERIFY2(label.startsWith(QStringLiteral("10")) && label.size() > 2, qPrintable(label));
  }

  void demoHasThreeRunsOfThreeAxes() {
    AnalysisDocument* doc = w_->document();
    QCOMPARE(doc->runCount(), 3);
    QCOMPARE(doc->axisCount(), 3);
    QCOMPARE(w_->plotItems().curve_graphs.size(), 9);
    QCOMPARE(w_->plotItems().fit_graphs.size(), 9);
    for (QCPGraph* g : w_->plotItems().curve_graphs) QVERIFY(g->dataCount() > 20);
    // The plot frames the data: τ from τ0 = 0.01 s to over 1000 s; σ between 1e-5 and 1e-1.
    QVERIFY(w_->plot()->xAxis->range().lower <= 0.01);
    QVERIFY(w_->plot()->xAxis->range().upper >= 1000.0);
    QVERIFY(w_->plot()->yAxis->range().lower >= 1e-6);
    QVERIFY(w_->plot()->yAxis->range().upper <= 1.0);
    // Every demo curve was fitted; the white-noise level N is near the paper's ~1e-3 m/s/√s.
    for (int r = 0; r < 3; ++r)
      for (int a = 0; a < 3; ++a) {
        const double n = coefficientN(*w_, r, a);
        QVERIFY2(n > 5e-4 && n < 3e-3, qPrintable(QString::number(n)));
      }
    // Table 2: one tab per axis, one row per run.
    QCOMPARE(w_->table2Count(), 3);
    // Table 2: three runs, then mean, CI low, CI high, SD of the run-to-run statistics.
    ResultTable* t2 = w_->table2(0);
    QCOMPARE(t2->rowCount(), 8);  // 3 runs, mean, CI low, CI high, SD, pooled
    // The pooled fit's row: its p-value in the label, what was tested in the tooltip, its N.
    QVERIFY2(t2->cellText(7, 0).startsWith(QStringLiteral("pooled")), qPrintable(t2->cellText(7, 0)));
    QVERIFY(!t2->item(7, 0)->toolTip().isEmpty());
    QVERIFY(t2->cellText(7, 1).contains(QStringLiteral("±")));
    // The model column names the chosen set, with the adequacy in its tooltip.
    const int model_col = t2->columnCount() - 1;
    QVERIFY2(t2->cellText(0, model_col).startsWith(QStringLiteral("N")), qPrintable(t2->cellText(0, model_col)));
    QVERIFY(t2->item(0, model_col)->toolTip().contains(QStringLiteral("χ²/dof")));
    QVERIFY(t2->cellText(0, 1).contains(QStringLiteral("±")));
    QCOMPARE(t2->cellText(3, 0), QStringLiteral("mean"));
    const double mean_n = (coefficientN(*w_, 0, 0) + coefficientN(*w_, 1, 0) + coefficientN(*w_, 2, 0)) / 3.0;
    QCOMPARE(QLocale().toDouble(t2->cellText(3, 1)), QLocale().toDouble(QLocale().toString(mean_n, 'g', 5)));
    const double ci_lo = QLocale().toDouble(t2->cellText(4, 1)), ci_hi = QLocale().toDouble(t2->cellText(5, 1));
    QVERIFY(ci_lo < mean_n && mean_n < ci_hi);
    QVERIFY(QLocale().toDouble(t2->cellText(6, 1)) > 0.0);
    QVERIFY(t2->toTsv().startsWith(QStringLiteral("Run\tN (")));
    QVERIFY(t2->toHtml().contains(QStringLiteral("<th>Run</th>")));
    // Datasheet units: N of an accelerometer in µg/√Hz.
    w_->unitsAction()->setChecked(true);
    QVERIFY2(t2->horizontalHeaderItem(1)->text().contains(QStringLiteral("µg/√Hz")),
             qPrintable(t2->horizontalHeaderItem(1)->text()));
    w_->unitsAction()->setChecked(false);
    QVERIFY(t2->horizontalHeaderItem(1)->text().contains(QStringLiteral("m/s")));
    // The bias panel: τ_opt of every run × axis inside the paper's 40–400 s floor region ± a factor.
    QCOMPARE(w_->biasPanel()->table()->rowCount(), 9);
    w_->biasPanel()->setTarget(0, 1.0);  // 1 m/s²: reached at once
    QVERIFY2(w_->biasPanel()->calculatorText().contains(QStringLiteral("τ ≥")), qPrintable(w_->biasPanel()->calculatorText()));
    w_->biasPanel()->setTarget(0, 1e-5);  // far below the ~3e-4 m/s² floor
    QVERIFY2(w_->biasPanel()->calculatorText().contains(QStringLiteral("unreachable")), qPrintable(w_->biasPanel()->calculatorText()));
    // Speed is bench_fit's business (tests/bench); here only that a refit happened and was timed.
    QVERIFY(w_->document()->lastRefitMs() > 0.0);
  }

  void regionDragRefitsAndUndoRestores() {
    const double n_before = coefficientN(*w_, 0, 0);
    const QString cell_before = w_->table2(0)->cellText(0, 1);
    QCPAxis* x = w_->plot()->xAxis;
    QCPAxis* y = w_->plot()->yAxis;
    w_->setRegionTerm(QStringLiteral("N"));
    const int py = static_cast<int>(y->coordToPixel(std::sqrt(y->range().lower * y->range().upper)));
    const QPoint from(static_cast<int>(x->coordToPixel(0.05)), py);
    const QPoint to(static_cast<int>(x->coordToPixel(2.0)), py);
    QWidget* plot = w_->plot();
    QTest::mousePress(plot, Qt::LeftButton, Qt::NoModifier, from);
    // Each move refits live (one GLS step per solve; its cost is bench_fit's "live" line): the
    // coefficients follow the drag before the release.
    QSignalSpy live(w_->document(), &AnalysisDocument::resultsChanged);
    for (int i = 1; i <= 5; ++i) QTest::mouseMove(plot, from + (to - from) * i / 5);
    QVERIFY(live.count() >= 1);
    bool any_live = false;
    for (const auto& args : live) any_live = any_live || args.at(0).toBool();
    QVERIFY(any_live);
    const double n_live = coefficientN(*w_, 0, 0);
    QVERIFY2(n_live > 0.0 && n_live != n_before, qPrintable(QStringLiteral("%1 -> %2").arg(n_before).arg(n_live)));
    // The release commits the band: the full fit runs as a job (progress, Cancel), the GUI
    // thread free meanwhile; until it lands the settings are those before the drag.
    QTest::mouseRelease(plot, Qt::LeftButton, Qt::NoModifier, to);
    QVERIFY(w_->jobs()->isBusy());
    QVERIFY(w_->document()->settings().scoped_regions.empty());
    QVERIFY(waitIdle(*w_));
    // The band belongs to the pane's quantity (the demo's accelerometers), not to every curve.
    QVERIFY(!bandOf(w_->document()->settings(), QString(), Term::N).has_value());
    const auto band = bandOf(w_->document()->settings(), QStringLiteral("accel"), Term::N);
    QVERIFY(band.has_value());
    QVERIFY2(band->tau_min > 0.03 && band->tau_min < 0.08, qPrintable(QString::number(band->tau_min)));
    QVERIFY2(band->tau_max > 1.5 && band->tau_max < 2.7, qPrintable(QString::number(band->tau_max)));
    const double n_after = coefficientN(*w_, 0, 0);
    QVERIFY2(n_after > 0.0 && n_after != n_before,
             qPrintable(QStringLiteral("%1 -> %2").arg(n_before).arg(n_after)));
    QVERIFY(w_->table2(0)->cellText(0, 1) != cell_before);
    QCOMPARE(w_->regionPanel()->table()->rowCount(), 1);

    QVERIFY(w_->undoAction()->isEnabled());
    w_->undoAction()->trigger();
    QVERIFY(w_->document()->settings().scoped_regions.empty());
    QCOMPARE(coefficientN(*w_, 0, 0), n_before);
    QCOMPARE(w_->table2(0)->cellText(0, 1), cell_before);
    w_->redoAction()->trigger();
    QCOMPARE(coefficientN(*w_, 0, 0), n_after);
    w_->undoAction()->trigger();
    w_->setRegionTerm(QString());
  }

  void slopeGuidesToggleAndDrag() {
    w_->setRegionTerm(QString());  // pan mode, whatever an earlier test left
    SlopeGuides* g = w_->slopeGuides();
    QCOMPARE(g->itemCount(), 0);
    w_->slopeGuidesAction()->trigger();
    QVERIFY(g->isShown());
    QCOMPARE(g->itemCount(), SlopeGuides::kCount);
    // The −½ guide touches the white-noise part: its read-off at τ = 1 s is near the fitted N.
    const double n_guide = g->readOff(1);
    const double n_fit = coefficientN(*w_, 0, 0);
    QVERIFY2(n_guide > 0.5 * n_fit && n_guide < 1.5 * n_fit,
             qPrintable(QStringLiteral("%1 vs %2").arg(n_guide).arg(n_fit)));
    // Drag the −½ guide down by 40 px at its read-off point (away from the other guides).
    const QPointF a = g->readOffPoint(1);
    QCPAxis* x = w_->plot()->xAxis;
    QCPAxis* y = w_->plot()->yAxis;
    const QPoint p(static_cast<int>(x->coordToPixel(a.x())), static_cast<int>(y->coordToPixel(a.y())));
    // Shift: a free drag.
    QTest::mousePress(w_->plot(), Qt::LeftButton, Qt::ShiftModifier, p);
    QVERIFY(g->isDragging());
    for (int i = 1; i <= 4; ++i) QTest::mouseMove(w_->plot(), p + QPoint(0, 10 * i));
    QTest::mouseRelease(w_->plot(), Qt::LeftButton, Qt::ShiftModifier, p + QPoint(0, 40));
    QVERIFY2(g->readOff(1) < 0.9 * n_guide, qPrintable(QString::number(g->readOff(1))));
    // Without Shift the anchor snaps onto the curve at the mouse τ (here 10 s).
    const QPointF b = g->readOffPoint(1);
    const QPoint q(static_cast<int>(x->coordToPixel(b.x())), static_cast<int>(y->coordToPixel(b.y())));
    const QPoint target(static_cast<int>(x->coordToPixel(10.0)), q.y() - 60);
    QTest::mousePress(w_->plot(), Qt::LeftButton, Qt::NoModifier, q);
    QVERIFY(g->isDragging());
    QTest::mouseMove(w_->plot(), (q + target) / 2);
    QTest::mouseMove(w_->plot(), target);
    QTest::mouseRelease(w_->plot(), Qt::LeftButton, Qt::NoModifier, target);
    const QPointF anchored = g->anchor(1);
    QVERIFY2(std::abs(std::log10(anchored.x()) - 1.0) < 0.02, qPrintable(QString::number(anchored.x())));
    QVERIFY2(std::abs(anchored.y() / g->snapValue(anchored.x()) - 1.0) < 1e-9, qPrintable(QString::number(anchored.y())));
    w_->slopeGuidesAction()->trigger();
    QCOMPARE(g->itemCount(), 0);
  }

  void regionBoundsEditNumerically() {
    w_->regionEditor()->setActiveTerm(QString());
    allanite::AnalysisSettings s = w_->document()->settings();
    setBand(s, QString(), Term::K, TauRange{100.0, 3000.0});
    w_->document()->changeSettings(s, QStringLiteral("test"));
    QTableWidget* t = w_->regionPanel()->table();
    QCOMPARE(t->rowCount(), 1);
    t->item(0, 1)->setText(QLocale().toString(200.0));  // as if typed
    QCOMPARE(bandOf(w_->document()->settings(), QString(), Term::K)->tau_min, 200.0);
    t->item(0, 2)->setText(QStringLiteral("not a number"));  // refused, the bound stays
    QCOMPARE(bandOf(w_->document()->settings(), QString(), Term::K)->tau_max, 3000.0);
    w_->undoAction()->trigger();
    w_->undoAction()->trigger();
    QVERIFY(!bandOf(w_->document()->settings(), QString(), Term::K).has_value());
  }

  void timeSeriesViewIsDecimated() {
    QCustomPlot* ts = w_->timeSeriesView()->plot();
    QCOMPARE(ts->graphCount(), 3);
    // 1.08 M samples per axis shown as a min/max envelope: two points per pixel column at most.
    const int columns = std::max(100, ts->axisRect()->width());
    for (int i = 0; i < 3; ++i) {
      QVERIFY(ts->graph(i)->dataCount() > 50);
      QVERIFY(ts->graph(i)->dataCount() <= 2 * columns);
    }
    // Zooming in re-decimates the visible part.
    ts->xAxis->setRange(100.0, 101.0);
    QCOMPARE(ts->graph(0)->dataCount(), 101);  // 1 s at 100 Hz: every sample (plus the edge one)
  }

  void crosshairReadsOffTauSigmaAndSlope() {
    w_->setRegionTerm(QString());
    QCPAxis* x = w_->plot()->xAxis;
    const auto& c = *w_->document()->curve(0, 0);
    const QPoint p(static_cast<int>(x->coordToPixel(c[5].tau)), static_cast<int>(w_->plot()->yAxis->coordToPixel(c[5].dev)));
    QTest::mouseMove(w_->plot(), p);
    QLabel* readout = nullptr;
    for (QLabel* l : w_->statusBar()->findChildren<QLabel*>())
      if (l->text().startsWith(QStringLiteral("τ = "))) readout = l;
    QVERIFY(readout);
    // The readout follows the display locale (the suite also runs under de_DE: "-0,50").
    const QString slope = QStringLiteral("local slope %1").arg(QLocale().toString(-0.5, 'f', 1));
    QVERIFY2(readout->text().contains(slope), qPrintable(readout->text()));
  }

  void cancellingARecomputeKeepsThePreviousState() {
    const allanite::AnalysisSettings before = w_->document()->settings();
    const auto curve_before = *w_->document()->curve(1, 2);
    const double n_before = coefficientN(*w_, 1, 2);
    QSignalSpy cancelled(w_->jobs(), &JobRunner::cancelled);
    w_->setTauGrid(TauGridKind::All);  // every m of 9 × 1.08 M samples: seconds of work
    QVERIFY(w_->jobs()->isBusy());
    // No report while the curves are being replaced (before: enabled, and written on the GUI thread).
    QAction* report = w_->exportController()->reportAction();
    QVERIFY(!report->isEnabled());
    QVERIFY(w_->exportController()->curvesAction()->isEnabled());
    QTest::qWait(100);
    // The status bar shows the job with a progress bar and Cancel; the window stays responsive.
    auto* status = w_->findChild<JobStatusWidget*>();
    QVERIFY(status && status->isVisible());
    QTest::mouseClick(status->cancelButton(), Qt::LeftButton);
    QVERIFY(waitIdle(*w_, 10000));
    QCOMPARE(cancelled.count(), 1);
    QVERIFY(report->isEnabled());
    QCOMPARE(w_->document()->settings(), before);
    const auto& curve_after = *w_->document()->curve(1, 2);
    QCOMPARE(curve_after.size(), curve_before.size());
    QCOMPARE(curve_after.back().dev, curve_before.back().dev);
    QCOMPARE(coefficientN(*w_, 1, 2), n_before);
    QCOMPARE(w_->tauGridBox()->currentData().toInt(), static_cast<int>(before.curves.grid.kind));
  }

  void monteCarloCheckFillsTheBiasPanel() {
    w_->runMonteCarlo(0);
    QVERIFY(waitIdle(*w_));
    ResultTable* mc = w_->biasPanel()->monteCarloTable();
    QCOMPARE(mc->rowCount(), 8);
    // White noise + random walk dominate the demo: the averaging variance follows σ²_A within MC noise.
    const double ratio = QLocale().toDouble(mc->cellText(0, 3));
    QVERIFY2(ratio > 0.6 && ratio < 1.6, qPrintable(mc->cellText(0, 3)));
  }

  void changingTheStatisticRecomputes() {
    w_->setStatistic(Statistic::Adev);
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->settings().curves.stat, Statistic::Adev);
    QCOMPARE(w_->statisticBox()->currentData().toInt(), static_cast<int>(Statistic::Adev));
    QVERIFY(w_->document()->axisRecord(0, 0) && w_->document()->axisRecord(0, 0)->has_fit);
    w_->setStatistic(Statistic::Oadev);
    QVERIFY(waitIdle(*w_));
  }

  void exportsPngSvgPdf() {
    QTemporaryDir dir;
    QString error;
    const QString png = dir.filePath(QStringLiteral("plot.png"));
    QVERIFY2(w_->exportPlotTo(png, QSize(800, 500), 2.0, &error), qPrintable(error));
    QImage image(png);
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), QSize(1600, 1000));
    // Exports are light: the corner is white even when the screen theme is dark.
    QCOMPARE(QColor(image.pixel(2, 2)), QColor(Qt::white));

    const QString svg = dir.filePath(QStringLiteral("plot.svg"));
    QVERIFY2(w_->exportPlotTo(svg, QSize(800, 500), 1.0, &error), qPrintable(error));
    QFile svg_file(svg);
    QVERIFY(svg_file.open(QIODevice::ReadOnly));
    QXmlStreamReader xml(&svg_file);
    bool root_svg = false;
    int paths = 0;
    while (!xml.atEnd()) {
      if (xml.readNext() == QXmlStreamReader::StartElement) {
        if (!root_svg && xml.name() == QLatin1String("svg")) root_svg = true;
        if (xml.name() == QLatin1String("path") || xml.name() == QLatin1String("polyline")) ++paths;
      }
    }
    QVERIFY2(!xml.hasError(), qPrintable(xml.errorString()));
    QVERIFY(root_svg);
    QVERIFY(paths > 20);

    const QString pdf = dir.filePath(QStringLiteral("plot.pdf"));
    QVERIFY2(w_->exportPlotTo(pdf, QSize(800, 500), 1.0, &error), qPrintable(error));
    QFile pdf_file(pdf);
    QVERIFY(pdf_file.open(QIODevice::ReadOnly));
    const QByteArray bytes = pdf_file.readAll();
    QVERIFY(bytes.startsWith("%PDF"));
    QVERIFY(bytes.size() > 2000);

    QVERIFY(!w_->exportPlotTo(dir.filePath(QStringLiteral("plot.bmpx")), {}, 1.0, &error));
    QVERIFY(!error.isEmpty());
  }

  void darkThemeAndBack() {
    w_->setThemeChoice(2);
    QVERIFY(w_->plot()->axisRect()->backgroundBrush().color().lightness() < 100);
    w_->setThemeChoice(1);
    QVERIFY(w_->plot()->axisRect()->backgroundBrush().color().lightness() > 200);
  }

  void preferencesPersistAndApply() {
    SettingsDialog::Values v = SettingsDialog::load();
    v.datasheet_units = true;
    v.export_scale = 3.0;
    SettingsDialog dialog(v);  // never exec'd
    QCOMPARE(dialog.values().export_scale, 3.0);
    w_->applyPreferences(dialog.values());
    QVERIFY(w_->unitsAction()->isChecked());
    QCOMPARE(SettingsDialog::load().export_scale, 3.0);
    QCOMPARE(QSettings().value(QStringLiteral("units")).toString(), QStringLiteral("datasheet"));
    v.datasheet_units = false;
    w_->applyPreferences(v);
    QVERIFY(!w_->unitsAction()->isChecked());
  }

  void switchesToUkrainian() {
    auto* tabs = qobject_cast<QTabWidget*>(w_->centralWidget());
    QVERIFY(tabs);
    QCOMPARE(tabs->tabText(0), QStringLiteral("Allan deviation"));
    QVERIFY(w_->setLanguage(QStringLiteral("uk")));
    QCOMPARE(tabs->tabText(0), QStringLiteral("Девіація Аллана"));
    QCOMPARE(w_->slopeGuidesAction()->text(), QStringLiteral("Лінії &нахилу"));
    // Qt's own strings come from qtbase_uk.
    QDialogButtonBox box(QDialogButtonBox::Cancel);
    QVERIFY2(box.button(QDialogButtonBox::Cancel)->text() != QStringLiteral("Cancel"),
             "qtbase_uk.qm not loaded (install qt6-translations-l10n)");
    QVERIFY(w_->setLanguage(QStringLiteral("en")));
    QCOMPARE(tabs->tabText(0), QStringLiteral("Allan deviation"));
  }

  void importDialogPreviewsTheFixture() {
    QTemporaryDir dir;
    const QString path = writeFixture(dir);
    ImportDialog dialog({path});  // never exec'd: the test reads its state
    QVERIFY2(dialog.previewSummary().has_header, qPrintable(dialog.detectionText()));
    QCOMPARE(dialog.previewSummary().delimiter, ',');
    QVERIFY(dialog.previewSummary().time.has_time_column);
    QCOMPARE(dialog.previewTable()->columnCount(), 4);
    QVERIFY(dialog.previewTable()->rowCount() >= 10);
    QCOMPARE(dialog.mappingTable()->rowCount(), 3);
    QVERIFY(std::abs(dialog.previewSummary().rate_hz - 100.0) < 1e-6);
    const ImportOptions o = dialog.options();
    QCOMPARE(o.gaps, GapPolicy::Stop);
    QVERIFY(o.columns.empty());
  }

  void opensAFixtureFile() {
    QTemporaryDir dir;
    const QString path = writeFixture(dir);
    w_->openFiles({path});
    QVERIFY(waitIdle(*w_));
    AnalysisDocument* doc = w_->document();
    QCOMPARE(doc->runCount(), 1);
    QCOMPARE(doc->axisCount(), 3);
    QCOMPARE(QString::fromStdString(doc->session()->runs[0].axes[0].name), QStringLiteral("ax"));
    QCOMPARE(w_->plotItems().curve_graphs.size(), 3);
    QCOMPARE(w_->table2Count(), 3);
    QCOMPARE(w_->table2(0)->rowCount(), 1);  // one run: no run-to-run rows
    QVERIFY(w_->plot()->xAxis->range().lower <= 0.01);
    // White noise 1e-3 m/s/√s was simulated: the fit finds it within 20 %.
    const double n = coefficientN(*w_, 0, 0);
    QVERIFY2(std::abs(n - 1e-3) < 2e-4, qPrintable(QString::number(n)));
    QVERIFY(w_->windowTitle().contains(QStringLiteral("static_log.csv")));
    QVERIFY2(w_->importLog()->toPlainText().contains(QStringLiteral("static_log.csv: 60000 rows")),
             qPrintable(w_->importLog()->toPlainText()));
    QCOMPARE(w_->document()->provenance().summaries.size(), std::size_t{1});
  }

  void aSavedProjectKeepsTheImportOptions() {
    // A project saved after a GUI import must replay that import, not the defaults.
    QTemporaryDir dir;
    const QString path = writeFixture(dir);
    ImportOptions options;
    options.gaps = GapPolicy::Split;
    w_->openFiles({path}, options);
    QVERIFY(waitIdle(*w_));
    auto project = w_->exportController()->project();
    QVERIFY(project.ok());
    QCOMPARE(project->import.gaps, GapPolicy::Split);
  }

  void severalFilesBecomeSeveralRuns() {
    QTemporaryDir dir;
    const QString a = writeFixture(dir, QStringLiteral("day1.csv"), 11);
    const QString b = writeFixture(dir, QStringLiteral("day2.csv"), 12);
    w_->openFiles({a, b});
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->runCount(), 2);
    QCOMPARE(w_->plotItems().curve_graphs.size(), 6);
    QCOMPARE(w_->table2(0)->rowCount(), 2 + 5);  // two runs, mean, CI low, CI high, SD, pooled
    QCOMPARE(w_->document()->provenance().summaries.size(), std::size_t{2});
  }

  void table2HasAColumnForEveryTermTheModelsHave() {
    // Before: Table 2's columns were the ticked terms (N, B, K): the Q the model selection added
    // had no column, and the row of an axis without a fit was one cell short of the header.
    QTemporaryDir dir;
    const AxisNoise noise = allanite::test::axisNoise(2e-4, 1e-3, 0.0, 0.0, 0.0, 0.1);  // Q dominates short τ
    const QString a = writeFixture(dir, QStringLiteral("q1.csv"), 21, noise);
    const QString b = writeFixture(dir, QStringLiteral("q2.csv"), 22, noise);
    w_->openFiles({a, b});
    QVERIFY(waitIdle(*w_));
    AnalysisDocument* doc = w_->document();
    QVERIFY(doc->settings().select_terms);
    QVERIFY(!doc->settings().fit.terms[static_cast<std::size_t>(termIndex(Term::Q))]);
    const AxisRecord* rec = doc->axisRecord(0, 0);
    QVERIFY(rec && rec->has_fit);
    QVERIFY2(rec->model_terms.find('Q') != std::string::npos, (rec->model_terms + "\n" + rec->model_selection).c_str());
    ResultTable* t2 = w_->table2(0);
    QCOMPARE(t2->rowCount(), 2 + 5);
    QVERIFY2(t2->horizontalHeaderItem(1)->text().startsWith(QStringLiteral("Q (")), qPrintable(t2->horizontalHeaderItem(1)->text()));
    QVERIFY(t2->horizontalHeaderItem(1)->toolTip().startsWith(QStringLiteral("Q")));
    QVERIFY2(t2->cellText(0, 1).contains(QStringLiteral("±")), qPrintable(t2->cellText(0, 1)));
    QVERIFY(t2->cellText(2, 1) != QStringLiteral("—"));  // the mean of Q over the runs
    QVERIFY(t2->horizontalHeaderItem(2)->text().startsWith(QStringLiteral("N (")));
    // The Model tooltip says what the selection tried.
    const int model_col = t2->columnCount() - 1;
    QVERIFY2(t2->item(0, model_col)->toolTip().contains(QStringLiteral("Model selection: ")),
             qPrintable(t2->item(0, model_col)->toolTip()));
    // No fit (HDEV): every coefficient "—", the reason in the Model column.
    w_->setStatistic(Statistic::Hdev);
    QVERIFY(waitIdle(*w_));
    QVERIFY(!doc->axisRecord(0, 0)->has_fit);
    t2 = w_->table2(0);
    const int model = t2->columnCount() - 1;
    QCOMPARE(t2->horizontalHeaderItem(model)->text(), QStringLiteral("Model"));
    QCOMPARE(t2->cellText(0, model), QString::fromStdString(doc->axisRecord(0, 0)->fit_error));
    QVERIFY(!t2->cellText(0, model).isEmpty());
    QVERIFY(t2->cellText(0, model - 1).isEmpty());  // χ²/dof
    QCOMPARE(t2->cellText(0, 1), QStringLiteral("—"));
    w_->setStatistic(Statistic::Oadev);
    QVERIFY(waitIdle(*w_));
  }

  void aBadFileReportsItsLineInTheStatusBar() {
    // The importer's Error (code, file, line) reaches the status bar whole, not as a bare message.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("bad.csv"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("t,ax\n");
    for (int i = 0; i < 50; ++i) f.write(QByteArray::number(i * 0.01) + "," + QByteArray::number(i % 3) + "\n");
    f.write("0.50,1.5abc\n");
    for (int i = 51; i < 100; ++i) f.write(QByteArray::number(i * 0.01) + "," + QByteArray::number(i % 3) + "\n");
    f.close();
    QSignalSpy failed(w_->jobs(), &JobRunner::failed);
    w_->openFiles({path});
    QVERIFY(waitIdle(*w_));
    QCOMPARE(failed.count(), 1);
    QVERIFY(w_->lastError().has_value());
    QCOMPARE(w_->lastError()->line, std::int64_t{52});
    const QString shown = w_->statusBar()->currentMessage();
    QVERIFY2(shown.contains(QStringLiteral("bad.csv:52")) && shown.contains(QStringLiteral("Number")), qPrintable(shown));
    QVERIFY(!prompts_.isEmpty());
    QVERIFY2(prompts_.back().contains(QStringLiteral("bad.csv:52")), qPrintable(prompts_.back()));
  }

  void aFontResolves() {
    // Missing fonts fail silently (boxes instead of labels): demand a real family.
    QVERIFY2(!QFontDatabase::families().isEmpty(), "no font families: install fonts-dejavu-core");
    QFontInfo info(QFont(QStringLiteral("DejaVu Sans")));
    QVERIFY2(info.family().contains(QStringLiteral("DejaVu")), qPrintable(info.family()));
  }

 private:
  MainWindow* w_ = nullptr;
  QStringList prompts_;  // what the injected error prompt was asked to show
};

ALLANITE_UI_TEST_MAIN(TestMainWindow)
#include "test_main_window.moc"

// The reusable pieces without the main window: Allan plot renderer and headless export, region
// editor, min/max decimation, the job runner with a cancellable dummy workload, result tables.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QImage>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "ui_test_main.hpp"
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <thread>
#include <vector>

#include <qcustomplot.h>

#include "jobs/job_runner.hpp"
#include "plot/allan_plot.hpp"
#include "plot/plot_exporter.hpp"
#include "plot/region_editor.hpp"
#include "plot/time_series_view.hpp"
#include "widgets/result_table.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

// A synthetic σ(τ) = sqrt(N²/τ + K²τ/3) curve with ±20 % intervals.
PlotCurve syntheticCurve(int axis, int run) {
  PlotCurve c;
  c.label = QStringLiteral("run %1 · %2").arg(run + 1).arg(axis);
  c.axis_index = axis;
  c.run_index = run;
  for (int i = 0; i <= 40; ++i) {
    const double tau = 0.01 * std::pow(10.0, i / 8.0);
    const double dev = std::sqrt(1e-6 / tau + 1e-10 * tau / 3.0);
    c.tau << tau;
    c.dev << dev;
    c.lo << 0.8 * dev;
    c.hi << 1.2 * dev;
  }
  return c;
}

// The grid legend's item at (row, column).
QCPAbstractLegendItem* cell(QCPLegend* grid, int row, int column) {
  return qobject_cast<QCPAbstractLegendItem*>(grid->element(row, column));
}

}  // namespace

class TestPlotWidgets : public QObject {
  Q_OBJECT

 private slots:
  void manyCurvesGetARunByAxisGridLegend() {
    // Before: 18 curves were 18 legend entries (plus the fit, terms, markers), one column of them.
    QCustomPlot plot;
    plot.resize(1000, 700);
    AllanPlotContent content;
    const QStringList axes{QStringLiteral("gx"), QStringLiteral("gy"), QStringLiteral("gz"),
                           QStringLiteral("ax"), QStringLiteral("ay"), QStringLiteral("az")};
    for (int r = 0; r < 3; ++r)
      for (int a = 0; a < 6; ++a) {
        PlotCurve c = syntheticCurve(a, r);
        c.run_name = QStringLiteral("day %1").arg(r + 1);
        c.axis_name = axes[a];
        c.visible = !(r == 1 && a == 2);  // one hidden curve keeps its (greyed) cell
        content.curves << c;
      }
    content.fits << fitFromModel(makeNoiseModel(0.0, 1e-3, 0.0, 1e-5, 0.0), 0.01, 1e3, QStringLiteral("fit"), 0, 0);
    const AllanPlotItems items = fillAllanPlot(&plot, content, {});
    plot.replot();
    QVERIFY(items.curve_grid);
    QCOMPARE(items.curve_grid->rowCount(), 1 + 3);
    QCOMPARE(items.curve_grid->columnCount(), 1 + 6);
    // No curve in the flat legend, which keeps the fit.
    for (QCPGraph* g : items.curve_graphs)
      for (int i = 0; i < plot.legend->itemCount(); ++i)
        if (auto* pli = qobject_cast<QCPPlottableLegendItem*>(plot.legend->item(i))) QVERIFY(pli->plottable() != g);
    QVERIFY(plot.legend->visible() && plot.legend->itemCount() >= 1);
    // 18 cells, 6 axis and 3 run headers, each with the curves a click toggles.
    QCOMPARE(items.legend_curves.size(), 18 + 6 + 3);
    QCOMPARE(items.legend_curves.value(cell(items.curve_grid, 0, 3)), (QVector<int>{2, 8, 14}));  // gz's header
    QCOMPARE(items.legend_curves.value(cell(items.curve_grid, 2, 0)), (QVector<int>{6, 7, 8, 9, 10, 11}));  // day 2
    QCOMPARE(items.legend_curves.value(cell(items.curve_grid, 2, 3)), QVector<int>{8});  // day 2 · gz, hidden
    // Beside the data, above the flat legend, inside the widget.
    const QRect grid = items.curve_grid->outerRect();
    QVERIFY(!plot.axisRect()->rect().intersects(grid));
    QVERIFY(grid.bottom() <= plot.legend->outerRect().top());
    QVERIFY2(grid.right() + 1 < plot.width(), qPrintable(QString::number(grid.right())));
    QVERIFY(grid.height() < plot.height() / 2);
    // Nine curves stay a flat legend; a refill removes the grid.
    content.curves.resize(9);
    const AllanPlotItems few = fillAllanPlot(&plot, content, {});
    QVERIFY(!few.curve_grid);
    QVERIFY(few.legend_curves.isEmpty());
    QCOMPARE(plot.plotLayout()->elementCount(), 2);  // the axis rect and the legend column
  }

  void fillsAnyPlotWithCurvesFitsAndRegions() {
    QCustomPlot plot;
    plot.resize(800, 500);
    AllanPlotContent content;
    content.curves << syntheticCurve(0, 0) << syntheticCurve(1, 0);
    NoiseModel model = makeNoiseModel(0.0, 1e-3, 0.0, 1e-5, 0.0);
    content.fits << fitFromModel(model, 0.01, 1e3, QStringLiteral("fit"), 0, 0);
    content.fits.back().tau_opt = 300.0;
    content.fits.back().sigma_min = 1e-4;
    content.regions << PlotRegion{QStringLiteral("N"), 0.01, 1.0};
    // Misfit bands: a range and a single point (drawn with a width around it).
    content.misfits << PlotMisfit{2.0, 20.0, QStringLiteral("misfit")} << PlotMisfit{300.0, 300.0, QString()};
    AllanPlotOptions options;
    options.ci = CiStyle::Band;
    options.title = QStringLiteral("Title");
    const AllanPlotItems items = fillAllanPlot(&plot, content, options);
    QCOMPARE(items.curve_graphs.size(), 2);
    QCOMPARE(items.fit_graphs.size(), 1);
    QCOMPARE(items.region_rects.size(), 1);
    QCOMPARE(items.misfit_rects.size(), 2);
    QCOMPARE(items.misfit_rects[0]->topLeft->coords().x(), 2.0);
    QCOMPARE(items.misfit_rects[0]->bottomRight->coords().x(), 20.0);
    QVERIFY(items.misfit_rects[1]->topLeft->coords().x() < 300.0);
    QVERIFY(items.misfit_rects[1]->bottomRight->coords().x() > 300.0);
    // 2 curves + 2 × 2 band graphs + fit + N and K components + τ_opt marker.
    QCOMPARE(plot.graphCount(), 2 + 4 + 1 + 2 + 1);
    QCOMPARE(content.fits.back().components.size(), 2);
    QCOMPARE(plot.xAxis->scaleType(), QCPAxis::stLogarithmic);
    QCOMPARE(plot.xAxis->range().lower, 0.01);
    QCOMPARE(plot.xAxis->range().upper, 1000.0);
    QVERIFY(plot.yAxis->range().lower <= 0.8 * content.curves[0].dev.last());
    // The model matches N²/τ + K²τ/3 at τ = 1 s.
    const PlotFit& f = content.fits.back();
    const int i = static_cast<int>(std::lower_bound(f.tau.begin(), f.tau.end(), 1.0) - f.tau.begin());
    QVERIFY(std::abs(f.dev[i] - std::sqrt(1e-6 / f.tau[i] + 1e-10 * f.tau[i] / 3.0)) < 1e-12);
    // Refilling replaces, never accumulates.
    fillAllanPlot(&plot, content, options);
    QCOMPARE(plot.graphCount(), 10);
    QCOMPARE(plot.plotLayout()->rowCount(), 2);  // one title row
    // A few entries too: the legend in its own column right of the axes, never over the data
    // (what screen, exports and the report draw).
    plot.replot();
    QVERIFY(plot.legend->visible());
    QVERIFY(plot.legend->layout() != plot.axisRect()->insetLayout());
    QVERIFY(!plot.axisRect()->rect().intersects(plot.legend->outerRect()));
    // As tall as its entries, at the top (not spread over the axis rect's height).
    QVERIFY2(plot.legend->outerRect().height() < plot.axisRect()->rect().height() / 2,
             qPrintable(QString::number(plot.legend->outerRect().height())));
    QVERIFY(plot.legend->outerRect().top() <= plot.axisRect()->rect().top() + 8);
  }

  void exportsHeadlessInLightTheme() {
    QTemporaryDir dir;
    AllanPlotContent content;
    content.curves << syntheticCurve(0, 0);
    AllanPlotOptions options;  // light by default
    QString error;
    const QString png = dir.filePath(QStringLiteral("a.png"));
    QVERIFY2(exportAllanPlot(content, options, png, PlotFormat::Png, QSize(640, 400), 1.5, &error), qPrintable(error));
    QImage image(png);
    QCOMPARE(image.size(), QSize(960, 600));
    QCOMPARE(QColor(image.pixel(1, 1)), QColor(Qt::white));
    const QString svg = dir.filePath(QStringLiteral("a.svg"));
    QVERIFY(exportAllanPlot(content, options, svg, PlotFormat::Svg, QSize(640, 400), 1.0, &error));
    QFile f(svg);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readAll().contains("<svg"));
    PlotFormat format;
    QVERIFY(plotFormatFromPath(QStringLiteral("x.PDF"), &format));
    QCOMPARE(format, PlotFormat::Pdf);
    QVERIFY(!plotFormatFromPath(QStringLiteral("x.jpg2"), &format));
  }

  void regionEditorCreatesMovesAndResizes() {
    QCustomPlot plot;
    plot.resize(800, 500);
    fillAllanPlot(&plot, AllanPlotContent{{syntheticCurve(0, 0)}, {}, {}, {}, {}}, AllanPlotOptions{});
    plot.replot();
    RegionEditor editor(&plot);
    QSignalSpy committed(&editor, &RegionEditor::regionCommitted);
    QSignalSpy edited(&editor, &RegionEditor::regionEdited);
    auto px = [&](double tau) { return static_cast<int>(plot.xAxis->coordToPixel(tau)); };
    const int y = 250;
    // Off: the editor leaves the mouse to QCustomPlot.
    QTest::mousePress(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(0.1), y));
    QTest::mouseMove(&plot, QPoint(px(1.0), y));
    QTest::mouseRelease(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(1.0), y));
    QCOMPARE(committed.count(), 0);
    editor.setActiveTerm(QStringLiteral("K"));
    QTest::mousePress(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(10.0), y));
    QTest::mouseMove(&plot, QPoint(px(30.0), y));
    QTest::mouseMove(&plot, QPoint(px(100.0), y));
    QTest::mouseRelease(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(100.0), y));
    QCOMPARE(committed.count(), 1);
    QVERIFY(edited.count() >= 2);
    auto r = editor.regions().value(QStringLiteral("K"));
    QVERIFY(std::abs(std::log10(r.first) - 1.0) < 0.02 && std::abs(std::log10(r.second) - 2.0) < 0.02);
    // Drag the right edge to 1000 s.
    QTest::mousePress(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(r.second), y));
    QTest::mouseMove(&plot, QPoint(px(1000.0), y));
    QTest::mouseRelease(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(1000.0), y));
    r = editor.regions().value(QStringLiteral("K"));
    QVERIFY(std::abs(std::log10(r.second) - 3.0) < 0.02);
    QVERIFY(std::abs(std::log10(r.first) - 1.0) < 0.02);
    // Move it by a decade (drag inside).
    QTest::mousePress(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(100.0), y));
    QTest::mouseMove(&plot, QPoint(px(10.0), y));
    QTest::mouseRelease(&plot, Qt::LeftButton, Qt::NoModifier, QPoint(px(10.0), y));
    r = editor.regions().value(QStringLiteral("K"));
    QVERIFY(std::abs(std::log10(r.first) - 0.0) < 0.03 && std::abs(std::log10(r.second) - 2.0) < 0.03);
    QCOMPARE(committed.count(), 3);
  }

  void decimatesToAnEnvelope() {
    std::vector<double> x(1'000'000);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(static_cast<double>(i) * 1e-3);
    x[123456] = 5.0;  // a spike must survive decimation
    x[654321] = -7.0;
    QVector<double> keys, values;
    decimateMinMax(x, 0.01, 0.0, 0, static_cast<std::int64_t>(x.size()), 500, &keys, &values);
    QCOMPARE(keys.size(), 1000);
    QCOMPARE(*std::max_element(values.begin(), values.end()), 5.0);
    QCOMPARE(*std::min_element(values.begin(), values.end()), -7.0);
    QVERIFY(std::is_sorted(keys.begin(), keys.end()));
    decimateMinMax(x, 0.01, 0.0, 10, 20, 500, &keys, &values);  // few samples: all of them
    QCOMPARE(keys.size(), 10);
    QCOMPARE(values[0], x[10]);
    decimateMinMax(x, 0.01, 0.0, -5, 3, 500, &keys, &values);  // clamped
    QCOMPARE(keys.size(), 3);
  }

  // The block index gives the direct scan's envelope exactly, ties (quantised samples) and
  // order of the extremes included, for whole runs, zooms and ranges inside one block.
  void envelopeIndexGivesTheSameEnvelope() {
    std::vector<double> x(300'000 + 77);
    std::uint64_t state = 99;
    auto next = [&state] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return state >> 33;
    };
    for (double& v : x) v = static_cast<double>(static_cast<int>(next() % 41) - 20);  // many ties
    const EnvelopeIndex index(x);
    QCOMPARE(index.size(), static_cast<std::int64_t>(x.size()));
    const auto n = static_cast<std::int64_t>(x.size());
    struct Case {
      std::int64_t first, last;
      int columns;
    };
    std::vector<Case> cases = {{0, n, 1500}, {0, n, 1}, {0, n, 7}, {10, 300, 100}, {1000, 1200, 50}, {-5, n + 9, 999}};
    for (int k = 0; k < 200; ++k) {
      const auto a = static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(n));
      const auto b = static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(n));
      cases.push_back({std::min(a, b), std::max(a, b) + 1, 1 + static_cast<int>(next() % 2000)});
    }
    for (const Case& c : cases) {
      QVector<double> keys, values, ikeys, ivalues;
      decimateMinMax(x, 0.001, 5.0, c.first, c.last, c.columns, &keys, &values);
      decimateMinMax(x, 0.001, 5.0, c.first, c.last, c.columns, &ikeys, &ivalues, &index);
      QCOMPARE(ikeys, keys);
      QCOMPARE(ivalues, values);
    }
    for (int k = 0; k < 2000; ++k) {  // single ranges against std::minmax_element
      const auto a = static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(n));
      const std::int64_t e = std::min(n, a + 1 + static_cast<std::int64_t>(next() % 5000));
      const auto [lo, hi] = std::minmax_element(x.begin() + a, x.begin() + e);
      const EnvelopeIndex::Extremes got = index.extremes(x, a, e);
      QCOMPARE(got.lo, static_cast<std::int64_t>(lo - x.begin()));
      QCOMPARE(got.hi, static_cast<std::int64_t>(hi - x.begin()));
    }
  }

  void jobRunnerCancelsAndApplies() {
    JobRunner runner;
    std::atomic<bool> stopped{false};
    bool applied = false;
    QSignalSpy cancelled(&runner, &JobRunner::cancelled);
    QSignalSpy finished(&runner, &JobRunner::finished);
    QSignalSpy progress(&runner, &JobRunner::progressChanged);
    // A dummy workload that only ends when cancelled.
    runner.start(QStringLiteral("endless"), [&](const ProgressFn& p) {
      for (int i = 0;; ++i) {
        if (!p(std::fmod(i * 1e-3, 1.0))) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      stopped = true;
      return Result<JobApply>(JobApply([&]() { applied = true; }));
    });
    QVERIFY(runner.isBusy());
    QTRY_VERIFY(progress.count() > 1);  // the worker runs
    runner.cancel();
    QTRY_COMPARE(cancelled.count(), 1);
    QVERIFY(stopped);
    QVERIFY(!applied);  // a cancelled job's result is dropped
    QVERIFY(!runner.isBusy());
    runner.start(QStringLiteral("quick"), [&](const ProgressFn& p) {
      p(0.5);
      return Result<JobApply>(JobApply([&]() { applied = true; }));
    });
    QTRY_COMPARE(finished.count(), 1);
    QVERIFY(applied);
    QSignalSpy failed(&runner, &JobRunner::failed);
    // A failing job hands its Error over whole: code, file and line survive.
    runner.start(QStringLiteral("bad"), [](const ProgressFn&) -> Result<JobApply> {
      return Error{ErrorCode::Number, "not a number", "log.csv", 17, 3};
    });
    QTRY_COMPARE(failed.count(), 1);
    const auto error = failed.at(0).at(1).value<Error>();
    QCOMPARE(error.code, ErrorCode::Number);
    QCOMPARE(error.path, std::string("log.csv"));
    QCOMPARE(error.line, std::int64_t{17});
    // A Cancelled error is a cancellation, not a failure.
    runner.start(QStringLiteral("stop"), [](const ProgressFn&) -> Result<JobApply> {
      return Error{ErrorCode::Cancelled, "cancelled", {}, 0, 0};
    });
    QTRY_COMPARE(cancelled.count(), 2);
    QCOMPARE(failed.count(), 1);
    // The one catch-all still turns an exception into a failure.
    runner.start(QStringLiteral("throws"), [](const ProgressFn&) -> Result<JobApply> { throw std::runtime_error("boom"); });
    QTRY_COMPARE(failed.count(), 2);
    QCOMPARE(failed.at(1).at(1).value<Error>().message, std::string("boom"));
  }

  void tablesCopyAsTsvAndHtml() {
    ResultTable t;
    t.setContent({QStringLiteral("a"), QStringLiteral("b<")}, {{QStringLiteral("1"), QStringLiteral("2")}, {QStringLiteral("x")}});
    QCOMPARE(t.toTsv(), QStringLiteral("a\tb<\n1\t2\nx\t\n"));
    QVERIFY(t.toHtml().contains(QStringLiteral("<th>b&lt;</th>")));
    t.copyToClipboard();
    QCOMPARE(QGuiApplication::clipboard()->text(), t.toTsv());
  }
};

ALLANITE_UI_TEST_MAIN(TestPlotWidgets)
#include "test_plot_widgets.moc"

// Regions per curve group in the real window, offscreen (issue 13.6): a band drawn on the gyro pane
// belongs to the gyro axes only (the accel pane and the accel fits do not see it); the Regions tab
// says which curves it applies to and narrows it to one axis in every run; the fit uses only the
// bands of each curve's group; a project keeps the scoped bands.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QComboBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

#include "ui_test_main.hpp"

#include <qcustomplot.h>

#include "allanite/analysis_settings.hpp"
#include "imu_fixture.hpp"
#include "main_window.hpp"
#include "model/analysis_document.hpp"
#include "plot/region_editor.hpp"
#include "ui_fixture.hpp"
#include "widgets/region_panel.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

// The N region the fit of run × axis used, or nullopt.
std::optional<std::pair<double, double>> regionOfN(MainWindow& w, int run, int axis) {
  const AxisRecord* a = w.document()->axisRecord(run, axis);
  if (!a) return std::nullopt;
  for (const TermRecord& t : a->terms)
    if (t.term == Term::N) return t.region;
  return std::nullopt;
}

// Drags the region tool of `term` across a pane from tau_from to tau_to (s), at mid height, and
// waits for the refit the release starts.
bool dragBand(MainWindow& w, QCustomPlot* plot, const QString& term, double tau_from, double tau_to) {
  w.setRegionTerm(term);
  const int py = static_cast<int>(plot->yAxis->coordToPixel(std::sqrt(plot->yAxis->range().lower * plot->yAxis->range().upper)));
  const QPoint from(static_cast<int>(plot->xAxis->coordToPixel(tau_from)), py);
  const QPoint to(static_cast<int>(plot->xAxis->coordToPixel(tau_to)), py);
  QTest::mousePress(plot, Qt::LeftButton, Qt::NoModifier, from);
  for (int i = 1; i <= 4; ++i) QTest::mouseMove(plot, from + (to - from) * i / 4);
  QTest::mouseRelease(plot, Qt::LeftButton, Qt::NoModifier, to);
  w.setRegionTerm(QString());
  return ui::test::waitIdle(w);
}

}  // namespace

class TestRegionsUi : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QStringList paths;
    for (int i = 1; i <= 2; ++i) {
      paths << dir_.filePath(QStringLiteral("imu%1.csv").arg(i));
      allanite::test::writeImuLog(paths.back(), 90 + static_cast<std::uint64_t>(i), 20.0, 300.0);
    }
    w_ = ui::test::openTestWindow(QSize(1500, 950));
    QVERIFY(w_);
    w_->openFiles(paths, allanite::test::imuImportOptions());
    QVERIFY(ui::test::waitIdle(*w_));
    QCOMPARE(w_->paneCount(), 2);
    QCOMPARE(w_->document()->axisCount(), 6);
  }

  void aBandDrawnOnTheGyroPaneBelongsToTheGyros() {
    // Before: one global set of bands, fitted on gyro and accel curves alike.
    QVERIFY(dragBand(*w_, w_->panePlot(0), QStringLiteral("N"), 0.2, 5.0));

    const allanite::AnalysisSettings& s = w_->document()->settings();
    QVERIFY(!bandOf(s, QString(), Term::N).has_value());
    QVERIFY(bandOf(s, QStringLiteral("gyro"), Term::N).has_value());
    QVERIFY(!s.scoped_regions.count("accel"));
    // Each pane draws its own bands.
    QVERIFY(w_->paneRegions(0)->regions().contains(QStringLiteral("N")));
    QVERIFY(w_->paneRegions(1)->regions().isEmpty());
    // The fit: every gyro curve with the band, no accel curve.
    const TauRange band = *bandOf(s, QStringLiteral("gyro"), Term::N);
    for (int r = 0; r < 2; ++r) {
      for (int a = 0; a < 3; ++a) {
        const auto used = regionOfN(*w_, r, a);
        QVERIFY(used.has_value());
        QCOMPARE(used->first, band.tau_min);
        QCOMPARE(used->second, band.tau_max);
      }
      for (int a = 3; a < 6; ++a) QVERIFY2(!regionOfN(*w_, r, a).has_value(), qPrintable(QString::number(a)));
    }
    // The Regions tab says which curves it applies to.
    QTableWidget* t = w_->regionPanel()->table();
    QCOMPARE(t->rowCount(), 1);
    const QStringList curves = t->item(0, 4)->data(Qt::UserRole).toStringList();
    QCOMPARE(curves.size(), 6);  // 2 runs × gx, gy, gz
    for (const QString& c : curves) QVERIFY2(c.contains(QStringLiteral(" · g")), qPrintable(c));
    auto* scope = qobject_cast<QComboBox*>(t->cellWidget(0, 3));
    QVERIFY(scope);
    QCOMPARE(scope->currentData().toString(), QStringLiteral("gyro"));
  }

  void theRegionsTabNarrowsABandToOneAxisOfEveryRun() {
    QTableWidget* t = w_->regionPanel()->table();
    auto* scope = qobject_cast<QComboBox*>(t->cellWidget(0, 3));
    QVERIFY(scope);
    const int gx = scope->findData(QString::fromStdString(axisRegionKey("gx")));
    QVERIFY(gx >= 0);
    scope->setCurrentIndex(gx);
    emit scope->activated(gx);  // as chosen by the user
    const allanite::AnalysisSettings& s = w_->document()->settings();
    QVERIFY(!s.scoped_regions.count("gyro"));
    QVERIFY(bandOf(s, QStringLiteral("axis:gx"), Term::N).has_value());
    for (int r = 0; r < 2; ++r) {
      QVERIFY(regionOfN(*w_, r, 0).has_value());   // gx
      QVERIFY(!regionOfN(*w_, r, 1).has_value());  // gy
      QVERIFY(!regionOfN(*w_, r, 3).has_value());  // ax
    }
    t = w_->regionPanel()->table();  // rebuilt
    QCOMPARE(t->item(0, 4)->data(Qt::UserRole).toStringList().size(), 2);
    // The gyro pane labels it as gx's band.
    QVERIFY(w_->paneRegions(0)->regions().contains(QStringLiteral("N@gx")));
    // Undo brings the quantity's band back.
    w_->undoAction()->trigger();
    QVERIFY(bandOf(w_->document()->settings(), QStringLiteral("gyro"), Term::N).has_value());
  }

  void theWindowsSettingsAreTheCoreSettings() {
    // What projects and reports store is what the window edits: one settings type.
    const allanite::AnalysisSettings& core = w_->document()->settings();
    QVERIFY(!core.scoped_regions.empty());
    QVERIFY(core == w_->document()->record().settings);
    QVERIFY(core.scoped_regions.count("gyro") == 1);
    QVERIFY(core.fitOptionsFor("gy", "rad/s").regions[static_cast<std::size_t>(termIndex(Term::N))].has_value());
    QVERIFY(!core.fitOptionsFor("ay", "m/s^2").regions[static_cast<std::size_t>(termIndex(Term::N))].has_value());
  }

  void aBandForATermNotTickedTicksIt() {
    // Before: a band for R (not ticked: the selection may still find R) was a region for a term
    // not fitted; core refused the settings and every fit was cleared.
    QVERIFY(!w_->document()->settings().fit.terms[static_cast<std::size_t>(termIndex(Term::R))]);
    QVERIFY(dragBand(*w_, w_->panePlot(1), QStringLiteral("R"), 5.0, 60.0));
    const allanite::AnalysisSettings& s = w_->document()->settings();
    QVERIFY(bandOf(s, QStringLiteral("accel"), Term::R).has_value());
    QVERIFY(s.fit.terms[static_cast<std::size_t>(termIndex(Term::R))]);
    QVERIFY(s.validate().ok());
    // Every curve keeps its fit; the accel fits use the band.
    for (int r = 0; r < 2; ++r)
      for (int a = 0; a < 6; ++a) {
        const AxisRecord* rec = w_->document()->axisRecord(r, a);
        QVERIFY(rec);
        QVERIFY2(rec->has_fit, rec->fit_error.c_str());
      }
    QVERIFY(w_->document()->record().summary.size() == 6);
    // Unticking R removes its bands: the settings stay valid and the fits stay.
    QAction* tick = w_->termAction(termIndex(Term::R));
    QVERIFY(tick && tick->isChecked());
    tick->trigger();
    const allanite::AnalysisSettings& after = w_->document()->settings();
    QVERIFY(!after.fit.terms[static_cast<std::size_t>(termIndex(Term::R))]);
    QVERIFY(!bandOf(after, QStringLiteral("accel"), Term::R).has_value());
    QVERIFY(after.validate().ok());
    QVERIFY(w_->document()->axisRecord(0, 3)->has_fit);
    // The N band of gyro stays.
    QVERIFY(bandOf(after, QStringLiteral("gyro"), Term::N).has_value());
  }

  void cleanupTestCase() { delete w_; }

 private:
  QTemporaryDir dir_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestRegionsUi)
#include "test_regions_ui.moc"

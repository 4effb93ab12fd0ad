// The motion check's offer in the real window, offscreen (issue 13.5): a log whose sensor rotates
// after 51 s and settles in a new orientation enables "Analyse static segment only" (an action and
// a status-bar button); taking it re-imports the file cut to its longest static stretch. A static
// log never offers it.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QDir>
#include <QFile>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTemporaryDir>
#include <QtTest>
#include <charconv>
#include <random>
#include <string>

#include "ui_test_main.hpp"

#include "imu_fixture.hpp"
#include "main_window.hpp"
#include "model/analysis_document.hpp"
#include "ui_fixture.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

constexpr double kRate = 20.0, kDuration = 300.0;

// 6 axes (deg/s, g): white noise; from 51 to 63 s the sensor turns about z at 30 °/s, and from
// then on it lies tilted (ax 0.5 g, az 0.87 g). The longest static stretch is 63–300 s.
void writeMovingLog(const QString& path) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gyro(0.0, 0.05), accel(0.0, 1e-3);
  allanite::test::CsvText csv("time,gx,gy,gz,ax,ay,az");
  const int n = static_cast<int>(kRate * kDuration);
  for (int i = 0; i < n; ++i) {
    const double t = i / kRate;
    const bool turning = t >= 51.0 && t < 63.0, tilted = t >= 51.0;
    csv.put(t);
    for (int k = 0; k < 3; ++k) csv.put(gyro(rng) + (k == 2 && turning ? 30.0 : 0.0));
    const double level[3] = {tilted ? 0.5 : 0.0, 0.0, tilted ? 0.866 : 1.0};
    for (double l : level) csv.put(l + accel(rng));
    csv.endRow();
  }
  QVERIFY(csv.save(path));
}

}  // namespace

class TestMotionUi : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    moving_ = dir_.filePath(QStringLiteral("turned.csv"));
    writeMovingLog(moving_);
    w_ = ui::test::openTestWindow();
    QVERIFY(w_);
  }

  void aStaticLogOffersNothing() {
    const QString path = dir_.filePath(QStringLiteral("static.csv"));
    allanite::test::writeImuLog(path, 3, kRate, 200.0);
    w_->openFiles({path}, allanite::test::imuImportOptions());
    QVERIFY(ui::test::waitIdle(*w_));
    QVERIFY(!w_->staticOnlyAction()->isEnabled());
    auto* button = w_->findChild<QPushButton*>(QStringLiteral("staticOnlyButton"));
    QVERIFY(button);
    QVERIFY(!button->isVisible());
  }

  void motionOffersTheStaticSegmentAndTakingItCutsTheRun() {
    w_->openFiles({moving_}, allanite::test::imuImportOptions());
    QVERIFY(ui::test::waitIdle(*w_));
    QCOMPARE(w_->document()->runCount(), 1);
    const double full = w_->document()->session()->runs.front().axes.front().duration();
    QVERIFY(full > 290.0);
    QVERIFY2(w_->importLog()->toPlainText().contains(QStringLiteral("not static")), qPrintable(w_->importLog()->toPlainText()));
    // Offered in the menu and, in plain sight, in the status bar.
    QVERIFY(w_->staticOnlyAction()->isEnabled());
    auto* button = w_->findChild<QPushButton*>(QStringLiteral("staticOnlyButton"));
    QVERIFY(button && button->isVisible());
    QCOMPARE(button->text(), w_->staticOnlyAction()->text().remove(QLatin1Char('&')));

    QVERIFY(ui::test::saveScreenshot(w_, QStringLiteral("motion-warning.png")));

    QTest::mouseClick(button, Qt::LeftButton);
    QVERIFY(ui::test::waitIdle(*w_));
    const Session* s = w_->document()->session();
    QVERIFY(s && s->runs.size() == 1);
    const double cut = s->runs.front().axes.front().duration();
    // 63–300 s, give or take the motion check's 1 s windows.
    QVERIFY2(cut > 225.0 && cut < 240.0, qPrintable(QString::number(cut)));
    QVERIFY(w_->document()->provenance().options.static_only);
    QCOMPARE(w_->document()->provenance().options.units, allanite::test::imuImportOptions().units);  // the same import otherwise
    QVERIFY(w_->importLog()->toPlainText().contains(QStringLiteral("static")));
    QVERIFY(!w_->staticOnlyAction()->isEnabled());  // done: not offered again
    QVERIFY(!button->isVisible());
    QVERIFY(w_->document()->axisRecord(0, 0) && w_->document()->axisRecord(0, 0)->has_fit);
  }

  void cleanupTestCase() { delete w_; }

 private:
  QTemporaryDir dir_;
  QString moving_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestMotionUi)
#include "test_motion_ui.moc"

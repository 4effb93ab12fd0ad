// Opening files into a loaded session (issue 13.7): an injected prompt chooses "add as runs" or
// "replace" (regions kept when adding), Open recent keeps file sets, slope guides re-anchor to new
// data; one number format throughout the locale (the toolbar in Ukrainian: test_toolbar).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QTemporaryDir>
#include <QtTest>

#include "ui_test_main.hpp"

#include <qcustomplot.h>

#include "imu_fixture.hpp"
#include "jobs/job_runner.hpp"
#include "main_window.hpp"
#include "ui_fixture.hpp"
#include "model/analysis_document.hpp"
#include "model/number_format.hpp"
#include "plot/slope_guides.hpp"

using namespace allanite;
using namespace allanite::ui;
using allanite::ui::test::openTestWindow;
using allanite::ui::test::waitIdle;

class TestSessionUi : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    for (int i = 1; i <= 3; ++i) {
      paths_ << dir_.filePath(QStringLiteral("day%1.csv").arg(i));
      allanite::test::writeImuLog(paths_.back(), 70 + static_cast<std::uint64_t>(i), 20.0, 200.0);
    }
    w_ = openTestWindow(QSize(1400, 900), [this](const QString&, const QString& text) { errors_ << text; });
    QVERIFY(w_);
    w_->setOpenPrompt([this](const QStringList&) {
      ++asked_;
      return answer_;
    });
  }

  void openingIntoASessionAsksAndCanAddRuns() {
    w_->openFiles({paths_[0], paths_[1]}, allanite::test::imuImportOptions());
    QVERIFY(waitIdle(*w_));
    QCOMPARE(asked_, 0);  // nothing loaded yet: no question
    QCOMPARE(w_->document()->runCount(), 2);
    allanite::AnalysisSettings s = w_->document()->settings();
    ui::setBand(s, QString(), Term::N, TauRange{0.1, 2.0});
    w_->document()->changeSettings(s, QStringLiteral("region"));
    // Today the session was replaced without a word. Now: asked; "add as runs" keeps runs and regions.
    answer_ = MainWindow::OpenChoice::AddRuns;
    w_->openFiles({paths_[2]}, allanite::test::imuImportOptions());
    QVERIFY(waitIdle(*w_));
    QCOMPARE(asked_, 1);
    QCOMPARE(w_->document()->runCount(), 3);
    QVERIFY(ui::bandOf(w_->document()->settings(), QString(), Term::N).has_value());
    QCOMPARE(w_->document()->record().axes.size(), std::size_t{3} * static_cast<std::size_t>(w_->document()->axisCount()));
    QCOMPARE(w_->document()->provenance().summaries.size(), std::size_t{3});
    QCOMPARE(w_->document()->provenance().sha256.size(), 3);
    // Other options than the session's: refused with a message, nothing changes.
    ImportOptions other = allanite::test::imuImportOptions();
    other.units.clear();
    w_->openFiles({paths_[0]}, other);
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->runCount(), 3);
    QVERIFY(!errors_.isEmpty());
    // Cancel leaves everything as it is.
    answer_ = MainWindow::OpenChoice::Cancel;
    w_->openFiles({paths_[0]}, allanite::test::imuImportOptions());
    QVERIFY(!w_->jobs()->isBusy());
    QCOMPARE(w_->document()->runCount(), 3);
  }

  void replacingResetsRegionsAndReanchorsTheGuides() {
    const QPointF before = w_->slopeGuides()->anchor(1);
    answer_ = MainWindow::OpenChoice::Replace;
    // Different data (one 1-axis-group file with other noise): the anchors follow it.
    const QString other = dir_.filePath(QStringLiteral("quiet.csv"));
    allanite::test::writeImuLog(other, 99, 20.0, 200.0);
    QFile f(other);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QByteArray text = f.readAll();
    f.close();
    w_->openFiles({other}, allanite::test::imuImportOptions());
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->runCount(), 1);
    QVERIFY(!ui::hasRegions(w_->document()->settings()));
    const QPointF after = w_->slopeGuides()->anchor(1);
    QVERIFY2(after != before, "the slope guides kept the old data's anchors");
    // The N guide (slope −½) touches the new first curve from below.
    const auto* c = w_->document()->curve(0, 0);
    QVERIFY(c && !c->empty());
    double best = 1e300;
    for (const DevPoint& p : *c) best = std::min(best, std::log(p.dev) + 0.5 * std::log(p.tau));
    QVERIFY(std::abs(std::log(after.y()) + 0.5 * std::log(after.x()) - best) < 1e-6);
  }

  void openRecentKeepsFileSets() {
    // The 2-file set opened first is one entry, not two single files.
    const auto& sets = w_->recentSets();
    bool found = false;
    for (const QStringList& s : sets) found = found || (s.size() == 2 && s[0].endsWith(QStringLiteral("day1.csv")));
    QVERIFY(found);
    QVERIFY(w_->recentMenu()->actions().size() == sets.size());
    bool labelled = false;
    for (QAction* a : w_->recentMenu()->actions()) labelled = labelled || a->text().contains(QStringLiteral("+ 1"));
    QVERIFY(labelled);
    // Stored as sets, so the next start offers them again.
    const QStringList stored = QSettings().value(QStringLiteral("recentFiles")).toStringList();
    bool stored_set = false;
    for (const QString& e : stored) stored_set = stored_set || e.split(QLatin1Char('\n')).size() == 2;
    QVERIFY(stored_set);
  }

  void oneNumberFormatThroughoutTheLocale() {
    // "51,175" next to "2 933,1": digit grouping in some cells, not in others. Now: never grouped.
    QLocale::setDefault(QLocale(QLocale::Ukrainian));
    QCOMPARE(formatValue(2933.1, 5), QStringLiteral("2933,1"));
    QCOMPARE(formatFixed(2933.14, 1), QStringLiteral("2933,1"));
    QCOMPARE(formatValue(51.175, 5), QStringLiteral("51,175"));
    QLocale::setDefault(QLocale::c());
  }

  void cleanupTestCase() { delete w_; }

 private:
  QTemporaryDir dir_;
  QStringList paths_;
  MainWindow* w_ = nullptr;
  MainWindow::OpenChoice answer_ = MainWindow::OpenChoice::Replace;
  int asked_ = 0;
  QStringList errors_;
};

ALLANITE_UI_TEST_MAIN(TestSessionUi)
#include "test_session_ui.moc"

// The GUI on binary logs: the import dialog's topic/dataset picker and sample preview for each
// format, the import through the window's job (progress, Cancel), and the result.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

#include "allanite/log_import.hpp"
#include "dialogs/import_dialog.hpp"
#include "dialogs/log_source_picker.hpp"
#include "jobs/job_runner.hpp"
#include "log_writers.hpp"
#include "main_window.hpp"
#include "ui_test_main.hpp"
#include "wait_idle.hpp"
#include "model/analysis_document.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

using allanite::ui::test::waitIdle;

}  // namespace

class TestLogImportUi : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(dir_.isValid());
    const std::filesystem::path d = dir_.path().toStdString();
    log_ = allanite::test::makeImuLog(4000);
    allanite::test::writeCsv(d / "imu.csv", log_);
    QVERIFY(allanite::test::makePythonFixtures(d / "imu.csv", d));  // imu_bz2.bag, imu.h5, imu_v5.mat
    allanite::test::writeDb3(d / "imu.db3", {{"/imu", "sensor_msgs/msg/Imu", &log_}, {"/odom", "nav_msgs/msg/Odometry", nullptr}});
    allanite::test::writeMcap(d / "imu.mcap", log_, "lz4");
    QVERIFY(allanite::test::writeMat73(d / "imu_v73.mat", log_));
    w_ = new MainWindow;
    // Opening into a loaded session replaces it here (test_session_ui covers the question).
    w_->setOpenPrompt([](const QStringList&) { return MainWindow::OpenChoice::Replace; });
  }
  void cleanupTestCase() { delete w_; }

  void dialogPicksTopicsAndPreviews_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("candidates");
    QTest::addColumn<int>("axes");
    QTest::addColumn<int>("first");  // the CSV column of the first axis (arrays come in file order)
    QTest::newRow("ros1") << "imu_bz2.bag" << 1 << 6 << 0;
    QTest::newRow("db3") << "imu.db3" << 2 << 6 << 0;
    QTest::newRow("mcap") << "imu.mcap" << 1 << 6 << 0;
    QTest::newRow("hdf5") << "imu.h5" << 4 << 6 << 3;  // /imu/accel, /imu/gyro, /imu/time, /notes_len
    QTest::newRow("mat5") << "imu_v5.mat" << 3 << 6 << 0;
    QTest::newRow("mat73") << "imu_v73.mat" << 3 << 6 << 3;
  }
  void dialogPicksTopicsAndPreviews() {
    QFETCH(QString, file);
    QFETCH(int, candidates);
    QFETCH(int, axes);
    ImportDialog dialog({dir_.filePath(file)});  // never exec'd: the test reads its state
    LogSourcePicker* picker = dialog.logPicker();
    QVERIFY(picker);
    QCOMPARE(picker->candidatesTable()->rowCount(), candidates);
    QCOMPARE(picker->samplesTable()->rowCount(), 20);
    QCOMPARE(picker->samplesTable()->columnCount(), axes);
    QCOMPARE(dialog.mappingTable()->rowCount(), axes);
    QVERIFY2(std::abs(dialog.previewSummary().rate_hz - 200.0) < 1e-9, qPrintable(dialog.detectionText()));
    // the first previewed sample is the log's first sample
    QFETCH(int, first);
    const double v = QLocale().toDouble(picker->samplesTable()->item(0, 0)->text());
    QVERIFY(std::abs(v - log_.v[0][static_cast<std::size_t>(first)]) < 1e-8);
  }

  void unTickingADatasetDropsItsAxes() {
    ImportDialog dialog({dir_.filePath(QStringLiteral("imu.h5"))});
    LogSourcePicker* picker = dialog.logPicker();
    QVERIFY(picker);
    QTableWidget* t = picker->candidatesTable();
    QCOMPARE(t->item(0, 0)->text(), QStringLiteral("/imu/accel"));
    t->item(0, 0)->setCheckState(Qt::Unchecked);
    QCOMPARE(picker->samplesTable()->columnCount(), 3);
    QCOMPARE(dialog.mappingTable()->rowCount(), 3);
    const ImportOptions o = dialog.options();
    QCOMPARE(o.datasets, std::vector<std::string>{"/imu/gyro"});
  }

  void dialogOptionsNameTheTopic() {
    ImportDialog dialog({dir_.filePath(QStringLiteral("imu.db3"))});
    const ImportOptions o = dialog.options();
    QVERIFY(o.topic.has_value());
    QCOMPARE(QString::fromStdString(*o.topic), QStringLiteral("/imu"));
    QVERIFY(o.columns.empty());
  }

  void windowOpensEachFormat_data() { dialogPicksTopicsAndPreviews_data(); }
  void windowOpensEachFormat() {
    QFETCH(QString, file);
    QFETCH(int, axes);
    QFETCH(int, first);
    ImportDialog dialog({dir_.filePath(file)});
    w_->openFiles({dir_.filePath(file)}, dialog.options());
    QVERIFY(waitIdle(*w_));
    AnalysisDocument* doc = w_->document();
    QCOMPARE(doc->runCount(), 1);
    QCOMPARE(doc->axisCount(), axes);
    QCOMPARE(doc->session()->runs[0].axes[0].data.size(), log_.v.size());
    QCOMPARE(doc->session()->runs[0].axes[0].data[5], log_.v[5][static_cast<std::size_t>(first)]);
    QCOMPARE(w_->document()->provenance().summaries.size(), std::size_t{1});
    QVERIFY(w_->windowTitle().contains(QFileInfo(file).completeBaseName()));
  }

  void aBigBagImportCanBeCancelled() {
    const std::filesystem::path big = std::filesystem::path(dir_.path().toStdString()) / "big.bag";
    allanite::test::writeRos1Bag(big, allanite::test::makeImuLog(400000), "bz2");  // bz2 decompression: seconds of work
    const int runs_before = w_->document()->runCount();
    const auto* first_before = &w_->document()->session()->runs[0];
    QSignalSpy cancelled(w_->jobs(), &JobRunner::cancelled);
    w_->openFiles({QString::fromStdString(big.string())});
    QVERIFY(w_->jobs()->isBusy());
    QTest::qWait(50);
    w_->jobs()->cancel();
    QVERIFY(waitIdle(*w_, 20000));
    QCOMPARE(cancelled.count(), 1);
    QCOMPARE(w_->document()->runCount(), runs_before);  // the previous session stays
    QCOMPARE(&w_->document()->session()->runs[0], first_before);
  }

 private:
  QTemporaryDir dir_;
  allanite::test::ImuLog log_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestLogImportUi)
#include "test_log_import_ui.moc"

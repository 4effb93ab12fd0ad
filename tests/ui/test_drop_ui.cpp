// Drag and drop on the real window (issue 12): CSV files and binary logs of every format dropped as
// file URLs go through the import dialog (injected: the test reads the real dialog and accepts it,
// nothing is exec'd), load as runs, ask the add/replace question once a session is open, and a bad
// file ends in an error that names the file and the line; a corrupt HDF5 file that crashes libhdf5
// leaves the workbench running.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QDropEvent>
#include <QLabel>
#include <QPushButton>
#include <QMimeData>
#include <QTemporaryDir>
#include <QUrl>
#include <QtTest>

#include "dialogs/import_dialog.hpp"
#include "dialogs/log_source_picker.hpp"
#include "imu_fixture.hpp"
#include "log_writers.hpp"
#include "main_window.hpp"
#include "model/analysis_document.hpp"
#include "ui_test_main.hpp"
#include "wait_idle.hpp"

using namespace allanite;
using namespace allanite::ui;

class TestDropUi : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    for (int i = 1; i <= 3; ++i) {
      csv_ << dir_.filePath(QStringLiteral("run %1.csv").arg(i));  // a space in the name, as users have
      allanite::test::writeImuLog(csv_.back(), 40 + static_cast<std::uint64_t>(i), 50.0, 120.0);
    }
    const std::filesystem::path d = dir_.path().toStdString();
    log_ = allanite::test::makeImuLog(3000);
    allanite::test::writeMcap(d / "imu.mcap", log_, "lz4");
    // one file of every other log format, for the drop of each
    allanite::test::writeRos1Bag(d / "imu.bag", log_, "bz2");
    allanite::test::writeDb3(d / "imu.db3", {{"/imu0", "sensor_msgs/msg/Imu", &log_}});
    QVERIFY(allanite::test::writeHdf5(d / "imu.h5", log_));
    QVERIFY(allanite::test::writeMat(d / "imu_v73.mat", log_));
    QVERIFY(allanite::test::writeMat(d / "imu_v5.mat", log_, MAT_FT_MAT5));
    // 6000 good rows (past the dialog's 200-line preview), then a text cell on line 4502.
    bad_ = dir_.filePath(QStringLiteral("bad.csv"));
    std::string text = "time,gx\n";
    for (int i = 0; i < 6000; ++i) {
      // not std::to_string(double): under QApplication the C locale may print a decimal comma
      const std::string value = i == 4500 ? std::string("0.0x12") : "0.00" + std::string(1, static_cast<char>('0' + i % 7));
      text += std::to_string(i) + ".0," + value + '\n';
    }
    QFile f(bad_);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(text.data(), static_cast<qint64>(text.size()));
    f.close();

    w_ = new MainWindow;
    w_->setErrorPrompt([this](const QString&, const QString& message) { errors_ << message; });
    w_->setOpenPrompt([this](const QStringList& paths) {
      asked_ << paths;
      return answer_;
    });
    w_->setImportPrompt([this](ImportDialog& dialog) {
      ++dialogs_;
      dialog_ok_ = dialog.previewOk();
      dialog_logs_ = dialog.logPicker() != nullptr;
      dialog_text_.clear();
      for (const QLabel* label : dialog.findChildren<QLabel*>()) dialog_text_ += label->text() + QLatin1Char('\n');
      if (!dialog.okButton()->isEnabled()) return false;  // a user could not press OK either
      dialog.accept();
      return true;
    });
    w_->resize(1200, 800);
    w_->show();
    QVERIFY(QTest::qWaitForWindowExposed(w_));
  }
  void cleanupTestCase() { delete w_; }

  void dragEnterAcceptsFileUrlsOnly() {
    QMimeData files;
    files.setUrls({QUrl::fromLocalFile(csv_[0])});
    QDragEnterEvent enter(QPoint(100, 100), Qt::CopyAction, &files, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(w_, &enter);
    QVERIFY(enter.isAccepted());
    QMimeData text;
    text.setText(QStringLiteral("1,2,3"));
    QDragEnterEvent other(QPoint(100, 100), Qt::CopyAction, &text, Qt::LeftButton, Qt::NoModifier);
    other.ignore();
    QApplication::sendEvent(w_, &other);
    QVERIFY(!other.isAccepted());
    // A remote URL is not opened: no dialog, no job.
    drop({QUrl(QStringLiteral("https://example.org/imu.csv"))});
    QCOMPARE(dialogs_, 0);
    QVERIFY(!w_->jobs()->isBusy());
  }

  void droppingTwoCsvFilesLoadsTwoRuns() {
    drop({QUrl::fromLocalFile(csv_[0]), QUrl::fromLocalFile(csv_[1])});
    QCOMPARE(dialogs_, 1);
    QVERIFY(dialog_ok_);
    QVERIFY(!dialog_logs_);
    QVERIFY(ui::test::waitIdle(*w_));
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join(QLatin1Char('\n'))));
    QVERIFY(asked_.isEmpty());  // nothing was open: no question
    QCOMPARE(w_->document()->runCount(), 2);
    QCOMPARE(w_->document()->axisCount(), 6);
    QCOMPARE(w_->document()->provenance().summaries.size(), std::size_t{2});
    QCOMPARE(w_->document()->provenance().summaries[0].rows_read, std::int64_t{6000});
    QVERIFY(w_->document()->curve(0, 0) && !w_->document()->curve(0, 0)->empty());
  }

  void droppingOntoASessionAsksAddOrReplace() {
    answer_ = MainWindow::OpenChoice::AddRuns;
    drop({QUrl::fromLocalFile(csv_[2])});
    QVERIFY(ui::test::waitIdle(*w_));
    QCOMPARE(asked_.size(), 1);
    QCOMPARE(asked_[0], QStringList{csv_[2]});
    QCOMPARE(w_->document()->runCount(), 3);
    // Cancel keeps the session as it is.
    answer_ = MainWindow::OpenChoice::Cancel;
    drop({QUrl::fromLocalFile(csv_[0])});
    QVERIFY(ui::test::waitIdle(*w_));
    QCOMPARE(asked_.size(), 2);
    QCOMPARE(w_->document()->runCount(), 3);
  }

  void droppingABinaryLogReplacesTheSession() {
    answer_ = MainWindow::OpenChoice::Replace;
    drop({QUrl::fromLocalFile(dir_.filePath(QStringLiteral("imu.mcap")))});
    QVERIFY(dialog_logs_);  // the dialog showed the topic picker
    QVERIFY(ui::test::waitIdle(*w_));
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join(QLatin1Char('\n'))));
    QCOMPARE(asked_.size(), 3);
    QCOMPARE(w_->document()->runCount(), 1);
    QCOMPARE(w_->document()->axisCount(), 6);
    const Session* s = w_->document()->session();
    QVERIFY(s);
    QCOMPARE(s->runs[0].axes[0].data.size(), log_.v.size());
    QCOMPARE(s->runs[0].axes[0].data[0], log_.v[0][0]);
    QCOMPARE(s->runs[0].axes[0].data.back(), log_.v.back()[0]);
  }

  void droppingEachLogFormatLoadsIt_data() {
    QTest::addColumn<QString>("file");
    for (const char* f : {"imu.bag", "imu.db3", "imu.h5", "imu_v73.mat", "imu_v5.mat"})
      QTest::newRow(f) << QString::fromLatin1(f);
  }
  void droppingEachLogFormatLoadsIt() {
    QFETCH(QString, file);
    answer_ = MainWindow::OpenChoice::Replace;
    drop({QUrl::fromLocalFile(dir_.filePath(file))});
    QVERIFY(dialog_logs_);  // the topic or array picker
    QVERIFY(ui::test::waitIdle(*w_));
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join(QLatin1Char('\n'))));
    QCOMPARE(w_->document()->runCount(), 1);
    QCOMPARE(w_->document()->axisCount(), 6);
    const Session* s = w_->document()->session();
    QVERIFY(s);
    const Axis* gx = nullptr;
    for (const Axis& ax : s->runs[0].axes)
      if (ax.name == "gyro_x") gx = &ax;
    QVERIFY(gx);
    QCOMPARE(gx->data.size(), log_.v.size());
    for (std::size_t i = 0; i < log_.v.size(); ++i) QCOMPARE(gx->data[i], log_.v[i][0]);
  }

  void droppingABadFileNamesFileAndLine() {
    answer_ = MainWindow::OpenChoice::Replace;
    const int runs = w_->document()->runCount();
    drop({QUrl::fromLocalFile(bad_)});
    QVERIFY(dialog_ok_);  // the preview's 200 lines are fine; the error comes from the import
    QVERIFY(ui::test::waitIdle(*w_));
    QCOMPARE(errors_.size(), 1);
    QVERIFY2(errors_[0].contains(QStringLiteral("bad.csv:4502")), qPrintable(errors_[0]));
    QVERIFY(w_->lastError().has_value());
    QCOMPARE(w_->lastError()->line, std::int64_t{4502});
    QVERIFY(QString::fromStdString(w_->lastError()->path).endsWith(QStringLiteral("bad.csv")));
    QCOMPARE(w_->document()->runCount(), runs);  // the loaded session is kept
  }

  void droppingAnHdf5FileThatCrashesLibhdf5KeepsTheWorkbench() {
    // tests/data/corrupt_hdf5_null_read.h5 makes libhdf5 1.10.8 read through a null pointer
    const QString corrupt = dir_.filePath(QStringLiteral("corrupt.h5"));
    QVERIFY(QFile::copy(QStringLiteral(ALLANITE_TEST_DATA_DIR "/corrupt_hdf5_null_read.h5"), corrupt));
    answer_ = MainWindow::OpenChoice::Replace;
    const int runs = w_->document()->runCount();
    const int dialogs = dialogs_;
    const qsizetype errors = errors_.size();
    drop({QUrl::fromLocalFile(corrupt)});
    QCOMPARE(dialogs_, dialogs + 1);
    QVERIFY(ui::test::waitIdle(*w_));
    // the dialog says so (and an import, if one was started, fails with the same words)
    const QString said = dialog_text_ + errors_.mid(errors).join(QLatin1Char('\n'));
    QVERIFY2(said.contains(QStringLiteral("libhdf5 crashed reading the file")), qPrintable(said));
    QVERIFY2(said.contains(QStringLiteral("corrupt.h5")), qPrintable(said));
    QCOMPARE(w_->document()->runCount(), runs);  // we are still here, the session is kept
    drop({QUrl::fromLocalFile(csv_[0])});
    QVERIFY(ui::test::waitIdle(*w_));
    QCOMPARE(w_->document()->runCount(), 1);  // and the window still imports
  }

 private:
  // Sends a drop of `urls` at the window's centre, as the platform's drag manager delivers it.
  void drop(const QList<QUrl>& urls) {
    QMimeData mime;
    mime.setUrls(urls);
    const QPointF at(w_->width() / 2.0, w_->height() / 2.0);
    QDragEnterEvent enter(at.toPoint(), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(w_, &enter);
    QDropEvent event(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(w_, &event);
  }

  QTemporaryDir dir_;
  QStringList csv_;
  QString bad_;
  allanite::test::ImuLog log_;
  MainWindow* w_ = nullptr;
  MainWindow::OpenChoice answer_ = MainWindow::OpenChoice::Replace;
  QList<QStringList> asked_;
  QStringList errors_;
  int dialogs_ = 0;
  bool dialog_ok_ = false;
  bool dialog_logs_ = false;
  QString dialog_text_;
};

ALLANITE_UI_TEST_MAIN(TestDropUi)
#include "test_drop_ui.moc"

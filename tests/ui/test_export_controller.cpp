// The workbench exports: the File-menu actions, the record of the current analysis, reports, curves,
// project save/open (missing data answered by an injected choice), Kalibr refusal without gyros.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QFile>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QScopeGuard>
#include <QSignalSpy>
#include <QThread>
#include <atomic>
#include <memory>
#include <QtTest>

#include "ui_test_main.hpp"

#include "export/export_controller.hpp"
#include "export/report_writer.hpp"
#include "jobs/job_runner.hpp"
#include "main_window.hpp"
#include "model/analysis_document.hpp"
#include "project/project_file.hpp"
#include "project/project_replay.hpp"

using namespace allanite;
using namespace allanite::ui;

class TestExportController : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    window_ = new MainWindow;
    QMenu* file = window_->menuBar()->actions().first()->menu();
    QVERIFY(file);
    ctl_ = new ExportController(window_->document(), file, window_);
    ctl_->setLoader({[this](const allanite::AnalysisSettings& s) { window_->loadDemo(s); },
                     [this](const QStringList& p, const ImportOptions& o, const allanite::AnalysisSettings& s) { window_->openFiles(p, o, s); }});
    ctl_->setErrorSink([this](const QString& m) { errors_ << m; });
    QVERIFY(!ctl_->reportAction()->isEnabled());  // nothing loaded yet
    QVERIFY(file->actions().contains(ctl_->reportAction()));
    QVERIFY(file->actions().contains(ctl_->openProjectAction()));
    QVERIFY(!ctl_->kalibrAction()->text().isEmpty());
    window_->loadDemo();
    QTRY_VERIFY_WITH_TIMEOUT(window_->document()->session() != nullptr, 120000);
    QTRY_VERIFY_WITH_TIMEOUT(window_->document()->axisRecord(0, 0) && window_->document()->axisRecord(0, 0)->has_fit,
                             60000);
    QVERIFY(ctl_->reportAction()->isEnabled());
  }

  // The Report action draws the plots here and hands the PDF writing to a job on a worker thread;
  // the file equals the one written in one go (same pages), and a cancelled write leaves no file.
  void reportWrittenByAJob() {
    // Shared with the job (which may outlive a failing check); the starter goes when the slot ends.
    auto worker = std::make_shared<std::atomic<QThread*>>(nullptr);
    auto titles = std::make_shared<QStringList>();
    const auto reset = qScopeGuard([this] { ctl_->setJobStarter({}); });
    ctl_->setJobStarter([this, worker, titles](const QString& title, JobWork work) {
      *titles << title;
      window_->jobs()->start(title, [worker, work](const ProgressFn& progress) {
        *worker = QThread::currentThread();
        return work(progress);
      });
      return true;
    });
    QTRY_VERIFY_WITH_TIMEOUT(!window_->jobs()->isBusy(), 60000);
    QSignalSpy finished(window_->jobs(), &JobRunner::finished);
    const QString job_pdf = dir_.filePath(QStringLiteral("job.pdf")), direct_pdf = dir_.filePath(QStringLiteral("direct.pdf"));
    ctl_->setSaveChooser([&](ExportController::SaveKind, const QString&) { return job_pdf; });
    ctl_->reportAction()->trigger();
    // Waited for with the event loop running: JobRunner::waitForFinished could run a job that has
    // not started yet on this thread (QFuture takes it from the pool).
    QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 60000);
    QVERIFY(QFile::exists(job_pdf));
    QCOMPARE(titles->size(), 1);
    QVERIFY(worker->load() != nullptr);
    QVERIFY(worker->load() != QCoreApplication::instance()->thread());
    QVERIFY(ctl_->exportReport(direct_pdf).ok());
    auto pages = [](const QString& path) {
      QFile f(path);
      if (!f.open(QIODevice::ReadOnly)) return -1;
      const QString text = QString::fromLatin1(f.readAll());
      return static_cast<int>(text.count(QRegularExpression(QStringLiteral("/Type\\s*/Page(?!s)"))));
    };
    QVERIFY(pages(job_pdf) > 3);
    QCOMPARE(pages(job_pdf), pages(direct_pdf));
    QVERIFY(errors_.isEmpty());

    auto prepared = ReportWriter::prepare(ctl_->record(), dir_.filePath(QStringLiteral("cancelled.pdf")), {});
    QVERIFY(prepared.ok());
    auto st = ReportWriter::writePrepared(*prepared, [](double f) { return f < 0.3; });
    QVERIFY(!st.ok());
    QCOMPARE(st.error().code, ErrorCode::Cancelled);
    QVERIFY(!QFile::exists(dir_.filePath(QStringLiteral("cancelled.pdf"))));
  }

  void noReportBesideARunningJob() {
    // Before: a starter that refused (another job running) made the controller write the report
    // itself, on the GUI thread, and Report stayed enabled while a job ran.
    const auto reset = qScopeGuard([this] {
      ctl_->setJobStarter({});
      ctl_->setBusy(false);
      errors_.clear();
    });
    ctl_->setBusy(true);
    QVERIFY(!ctl_->reportAction()->isEnabled());
    QVERIFY(ctl_->curvesAction()->isEnabled());
    ctl_->setBusy(false);
    QVERIFY(ctl_->reportAction()->isEnabled());
    int asked = 0;
    ctl_->setJobStarter([&asked](const QString&, JobWork) {
      ++asked;
      return false;
    });
    errors_.clear();
    const QString path = dir_.filePath(QStringLiteral("refused.pdf"));
    ctl_->exportReportInBackground(path);
    QCOMPARE(asked, 1);
    QVERIFY(!QFile::exists(path));
    QCOMPARE(errors_.size(), 1);
    QVERIFY2(errors_.front().contains(QStringLiteral("another job")), qPrintable(errors_.front()));
  }

  void recordOfTheDemo() {
    const AnalysisRecord r = ctl_->record();
    QCOMPARE(r.axes.size(), 9u);  // 3 runs x 3 axes
    QVERIFY(r.axes[0].has_fit);
    QVERIFY(!r.axes[0].curve.empty());
    QCOMPARE(r.tables.size(), 1u);
    QVERIFY(r.sources.empty());  // simulated
    QCOMPARE(r.axes[0].unit, std::string("m/s^2"));
  }

  void exportsWrite() {
    QVERIFY(ctl_->exportReport(dir_.filePath(QStringLiteral("r.pdf"))).ok());
    QFile pdf(dir_.filePath(QStringLiteral("r.pdf")));
    QVERIFY(pdf.open(QIODevice::ReadOnly));
    QVERIFY(pdf.read(5) == "%PDF-");
    QVERIFY(ctl_->exportReport(dir_.filePath(QStringLiteral("r.html"))).ok());
    QVERIFY(ctl_->exportCurves(dir_.filePath(QStringLiteral("c.csv"))).ok());
    QVERIFY(ctl_->exportCoefficients(dir_.filePath(QStringLiteral("k.json"))).ok());
    QFile csv(dir_.filePath(QStringLiteral("c.csv")));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    QVERIFY(csv.readLine().startsWith("run,axis,statistic"));
    // The demo is an accelerometer only: Kalibr needs gyros too.
    auto k = ctl_->exportKalibr(dir_.filePath(QStringLiteral("imu.yaml")));
    QVERIFY(!k.ok());
    QVERIFY(QString::fromStdString(k.error().message).contains(QStringLiteral("gyroscope")));
    QVERIFY(!QFile::exists(dir_.filePath(QStringLiteral("imu.yaml"))));
    // Through the action with an injected chooser.
    ctl_->setSaveChooser([this](ExportController::SaveKind, const QString&) { return dir_.filePath(QStringLiteral("via-action.html")); });
    ctl_->reportAction()->trigger();
    QVERIFY(QFile::exists(dir_.filePath(QStringLiteral("via-action.html"))));
  }

  void projectSaveAndOpenWithMissingData() {
    const QString path = dir_.filePath(QStringLiteral("demo.allanite"));
    QVERIFY(ctl_->saveProjectTo(path).ok());
    auto p = loadProject(path);
    QVERIFY(p.ok());
    QVERIFY(p->demo);
    QVERIFY(p->analysis == window_->document()->settings());
    QCOMPARE(p->results->axes.size(), 9u);
    QCOMPARE(p->results->axes[4].curve[3].dev, ctl_->record().axes[4].curve[3].dev);
    // Headless replay (what `allanite-cli run` does) gives the workbench's numbers exactly.
    auto fresh = replayProject(*p, path);
    QVERIFY2(fresh.ok(), fresh.ok() ? "" : fresh.error().toString().c_str());
    const QStringList diffs = compareRecords(*p->results, *fresh);
    QVERIFY2(diffs.isEmpty(), qPrintable(diffs.join(QLatin1Char('\n'))));

    // A project whose data file is gone: the injected answer keeps the stored results.
    Project gone = *p;
    gone.demo = false;
    gone.data.push_back(ProjectDataRef{QStringLiteral("nowhere.csv"), dir_.filePath(QStringLiteral("nowhere.csv")),
                                       QString(64, QLatin1Char('0')), 10});
    const QString gone_path = dir_.filePath(QStringLiteral("gone.allanite"));
    QVERIFY(saveProject(gone, gone_path).ok());
    QString asked;
    ctl_->setMissingDataAsker([&](const QString& problem) {
      asked = problem;
      return ExportController::MissingDataChoice::Cancel;
    });
    QVERIFY(!ctl_->openProject(gone_path));
    QVERIFY(asked.contains(QStringLiteral("nowhere.csv")));
    ctl_->setMissingDataAsker([](const QString&) { return ExportController::MissingDataChoice::UseStoredResults; });
    QVERIFY(ctl_->openProject(gone_path));
    QVERIFY(ctl_->usingStoredResults());

    // A corrupt project: an error through the sink, no crash.
    QFile bad(dir_.filePath(QStringLiteral("bad.allanite")));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("{\"format\":");
    bad.close();
    errors_.clear();
    QVERIFY(!ctl_->openProject(bad.fileName()));
    QCOMPARE(errors_.size(), 1);
    QVERIFY(errors_[0].contains(QStringLiteral("corrupt or truncated")));
  }

  void cleanupTestCase() { delete window_; }

 private:
  QTemporaryDir dir_;
  MainWindow* window_ = nullptr;
  ExportController* ctl_ = nullptr;
  QStringList errors_;
};

ALLANITE_UI_TEST_MAIN(TestExportController)
#include "test_export_controller.moc"

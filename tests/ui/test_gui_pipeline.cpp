// Issue 9's GUI leg: for the same inputs and settings the workbench's document holds the numbers of
// the core pipeline (allanite::analyze, which `allanite-cli analyze`, `report` and `run` call: see
// tests/cli/test_cli_pipeline.cpp), and a project saved from the window reloads into the window with
// every setting, including those without a control (explicit tau list, Gauss-Markov, alpha, open
// region ends).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QTemporaryDir>
#include <limits>
#include <QtTest>

#include "allanite/import.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"
#include "export/export_controller.hpp"
#include "imu_fixture.hpp"
#include "main_window.hpp"
#include "ui_test_main.hpp"
#include "wait_idle.hpp"

using namespace allanite;
using namespace allanite::ui;
using namespace allanite::ui::test;

namespace {

// The settings of each case, in the core type (what a project stores).
allanite::AnalysisSettings caseSettings(int which) {
  allanite::AnalysisSettings s;
  switch (which) {
    case 0:  // the defaults
      break;
    case 1:  // explicit taus, four terms, 95 % intervals
      s.curves.grid = *parseTauGrid("0.02,0.05,0.1,0.2,0.5,1,2,5,10,20,50");
      s.fit.terms = {false, true, true, true, true};
      s.curves.ci_level = 0.95;
      break;
    case 2:  // Gauss-Markov, many:10, alpha 0.1
      s.curves.grid = *parseTauGrid("many:10");
      s.fit.gauss_markov = true;
      s.alpha = 0.1;
      break;
    case 3:  // regions with open ends, the paper's method, no intervals shown
      s.fit.regions[static_cast<std::size_t>(termIndex(Term::K))] = TauRange{20.0, std::numeric_limits<double>::infinity()};
      s.fit.regions[static_cast<std::size_t>(termIndex(Term::N))] = TauRange{0.0, 1.0};
      s.fit.method = FitMethod::Paper;
      s.curves.ci_level = 0.0;
      break;
    default: break;
  }
  return s;
}

}  // namespace

class TestGuiPipeline : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    for (int i = 0; i < 2; ++i) {
      paths_ << dir_.filePath(QStringLiteral("run%1.csv").arg(i + 1));
      allanite::test::writeImuLog(paths_.back(), 40 + static_cast<std::uint64_t>(i), 50.0, 300.0);
    }
    w_ = new MainWindow;
    w_->setOpenPrompt([](const QStringList&) { return MainWindow::OpenChoice::Replace; });
  }
  void cleanupTestCase() { delete w_; }

  void theDocumentHoldsThePipelinesNumbers_data() {
    QTest::addColumn<int>("which");
    QTest::newRow("defaults") << 0;
    QTest::newRow("explicit taus, N,B,K,R") << 1;
    QTest::newRow("gauss-markov") << 2;
    QTest::newRow("open regions, paper") << 3;
  }
  void theDocumentHoldsThePipelinesNumbers() {
    QFETCH(int, which);
    const allanite::AnalysisSettings settings = caseSettings(which);
    QVERIFY(settings.validate().ok());
    // The reference: the core pipeline on the same files.
    std::vector<std::string> files;
    for (const QString& p : std::as_const(paths_)) files.push_back(p.toStdString());
    auto session = importFiles(files, allanite::test::imuImportOptions());
    QVERIFY(session.ok());
    auto reference = analyze(*session, settings);
    QVERIFY(reference.ok());

    // The window, loading the files with those settings (as a project does).
    w_->openFiles(paths_, allanite::test::imuImportOptions(), settings);
    QVERIFY(waitIdle(*w_));
    const AnalysisRecord& shown = w_->document()->record();
    QVERIFY(shown.settings == settings);
    QCOMPARE(shown.axes.size(), reference->axes.size());
    const auto diffs = allanite::compareRecords(*reference, shown);
    QVERIFY2(diffs.empty(), diffs.empty() ? "" : diffs.front().c_str());
    // The record is what every view and export renders: it has fits.
    for (const AxisRecord& a : shown.axes) QVERIFY2(a.has_fit, a.fit_error.c_str());
    // The load built every run's time-series envelope indexes (the view draws from them).
    const Session* loaded = w_->document()->session();
    for (int r = 0; r < static_cast<int>(loaded->runs.size()); ++r) {
      const RunEnvelopes e = w_->document()->envelopes(r);
      QVERIFY(e);
      QCOMPARE(e->size(), loaded->runs[static_cast<std::size_t>(r)].axes.size());
      for (std::size_t a = 0; a < e->size(); ++a)
        QCOMPARE((*e)[a].size(), static_cast<std::int64_t>(loaded->runs[static_cast<std::size_t>(r)].axes[a].data.size()));
    }
  }

  void aProjectSavedFromTheWindowReloadsEverySetting_data() { theDocumentHoldsThePipelinesNumbers_data(); }
  void aProjectSavedFromTheWindowReloadsEverySetting() {
    QFETCH(int, which);
    const allanite::AnalysisSettings settings = caseSettings(which);
    w_->openFiles(paths_, allanite::test::imuImportOptions(), settings);
    QVERIFY(waitIdle(*w_));
    const AnalysisRecord before = w_->document()->record();
    const QString project = dir_.filePath(QStringLiteral("case%1.allanite").arg(which));
    QVERIFY(w_->exportController()->saveProjectTo(project).ok());
    auto loaded = loadProject(project);
    QVERIFY(loaded.ok());
    QVERIFY(loaded->analysis == settings);

    // Into a window whose settings differ: every setting comes back, and with it every number.
    w_->loadDemo();
    QVERIFY(waitIdle(*w_, 120000));
    QVERIFY(w_->exportController()->openProject(project));
    QVERIFY(waitIdle(*w_));
    QVERIFY(w_->document()->record().settings == settings);
    QVERIFY(w_->document()->settings() == settings);
    const auto diffs = allanite::compareRecords(before, w_->document()->record());
    QVERIFY2(diffs.empty(), diffs.empty() ? "" : diffs.front().c_str());
  }

 private:
  QTemporaryDir dir_;
  QStringList paths_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestGuiPipeline)
#include "test_gui_pipeline.moc"

// The workbench's model controls on the demo session (issue 10, GUI): the automatic term selection
// toggle and what it chose, the requested terms above Table 2, the extra parameters' columns, the
// region proposal as bands that can be adopted and dragged, the committed refit as a job with
// Cancel, and a load that draws each pane once.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QLabel>
#include <QMenuBar>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include <qcustomplot.h>

#include "allanite/model_select.hpp"
#include "export/export_controller.hpp"
#include "jobs/job_runner.hpp"
#include "main_window.hpp"
#include "model/analysis_document.hpp"
#include "model/plot_content.hpp"
#include "model/region_proposal.hpp"
#include "plot/region_editor.hpp"
#include "ui_fixture.hpp"
#include "ui_test_main.hpp"
#include "widgets/result_table.hpp"

using namespace allanite;
using namespace allanite::ui;
using allanite::ui::test::waitIdle;

namespace {

double coefficientOf(const MainWindow& w, int run, int axis, Term term) {
  const AxisRecord* f = w.document()->axisRecord(run, axis);
  if (!f || !f->has_fit) return -1.0;
  for (const TermRecord& t : f->terms)
    if (t.term == term) return t.coefficient.value;
  return -1.0;
}

bool inMenus(const MainWindow& w, const QAction* action) {
  for (const QMenu* m : w.menuBar()->findChildren<QMenu*>())
    if (m->actions().contains(const_cast<QAction*>(action))) return true;
  return false;
}

QPoint atTau(QCustomPlot* plot, double tau) {
  const double mid = std::sqrt(plot->yAxis->range().lower * plot->yAxis->range().upper);
  return {static_cast<int>(plot->xAxis->coordToPixel(tau)), static_cast<int>(plot->yAxis->coordToPixel(mid))};
}

void drag(QCustomPlot* plot, QPoint from, QPoint to) {
  QTest::mousePress(plot, Qt::LeftButton, Qt::NoModifier, from);
  for (int i = 1; i <= 4; ++i) QTest::mouseMove(plot, from + (to - from) * i / 4);
  QTest::mouseRelease(plot, Qt::LeftButton, Qt::NoModifier, to);
}

}  // namespace

class TestModelTermsUi : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    w_ = ui::test::openTestWindow(QSize(1500, 950));
    QVERIFY(w_);
    w_->loadDemo();
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->runCount(), 3);
  }
  void cleanupTestCase() { delete w_; }

  void aLoadDrawsEachPaneOnce() {
    // Before: setSession's curvesChanged and settingsChanged each redrew every pane.
    QSignalSpy drawn(w_->panePlot(0), &QCustomPlot::beforeReplot);
    allanite::AnalysisSettings s = w_->document()->settings();
    s.alpha = 0.1;  // settings that differ: the load emits settingsChanged too
    w_->loadDemo(s);
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->settings().alpha, 0.1);
    QCoreApplication::processEvents();
    QCOMPARE(drawn.count(), 1);
  }

  void theRequestedTermsAndTheChosenSetsShowAboveTable2() {
    QLabel* info = w_->modelInfo();
    QVERIFY(info && info->isVisible());
    // The report's "Requested terms" row, in the workbench.
    QVERIFY2(info->text().contains(QStringLiteral("Requested terms: N, B, K")), qPrintable(info->text()));
    QVERIFY2(info->text().contains(QStringLiteral("Model selection: on")), qPrintable(info->text()));
    // The chosen sets with their counts: the models of the nine curves.
    int counted = 0;
    QMap<QString, int> sets;
    for (const AxisRecord& a : w_->document()->record().axes) ++sets[QString::fromStdString(a.model_terms)];
    for (auto it = sets.cbegin(); it != sets.cend(); ++it) {
      QVERIFY2(info->text().contains(QStringLiteral("%1 (%2)").arg(it.key()).arg(it.value())), qPrintable(info->text()));
      counted += it.value();
    }
    QCOMPARE(counted, 9);
    // Each curve's selection in the tooltip.
    for (const AxisRecord& a : w_->document()->record().axes)
      QVERIFY2(info->toolTip().contains(QString::fromStdString(a.run + " · " + a.axis + ": " + a.model_terms)),
               qPrintable(info->toolTip()));
  }

  void theSelectionToggleSitsBesideTheTermsAndRefits() {
    QAction* select = w_->selectTermsAction();
    QVERIFY(select && select->isCheckable());
    QVERIFY(inMenus(*w_, select));
    QVERIFY(select->isChecked());
    QVERIFY(w_->document()->settings().select_terms);
    bool any_selection = false;
    for (const AxisRecord& a : w_->document()->record().axes) any_selection = any_selection || !a.model_selection.empty();
    QVERIFY(any_selection);  // on: every curve says how its set was chosen
    select->trigger();
    QVERIFY(!w_->document()->settings().select_terms);
    QVERIFY(!w_->document()->record().settings.select_terms);
    for (const AxisRecord& a : w_->document()->record().axes) {
      QVERIFY2(a.model_selection.empty(), a.model_selection.c_str());
      // Only ticked terms (those the data determine), nothing added.
      for (const QString& t : QString::fromStdString(a.model_terms).split(QLatin1Char(',')))
        QVERIFY2(t == QLatin1String("N") || t == QLatin1String("B") || t == QLatin1String("K"), a.model_terms.c_str());
    }
    QVERIFY2(w_->modelInfo()->text().contains(QStringLiteral("Model selection: off")), qPrintable(w_->modelInfo()->text()));
    w_->undoAction()->trigger();
    QVERIFY(w_->document()->settings().select_terms);
    QVERIFY(select->isChecked());  // the checkbox follows undo
    w_->redoAction()->trigger();
    QVERIFY(!select->isChecked());
  }

  void theSelectionChoiceIsSavedInAndReplayedFromProjects() {
    QVERIFY(!w_->document()->settings().select_terms);  // off, from the test before
    const QString path = dir_.filePath(QStringLiteral("off.allanite"));
    QVERIFY(w_->exportController()->saveProjectTo(path).ok());
    w_->selectTermsAction()->trigger();  // on again in the window
    QVERIFY(w_->document()->settings().select_terms);
    QVERIFY(w_->exportController()->openProject(path));
    QVERIFY(waitIdle(*w_));
    QVERIFY(!w_->document()->settings().select_terms);
    QVERIFY(!w_->selectTermsAction()->isChecked());
    w_->selectTermsAction()->trigger();
    QVERIFY(w_->document()->settings().select_terms);
  }

  void table2HasTheSinusoidsColumnsWithTheirUnits() {
    allanite::AnalysisSettings s = w_->document()->settings();
    s.fit.sinusoid = true;
    w_->document()->changeSettings(s, QStringLiteral("test"));
    ResultTable* t = w_->table2(0);
    QStringList headers;
    for (int c = 0; c < t->columnCount(); ++c) headers << t->horizontalHeaderItem(c)->text();
    const int amp = static_cast<int>(headers.indexOf(QRegularExpression(QStringLiteral("^SIN A \\(m/s.*\\)$"))));
    const int freq = static_cast<int>(headers.indexOf(QStringLiteral("SIN f (Hz)")));
    QVERIFY2(amp > 0 && freq == amp + 1, qPrintable(headers.join(QStringLiteral(" | "))));
    QVERIFY(t->horizontalHeaderItem(freq)->toolTip().contains(QStringLiteral("frequency")));
    // A run's cell: a value or its bound, never empty.
    QVERIFY(!t->cellText(0, freq).isEmpty());
    w_->undoAction()->trigger();
    QVERIFY(!w_->document()->settings().fit.sinusoid);
  }

  void theRegionProposalShowsAsBandsAndIsAdoptedAsRegions() {
    QAction* show = w_->proposalsAction();
    QVERIFY(show && !show->isChecked());
    QVERIFY(w_->paneItems(0).proposal_rects.isEmpty());
    QVERIFY(w_->adoptProposalAction()->isEnabled());
    show->trigger();
    // The focus curve's proposal (core proposeRegions over its fitted points), one band per stretch.
    const AxisRecord* focus = w_->document()->axisRecord(w_->document()->focusRun(), w_->document()->focusAxis());
    QVERIFY(focus && focus->has_fit);
    std::vector<double> taus;
    for (const DevPoint& p : focus->curve)
      if (p.tau >= focus->fit_range.tau_min && p.tau <= focus->fit_range.tau_max) taus.push_back(p.tau);
    const std::vector<TermBand> core = proposeRegions(focus->model(), taus);
    QVERIFY(core.size() >= 2);
    const AllanPlotItems& items = w_->paneItems(0);
    QCOMPARE(items.proposal_rects.size(), static_cast<qsizetype>(core.size()));
    for (std::size_t k = 0; k < core.size(); ++k) {
      QVERIFY(items.proposal_labels[static_cast<qsizetype>(k)]->text().startsWith(QString::fromStdString(core[k].term)));
      // Each band holds its points and only those.
      const double lo = items.proposal_rects[static_cast<qsizetype>(k)]->topLeft->coords().x();
      const double hi = items.proposal_rects[static_cast<qsizetype>(k)]->bottomRight->coords().x();
      QVERIFY2(lo <= core[k].tau_lo && hi >= core[k].tau_hi, qPrintable(QStringLiteral("%1: %2–%3").arg(k).arg(lo).arg(hi)));
      if (k > 0) QVERIFY(lo > core[k - 1].tau_hi);
    }

    // Adopt: the power-law terms' bands become the pane's (accelerometers') regions, one undo entry.
    const int undo_before = w_->document()->undoStack()->index();
    w_->adoptProposalAction()->trigger();
    QVERIFY(waitIdle(*w_));
    QCOMPARE(w_->document()->undoStack()->index(), undo_before + 1);
    QVERIFY(!show->isChecked());
    QVERIFY(w_->paneItems(0).proposal_rects.isEmpty());
    const allanite::AnalysisSettings& s = w_->document()->settings();
    QVERIFY(s.scoped_regions.count("accel"));
    QStringList adopted;
    for (const TermBand& b : core) {
      const auto term = parseTerm(b.term);
      if (!term) continue;
      const auto band = bandOf(s, QStringLiteral("accel"), *term);
      QVERIFY2(band.has_value(), b.term.c_str());
      QVERIFY(band->tau_min <= b.tau_lo && band->tau_max >= b.tau_hi);
      adopted << QString::fromStdString(b.term);
    }
    QVERIFY(!adopted.isEmpty());
    // The region editor holds them: the existing region picking edits them.
    for (const QString& t : std::as_const(adopted)) QVERIFY(w_->paneRegions(0)->regions().contains(t));
    // The fits use them.
    const auto term0 = *parseTerm(adopted.front().toStdString());
    const TauRange band0 = *bandOf(s, QStringLiteral("accel"), term0);
    for (const TermRecord& t : w_->document()->axisRecord(0, 0)->terms)
      if (t.term == term0) {
        QVERIFY(t.region.has_value());
        QCOMPARE(t.region->first, band0.tau_min);
      }

    // Drag the first adopted band's upper edge to a longer τ: refits (live, then the job), and the
    // settings take the new edge.
    QCustomPlot* plot = w_->panePlot(0);
    w_->setRegionTerm(adopted.front());
    const double new_hi = band0.tau_max * 1.6;
    drag(plot, atTau(plot, band0.tau_max), atTau(plot, new_hi));
    QVERIFY(waitIdle(*w_));
    w_->setRegionTerm(QString());
    const TauRange moved = *bandOf(w_->document()->settings(), QStringLiteral("accel"), term0);
    QCOMPARE(moved.tau_min, band0.tau_min);
    QVERIFY2(std::abs(std::log(moved.tau_max / new_hi)) < 0.05, qPrintable(QString::number(moved.tau_max)));
    w_->undoAction()->trigger();
    w_->undoAction()->trigger();
    QVERIFY(w_->document()->settings().scoped_regions.empty());
  }

  void cancellingTheCommittedRefitKeepsTheResultsOfTheSettings() {
    const double n_before = coefficientOf(*w_, 0, 0, Term::N);
    const allanite::AnalysisSettings before = w_->document()->settings();
    QCustomPlot* plot = w_->panePlot(0);
    w_->setRegionTerm(QStringLiteral("N"));
    QSignalSpy cancelled(w_->jobs(), &JobRunner::cancelled);
    drag(plot, atTau(plot, 0.05), atTau(plot, 2.0));
    w_->setRegionTerm(QString());
    // The drag refitted live; the release started the full fit as a job, which is cancelled.
    QVERIFY(w_->jobs()->isBusy());
    QVERIFY(coefficientOf(*w_, 0, 0, Term::N) != n_before);
    w_->jobs()->cancel();
    QVERIFY(waitIdle(*w_));
    QCOMPARE(cancelled.count(), 1);
    QVERIFY(w_->document()->settings() == before);
    QCOMPARE(coefficientOf(*w_, 0, 0, Term::N), n_before);  // the live fit's numbers are gone
    QVERIFY(w_->paneRegions(0)->regions().isEmpty());
  }

 private:
  QTemporaryDir dir_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestModelTermsUi)
#include "test_model_terms_ui.moc"

// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/number_format.hpp"
#include "main_window.hpp"

#include <qcustomplot.h>

#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QResizeEvent>
#include <QSplitter>
#include <QSettings>
#include <QStatusBar>
#include <QStyle>
#include <QTabWidget>
#include <QTableWidgetItem>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "allanite/bias.hpp"
#include "allanite/demo.hpp"
#include "allanite/multirun.hpp"
#include "appearance/language.hpp"
#include "appearance/theme.hpp"
#include "dialogs/import_dialog.hpp"
#include "dialogs/settings_dialog.hpp"
#include "export/export_controller.hpp"
#include "jobs/job_runner.hpp"
#include "model/analysis_document.hpp"
#include "model/curve_groups.hpp"
#include "model/plot_content.hpp"
#include "model/region_proposal.hpp"
#include "model/model_summary.hpp"
#include "model/settings_keys.hpp"
#include "model/table2_columns.hpp"
#include "model/unit_choice.hpp"
#include "plot/region_editor.hpp"
#include "plot/slope_guides.hpp"
#include "plot/time_series_view.hpp"
#include "widgets/bias_panel.hpp"
#include "widgets/data_panel.hpp"
#include "widgets/job_status_widget.hpp"
#include "widgets/region_panel.hpp"
#include "widgets/result_table.hpp"

namespace allanite::ui {
namespace {

constexpr int kMaxRecent = 8;
const char* const kTerms[] = {"Q", "N", "B", "K", "R"};

QString termTooltip(int term) {
  switch (term) {
    case 0: return MainWindow::tr("Q — quantization noise: σ falls with slope −1 (σ² = 3Q²/τ²)");
    case 1: return MainWindow::tr("N — velocity/angle random walk (white rate noise): slope −½ (σ² = N²/τ); read at τ = 1 s");
    case 2: return MainWindow::tr("B — bias instability (flicker noise): flat part, slope 0 (σ² = (2 ln2/π)·B²)");
    case 3: return MainWindow::tr("K — acceleration/rate random walk: slope +½ (σ² = K²τ/3); read at τ = 3 s");
    case 4: return MainWindow::tr("R — rate ramp (drift): slope +1 (σ² = R²τ²/2)");
    default: return {};
  }
}

QString qs(const std::string& s) { return QString::fromStdString(s); }

QString withSigma(double value, double sigma) {
  QString t = formatValue(value, 5);
  if (sigma > 0.0) t += QStringLiteral(" ± ") + formatValue(sigma, 2);
  return t;
}

// A fitted term in display units (× per_si); a term the data do not determine shows its bound.
QString coefficientText(const TermRecord* c, double per_si) {
  if (!c) return {};
  if (!c->determined)
    return std::isfinite(c->upper_bound) ? MainWindow::tr("< %1 (n.i.)").arg(formatValue(c->upper_bound * per_si, 3))
                                         : MainWindow::tr("n.i.");
  return withSigma(c->coefficient.value * per_si, c->sigma * per_si);
}

const TermRecord* termOf(const AxisRecord& a, int t) {
  for (const TermRecord& tr : a.terms)
    if (termIndex(tr.term) == t) return &tr;
  return nullptr;
}

const ParamRecord* paramOf(const AxisRecord& a, std::string_view name) {
  for (const ParamRecord& p : a.params)
    if (p.name == name) return &p;
  return nullptr;
}

// A Gauss-Markov parameter in display units; one the data do not determine shows its bound.
QString paramText(const ParamRecord& p, double per_si) {
  if (!p.determined)
    return std::isfinite(p.upper_bound) ? MainWindow::tr("< %1 (n.i.)").arg(formatValue(p.upper_bound * per_si, 3))
                                        : MainWindow::tr("n.i.");
  return withSigma(p.value.value * per_si, p.sigma * per_si);
}

// The chosen term set and whether it describes the curve: "N,B,K" or "N,B — not adequate".
QString modelCell(const AxisRecord& a) {
  const QString terms = QString::fromStdString(a.model_terms);
  return a.fit_quality.adequate ? terms : MainWindow::tr("%1 — not adequate").arg(terms);
}

// Adequacy, misfit bands and fit range of one fit, for a tooltip.
QString modelTooltip(const AxisRecord& a) {
  const FitQuality& q = a.fit_quality;
  QStringList lines;
  lines << (q.adequate ? MainWindow::tr("The model describes the curve: χ²/dof %1, p = %2, %3 % of the points inside its 95 % band")
                       : MainWindow::tr("The model does not describe the curve: χ²/dof %1, p = %2, %3 % of the points inside its 95 % band; σ inflated by √(χ²/dof)"))
               .arg(formatValue(q.reduced_chi2, 3), formatValue(q.p_value, 2), formatValue(100.0 * q.fraction_inside, 3));
  if (!q.misfit_bands.empty()) {
    QStringList bands;
    for (const TauRange& b : q.misfit_bands)
      bands << MainWindow::tr("%1–%2 s").arg(formatValue(b.tau_min, 3), formatValue(b.tau_max, 3));
    lines << MainWindow::tr("Misfit at τ: %1").arg(bands.join(QStringLiteral(", ")));
  }
  lines << MainWindow::tr("Fit range τ ≥ %1 s: %2").arg(formatValue(a.fit_range.tau_min, 3), QString::fromStdString(a.fit_range.reason));
  if (a.fit_fallback) lines << MainWindow::tr("Refitted with the paper's relative weights: the GLS fit left the data");
  if (!a.model_selection.empty()) lines << MainWindow::tr("Model selection: %1").arg(qs(a.model_selection));
  return lines.join(QLatin1Char('\n'));
}

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      doc_(new AnalysisDocument(this)),
      jobs_(new JobRunner(this)),
      language_(new LanguageManager(this)) {
  setObjectName(QStringLiteral("MainWindow"));
  setAcceptDrops(true);

  central_tabs_ = new QTabWidget(this);
  // One pane per quantity (angular rate, acceleration, ...): curves of different units never share an axis.
  pane_area_ = new QSplitter(Qt::Horizontal, central_tabs_);
  pane_area_->setObjectName(QStringLiteral("allanPanes"));
  pane_area_->setChildrenCollapsible(false);
  ts_view_ = new TimeSeriesView(central_tabs_);
  central_tabs_->addTab(pane_area_, QString());
  central_tabs_->addTab(ts_view_, QString());
  setCentralWidget(central_tabs_);

  createActions();
  setPaneCount(1);
  createMenus();
  createToolBar();
  createDocks();

  error_prompt_ = [this](const QString& title, const QString& text) { QMessageBox::warning(this, title, text); };
  import_prompt_ = [](ImportDialog& dialog) { return dialog.exec() == QDialog::Accepted; };
  open_prompt_ = [this](const QStringList& paths) {
    QMessageBox box(QMessageBox::Question, tr("Open logs"),
                    tr("A session with %n run(s) is open. Add the %1 file(s) as runs, or replace the session?", nullptr,
                       doc_->runCount())
                        .arg(paths.size()),
                    QMessageBox::NoButton, this);
    QPushButton* add = box.addButton(tr("Add as runs"), QMessageBox::AcceptRole);
    QPushButton* replace = box.addButton(tr("Replace"), QMessageBox::DestructiveRole);
    box.addButton(QMessageBox::Cancel);
    box.exec();
    if (box.clickedButton() == add) return OpenChoice::AddRuns;
    if (box.clickedButton() == replace) return OpenChoice::Replace;
    return OpenChoice::Cancel;
  };
  job_status_ = new JobStatusWidget(jobs_, this);
  readout_ = new QLabel(this);
  readout_->setMinimumWidth(360);
  fit_status_ = new QLabel(this);
  statusBar()->addWidget(readout_);
  statusBar()->addWidget(fit_status_, 1);
  static_button_ = new QPushButton(this);
  static_button_->setObjectName(QStringLiteral("staticOnlyButton"));
  static_button_->setVisible(false);
  connect(static_button_, &QPushButton::clicked, act_static_only_, &QAction::trigger);
  statusBar()->addPermanentWidget(static_button_);
  statusBar()->addPermanentWidget(job_status_);

  connect(doc_, &AnalysisDocument::resultsChanged, this, [this](bool live) {
    showFitStatus();
    refreshTables();
    if (live) refreshPlot(false);
  });
  connect(doc_, &AnalysisDocument::curvesChanged, this, [this]() {
    session_redraw_pending_ = false;
    refreshPlot(true);
    // Each pane's guides anchor on its group's first curve of the first run (new data: new anchors).
    for (int i = 0; i < panes_.size(); ++i) {
      const QVector<int> axes = paneAxes(i);
      const auto* c = axes.isEmpty() ? nullptr : doc_->curve(0, axes.front());
      QVector<double> t, d;
      if (c)
        for (const DevPoint& p : *c) {
          t.push_back(p.tau);
          d.push_back(p.dev);
        }
      panes_[i].guides->anchorToCurve(t, d);
      panes_[i].guides->setSnapCurve(t, d);
      // Read-offs in the pane's SI unit, as Table 2's headers (N in rad/s·√s, ...).
      std::array<QString, SlopeGuides::kCount> units;
      if (const std::string si = i < doc_->groups().size() ? doc_->groups()[i].unit.toStdString() : std::string(); !si.empty())
        for (int k = 0; k < SlopeGuides::kCount; ++k) units[k] = displayUnitFor(si, quantityOf(static_cast<Term>(k)), false).label;
      panes_[i].guides->setTermUnits(units);
    }
    syncToolbar();
  });
  connect(doc_, &AnalysisDocument::sessionChanged, this, [this]() {
    session_redraw_pending_ = true;  // its curvesChanged follows (AnalysisDocument::setSession)
    setPaneCount(std::max<int>(1, static_cast<int>(doc_->groups().size())));
    const Session* s = doc_->session();
    ts_view_->setRun(s && !s->runs.empty() ? &s->runs.front() : nullptr, 0, doc_->envelopes(0));
    setWindowTitle(tr("%1 — Allanite").arg(doc_->sourceName()));
    // The motion check found the sensor moving: offer the longest static stretch, in plain sight.
    act_static_only_->setEnabled(motionUncut());
    static_button_->setVisible(motionUncut());
  });
  connect(doc_, &AnalysisDocument::settingsChanged, this, [this](const AnalysisSettings&) {
    if (!session_redraw_pending_) refreshPlot(false);
    syncToolbar();
  });
  connect(doc_, &AnalysisDocument::visibilityChanged, this, [this]() {
    // Guides snap to the focus run × axis (the one whose components are drawn) in its own pane.
    const int pane = doc_->groupOfAxis(doc_->focusAxis());
    if (const auto* c = doc_->curve(doc_->focusRun(), doc_->focusAxis()); c && pane >= 0 && pane < panes_.size()) {
      QVector<double> t, d;
      for (const DevPoint& p : *c) {
        t.push_back(p.tau);
        d.push_back(p.dev);
      }
      panes_[pane].guides->setSnapCurve(t, d);
    }
    refreshPlot(false);
  });
  connect(data_panel_, &DataPanel::runActivated, this, [this](int run) {
    const Session* s = doc_->session();
    if (s && run >= 0 && run < static_cast<int>(s->runs.size())) ts_view_->setRun(&s->runs[run], run, doc_->envelopes(run));
  });
  connect(jobs_, &JobRunner::failed, this, [this](const QString& title, const Error& error) {
    // Error::toString() keeps the file and line ("path:line:column: message"); the code says what kind.
    const QString message = qs(error.toString());
    last_error_ = error;
    statusBar()->showMessage(tr("%1 failed (%2): %3").arg(title, errorCodeLabel(error.code), message), 10000);
    if (isVisible() && !qEnvironmentVariableIsSet("ALLANITE_NO_DIALOGS") && error_prompt_)
      error_prompt_(title, tr("%1\n\n(error: %2)").arg(message, errorCodeLabel(error.code)));
  });
  // A committed refit that did not land: the results of the settings come back (a live drag
  // overwrote them).
  const auto endCommit = [this]() {
    if (!commit_running_) return;
    commit_running_ = false;
    doc_->restoreCommittedResults();
    refreshPlot(false);
  };
  connect(jobs_, &JobRunner::failed, this, endCommit);
  connect(jobs_, &JobRunner::cancelled, this, [this, endCommit](const QString& title) {
    endCommit();
    statusBar()->showMessage(tr("%1 cancelled; the previous results are kept").arg(title), 6000);
    syncToolbar();
  });
  connect(jobs_, &JobRunner::busyChanged, this, [this](bool busy) {
    act_demo_->setEnabled(!busy);
    act_open_->setEnabled(!busy);
    act_static_only_->setEnabled(!busy && motionUncut());
    if (export_controller_) export_controller_->setBusy(busy);
  });
  connect(doc_->undoStack(), &QUndoStack::canUndoChanged, act_undo_, &QAction::setEnabled);
  connect(doc_->undoStack(), &QUndoStack::canRedoChanged, act_redo_, &QAction::setEnabled);

  bias_panel_->setCalculator([this](int row, double eps) -> QString {
    // Rows run over runs × axes; ε is in the row's display unit.
    const int axes = doc_->axisCount();
    if (axes == 0) return {};
    const int r = row / axes, a = row % axes;
    const AxisRecord* f = doc_->axisRecord(r, a);
    if (!f || !f->has_fit) return tr("no fit");
    const UnitChoice unit = displayUnitFor(doc_->session()->runs[r].axes[a].unit, Quantity::Rate,
                                           act_units_ && act_units_->isChecked());
    auto t = averagingTimeFor(f->model(), eps / unit.per_si);
    if (!t) return qs(t.error().message);
    if (!t->reachable)
      return tr("unreachable: the floor is σ_min = %1 %2").arg(formatValue(t->floor_sigma * unit.per_si, 4), unit.label);
    return tr("average for τ ≥ %1 s").arg(formatValue(t->tau, 4));
  });

  connect(bias_panel_, &BiasPanel::monteCarloRequested, this, &MainWindow::runMonteCarlo);
  // Reports, data exports and projects (ui/export) hang off the File menu.
  export_controller_ = new ExportController(doc_, file_menu_, this);
  export_controller_->setLoader({[this](const AnalysisSettings& settings) { loadDemo(settings); },
                                 [this](const QStringList& paths, const ImportOptions& options, const AnalysisSettings& settings) {
                                   openFiles(paths, options, settings);
                                 }});
  // The report's file is written by a job; never at the cost of a running one (it would be cancelled).
  export_controller_->setJobStarter([this](const QString& title, JobWork work) {
    if (jobs_->isBusy()) return false;
    jobs_->start(title, std::move(work));
    return true;
  });

  retranslate();
  readSettings();
  styleToolBars();
}

MainWindow::~MainWindow() = default;

ResultTable* MainWindow::table2(int axis) const {
  return axis >= 0 && axis < table2_.size() ? table2_[axis] : nullptr;
}

int MainWindow::table2Count() const { return static_cast<int>(table2_.size()); }

QVector<int> MainWindow::paneAxes(int pane) const {
  const auto& groups = doc_->groups();
  return pane >= 0 && pane < groups.size() ? groups[pane].axes : QVector<int>{};
}

void MainWindow::setPaneCount(int count) {
  while (panes_.size() > count) {
    Pane p = panes_.takeLast();
    delete p.guides;
    delete p.regions;
    delete p.plot;
  }
  while (panes_.size() < count) addPane();
}

void MainWindow::addPane() {
  Pane p;
  const int index = static_cast<int>(panes_.size());
  p.plot = new QCustomPlot(pane_area_);
  p.plot->setObjectName(index == 0 ? QStringLiteral("allanPlot") : QStringLiteral("allanPlot%1").arg(index + 1));
  p.plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom | QCP::iSelectLegend);
  setupLogAxes(p.plot);
  p.plot->xAxis->setRange(1e-2, 1e4);
  p.plot->yAxis->setRange(1e-5, 1e-2);
  p.guides = new SlopeGuides(p.plot, this);
  p.guides->setShown(act_guides_ && act_guides_->isChecked());
  p.regions = new RegionEditor(p.plot, this);
  p.regions->setActiveTerm(region_term_);
  p.plot->setInteraction(QCP::iRangeDrag, region_term_.isEmpty());
  // A band drawn on a pane belongs to the pane's quantity ("N"), or to one of its axes ("N@gx").
  connect(p.regions, &RegionEditor::regionEdited, this, [this, index](const QString& key, double lo, double hi) {
    if (const auto band = parseBandKey(key)) doc_->refitLive(doc_->bandScope(index, *band), band->term, lo, hi);
  });
  connect(p.regions, &RegionEditor::regionCommitted, this,
          [this, index](const QString& key, double lo, double hi, double, double) {
            const auto band = parseBandKey(key);
            if (!band) return;
            AnalysisSettings s = doc_->settings();
            setBand(s, doc_->bandScope(index, *band), band->term, TauRange{lo, hi});
            commitRefit(s, tr("Set %1 region").arg(termText(band->term)));
          });
  QCustomPlot* plot = p.plot;
  connect(plot, &QCustomPlot::mouseMove, this, [this, plot](QMouseEvent* e) { updateReadout(plot, e); });
  // A legend click hides (or shows) the run × axis: its curve, CIs, fit, components and τ_opt marker.
  // With many curves the grid legend's cell does the same, and a run's or an axis's header hides
  // (or, when all are hidden, shows) its row or column.
  connect(plot, &QCustomPlot::legendClick, this, [this, plot](QCPLegend*, QCPAbstractLegendItem* item, QMouseEvent*) {
    for (const Pane& pane : std::as_const(panes_)) {
      if (pane.plot != plot) continue;
      if (const auto cells = pane.items.legend_curves.find(item); cells != pane.items.legend_curves.end()) {
        QVector<QPair<int, int>> curves;
        bool any_shown = false;
        for (int k : cells.value()) {
          if (k < 0 || k >= pane.curve_keys.size()) continue;
          curves.push_back({pane.curve_keys[k].first, pane.curve_keys[k].second});
          any_shown = any_shown || doc_->isShown(curves.back().first, curves.back().second);
        }
        QMetaObject::invokeMethod(this, [this, curves, any_shown]() { doc_->setShown(curves, !any_shown); }, Qt::QueuedConnection);
        return;
      }
      auto* pli = qobject_cast<QCPPlottableLegendItem*>(item);
      if (!pli) return;
      const int k = static_cast<int>(pane.items.curve_graphs.indexOf(qobject_cast<QCPGraph*>(pli->plottable())));
      if (k < 0 || k >= pane.curve_keys.size()) return;
      const auto [run, axis] = pane.curve_keys[k];
      // Queued: the refresh deletes the legend item QCustomPlot is still handling.
      QMetaObject::invokeMethod(this, [this, run, axis]() { doc_->setShown(run, axis, !doc_->isShown(run, axis)); },
                                Qt::QueuedConnection);
      return;
    }
  });
  pane_area_->addWidget(p.plot);
  panes_.push_back(p);
}

void MainWindow::createActions() {
  act_open_ = new QAction(this);
  act_open_->setShortcut(QKeySequence::Open);
  connect(act_open_, &QAction::triggered, this, &MainWindow::openDialog);
  act_demo_ = new QAction(this);
  act_demo_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_D));
  connect(act_demo_, &QAction::triggered, this, [this]() { loadDemo(); });
  act_export_ = new QAction(this);
  act_export_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  connect(act_export_, &QAction::triggered, this, &MainWindow::exportDialog);
  act_quit_ = new QAction(this);
  act_quit_->setShortcut(QKeySequence::Quit);
  connect(act_quit_, &QAction::triggered, this, &QWidget::close);
  act_undo_ = doc_->undoStack()->createUndoAction(this);
  act_undo_->setShortcut(QKeySequence::Undo);
  act_redo_ = doc_->undoStack()->createRedoAction(this);
  act_redo_->setShortcut(QKeySequence::Redo);
  act_copy_ = new QAction(this);
  act_copy_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_C));
  connect(act_copy_, &QAction::triggered, this, [this]() {
    if (results_tabs_->currentWidget() == bias_panel_) bias_panel_->table()->copyToClipboard();
    else if (auto* t = table2(table2_tabs_->currentIndex())) t->copyToClipboard();
  });
  act_guides_ = new QAction(this);
  act_guides_->setCheckable(true);
  act_guides_->setShortcut(QKeySequence(Qt::Key_G));
  connect(act_guides_, &QAction::toggled, this, [this](bool on) {
    for (const Pane& p : std::as_const(panes_)) p.guides->setShown(on);
  });
  act_components_ = new QAction(this);
  act_components_->setCheckable(true);
  act_components_->setChecked(true);
  act_components_->setShortcut(QKeySequence(Qt::Key_C));
  connect(act_components_, &QAction::toggled, this, [this]() { refreshPlot(false); });
  act_fit_ = new QAction(this);
  act_fit_->setCheckable(true);
  act_fit_->setChecked(true);
  act_fit_->setShortcut(QKeySequence(Qt::Key_F));
  connect(act_fit_, &QAction::toggled, this, [this]() { refreshPlot(false); });
  act_weighted_ = new QAction(this);
  act_weighted_->setCheckable(true);
  connect(act_weighted_, &QAction::toggled, this, [this](bool on) {
    AnalysisSettings s = doc_->settings();
    s.fit.method = on ? FitMethod::Weighted : FitMethod::Paper;
    doc_->changeSettings(s, on ? tr("Weighted fit") : tr("Paper's fit"));
  });
  act_robust_ = new QAction(this);
  act_robust_->setCheckable(true);
  connect(act_robust_, &QAction::toggled, this, [this](bool on) {
    AnalysisSettings s = doc_->settings();
    s.robust = on;
    startRecompute(s);
  });
  act_classic_ = new QAction(this);
  act_classic_->setCheckable(true);
  act_classic_->setChecked(doc_->showClassic());
  connect(act_classic_, &QAction::toggled, doc_, &AnalysisDocument::setShowClassic);
  act_static_only_ = new QAction(this);
  act_static_only_->setEnabled(false);
  connect(act_static_only_, &QAction::triggered, this, &MainWindow::analyseStaticOnly);
  act_units_ = new QAction(this);
  act_units_->setCheckable(true);
  act_units_->setShortcut(QKeySequence(Qt::Key_U));
  connect(act_units_, &QAction::toggled, this, [this](bool on) {
    QSettings().setValue(settings_key::kUnits, on ? settings_key::kUnitsDatasheet : settings_key::kUnitsSi);
    refreshTables();
  });
  act_reset_zoom_ = new QAction(this);
  act_reset_zoom_->setShortcut(QKeySequence(Qt::Key_Home));
  connect(act_reset_zoom_, &QAction::triggered, this, [this]() { refreshPlot(true); });
  act_about_ = new QAction(this);
  connect(act_about_, &QAction::triggered, this, &MainWindow::showAbout);
  act_settings_ = new QAction(this);
  act_settings_->setShortcut(QKeySequence::Preferences);
  act_settings_->setMenuRole(QAction::PreferencesRole);
  connect(act_settings_, &QAction::triggered, this, [this]() {
    SettingsDialog dialog(SettingsDialog::load(), this);
    if (dialog.exec() == QDialog::Accepted) applyPreferences(dialog.values());
  });
  act_about_qt_ = new QAction(this);
  connect(act_about_qt_, &QAction::triggered, qApp, &QApplication::aboutQt);

  region_group_ = new QActionGroup(this);
  region_group_->setExclusive(true);
  for (int i = 0; i <= 5; ++i) {
    auto* a = new QAction(this);
    a->setCheckable(true);
    a->setShortcut(QKeySequence(Qt::ALT | static_cast<Qt::Key>(Qt::Key_0 + i)));
    region_group_->addAction(a);
    region_actions_.push_back(a);
    const QString term = i == 0 ? QString() : QString::fromLatin1(kTerms[i - 1]);
    connect(a, &QAction::triggered, this, [this, term]() { setRegionTerm(term); });
  }
  region_actions_.front()->setChecked(true);
  for (int i = 0; i < 5; ++i) {
    auto* a = new QAction(QString::fromLatin1(kTerms[i]), this);
    a->setCheckable(true);
    a->setChecked(doc_->settings().fit.terms[static_cast<std::size_t>(i)]);
    connect(a, &QAction::toggled, this, [this, i](bool on) {
      AnalysisSettings s = doc_->settings();
      s.fit.terms[static_cast<std::size_t>(i)] = on;
      if (!on) removeTermBands(s, static_cast<Term>(i));  // a band of a term not fitted is invalid
      doc_->changeSettings(s, on ? tr("Fit %1").arg(QString::fromLatin1(kTerms[i]))
                                 : tr("Do not fit %1").arg(QString::fromLatin1(kTerms[i])));
    });
    term_actions_.push_back(a);
  }
  act_proposals_ = new QAction(this);
  act_proposals_->setCheckable(true);
  act_proposals_->setShortcut(QKeySequence(Qt::Key_P));
  connect(act_proposals_, &QAction::toggled, this, [this]() { refreshPlot(false); });
  act_adopt_proposal_ = new QAction(this);
  act_adopt_proposal_->setEnabled(false);
  connect(act_adopt_proposal_, &QAction::triggered, this, &MainWindow::adoptProposedRegions);
  act_select_terms_ = new QAction(this);
  act_select_terms_->setCheckable(true);
  act_select_terms_->setChecked(doc_->settings().select_terms);
  connect(act_select_terms_, &QAction::toggled, this, [this](bool on) {
    AnalysisSettings s = doc_->settings();
    s.select_terms = on;
    doc_->changeSettings(s, on ? tr("Select terms automatically") : tr("Fit the ticked terms only"));
  });
}

void MainWindow::createMenus() {
  file_menu_ = menuBar()->addMenu(QString());
  file_menu_->addAction(act_open_);
  recent_menu_ = file_menu_->addMenu(QString());
  file_menu_->addAction(act_demo_);
  file_menu_->addSeparator();
  file_menu_->addAction(act_export_);
  file_menu_->addSeparator();
  file_menu_->addAction(act_quit_);

  edit_menu_ = menuBar()->addMenu(QString());
  edit_menu_->addAction(act_undo_);
  edit_menu_->addAction(act_redo_);
  edit_menu_->addSeparator();
  edit_menu_->addAction(act_copy_);
  edit_menu_->addSeparator();
  edit_menu_->addAction(act_settings_);

  view_menu_ = menuBar()->addMenu(QString());
  view_menu_->addAction(act_fit_);
  view_menu_->addAction(act_components_);
  view_menu_->addAction(act_proposals_);
  view_menu_->addAction(act_guides_);
  view_menu_->addAction(act_classic_);
  view_menu_->addAction(act_reset_zoom_);
  view_menu_->addAction(act_units_);
  view_menu_->addSeparator();
  theme_menu_ = view_menu_->addMenu(QString());
  theme_group_ = new QActionGroup(this);
  for (int i = 0; i < 3; ++i) {
    auto* a = theme_menu_->addAction(QString());
    a->setCheckable(true);
    a->setData(i);
    theme_group_->addAction(a);
    connect(a, &QAction::triggered, this, [this, i]() { setThemeChoice(i); });
  }
  language_menu_ = view_menu_->addMenu(QString());
  language_group_ = new QActionGroup(this);
  for (const QString& code : QStringList{QStringLiteral("system"), QStringLiteral("en"), QStringLiteral("uk")}) {
    auto* a = language_menu_->addAction(QString());
    a->setCheckable(true);
    a->setData(code);
    language_group_->addAction(a);
    connect(a, &QAction::triggered, this, [this, code]() {
      setLanguage(code);
      QSettings().setValue(settings_key::kLanguage, code);
    });
  }

  analysis_menu_ = menuBar()->addMenu(QString());
  for (QAction* a : std::as_const(term_actions_)) analysis_menu_->addAction(a);
  analysis_menu_->addAction(act_select_terms_);
  analysis_menu_->addSeparator();
  analysis_menu_->addAction(act_weighted_);
  analysis_menu_->addAction(act_robust_);
  analysis_menu_->addAction(act_static_only_);
  analysis_menu_->addSeparator();
  for (QAction* a : std::as_const(region_actions_)) analysis_menu_->addAction(a);
  analysis_menu_->addAction(act_adopt_proposal_);

  help_menu_ = menuBar()->addMenu(QString());
  help_menu_->addAction(act_about_);
  help_menu_->addAction(act_about_qt_);
}

void MainWindow::createToolBar() {
  toolbar_ = addToolBar(QString());
  toolbar_->setObjectName(QStringLiteral("mainToolBar"));
  toolbar_->addAction(act_open_);
  toolbar_->addAction(act_demo_);
  toolbar_->addAction(act_export_);
  toolbar_->addSeparator();
  stat_box_ = new QComboBox(toolbar_);
  for (Statistic s : kAllStatistics) stat_box_->addItem(statisticShortName(s), static_cast<int>(s));
  grid_box_ = new QComboBox(toolbar_);
  for (int i = 0; i < 4; ++i) grid_box_->addItem(QString(), i);  // TauGridKind order
  ci_box_ = new QComboBox(toolbar_);
  // Always some level: the weighted fit needs each point's edf ("Hide CIs" only hides them).
  for (double level : {0.683, 0.90, 0.95, 0.99}) ci_box_->addItem(QString(), level);
  ci_style_box_ = new QComboBox(toolbar_);
  for (int i = 0; i < 3; ++i) ci_style_box_->addItem(QString(), i);
  ci_style_box_->setCurrentIndex(1);
  // Each as wide as its longest item in the current language (QComboBox's default sizes once, at
  // the first show, so a language switch cut "Багато τ (~20 на декаду)" short).
  for (QComboBox* box : {stat_box_, grid_box_, ci_box_, ci_style_box_}) box->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  toolbar_->addWidget(stat_box_);
  toolbar_->addWidget(grid_box_);
  toolbar_->addWidget(ci_box_);
  toolbar_->addWidget(ci_style_box_);
  // The plot tools are a toolbar of their own, so that they wrap onto a second row when the
  // window (or a longer language) leaves no room beside the first (fitToolBars).
  plot_toolbar_ = addToolBar(QString());
  plot_toolbar_->setObjectName(QStringLiteral("plotToolBar"));
  plot_toolbar_->addAction(act_fit_);
  plot_toolbar_->addAction(act_components_);
  plot_toolbar_->addAction(act_guides_);
  plot_toolbar_->addSeparator();
  region_label_ = new QLabel(plot_toolbar_);
  plot_toolbar_->addWidget(region_label_);
  for (QAction* a : std::as_const(region_actions_)) plot_toolbar_->addAction(a);
  plot_toolbar_->addAction(act_proposals_);
  plot_toolbar_->addAction(act_adopt_proposal_);
  plot_toolbar_->addSeparator();
  plot_toolbar_->addAction(act_reset_zoom_);
  connect(stat_box_, &QComboBox::activated, this,
          [this](int) { setStatistic(static_cast<Statistic>(stat_box_->currentData().toInt())); });
  connect(grid_box_, &QComboBox::activated, this,
          [this](int) { setTauGrid(static_cast<TauGridKind>(grid_box_->currentData().toInt())); });
  connect(ci_box_, &QComboBox::activated, this, [this](int) { setCiLevel(ci_box_->currentData().toDouble()); });
  connect(ci_style_box_, &QComboBox::activated, this, [this](int) { refreshPlot(false); });
}

void MainWindow::createDocks() {
  data_panel_ = new DataPanel(doc_, this);
  data_dock_ = new QDockWidget(this);
  data_dock_->setObjectName(QStringLiteral("dataDock"));
  data_dock_->setWidget(data_panel_);
  addDockWidget(Qt::LeftDockWidgetArea, data_dock_);

  results_tabs_ = new QTabWidget(this);
  // Table 2's page: what the models are made of (requested terms, selection, chosen sets) above
  // one tab per axis.
  auto* table2_page = new QWidget(results_tabs_);
  auto* table2_layout = new QVBoxLayout(table2_page);
  table2_layout->setContentsMargins(0, 2, 0, 0);
  table2_layout->setSpacing(2);
  model_info_ = new QLabel(table2_page);
  model_info_->setObjectName(QStringLiteral("modelInfo"));
  model_info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  table2_tabs_ = new QTabWidget(table2_page);
  table2_tabs_->setTabPosition(QTabWidget::West);
  table2_layout->addWidget(model_info_);
  table2_layout->addWidget(table2_tabs_, 1);
  bias_panel_ = new BiasPanel(results_tabs_);
  region_panel_ = new RegionPanel(doc_, results_tabs_);
  results_tabs_->addTab(table2_page, QString());
  results_tabs_->addTab(bias_panel_, QString());
  results_tabs_->addTab(region_panel_, QString());
  import_log_ = new QPlainTextEdit(results_tabs_);
  import_log_->setReadOnly(true);
  results_tabs_->addTab(import_log_, QString());
  results_dock_ = new QDockWidget(this);
  results_dock_->setObjectName(QStringLiteral("resultsDock"));
  results_dock_->setWidget(results_tabs_);
  addDockWidget(Qt::BottomDockWidgetArea, results_dock_);
  view_menu_->addSeparator();
  view_menu_->addAction(data_dock_->toggleViewAction());
  view_menu_->addAction(results_dock_->toggleViewAction());
  resizeDocks({results_dock_}, {260}, Qt::Vertical);
  resizeDocks({data_dock_}, {260}, Qt::Horizontal);
}

void MainWindow::retranslate() {
  if (doc_->session()) setWindowTitle(tr("%1 — Allanite").arg(doc_->sourceName()));
  else setWindowTitle(tr("Allanite"));
  central_tabs_->setTabText(0, tr("Allan deviation"));
  central_tabs_->setTabText(1, tr("Time series"));
  act_open_->setText(tr("&Open logs…"));
  act_open_->setToolTip(tr("Open one or more sensor logs; each file becomes a run (Ctrl+O)"));
  act_demo_->setText(tr("Open &demo session"));
  act_demo_->setToolTip(tr("Three simulated 3-hour runs of a 3-axis MEMS accelerometer (Ctrl+D)"));
  act_export_->setText(tr("&Export plot…"));
  act_export_->setToolTip(tr("Save the Allan plot as PNG, SVG or PDF (Ctrl+E)"));
  act_quit_->setText(tr("&Quit"));
  act_copy_->setText(tr("&Copy table"));
  act_copy_->setToolTip(tr("Copy the visible results table as TSV and HTML (Ctrl+Shift+C)"));
  act_classic_->setText(tr("Show &classic curve beside robust"));
  act_classic_->setToolTip(tr("With robust curves, draw the classic curve lighter behind each robust one (never fitted)"));
  act_guides_->setText(tr("Slope &guides"));
  act_guides_->setToolTip(tr("Show the −1, −½, 0, +½, +1 slope lines with their IEEE read-offs; drag a line to move it (G)"));
  act_components_->setText(tr("Model &components"));
  act_components_->setToolTip(tr("Draw each noise term of the selected run's fit as a dashed line (C)"));
  act_fit_->setText(tr("&Fitted model"));
  act_fit_->setToolTip(tr("Draw the fitted noise model over each curve (F)"));
  act_weighted_->setText(tr("&Weighted fit (GLS)"));
  act_weighted_->setToolTip(tr("Weights from each point's confidence interval instead of the paper's iterative least squares"));
  act_robust_->setText(tr("&Robust Allan variance"));
  act_robust_->setToolTip(tr("ADEV/OADEV by a robust M-estimator that resists spikes and heavy tails, with its own intervals; the fit uses it"));
  act_units_->setText(tr("&Datasheet units"));
  act_units_->setToolTip(tr("Show the tables in datasheet units (µg/√Hz, °/√h, ...) instead of SI (U)"));
  act_reset_zoom_->setText(tr("&Reset zoom"));
  act_reset_zoom_->setToolTip(tr("Fit the axes to the data (Home)"));
  act_proposals_->setText(tr("&Proposed regions"));
  act_proposals_->setIconText(tr("Proposed"));
  act_proposals_->setToolTip(tr("Show where each fitted term dominates the selected run's model as dotted bands: a "
                                "proposal for the weighting regions (P)"));
  act_adopt_proposal_->setText(tr("A&dopt proposed regions"));
  act_adopt_proposal_->setIconText(tr("Adopt"));
  act_adopt_proposal_->setToolTip(tr("Take the proposed bands of Q…R as each pane's weighting regions (with the model's "
                                     "terms) and refit; then drag their edges with a region tool"));
  act_select_terms_->setText(tr("&Select terms automatically"));
  act_select_terms_->setToolTip(tr("Start from the ticked terms and add Q, R, a Gauss–Markov term or a sinusoid where the "
                                   "data ask for them (the lowest BIC among the adequate sets; weighted fit without "
                                   "regions only); off: fit exactly the ticked terms"));
  act_static_only_->setText(tr("Analyse &static segment only"));
  act_static_only_->setToolTip(tr("The motion check found the sensor moving: import the files again with each run cut "
                                  "to its longest static stretch"));
  static_button_->setText(tr("Analyse static segment only"));
  static_button_->setToolTip(act_static_only_->toolTip());
  act_about_->setText(tr("&About Allanite"));
  act_settings_->setText(tr("&Preferences…"));
  act_about_qt_->setText(tr("About &Qt"));
  act_undo_->setText(tr("&Undo"));
  act_redo_->setText(tr("&Redo"));
  file_menu_->setTitle(tr("&File"));
  recent_menu_->setTitle(tr("Open &recent"));
  edit_menu_->setTitle(tr("&Edit"));
  view_menu_->setTitle(tr("&View"));
  theme_menu_->setTitle(tr("&Theme"));
  language_menu_->setTitle(tr("&Language"));
  analysis_menu_->setTitle(tr("&Analysis"));
  help_menu_->setTitle(tr("&Help"));
  const QStringList themes{tr("System"), tr("Light"), tr("Dark")};
  for (int i = 0; i < theme_group_->actions().size(); ++i) theme_group_->actions()[i]->setText(themes[i]);
  const QStringList langs{tr("System language"), QStringLiteral("English"), QStringLiteral("Українська")};
  for (int i = 0; i < language_group_->actions().size(); ++i) language_group_->actions()[i]->setText(langs[i]);
  toolbar_->setWindowTitle(tr("Main toolbar"));
  plot_toolbar_->setWindowTitle(tr("Plot tools"));
  data_dock_->setWindowTitle(tr("Data"));
  results_dock_->setWindowTitle(tr("Results"));
  results_tabs_->setTabText(0, tr("Table 2 (run to run)"));
  results_tabs_->setTabText(1, tr("Bias accuracy"));
  results_tabs_->setTabText(2, tr("Regions"));
  results_tabs_->setTabText(3, tr("Import log"));
  import_log_->setPlaceholderText(tr("What the importer reported about the opened files appears here"));
  stat_box_->setToolTip(tr("Statistic: ADEV non-overlapping, OADEV overlapping Allan, MDEV modified, TDEV time, HDEV/OHDEV Hadamard, TOTDEV total"));
  const QStringList grids{tr("Octave τ"), tr("Decade τ (1-2-4)"), tr("Many τ (~20/decade)"), tr("All τ")};
  for (int i = 0; i < 4; ++i) grid_box_->setItemText(i, grids[i]);
  grid_box_->setToolTip(tr("Which averaging times τ = m·τ0 to evaluate"));
  const QStringList cis{tr("CI 68.3 %"), tr("CI 90 %"), tr("CI 95 %"), tr("CI 99 %")};
  for (int i = 0; i < 4; ++i) ci_box_->setItemText(i, cis[i]);
  ci_box_->setToolTip(tr("Two-sided χ² confidence level of each point (EDF after Greenhall & Riley)"));
  const QStringList styles{tr("Hide CIs"), tr("Error bars"), tr("Band")};
  for (int i = 0; i < 3; ++i) ci_style_box_->setItemText(i, styles[i]);
  ci_style_box_->setToolTip(tr("How the confidence intervals are drawn"));
  region_label_->setText(tr(" Region: "));
  region_actions_[0]->setText(tr("Pan"));
  region_actions_[0]->setToolTip(tr("Drag to pan, wheel to zoom (Alt+0)"));
  for (int i = 1; i <= 5; ++i) {
    region_actions_[i]->setText(QString::fromLatin1(kTerms[i - 1]));
    region_actions_[i]->setIconText(QString::fromLatin1(kTerms[i - 1]));
    region_actions_[i]->setToolTip(tr("Drag across the plot to set the τ band fitted by this term (Alt+%1). %2")
                                       .arg(i)
                                       .arg(termTooltip(i - 1)));
    term_actions_[i - 1]->setText(tr("Fit term %1").arg(QString::fromLatin1(kTerms[i - 1])));
    term_actions_[i - 1]->setToolTip(termTooltip(i - 1));
  }
  for (QAction* a : region_actions_) a->setStatusTip(a->toolTip());
  refreshTables();
  refreshPlot(false);
  fitToolBars();
}

void MainWindow::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) retranslate();
  if (event->type() == QEvent::PaletteChange) styleToolBars();
  QMainWindow::changeEvent(event);
}

void MainWindow::resizeEvent(QResizeEvent* event) {
  QMainWindow::resizeEvent(event);
  fitToolBars();
}

namespace {

// The width a toolbar needs to show every item in one row (its layout's own hint is cached until
// the next layout pass, too late right after a retranslation).
int rowWidth(const QToolBar* bar) {
  const QStyle* st = bar->style();
  int w = st->pixelMetric(QStyle::PM_ToolBarHandleExtent, nullptr, bar) +
          2 * (st->pixelMetric(QStyle::PM_ToolBarFrameWidth, nullptr, bar) + st->pixelMetric(QStyle::PM_ToolBarItemMargin, nullptr, bar));
  const int spacing = st->pixelMetric(QStyle::PM_ToolBarItemSpacing, nullptr, bar);
  for (QAction* a : bar->actions())
    if (const QWidget* item = bar->widgetForAction(a); item && a->isVisible()) w += item->sizeHint().width() + spacing;
  return w;
}

}  // namespace

void MainWindow::fitToolBars() {
  if (!toolbar_ || !plot_toolbar_) return;
  // Both in the top row unless the user moved them: then their placement is theirs.
  if (toolBarArea(toolbar_) != Qt::TopToolBarArea || toolBarArea(plot_toolbar_) != Qt::TopToolBarArea ||
      toolbar_->isFloating() || plot_toolbar_->isFloating())
    return;
  const int slack = 16;  // the main window's layout margins
  const bool wrap = rowWidth(toolbar_) + rowWidth(plot_toolbar_) + slack > width();
  if (wrap == toolBarBreak(plot_toolbar_)) return;
  if (wrap) insertToolBarBreak(plot_toolbar_);
  else removeToolBarBreak(plot_toolbar_);
}

void MainWindow::styleToolBars() {
  if (!toolbar_ || !plot_toolbar_) return;
  const QString sheet = toolBarStyleSheet(QApplication::palette());
  for (QToolBar* bar : {toolbar_, plot_toolbar_})
    if (bar->styleSheet() != sheet) bar->setStyleSheet(sheet);
}

// ---------------------------------------------------------------- jobs

void MainWindow::loadDemo(const std::optional<AnalysisSettings>& given) {
  AnalysisSettings settings = given ? *given : doc_->settings();
  if (!given) clearRegions(settings);  // regions belong to the data they were drawn on
  auto timer = std::make_shared<QElapsedTimer>();
  timer->start();
  const QString source = QString::fromLatin1(kDemoSessionName.data());
  jobs_->start(tr("Simulating the demo session"), [this, settings, timer, source](const ProgressFn& progress) -> Result<JobApply> {
    auto loaded = ui::loadDemo(settings, source, progress);
    if (!loaded) return loaded.error();
    auto kept = std::make_shared<LoadedSession>(std::move(*loaded));
    return JobApply([this, kept, timer]() {
      doc_->setSession(std::move(*kept));
      showImportLog();
      last_load_ms_ = static_cast<double>(timer->nsecsElapsed()) / 1e6;
      statusBar()->showMessage(tr("Demo session ready in %1 s").arg(formatFixed(last_load_ms_ / 1000.0, 2)), 8000);
    });
  });
}

void MainWindow::openFiles(const QStringList& paths, const ImportOptions& options,
                           const std::optional<AnalysisSettings>& given) {
  if (paths.isEmpty()) return;
  const bool keep_regions = given.has_value();
  AnalysisSettings settings = given ? *given : doc_->settings();
  if (!keep_regions) clearRegions(settings);  // regions belong to the data they were drawn on
  // With a session loaded, ask: add the files as runs (regions stay) or replace it.
  bool add = false;
  if (doc_->session() && !doc_->provenance().demo && !keep_regions && open_prompt_) {
    const OpenChoice choice = open_prompt_(paths);
    if (choice == OpenChoice::Cancel) return;
    add = choice == OpenChoice::AddRuns;
  }
  std::vector<std::string> files;
  for (const QString& p : paths) files.push_back(QFile::encodeName(p).toStdString());
  auto timer = std::make_shared<QElapsedTimer>();
  timer->start();
  const QString source = paths.size() == 1 ? QFileInfo(paths.front()).fileName()
                                           : tr("%n files", nullptr, static_cast<int>(paths.size()));
  addRecentFile(paths);
  jobs_->start(tr("Importing %1").arg(source), [this, files, options, settings, timer, source, add](const ProgressFn& progress) -> Result<JobApply> {
    auto loaded = loadFiles(files, options, settings, source, progress);
    if (!loaded) return loaded.error();
    int warnings = 0;
    for (const ImportSummary& s : loaded->provenance.summaries) warnings += static_cast<int>(s.warnings.size());
    auto kept = std::make_shared<LoadedSession>(std::move(*loaded));
    return JobApply([this, timer, source, warnings, kept, add]() {
      // Projects and reports saved from now on replay this import exactly (the document keeps it).
      if (add) {
        if (auto st = doc_->addRuns(std::move(*kept)); !st) {
          last_error_ = st.error();
          statusBar()->showMessage(tr("Not added: %1").arg(qs(st.error().toString())), 10000);
          if (error_prompt_) error_prompt_(tr("Open logs"), qs(st.error().toString()));
          return;
        }
      } else {
        doc_->setSession(std::move(*kept));
      }
      showImportLog();
      last_load_ms_ = static_cast<double>(timer->nsecsElapsed()) / 1e6;
      statusBar()->showMessage(tr("Loaded %1 (%n import warning(s))", nullptr, warnings).arg(source), 8000);
    });
  });
}

bool MainWindow::motionUncut() const {
  const ImportProvenance& p = doc_->provenance();
  if (p.demo || p.options.static_only) return false;
  for (const ImportSummary& s : p.summaries)
    for (const ImportWarning& w : s.warnings)
      if (w.code == WarningCode::Motion) return true;
  return false;
}

void MainWindow::analyseStaticOnly() {
  if (!motionUncut() || jobs_->isBusy()) return;
  const ImportProvenance& p = doc_->provenance();
  QStringList paths;
  for (const ImportSummary& s : p.summaries)
    if (const QString path = QFile::decodeName(QByteArray::fromStdString(s.path)); !paths.contains(path)) paths << path;
  ImportOptions options = p.options;
  options.static_only = true;  // the importer cuts each run (and says so in a "static-only" warning)
  AnalysisSettings settings = doc_->settings();
  clearRegions(settings);  // they were drawn on the moving data
  openFiles(paths, options, settings);
}

void MainWindow::showImportLog() {
  QStringList lines;
  for (const ImportSummary& s : doc_->provenance().summaries) {
    lines << tr("%1: %2 rows, %3 Hz, %4 delimiter, %n warning(s)", nullptr, static_cast<int>(s.warnings.size()))
                 .arg(qs(s.path))
                 .arg(s.rows_read)
                 .arg(formatValue(s.rate_hz, 6), qs(s.delimiter_name));
    for (const ImportWarning& w : s.warnings)
      lines << (w.line > 0 ? tr("  line %1: %2").arg(w.line).arg(qs(w.message)) : QStringLiteral("  ") + qs(w.message));
    if (s.warnings_dropped > 0) lines << tr("  … and %1 more").arg(s.warnings_dropped);
    for (const SpikeChange& c : s.spike_changes)
      lines << (std::isnan(c.new_value)
                    ? tr("  line %1: axis '%2' spike %3 dropped").arg(c.line).arg(qs(c.axis), formatValue(c.old_value, 8))
                    : tr("  line %1: axis '%2' spike %3 replaced by %4")
                          .arg(c.line)
                          .arg(qs(c.axis), formatValue(c.old_value, 8), formatValue(c.new_value, 8)));
  }
  import_log_->setPlainText(lines.join(QLatin1Char('\n')));
  int warnings = 0;
  for (const ImportSummary& s : doc_->provenance().summaries) warnings += static_cast<int>(s.warnings.size());
  if (warnings > 0) results_tabs_->setCurrentWidget(import_log_);  // shown, not hidden
}

void MainWindow::startRecompute(const AnalysisSettings& settings) {
  auto session = doc_->sharedSession();
  if (!session) {
    // Nothing loaded: the choice only applies to the next data.
    doc_->setCurves({}, settings);
    syncToolbar();
    return;
  }
  const ImportProvenance provenance = doc_->provenance();
  jobs_->start(tr("Computing %1").arg(statisticShortName(settings.curves.stat)), [this, session, settings, provenance](const ProgressFn& progress) -> Result<JobApply> {
    // With robust curves the classic ones follow in the same job (the last tenth of its progress).
    const double split = settings.robust ? 0.9 : 1.0;
    auto curves = computeSessionCurves(*session, settings, provenance, [&](double f) { return reportProgress(progress, split * f); });
    if (!curves) return curves.error();
    auto classic = computeClassicCurves(*session, settings, [&](double f) { return reportProgress(progress, split + (1.0 - split) * f); });
    if (!classic) return classic.error();
    auto grid = std::make_shared<AnalysisRecord>(std::move(*curves));
    auto beside = std::make_shared<ClassicCurves>(std::move(*classic));
    return JobApply([this, grid, beside, settings, session]() {
      if (doc_->sharedSession() != session) return;  // another session was loaded meanwhile
      doc_->setCurves(std::move(*grid), settings, std::move(*beside));
    });
  });
}

void MainWindow::runMonteCarlo(int row) {
  const int axes = doc_->axisCount();
  if (axes == 0 || row < 0) return;
  const int r = row / axes, a = row % axes;
  const AxisRecord* fit = doc_->axisRecord(r, a);
  if (!fit || !fit->has_fit) return;
  const NoiseModel model = fit->model();
  const Axis& axis = doc_->session()->runs[r].axes[a];
  const double tau_max = std::max(10.0 * axis.tau0, axis.duration() / 10.0);
  MonteCarloOptions options;
  options.realisations = 200;
  options.tau0 = std::max(axis.tau0, tau_max / 20000.0);  // bounds the work: at most 20000 samples per realisation
  for (int i = 0; i < 8; ++i) options.taus.push_back(10.0 * options.tau0 * std::pow(tau_max / (10.0 * options.tau0), i / 7.0));
  options.seed = 12345;
  const QString caption = tr("%1 · %2: %3 realisations of the fitted model")
                              .arg(qs(doc_->session()->runs[r].name), qs(axis.name))
                              .arg(options.realisations);
  jobs_->start(tr("Monte Carlo check"), [this, model, options, caption](const ProgressFn& progress) -> Result<JobApply> {
    auto points = monteCarloBiasVariance(model, options, progress);
    if (!points) return points.error();
    auto shared = std::make_shared<std::vector<MonteCarloPoint>>(std::move(*points));
    return JobApply([this, shared, caption]() {
      QVector<QStringList> rows;
      for (const MonteCarloPoint& p : *shared)
        rows.push_back({formatValue(p.tau, 4), withSigma(p.variance, p.variance_sigma), formatValue(p.model_avar, 4),
                        p.model_avar > 0 ? formatValue(p.variance / p.model_avar, 3) : QString()});
      bias_panel_->setMonteCarlo(caption, rows);
    });
  });
}

void MainWindow::setStatistic(Statistic stat) {
  AnalysisSettings s = doc_->settings();
  s.curves.stat = stat;
  // The robust M-estimator exists for ADEV and OADEV only.
  if (stat != Statistic::Adev && stat != Statistic::Oadev) s.robust = false;
  startRecompute(s);
}

void MainWindow::setTauGrid(TauGridKind grid) {
  AnalysisSettings s = doc_->settings();
  if (s.curves.grid.kind != grid) s.curves.grid = TauGrid{grid, TauGrid{}.per_decade, {}};
  startRecompute(s);
}

void MainWindow::setCiLevel(double level) {
  AnalysisSettings s = doc_->settings();
  s.curves.ci_level = level;
  startRecompute(s);
}

// ---------------------------------------------------------------- analysis and display

void MainWindow::showFitStatus() {
  int ok = 0, total = 0;
  for (const AxisRecord& a : doc_->record().axes) {
    ++total;
    ok += a.has_fit;
  }
  if (total > 0) {
    fit_status_->setText(tr("%1 of %2 curves fitted in %3 ms")
                             .arg(ok)
                             .arg(total)
                             .arg(formatFixed(doc_->lastRefitMs(), 1)));
  } else {
    fit_status_->clear();
  }
}

AllanPlotOptions MainWindow::plotOptions(int pane, PlotTheme theme, bool rescale) const {
  AllanPlotOptions options;
  options.theme = theme;
  options.ci = static_cast<CiStyle>(ci_style_box_->currentData().toInt());
  options.show_fits = act_fit_->isChecked();
  options.show_components = act_components_->isChecked();
  options.rescale = rescale;
  const auto& groups = doc_->groups();
  const QString unit = pane < groups.size() ? prettyUnit(groups[pane].unit) : QString();
  options.y_label = statisticAxisLabel(doc_->settings().curves.stat, unit);
  if (groups.size() > 1) options.title = groupTitle(groups[pane]);
  return options;
}

void MainWindow::refreshPlot(bool rescale) {
  if (panes_.isEmpty() || !ci_style_box_) return;
  bool adoptable = false;
  for (int i = 0; i < panes_.size(); ++i) {
    Pane& p = panes_[i];
    const AllanPlotOptions options = plotOptions(i, currentPlotTheme(), rescale);
    AllanPlotContent content = buildPlotContent(*doc_, paneAxes(i), false, act_proposals_->isChecked());
    content.regions.clear();  // the region editor draws them (interactive)
    adoptable = adoptable || proposalRecord(*doc_, paneAxes(i));
    p.curve_keys.clear();
    for (const PlotCurve& c : content.curves) p.curve_keys.push_back({c.run_index, c.axis_index});
    p.items = fillAllanPlot(p.plot, content, options);
    p.regions->setTheme(options.theme);
    // Each pane's own bands (a pane being dragged keeps the band under the mouse).
    p.regions->setRegions(p.regions->isDragging() ? p.regions->regions() : doc_->groupBands(i));
    p.guides->rebuild();
    p.plot->replot();
  }
  act_adopt_proposal_->setEnabled(adoptable);
}

void MainWindow::commitRefit(const AnalysisSettings& settings, const QString& description) {
  if (jobs_->isBusy() && !commit_running_) {
    // A load or a recomputation runs (starting a job would cancel it): fit here, as before.
    doc_->changeSettings(settings, description);
    doc_->restoreCommittedResults();  // a no-op after a refit; unchanged settings: the live fits go
    refreshPlot(false);
    return;
  }
  // The full iterated fit of every curve: a job with progress and Cancel (the live refit during
  // the drag is the one synchronous step). A running refit is replaced (JobRunner::start).
  auto fit = std::make_shared<AnalysisDocument::PreparedFit>(doc_->prepareFit(settings));
  jobs_->start(tr("Refitting"), [this, fit, description](const ProgressFn& progress) -> Result<JobApply> {
    if (auto st = AnalysisDocument::runFit(*fit, progress); !st) return st.error();
    return JobApply([this, fit, description]() {
      commit_running_ = false;
      if (!doc_->adoptFit(std::move(*fit), description)) doc_->restoreCommittedResults();  // new curves meanwhile
      refreshPlot(false);
    });
  });
  commit_running_ = true;  // after start(): its cancelled() of a refit it replaces ends that one
}

void MainWindow::adoptProposedRegions() {
  AnalysisSettings s = doc_->settings();
  bool any = false;
  for (int i = 0; i < panes_.size(); ++i)
    if (const AxisRecord* rec = proposalRecord(*doc_, paneAxes(i))) {
      s = adoptProposal(std::move(s), doc_->bandScope(i, BandKey{}), *rec);
      any = true;
    }
  if (!any) return;
  {
    const QSignalBlocker block(act_proposals_);  // the bands are regions now
    act_proposals_->setChecked(false);
  }
  // New settings redraw the panes (settingsChanged); the same ones only lose the dotted bands.
  if (s == doc_->settings()) refreshPlot(false);
  else doc_->changeSettings(s, tr("Adopt proposed regions"));
}

void MainWindow::refreshModelInfo() {
  if (!model_info_) return;
  const AnalysisSettings& s = doc_->settings();
  const QString chosen = chosenSetsText(doc_->record());
  const QString selection = !s.select_terms                      ? tr("off")
                            : s.fit.method != FitMethod::Weighted ? tr("on, not applied (paper's method)")
                                                                  : tr("on");
  QString text = tr("Requested terms: %1 · Model selection: %2").arg(requestedTermsText(s), selection);
  if (!chosen.isEmpty()) text += tr(" · Fitted models: %1").arg(chosen);
  model_info_->setText(text);
  QStringList tip{tr("Model selection: %1").arg(modelSelectionText(s))};
  const QStringList lines = chosenSetLines(doc_->record());
  if (!lines.isEmpty()) tip << QString() << lines;
  model_info_->setToolTip(tip.join(QLatin1Char('\n')));
}

void MainWindow::refreshTables() {
  if (!table2_tabs_) return;
  refreshModelInfo();
  const Session* session = doc_->session();
  const int axes = doc_->axisCount();
  while (table2_.size() > axes) delete table2_.takeLast();
  while (table2_.size() < axes) {
    auto* t = new ResultTable(table2_tabs_);
    table2_.push_back(t);
    table2_tabs_->addTab(t, QString());
  }
  const bool datasheet = act_units_ && act_units_->isChecked();
  const double alpha = doc_->runToRunAlpha();
  QVector<BiasRow> bias_rows;
  for (int a = 0; a < axes; ++a) {
    const std::string& si_unit = session->runs.front().axes[a].unit;
    table2_tabs_->setTabText(a, qs(session->runs.front().axes[a].name));
    std::array<UnitChoice, 5> units;
    for (int t = 0; t < 5; ++t) units[t] = displayUnitFor(si_unit, quantityOf(static_cast<Term>(t)), datasheet);
    const UnitChoice rate_unit = displayUnitFor(si_unit, Quantity::Rate, datasheet);
    const AxisSummary* rr = doc_->runToRun(a);
    std::vector<const AxisRecord*> runs;
    for (int r = 0; r < doc_->runCount(); ++r) runs.push_back(doc_->axisRecord(r, a));
    const std::vector<Table2Column> columns = table2Columns(runs, rr, doc_->settings().fit);
    const int n_coef = static_cast<int>(columns.size());
    // Display factor of a coefficient column: the term's unit; an extra parameter's size (GM σ,
    // SIN A) in the rate unit, its time scale in s or Hz (SI).
    auto perSi = [&](const Table2Column& c) {
      if (c.term >= 0) return units[static_cast<std::size_t>(c.term)].per_si;
      return describeParam(c.param).unit == ParamUnit::Rate ? rate_unit.per_si : 1.0;
    };
    QStringList headers{tr("Run")};
    for (const Table2Column& c : columns) {
      if (c.term >= 0)
        headers << QStringLiteral("%1 (%2)").arg(QString::fromLatin1(kTerms[c.term]), units[static_cast<std::size_t>(c.term)].label);
      else
        headers << paramHeader(describeParam(c.param), rate_unit.label);
    }
    headers << tr("τ_opt (s)") << tr("σ_min (%1)").arg(rate_unit.label) << tr("χ²/dof") << tr("Model");
    QVector<QStringList> rows;
    QVector<QStringList> tips;  // per cell: why a "—" (or what a cell means), "" for none
    const int col_tau = 1 + n_coef, col_sigma = col_tau + 1, col_chi2 = col_sigma + 1, col_model = col_chi2 + 1;
    auto blankTips = [&]() { return QStringList(col_model + 1, QString()); };
    for (int r = 0; r < doc_->runCount(); ++r) {
      QStringList row{qs(session->runs[r].name)};
      QStringList tip = blankTips();
      const AxisRecord* f = doc_->axisRecord(r, a);
      BiasRow br;
      br.run = qs(session->runs[r].name);
      br.axis = qs(session->runs[r].axes[a].name);
      br.unit = rate_unit.label;
      if (f && f->has_fit) {
        for (int k = 0; k < n_coef; ++k) {
          const Table2Column& c = columns[static_cast<std::size_t>(k)];
          if (c.term >= 0) {
            const TermRecord* tr_ = termOf(*f, c.term);
            row << (tr_ ? coefficientText(tr_, perSi(c)) : QStringLiteral("—"));
            if (!tr_) tip[1 + k] = tr("not in this run's model");
            else if (!tr_->determined && !tr_->reason.empty()) tip[1 + k] = qs(tr_->reason);
          } else {
            const ParamRecord* p = paramOf(*f, c.param);
            row << (p ? paramText(*p, perSi(c)) : QStringLiteral("—"));
            if (!p) tip[1 + k] = tr("not in this run's model");
          }
        }
        const BiasAccuracyRecord& b = f->bias;
        if (b.found) {
          br.found = true;
          br.tau_opt = b.tau_opt.value;
          br.tau_opt_sigma = b.tau_opt_sigma;
          br.avar_min = b.avar_min.value * rate_unit.per_si * rate_unit.per_si;
          br.avar_min_sigma = b.avar_min_sigma * rate_unit.per_si * rate_unit.per_si;
          br.sigma_min = b.sigma_min.value * rate_unit.per_si;
          if (b.closed_form) br.note = tr("eq. 11 (N, B, K)");
        } else {
          br.note = b.tau_opt_lower_bound > 0.0
                        ? tr("no minimum: τ_opt ≥ %1 s").arg(formatValue(b.tau_opt_lower_bound, 3))
                        : tr("no minimum in the model");
          if (!b.reason.empty()) br.note += QStringLiteral(": ") + qs(b.reason);
        }
        if (!f->fit_quality.adequate) br.note += (br.note.isEmpty() ? QString() : QStringLiteral("; ")) + tr("model not adequate");
        row << (br.found ? withSigma(br.tau_opt, br.tau_opt_sigma) : QStringLiteral("—"))
            << (br.found ? withSigma(br.sigma_min, b.sigma_min_sigma * rate_unit.per_si) : QStringLiteral("—"))
            << formatValue(f->fit_chi2, 3) << modelCell(*f);
        if (!br.found) {
          const QString why = b.reason.empty() ? br.note : qs(b.reason);
          tip[col_tau] = why;
          tip[col_sigma] = why;
        }
        tip[col_model] = modelTooltip(*f);
        tip[col_chi2] = tip[col_model];
      } else {
        // No fit: every coefficient "—", τ_opt and σ_min empty, χ²/dof empty, the error as the model.
        for (int k = 0; k < n_coef; ++k) row << QStringLiteral("—");
        row << QString() << QString() << QString() << (f ? qs(f->fit_error) : QString());
        const QString why = f && !f->fit_error.empty() ? qs(f->fit_error) : tr("no fit for this run");
        for (int c = 1; c < col_tau; ++c) tip[c] = why;
      }
      rows.push_back(row);
      tips.push_back(tip);
      bias_rows.push_back(br);
    }
    // Table 2 summary: mean, Student-t CI of the mean (n − 1 dof), run-to-run SD.
    // (computed by the document in SI; every statistic scales linearly with the display unit)
    if (rr) {
      std::vector<std::pair<const RunToRunStat*, double>> stats;  // statistics, display factor
      for (const Table2Column& c : columns)
        stats.emplace_back(rr->find(c.term >= 0 ? termName(static_cast<Term>(c.term)) : std::string_view(c.param)), perSi(c));
      stats.emplace_back(rr->find("tau_opt"), 1.0);
      stats.emplace_back(rr->find("bias_sigma_min"), rate_unit.per_si);
      const QStringList labels{tr("mean"), tr("CI low (%1 %)").arg(formatValue(100 * (1 - alpha), 3)),
                               tr("CI high (%1 %)").arg(formatValue(100 * (1 - alpha), 3)), tr("SD (run to run)")};
      for (int k = 0; k < 4; ++k) {
        QStringList row{labels[k]};
        QStringList tip = blankTips();
        for (const auto& [st, per_si] : stats) {
          const int c = static_cast<int>(row.size());
          if (!st || st->n == 0) {
            row << QStringLiteral("—");
            tip[c] = st && !st->reason.empty() ? qs(st->reason) : tr("no run has a value");
            continue;
          }
          const double v = k == 0 ? st->mean : k == 1 ? st->ci_low : k == 2 ? st->ci_high : st->sd;
          row << (std::isfinite(v) ? formatValue(v * per_si, 5) : QStringLiteral("—"));
          if (!std::isfinite(v)) tip[c] = k == 0 ? tr("no value") : tr("needs two runs or more with a value");
          else if (k == 0 && st->n_identified >= 0)
            tip[c] = tr("mean of every run's estimate; identified in %1 of %2 runs").arg(st->n_identified).arg(st->n);
        }
        row << QString() << QString();
        rows.push_back(row);
        tips.push_back(tip);
      }
      // The pooled fit: common coefficients over the runs, and whether the runs agree with them.
      const PooledRecord& pr = rr->pooled;
      QStringList row{pr.found && std::isfinite(pr.p_value)
                          ? tr("pooled (p = %1)").arg(formatValue(pr.p_value, 2))
                          : tr("pooled")};
      QStringList tip = blankTips();
      tip[0] = pr.found ? (std::isfinite(pr.p_value) ? tr("%1: p = %2 (χ² %3, %4 dof)")
                                                            .arg(qs(pr.test), formatValue(pr.p_value, 3),
                                                                 formatValue(pr.chi2, 4))
                                                            .arg(pr.dof)
                                                      : qs(pr.test))
                        : qs(pr.reason);
      for (const Table2Column& c : columns) {
        const TermRecord* found = nullptr;
        if (c.term >= 0)
          for (const TermRecord& x : pr.terms)
            if (termIndex(x.term) == c.term) found = &x;
        if (!pr.found || !found) {
          row << QStringLiteral("—");
          tip[row.size() - 1] = pr.found ? tr("not in the pooled fit") : qs(pr.reason);
          continue;
        }
        row << coefficientText(found, perSi(c));
        if (!found->determined && !found->reason.empty()) tip[row.size() - 1] = qs(found->reason);
      }
      const BiasAccuracyRecord& pb = pr.bias;
      row << (pr.found && pb.found ? withSigma(pb.tau_opt.value, pb.tau_opt_sigma) : QStringLiteral("—"))
          << (pr.found && pb.found ? withSigma(pb.sigma_min.value * rate_unit.per_si, pb.sigma_min_sigma * rate_unit.per_si)
                                   : QStringLiteral("—"))
          << (pr.found ? formatValue(pr.quality.reduced_chi2, 3) : QString())
          << (pr.found ? qs(pr.model_terms) : QString());
      if (!(pr.found && pb.found)) {
        const QString why = !pr.found ? qs(pr.reason) : !pb.reason.empty() ? qs(pb.reason) : tr("no minimum in the pooled model");
        tip[col_tau] = why;
        tip[col_sigma] = why;
      }
      rows.push_back(row);
      tips.push_back(tip);
    }
    table2_[a]->setContent(headers, rows);
    for (int r = 0; r < tips.size(); ++r)
      for (int c = 0; c < tips[r].size(); ++c)
        if (!tips[r][c].isEmpty())
          if (QTableWidgetItem* item = table2_[a]->item(r, c)) item->setToolTip(tips[r][c]);
    for (int k = 0; k < n_coef; ++k) {
      const Table2Column& c = columns[static_cast<std::size_t>(k)];
      if (QTableWidgetItem* h = table2_[a]->horizontalHeaderItem(1 + k))
        h->setToolTip(c.term >= 0 ? termTooltip(c.term) : paramTooltip(describeParam(c.param)));
    }
  }
  bias_panel_->setRows(bias_rows);
}

void MainWindow::syncToolbar() {
  const AnalysisSettings& s = doc_->settings();
  const QSignalBlocker b1(stat_box_), b2(grid_box_), b3(ci_box_);
  stat_box_->setCurrentIndex(stat_box_->findData(static_cast<int>(s.curves.stat)));
  grid_box_->setCurrentIndex(grid_box_->findData(static_cast<int>(s.curves.grid.kind)));
  int ci = 0;
  for (int i = 0; i < ci_box_->count(); ++i)
    if (std::abs(ci_box_->itemData(i).toDouble() - s.curves.ci_level) < 1e-9) ci = i;
  ci_box_->setCurrentIndex(ci);
  for (int i = 0; i < 5; ++i) {
    const QSignalBlocker block(term_actions_[i]);
    term_actions_[i]->setChecked(s.fit.terms[static_cast<std::size_t>(i)]);
  }
  const QSignalBlocker block(act_weighted_), block_robust(act_robust_), block_select(act_select_terms_);
  act_select_terms_->setChecked(s.select_terms);
  act_weighted_->setChecked(s.fit.method == FitMethod::Weighted);
  act_robust_->setChecked(s.robust);
  act_robust_->setEnabled(s.curves.stat == Statistic::Adev || s.curves.stat == Statistic::Oadev);
}

void MainWindow::setRegionTerm(const QString& term) {
  region_term_ = term;
  for (const Pane& p : std::as_const(panes_)) {
    p.regions->setActiveTerm(term);
    // While drawing regions the left button belongs to the editor; the wheel still zooms.
    p.plot->setInteraction(QCP::iRangeDrag, term.isEmpty());
  }
  const int index = term.isEmpty() ? 0 : QStringLiteral("QNBKR").indexOf(term) + 1;
  if (index >= 0 && index < region_actions_.size()) region_actions_[index]->setChecked(true);
}

void MainWindow::updateReadout(QCustomPlot* plot, QMouseEvent* event) {
  int pane = 0;
  while (pane < panes_.size() && panes_[pane].plot != plot) ++pane;
  const QVector<int> axes = paneAxes(pane);
  const double tau = plot->xAxis->pixelToCoord(event->position().x());
  const double sigma = plot->yAxis->pixelToCoord(event->position().y());
  QString text = tr("τ = %1 s   σ = %2").arg(formatValue(tau, 4), formatValue(sigma, 4));
  // The local slope of the nearest visible curve, from the neighbouring points.
  double best_d = 20.0;
  QString slope;
  for (int r = 0; r < doc_->runCount(); ++r) {
    for (int a : axes) {
      const auto* c = doc_->curve(r, a);
      if (!c || !doc_->isShown(r, a) || c->size() < 2) continue;
      for (std::size_t i = 0; i < c->size(); ++i) {
        const double dx = plot->xAxis->coordToPixel((*c)[i].tau) - event->position().x();
        const double dy = plot->yAxis->coordToPixel((*c)[i].dev) - event->position().y();
        const double d = std::hypot(dx, dy);
        if (d >= best_d) continue;
        best_d = d;
        const std::size_t i0 = i == 0 ? 0 : i - 1, i1 = i + 1 < c->size() ? i + 1 : i;
        const double s = std::log((*c)[i1].dev / (*c)[i0].dev) / std::log((*c)[i1].tau / (*c)[i0].tau);
        slope = tr("   %1 · %2: σ(%3 s) = %4, local slope %5")
                    .arg(qs(doc_->session()->runs[r].name), qs(doc_->session()->runs[r].axes[a].name),
                         formatValue((*c)[i].tau, 4), formatValue((*c)[i].dev, 4),
                         formatFixed(s, 2));
        if ((*c)[i].non_gaussian)
          slope += tr(" — non-Gaussian differences: its interval is unreliable");
      }
    }
  }
  readout_->setText(text + slope);
}

// ---------------------------------------------------------------- export, files, settings

bool MainWindow::exportPlotTo(const QString& path, QSize size, double scale, QString* error) {
  PlotFormat format;
  if (!plotFormatFromPath(path, &format)) {
    if (error) *error = tr("Unknown image type: use .png, .svg or .pdf");
    return false;
  }
  // One offscreen plot per pane, side by side, with the panes' ranges; light theme for exports.
  const QSize total = size.isEmpty() ? QSize(1200 * static_cast<int>(panes_.size()), 800) : size;
  std::vector<std::unique_ptr<QCustomPlot>> plots;
  QVector<QCustomPlot*> raw;
  for (int i = 0; i < panes_.size(); ++i) {
    auto offscreen = std::make_unique<QCustomPlot>();
    offscreen->resize(total.width() / static_cast<int>(panes_.size()), total.height());
    AllanPlotOptions options = plotOptions(i, PlotTheme::Light, false);
    fillAllanPlot(offscreen.get(), buildPlotContent(*doc_, paneAxes(i), false, act_proposals_->isChecked()), options);
    offscreen->xAxis->setRange(panes_[i].plot->xAxis->range());
    offscreen->yAxis->setRange(panes_[i].plot->yAxis->range());
    offscreen->replot();  // the content draws the pane's bands (once)
    raw.push_back(offscreen.get());
    plots.push_back(std::move(offscreen));
  }
  return exportPlots(raw, path, format, total, scale, error);
}

void MainWindow::exportDialog() {
  QSettings settings;
  const QString folder = settings.value(settings_key::kExportFolder, last_folder_).toString();
  QString selected;
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export plot"), QDir(folder).filePath(QStringLiteral("allan.png")),
      tr("PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"), &selected);
  if (path.isEmpty()) return;
  settings.setValue(settings_key::kExportFolder, QFileInfo(path).absolutePath());
  QString error;
  const double scale = settings.value(settings_key::kExportScale, 2.0).toDouble();
  if (!exportPlotTo(path, QSize(1200, 800), scale, &error)) QMessageBox::warning(this, tr("Export plot"), error);
  else statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 6000);
}

void MainWindow::openDialog() {
  const QStringList paths = QFileDialog::getOpenFileNames(
      this, tr("Open sensor logs"), last_folder_,
      tr("Logs (*.csv *.txt *.tsv *.dat *.log *.gz *.bag *.db3 *.mcap *.h5 *.hdf5 *.mat);;All files (*)"));
  if (paths.isEmpty()) return;
  last_folder_ = QFileInfo(paths.front()).absolutePath();
  importThroughDialog(paths);
}

void MainWindow::importThroughDialog(const QStringList& paths) {
  ImportDialog dialog(paths, this);
  if (import_prompt_ && import_prompt_(dialog)) openFiles(paths, dialog.options());
}

void MainWindow::addRecentFile(const QStringList& paths) {
  // One entry per file set opened together, so a 3-file session reopens as one.
  QStringList set;
  for (const QString& p : paths) set << QFileInfo(p).absoluteFilePath();
  recent_sets_.removeAll(set);
  recent_sets_.prepend(set);
  while (recent_sets_.size() > kMaxRecent) recent_sets_.removeLast();
  QStringList stored;
  for (const QStringList& s : std::as_const(recent_sets_)) stored << s.join(QLatin1Char('\n'));
  QSettings().setValue(settings_key::kRecentFiles, stored);
  rebuildRecentMenu();
}

void MainWindow::openRecent(int index) {
  if (index < 0 || index >= recent_sets_.size()) return;
  importThroughDialog(recent_sets_[index]);
}

void MainWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  for (int i = 0; i < recent_sets_.size(); ++i) {
    const QStringList& set = recent_sets_[i];
    const QString first = QFileInfo(set.front()).fileName();
    QAction* a = recent_menu_->addAction(set.size() == 1 ? first
                                                         : tr("%1 + %n more", nullptr, static_cast<int>(set.size() - 1)).arg(first));
    a->setToolTip(set.join(QLatin1Char('\n')));
    a->setData(set);
    connect(a, &QAction::triggered, this, [this, i]() { openRecent(i); });
  }
  recent_menu_->setEnabled(!recent_sets_.isEmpty());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  if (paths.isEmpty()) return;
  event->acceptProposedAction();
  importThroughDialog(paths);
}

void MainWindow::showAbout() {
  QMessageBox::about(
      this, tr("About Allanite"),
      tr("<h3>Allanite %1</h3>"
         "<p>An Allan-variance workbench for inertial sensors: Allan-family statistics with confidence "
         "intervals, the five-term IEEE noise model, and the optimal bias-averaging time after A. V. Rudyk.</p>"
         "<p>Licence: GNU General Public License, version 3 or later.</p>"
         "<p>Built with Qt %2, QCustomPlot, Eigen, Boost.Math and FFTW.</p>")
          .arg(QStringLiteral(ALLANITE_VERSION), QString::fromLatin1(qVersion())));
}

void MainWindow::setThemeChoice(int choice) {
  theme_choice_ = choice;
  applyTheme(static_cast<ThemeChoice>(choice));
  if (QAction* a = theme_group_->actions().value(choice)) a->setChecked(true);
  QSettings().setValue(settings_key::kTheme, themeKey(static_cast<ThemeChoice>(choice)));
  ts_view_->setTheme(currentPlotTheme());
  styleToolBars();
  refreshPlot(false);
}

void MainWindow::applyPreferences(const SettingsDialog::Values& v) {
  SettingsDialog::store(v);
  setThemeChoice(v.theme);
  setLanguage(v.language);
  act_units_->setChecked(v.datasheet_units);
}

bool MainWindow::setLanguage(const QString& code) {
  const bool ok = language_->setLanguage(code);
  // The LanguageChange events are posted: deliver them now so every widget is retranslated.
  QCoreApplication::sendPostedEvents(nullptr, QEvent::LanguageChange);
  for (QAction* a : language_group_->actions())
    if (a->data().toString() == code) a->setChecked(true);
  return ok;
}

void MainWindow::readSettings() {
  QSettings settings;
  restoreGeometry(settings.value(settings_key::kWindowGeometry).toByteArray());
  restoreState(settings.value(settings_key::kWindowState).toByteArray());
  if (!settings.contains(settings_key::kWindowGeometry)) resize(1400, 900);
  recent_sets_.clear();
  for (const QString& entry : settings.value(settings_key::kRecentFiles).toStringList())
    if (!entry.isEmpty()) recent_sets_ << entry.split(QLatin1Char('\n'), Qt::SkipEmptyParts);
  last_folder_ = settings.value(settings_key::kOpenFolder).toString();
  rebuildRecentMenu();
  {
    const QSignalBlocker block(act_units_);
    act_units_->setChecked(settings.value(settings_key::kUnits).toString() == settings_key::kUnitsDatasheet);
  }
  theme_choice_ = static_cast<int>(parseThemeKey(settings.value(settings_key::kTheme).toString()));
  if (QAction* a = theme_group_->actions().value(theme_choice_)) a->setChecked(true);
  const QString lang = settings.value(settings_key::kLanguage, QStringLiteral("system")).toString();
  for (QAction* a : language_group_->actions())
    if (a->data().toString() == lang) a->setChecked(true);
}

void MainWindow::writeSettings() const {
  QSettings settings;
  settings.setValue(settings_key::kWindowGeometry, saveGeometry());
  settings.setValue(settings_key::kWindowState, saveState());
  settings.setValue(settings_key::kOpenFolder, last_folder_);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  jobs_->cancel();
  jobs_->waitForFinished();
  writeSettings();
  event->accept();
}

}  // namespace allanite::ui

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
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidgetItem>
#include <QToolBar>
#include <QUndoStack>
#include <cmath>

#include "allanite/bias.hpp"
#include "allanite/demo.hpp"
#include "allanite/multirun.hpp"
#include "app/language.hpp"
#include "app/theme.hpp"
#include "dialogs/import_dialog.hpp"
#include "dialogs/settings_dialog.hpp"
#include "export/export_controller.hpp"
#include "jobs/job_runner.hpp"
#include "model/analysis_document.hpp"
#include "model/plot_content.hpp"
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

// Unit of a coefficient for data in `unit` (Q: U·s, N: U·√s, B: U, K: U/√s, R: U/s).
QString coefficientUnit(int term, const QString& unit) {
  switch (term) {
    case 0: return unit + QStringLiteral("·s");
    case 1: return unit + QStringLiteral("·√s");
    case 2: return unit;
    case 3: return unit + QStringLiteral("/√s");
    case 4: return unit + QStringLiteral("/s");
    default: return unit;
  }
}

QString withSigma(double value, double sigma) {
  QString t = formatValue(value, 5);
  if (sigma > 0.0) t += QStringLiteral(" ± ") + formatValue(sigma, 2);
  return t;
}

// A coefficient in display units (× per_si); a term the data do not determine shows its bound.
QString coefficientText(const Coefficient& c, double per_si) {
  if (!c.requested) return {};
  if (!c.identified) return MainWindow::tr("< %1 (n.i.)").arg(formatValue(c.upper_bound * per_si, 3));
  return withSigma(c.value * per_si, c.sigma * per_si);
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
  plot_ = new QCustomPlot(central_tabs_);
  plot_->setObjectName(QStringLiteral("allanPlot"));
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom | QCP::iSelectLegend);
  setupLogAxes(plot_);
  plot_->xAxis->setRange(1e-2, 1e4);
  plot_->yAxis->setRange(1e-5, 1e-2);
  guides_ = new SlopeGuides(plot_, this);
  region_editor_ = new RegionEditor(plot_, this);
  ts_view_ = new TimeSeriesView(central_tabs_);
  central_tabs_->addTab(plot_, QString());
  central_tabs_->addTab(ts_view_, QString());
  setCentralWidget(central_tabs_);

  createActions();
  createMenus();
  createToolBar();
  createDocks();

  job_status_ = new JobStatusWidget(jobs_, this);
  readout_ = new QLabel(this);
  readout_->setMinimumWidth(360);
  fit_status_ = new QLabel(this);
  statusBar()->addWidget(readout_);
  statusBar()->addWidget(fit_status_, 1);
  statusBar()->addPermanentWidget(job_status_);

  connect(doc_, &AnalysisDocument::curvesChanged, this, [this]() {
    refit();
    refreshPlot(true);
    if (const Session* s = doc_->session(); s && !s->runs.empty()) {
      guides_->anchorToCurve(QVector<double>(), QVector<double>());
      const auto* c = doc_->curve(0, 0);
      if (c) {
        QVector<double> t, d;
        for (const DevPoint& p : *c) {
          t.push_back(p.tau);
          d.push_back(p.dev);
        }
        guides_->anchorToCurve(t, d);
        guides_->setSnapCurve(t, d);
      }
    }
    syncToolbar();
  });
  connect(doc_, &AnalysisDocument::sessionChanged, this, [this]() {
    const Session* s = doc_->session();
    ts_view_->setRun(s && !s->runs.empty() ? &s->runs.front() : nullptr, 0);
    setWindowTitle(tr("%1 — Allanite").arg(doc_->sourceName()));
  });
  connect(doc_, &AnalysisDocument::settingsChanged, this, [this](const AnalysisSettings&) {
    refit();
    refreshPlot(false);
    syncToolbar();
  });
  connect(doc_, &AnalysisDocument::visibilityChanged, this, [this]() {
    // Guides snap to the focus run × axis (the one whose components are drawn).
    if (const auto* c = doc_->curve(doc_->focusRun(), doc_->focusAxis())) {
      QVector<double> t, d;
      for (const DevPoint& p : *c) {
        t.push_back(p.tau);
        d.push_back(p.dev);
      }
      guides_->setSnapCurve(t, d);
    }
    refreshPlot(false);
  });
  connect(data_panel_, &DataPanel::runActivated, this, [this](int run) {
    const Session* s = doc_->session();
    if (s && run >= 0 && run < static_cast<int>(s->runs.size())) ts_view_->setRun(&s->runs[run], run);
  });
  connect(region_editor_, &RegionEditor::regionEdited, this, &MainWindow::refitLive);
  connect(region_editor_, &RegionEditor::regionCommitted, this,
          [this](const QString& term, double lo, double hi, double, double) {
            AnalysisSettings s = doc_->settings();
            s.regions[term] = {lo, hi};
            doc_->changeSettings(s, tr("Set %1 region").arg(term));
            if (doc_->settings().regions.value(term) != qMakePair(lo, hi)) refit();
          });
  connect(plot_, &QCustomPlot::mouseMove, this, &MainWindow::updateReadout);
  connect(plot_, &QCustomPlot::legendClick, this,
          [this](QCPLegend*, QCPAbstractLegendItem* item, QMouseEvent*) {
            auto* pli = qobject_cast<QCPPlottableLegendItem*>(item);
            if (!pli) return;
            QCPAbstractPlottable* p = pli->plottable();
            p->setVisible(!p->visible());
            pli->setTextColor(p->visible() ? plot_->legend->textColor() : QColor(150, 150, 150));
            plot_->replot();
          });
  connect(jobs_, &JobRunner::failed, this, [this](const QString& title, const QString& message) {
    statusBar()->showMessage(tr("%1 failed: %2").arg(title, message), 10000);
    if (isVisible() && !qEnvironmentVariableIsSet("ALLANITE_NO_DIALOGS"))
      QMessageBox::warning(this, title, message);
  });
  connect(jobs_, &JobRunner::cancelled, this, [this](const QString& title) {
    statusBar()->showMessage(tr("%1 cancelled; the previous results are kept").arg(title), 6000);
    syncToolbar();
  });
  connect(jobs_, &JobRunner::busyChanged, this, [this](bool busy) {
    act_demo_->setEnabled(!busy);
    act_open_->setEnabled(!busy);
  });
  connect(doc_->undoStack(), &QUndoStack::canUndoChanged, act_undo_, &QAction::setEnabled);
  connect(doc_->undoStack(), &QUndoStack::canRedoChanged, act_redo_, &QAction::setEnabled);

  bias_panel_->setCalculator([this](int row, double eps) -> QString {
    // Rows run over runs × axes; ε is in the row's display unit.
    const int axes = doc_->axisCount();
    if (axes == 0) return {};
    const int r = row / axes, a = row % axes;
    if (r >= fits_.size() || a >= fits_[r].size() || !fits_[r][a].fit) return tr("no fit");
    const UnitChoice unit = displayUnitFor(doc_->session()->runs[r].axes[a].unit, Quantity::Rate,
                                           act_units_ && act_units_->isChecked());
    auto t = averagingTimeFor(fits_[r][a].fit->model, eps / unit.per_si);
    if (!t) return qs(t.error().message);
    if (!t->reachable)
      return tr("unreachable: the floor is σ_min = %1 %2").arg(formatValue(t->floor_sigma * unit.per_si, 4), unit.label);
    return tr("average for τ ≥ %1 s").arg(formatValue(t->tau, 4));
  });

  connect(bias_panel_, &BiasPanel::monteCarloRequested, this, &MainWindow::runMonteCarlo);
  // Reports, data exports and projects (ui/export) hang off the File menu.
  export_controller_ = new ExportController(this, file_menu_);

  retranslate();
  readSettings();
}

MainWindow::~MainWindow() = default;

ResultTable* MainWindow::table2(int axis) const {
  return axis >= 0 && axis < table2_.size() ? table2_[axis] : nullptr;
}

int MainWindow::table2Count() const { return static_cast<int>(table2_.size()); }

void MainWindow::createActions() {
  act_open_ = new QAction(this);
  act_open_->setShortcut(QKeySequence::Open);
  connect(act_open_, &QAction::triggered, this, &MainWindow::openDialog);
  act_demo_ = new QAction(this);
  act_demo_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_D));
  connect(act_demo_, &QAction::triggered, this, &MainWindow::loadDemo);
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
  connect(act_guides_, &QAction::toggled, guides_, &SlopeGuides::setShown);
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
    s.weighted_fit = on;
    doc_->changeSettings(s, on ? tr("Weighted fit") : tr("Paper's fit"));
  });
  act_units_ = new QAction(this);
  act_units_->setCheckable(true);
  act_units_->setShortcut(QKeySequence(Qt::Key_U));
  connect(act_units_, &QAction::toggled, this, [this](bool on) {
    QSettings().setValue(QStringLiteral("units"), on ? QStringLiteral("datasheet") : QStringLiteral("si"));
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
    a->setChecked(doc_->settings().terms[i]);
    connect(a, &QAction::toggled, this, [this, i](bool on) {
      AnalysisSettings s = doc_->settings();
      s.terms[i] = on;
      doc_->changeSettings(s, on ? tr("Fit %1").arg(QString::fromLatin1(kTerms[i]))
                                 : tr("Do not fit %1").arg(QString::fromLatin1(kTerms[i])));
    });
    term_actions_.push_back(a);
  }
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
  view_menu_->addAction(act_guides_);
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
      QSettings().setValue(QStringLiteral("language"), code);
    });
  }

  analysis_menu_ = menuBar()->addMenu(QString());
  for (QAction* a : std::as_const(term_actions_)) analysis_menu_->addAction(a);
  analysis_menu_->addSeparator();
  analysis_menu_->addAction(act_weighted_);
  analysis_menu_->addSeparator();
  for (QAction* a : std::as_const(region_actions_)) analysis_menu_->addAction(a);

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
  toolbar_->addWidget(stat_box_);
  toolbar_->addWidget(grid_box_);
  toolbar_->addWidget(ci_box_);
  toolbar_->addWidget(ci_style_box_);
  toolbar_->addSeparator();
  toolbar_->addAction(act_fit_);
  toolbar_->addAction(act_components_);
  toolbar_->addAction(act_guides_);
  toolbar_->addSeparator();
  region_label_ = new QLabel(toolbar_);
  toolbar_->addWidget(region_label_);
  for (QAction* a : std::as_const(region_actions_)) toolbar_->addAction(a);
  toolbar_->addSeparator();
  toolbar_->addAction(act_reset_zoom_);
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
  table2_tabs_ = new QTabWidget(results_tabs_);
  table2_tabs_->setTabPosition(QTabWidget::West);
  bias_panel_ = new BiasPanel(results_tabs_);
  region_panel_ = new RegionPanel(doc_, results_tabs_);
  results_tabs_->addTab(table2_tabs_, QString());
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
  act_guides_->setText(tr("Slope &guides"));
  act_guides_->setToolTip(tr("Show the −1, −½, 0, +½, +1 slope lines with their IEEE read-offs; drag a line to move it (G)"));
  act_components_->setText(tr("Model &components"));
  act_components_->setToolTip(tr("Draw each noise term of the selected run's fit as a dashed line (C)"));
  act_fit_->setText(tr("&Fitted model"));
  act_fit_->setToolTip(tr("Draw the fitted noise model over each curve (F)"));
  act_weighted_->setText(tr("&Weighted fit (Ceres)"));
  act_weighted_->setToolTip(tr("Weights from each point's confidence interval instead of the paper's iterative least squares"));
  act_units_->setText(tr("&Datasheet units"));
  act_units_->setToolTip(tr("Show the tables in datasheet units (µg/√Hz, °/√h, ...) instead of SI (U)"));
  act_reset_zoom_->setText(tr("&Reset zoom"));
  act_reset_zoom_->setToolTip(tr("Fit the axes to the data (Home)"));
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
  data_dock_->setWindowTitle(tr("Data"));
  results_dock_->setWindowTitle(tr("Results"));
  results_tabs_->setTabText(0, tr("Table 2 (run to run)"));
  results_tabs_->setTabText(1, tr("Bias accuracy"));
  results_tabs_->setTabText(2, tr("Regions"));
  results_tabs_->setTabText(3, tr("Import log"));
  import_log_->setPlaceholderText(tr("What the importer reported about the opened files appears here"));
  stat_box_->setToolTip(tr("Statistic: ADEV non-overlapping, OADEV overlapping Allan, MDEV modified, TDEV time, HDEV/OHDEV Hadamard, TOTDEV total"));
  const QStringList grids{tr("Octave τ"), tr("Decade τ (1-2-5)"), tr("Many τ (~20/decade)"), tr("All τ")};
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
}

void MainWindow::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) retranslate();
  QMainWindow::changeEvent(event);
}

// ---------------------------------------------------------------- jobs

void MainWindow::loadDemo() {
  const AnalysisSettings settings = doc_->settings();
  auto timer = std::make_shared<QElapsedTimer>();
  timer->start();
  jobs_->start(tr("Simulating the demo session"), [this, settings, timer](const ProgressFn& progress) {
    auto session = takeOrThrow(makeDemoSession([&](double f) { return reportProgress(progress, 0.6 * f); }));
    if (!session) return std::function<void()>();
    auto shared = std::make_shared<const Session>(std::move(*session));
    auto curves = takeOrThrow(
        computeCurves(*shared, settings, [&](double f) { return reportProgress(progress, 0.6 + 0.4 * f); }));
    if (!curves) return std::function<void()>();
    auto grid = std::make_shared<CurveGrid>(std::move(*curves));
    return std::function<void()>([this, shared, grid, settings, timer]() {
      last_import_options_ = {};
      import_summaries_.clear();
      if (export_controller_) export_controller_->setImportOptions({});
      showImportLog();
      doc_->setSession(shared, std::move(*grid), settings, QString::fromLatin1(kDemoSessionName.data()));
      last_load_ms_ = static_cast<double>(timer->nsecsElapsed()) / 1e6;
      statusBar()->showMessage(tr("Demo session ready in %1 s").arg(QLocale().toString(last_load_ms_ / 1000.0, 'f', 2)), 8000);
    });
  });
}

void MainWindow::openFiles(const QStringList& paths, const ImportOptions& options) {
  if (paths.isEmpty()) return;
  const AnalysisSettings settings = doc_->settings();
  std::vector<std::string> files;
  for (const QString& p : paths) files.push_back(QFile::encodeName(p).toStdString());
  auto timer = std::make_shared<QElapsedTimer>();
  timer->start();
  const QString source = paths.size() == 1 ? QFileInfo(paths.front()).fileName()
                                           : tr("%n files", nullptr, static_cast<int>(paths.size()));
  addRecentFile(paths);
  jobs_->start(tr("Importing %1").arg(source), [this, files, options, settings, timer, source](const ProgressFn& progress) {
    std::vector<ImportSummary> summaries;
    auto session = takeOrThrow(
        importFiles(files, options, &summaries, [&](double f) { return reportProgress(progress, 0.5 * f); }));
    if (!session) return std::function<void()>();
    auto shared = std::make_shared<const Session>(std::move(*session));
    auto curves = takeOrThrow(
        computeCurves(*shared, settings, [&](double f) { return reportProgress(progress, 0.5 + 0.5 * f); }));
    if (!curves) return std::function<void()>();
    auto grid = std::make_shared<CurveGrid>(std::move(*curves));
    int warnings = 0;
    for (const ImportSummary& s : summaries) warnings += static_cast<int>(s.warnings.size());
    auto kept = std::make_shared<std::vector<ImportSummary>>(std::move(summaries));
    return std::function<void()>([this, shared, grid, settings, timer, source, warnings, kept, options]() {
      last_import_options_ = options;
      import_summaries_ = std::move(*kept);
      // Projects and reports saved from now on replay this import exactly.
      if (export_controller_) export_controller_->setImportOptions(options);
      showImportLog();
      doc_->setSession(shared, std::move(*grid), settings, source);
      last_load_ms_ = static_cast<double>(timer->nsecsElapsed()) / 1e6;
      statusBar()->showMessage(tr("Loaded %1 (%n import warning(s))", nullptr, warnings).arg(source), 8000);
    });
  });
}

void MainWindow::showImportLog() {
  QStringList lines;
  for (const ImportSummary& s : import_summaries_) {
    lines << tr("%1: %2 rows, %3 Hz, %4 delimiter, %n warning(s)", nullptr, static_cast<int>(s.warnings.size()))
                 .arg(qs(s.path))
                 .arg(s.rows_read)
                 .arg(formatValue(s.rate_hz, 6), qs(s.delimiter_name));
    for (const ImportWarning& w : s.warnings)
      lines << (w.line > 0 ? tr("  line %1: %2").arg(w.line).arg(qs(w.message)) : QStringLiteral("  ") + qs(w.message));
    if (s.warnings_dropped > 0) lines << tr("  … and %1 more").arg(s.warnings_dropped);
  }
  import_log_->setPlainText(lines.join(QLatin1Char('\n')));
  int warnings = 0;
  for (const ImportSummary& s : import_summaries_) warnings += static_cast<int>(s.warnings.size());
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
  jobs_->start(tr("Computing %1").arg(statisticShortName(settings.stat)), [this, session, settings](const ProgressFn& progress) {
    auto curves = takeOrThrow(computeCurves(*session, settings, progress));
    if (!curves) return std::function<void()>();
    auto grid = std::make_shared<CurveGrid>(std::move(*curves));
    return std::function<void()>([this, grid, settings, session]() {
      if (doc_->sharedSession() != session) return;  // another session was loaded meanwhile
      doc_->setCurves(std::move(*grid), settings);
    });
  });
}

void MainWindow::runMonteCarlo(int row) {
  const int axes = doc_->axisCount();
  if (axes == 0 || row < 0) return;
  const int r = row / axes, a = row % axes;
  if (r >= fits_.size() || a >= fits_[r].size() || !fits_[r][a].fit) return;
  const NoiseModel model = fits_[r][a].fit->model;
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
  jobs_->start(tr("Monte Carlo check"), [this, model, options, caption](const ProgressFn& progress) {
    auto points = takeOrThrow(monteCarloBiasVariance(model, options, progress));
    if (!points) return std::function<void()>();
    auto shared = std::make_shared<std::vector<MonteCarloPoint>>(std::move(*points));
    return std::function<void()>([this, shared, caption]() {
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
  s.stat = stat;
  startRecompute(s);
}

void MainWindow::setTauGrid(TauGridKind grid) {
  AnalysisSettings s = doc_->settings();
  s.grid = grid;
  startRecompute(s);
}

void MainWindow::setCiLevel(double level) {
  AnalysisSettings s = doc_->settings();
  s.ci_level = level;
  startRecompute(s);
}

// ---------------------------------------------------------------- analysis and display

void MainWindow::refit() {
  QElapsedTimer timer;
  timer.start();
  fits_ = fitCurves(doc_->curves(), doc_->settings());
  last_refit_ms_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  int ok = 0, total = 0;
  for (const auto& run : fits_)
    for (const AxisFit& f : run) {
      ++total;
      ok += f.fit.has_value();
    }
  if (total > 0) {
    fit_status_->setText(tr("%1 of %2 curves fitted in %3 ms")
                             .arg(ok)
                             .arg(total)
                             .arg(QLocale().toString(last_refit_ms_, 'f', 1)));
  } else {
    fit_status_->clear();
  }
  refreshTables();
  emit analysisUpdated();
}

void MainWindow::refitLive(const QString& term, double tau_min, double tau_max) {
  AnalysisSettings s = doc_->settings();
  s.regions[term] = {tau_min, tau_max};
  QElapsedTimer timer;
  timer.start();
  fits_ = fitCurves(doc_->curves(), s);
  last_refit_ms_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  refreshTables();
  refreshPlot(false);
}

void MainWindow::refreshPlot(bool rescale) {
  if (!plot_ || !ci_style_box_) return;
  AllanPlotOptions options;
  options.theme = currentPlotTheme();
  options.ci = static_cast<CiStyle>(ci_style_box_->currentData().toInt());
  options.show_fits = act_fit_->isChecked();
  options.show_components = act_components_->isChecked();
  options.rescale = rescale;
  const QString unit = doc_->axisCount() > 0 ? prettyUnit(qs(doc_->session()->runs.front().axes.front().unit)) : QString();
  options.y_label = statisticAxisLabel(doc_->settings().stat, unit);
  AllanPlotContent content = buildPlotContent(*doc_, fits_);
  const RegionMap live = region_editor_->isDragging() ? region_editor_->regions() : doc_->settings().regions;
  content.regions.clear();  // the region editor draws them (interactive)
  plot_items_ = fillAllanPlot(plot_, content, options);
  region_editor_->setTheme(options.theme);
  region_editor_->setRegions(live);
  guides_->rebuild();
  plot_->replot();
}

void MainWindow::refreshTables() {
  if (!table2_tabs_) return;
  const Session* session = doc_->session();
  const int axes = doc_->axisCount();
  while (table2_.size() > axes) delete table2_.takeLast();
  while (table2_.size() < axes) {
    auto* t = new ResultTable(table2_tabs_);
    table2_.push_back(t);
    table2_tabs_->addTab(t, QString());
  }
  const bool datasheet = act_units_ && act_units_->isChecked();
  const std::array<bool, 5>& terms = doc_->settings().terms;
  const double alpha = 0.05;
  QVector<BiasRow> bias_rows;
  bias_accuracy_.clear();
  for (int r = 0; r < doc_->runCount(); ++r) {
    QVector<std::optional<BiasAccuracy>> row;
    for (int a = 0; a < axes; ++a) {
      const AxisFit* f = r < fits_.size() && a < fits_[r].size() ? &fits_[r][a] : nullptr;
      std::optional<BiasAccuracy> b;
      if (f && f->fit)
        if (auto acc = biasAccuracy(*f->fit)) b = acc.value();
      row.push_back(b);
    }
    bias_accuracy_.push_back(row);
  }
  for (int a = 0; a < axes; ++a) {
    const std::string& si_unit = session->runs.front().axes[a].unit;
    table2_tabs_->setTabText(a, qs(session->runs.front().axes[a].name));
    std::array<UnitChoice, 5> units;
    for (int t = 0; t < 5; ++t) units[t] = displayUnitFor(si_unit, quantityOf(static_cast<Term>(t)), datasheet);
    const UnitChoice rate_unit = displayUnitFor(si_unit, Quantity::Rate, datasheet);
    QStringList headers{tr("Run")};
    for (int t = 0; t < 5; ++t)
      if (terms[t]) headers << QStringLiteral("%1 (%2)").arg(QString::fromLatin1(kTerms[t]), units[t].label);
    headers << tr("τ_opt (s)") << tr("σ_min (%1)").arg(rate_unit.label) << tr("χ²/dof");
    // Per-run values (display units) for the run-to-run statistics; nullopt = not identified.
    std::array<std::vector<std::optional<double>>, 5> per_term;
    std::vector<std::optional<double>> per_tau, per_sigma;
    QVector<QStringList> rows;
    for (int r = 0; r < doc_->runCount(); ++r) {
      QStringList row{qs(session->runs[r].name)};
      const AxisFit* f = r < fits_.size() && a < fits_[r].size() ? &fits_[r][a] : nullptr;
      const std::optional<BiasAccuracy>& b = bias_accuracy_[r][a];
      BiasRow br;
      br.run = qs(session->runs[r].name);
      br.axis = qs(session->runs[r].axes[a].name);
      br.unit = rate_unit.label;
      if (f && f->fit) {
        for (int t = 0; t < 5; ++t) {
          if (!terms[t]) continue;
          const Coefficient& c = f->fit->coefficients[t];
          row << coefficientText(c, units[t].per_si);
          per_term[t].push_back(c.identified ? std::optional<double>(c.value * units[t].per_si) : std::nullopt);
        }
        if (b && b->has_minimum) {
          br.found = true;
          br.tau_opt = b->tau_opt;
          br.tau_opt_sigma = b->tau_opt_sigma;
          br.avar_min = b->var_min * rate_unit.per_si * rate_unit.per_si;
          br.avar_min_sigma = b->var_min_sigma * rate_unit.per_si * rate_unit.per_si;
          br.sigma_min = b->sigma_min * rate_unit.per_si;
          if (b->closed_form) br.note = tr("eq. 11 (N, B, K)");
          per_tau.push_back(b->tau_opt);
          per_sigma.push_back(b->sigma_min * rate_unit.per_si);
        } else {
          br.note = b && b->tau_opt_lower_bound > 0.0
                        ? tr("no minimum: τ_opt ≥ %1 s").arg(formatValue(b->tau_opt_lower_bound, 3))
                        : tr("no minimum in the model");
          per_tau.push_back(std::nullopt);
          per_sigma.push_back(std::nullopt);
        }
        row << (br.found ? withSigma(br.tau_opt, br.tau_opt_sigma) : QStringLiteral("—"))
            << (br.found ? withSigma(br.sigma_min, b->sigma_min_sigma * rate_unit.per_si) : QStringLiteral("—"))
            << formatValue(f->fit->reduced_chi2, 3);
      } else {
        for (int t = 0; t < 5; ++t) {
          if (!terms[t]) continue;
          row << QStringLiteral("—");
          per_term[t].push_back(std::nullopt);
        }
        per_tau.push_back(std::nullopt);
        per_sigma.push_back(std::nullopt);
        row << QString() << QString() << (f ? f->error : QString());
      }
      rows.push_back(row);
      bias_rows.push_back(br);
    }
    // Table 2 summary: mean, Student-t CI of the mean (n − 1 dof), run-to-run SD.
    if (doc_->runCount() >= 2) {
      auto summarise = [&](const std::vector<std::optional<double>>& v) {
        auto st = runStatistics(std::span<const std::optional<double>>(v), alpha);
        return st ? std::optional<RunStatistics>(st.value()) : std::nullopt;
      };
      std::vector<std::optional<RunStatistics>> columns;
      for (int t = 0; t < 5; ++t)
        if (terms[t]) columns.push_back(summarise(per_term[t]));
      columns.push_back(summarise(per_tau));
      columns.push_back(summarise(per_sigma));
      const QStringList labels{tr("mean"), tr("CI low (%1 %)").arg(formatValue(100 * (1 - alpha), 3)),
                               tr("CI high (%1 %)").arg(formatValue(100 * (1 - alpha), 3)), tr("SD (run to run)")};
      for (int k = 0; k < 4; ++k) {
        QStringList row{labels[k]};
        for (const auto& st : columns) {
          if (!st) { row << QStringLiteral("—"); continue; }
          const double v = k == 0 ? st->mean : k == 1 ? st->ci_low : k == 2 ? st->ci_high : st->sd;
          row << ((k == 1 || k == 2 || k == 3) && !st->has_interval ? QStringLiteral("—") : formatValue(v, 5));
        }
        row << QString();
        rows.push_back(row);
      }
    }
    table2_[a]->setContent(headers, rows);
    int column = 1;
    for (int t = 0; t < 5; ++t)
      if (terms[t])
        if (QTableWidgetItem* h = table2_[a]->horizontalHeaderItem(column++)) h->setToolTip(termTooltip(t));
  }
  bias_panel_->setRows(bias_rows);
}

void MainWindow::syncToolbar() {
  const AnalysisSettings& s = doc_->settings();
  const QSignalBlocker b1(stat_box_), b2(grid_box_), b3(ci_box_);
  stat_box_->setCurrentIndex(stat_box_->findData(static_cast<int>(s.stat)));
  grid_box_->setCurrentIndex(grid_box_->findData(static_cast<int>(s.grid)));
  int ci = 0;
  for (int i = 0; i < ci_box_->count(); ++i)
    if (std::abs(ci_box_->itemData(i).toDouble() - s.ci_level) < 1e-9) ci = i;
  ci_box_->setCurrentIndex(ci);
  for (int i = 0; i < 5; ++i) {
    const QSignalBlocker block(term_actions_[i]);
    term_actions_[i]->setChecked(s.terms[i]);
  }
  const QSignalBlocker block(act_weighted_);
  act_weighted_->setChecked(s.weighted_fit);
}

void MainWindow::setRegionTerm(const QString& term) {
  region_editor_->setActiveTerm(term);
  // While drawing regions the left button belongs to the editor; the wheel still zooms.
  plot_->setInteraction(QCP::iRangeDrag, term.isEmpty());
  const int index = term.isEmpty() ? 0 : QStringLiteral("QNBKR").indexOf(term) + 1;
  if (index >= 0 && index < region_actions_.size()) region_actions_[index]->setChecked(true);
}

void MainWindow::updateReadout(QMouseEvent* event) {
  const double tau = plot_->xAxis->pixelToCoord(event->position().x());
  const double sigma = plot_->yAxis->pixelToCoord(event->position().y());
  const QLocale loc;
  QString text = tr("τ = %1 s   σ = %2").arg(formatValue(tau, 4), formatValue(sigma, 4));
  // The local slope of the nearest visible curve, from the neighbouring points.
  double best_d = 20.0;
  QString slope;
  for (int r = 0; r < doc_->runCount(); ++r) {
    for (int a = 0; a < doc_->axisCount(); ++a) {
      const auto* c = doc_->curve(r, a);
      if (!c || !doc_->isShown(r, a) || c->size() < 2) continue;
      for (std::size_t i = 0; i < c->size(); ++i) {
        const double dx = plot_->xAxis->coordToPixel((*c)[i].tau) - event->position().x();
        const double dy = plot_->yAxis->coordToPixel((*c)[i].dev) - event->position().y();
        const double d = std::hypot(dx, dy);
        if (d >= best_d) continue;
        best_d = d;
        const std::size_t i0 = i == 0 ? 0 : i - 1, i1 = i + 1 < c->size() ? i + 1 : i;
        const double s = std::log((*c)[i1].dev / (*c)[i0].dev) / std::log((*c)[i1].tau / (*c)[i0].tau);
        slope = tr("   %1 · %2: σ(%3 s) = %4, local slope %5")
                    .arg(qs(doc_->session()->runs[r].name), qs(doc_->session()->runs[r].axes[a].name),
                         formatValue((*c)[i].tau, 4), formatValue((*c)[i].dev, 4),
                         loc.toString(s, 'f', 2));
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
  AllanPlotOptions options;  // exports default to the light theme
  options.theme = PlotTheme::Light;
  options.ci = static_cast<CiStyle>(ci_style_box_->currentData().toInt());
  options.show_fits = act_fit_->isChecked();
  options.show_components = act_components_->isChecked();
  const QString unit = doc_->axisCount() > 0 ? prettyUnit(qs(doc_->session()->runs.front().axes.front().unit)) : QString();
  options.y_label = statisticAxisLabel(doc_->settings().stat, unit);
  options.rescale = false;
  QCustomPlot offscreen;
  offscreen.resize(size.isEmpty() ? QSize(1200, 800) : size);
  fillAllanPlot(&offscreen, buildPlotContent(*doc_, fits_), options);
  offscreen.xAxis->setRange(plot_->xAxis->range());
  offscreen.yAxis->setRange(plot_->yAxis->range());
  RegionEditor regions(&offscreen);
  regions.setRegions(doc_->settings().regions);
  offscreen.replot();
  return exportPlot(&offscreen, path, format, offscreen.size(), scale, error);
}

void MainWindow::exportDialog() {
  QSettings settings;
  const QString folder = settings.value(QStringLiteral("folders/export"), last_folder_).toString();
  QString selected;
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export plot"), QDir(folder).filePath(QStringLiteral("allan.png")),
      tr("PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"), &selected);
  if (path.isEmpty()) return;
  settings.setValue(QStringLiteral("folders/export"), QFileInfo(path).absolutePath());
  QString error;
  const double scale = settings.value(QStringLiteral("export/scale"), 2.0).toDouble();
  if (!exportPlotTo(path, QSize(1200, 800), scale, &error)) QMessageBox::warning(this, tr("Export plot"), error);
  else statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 6000);
}

void MainWindow::openDialog() {
  const QStringList paths = QFileDialog::getOpenFileNames(
      this, tr("Open sensor logs"), last_folder_,
      tr("Logs (*.csv *.txt *.tsv *.dat *.log *.gz *.bag *.db3 *.mcap *.h5 *.hdf5 *.mat);;All files (*)"));
  if (paths.isEmpty()) return;
  last_folder_ = QFileInfo(paths.front()).absolutePath();
  ImportDialog dialog(paths, this);
  if (dialog.exec() != QDialog::Accepted) return;
  openFiles(paths, dialog.options());
}

void MainWindow::addRecentFile(const QStringList& paths) {
  for (const QString& p : paths) {
    const QString abs = QFileInfo(p).absoluteFilePath();
    recent_files_.removeAll(abs);
    recent_files_.prepend(abs);
  }
  while (recent_files_.size() > kMaxRecent) recent_files_.removeLast();
  QSettings().setValue(QStringLiteral("recentFiles"), recent_files_);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  for (const QString& p : std::as_const(recent_files_)) {
    QAction* a = recent_menu_->addAction(QFileInfo(p).fileName());
    a->setToolTip(p);
    connect(a, &QAction::triggered, this, [this, p]() {
      ImportDialog dialog({p}, this);
      if (dialog.exec() == QDialog::Accepted) openFiles({p}, dialog.options());
    });
  }
  recent_menu_->setEnabled(!recent_files_.isEmpty());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  if (paths.isEmpty()) return;
  ImportDialog dialog(paths, this);
  if (dialog.exec() == QDialog::Accepted) openFiles(paths, dialog.options());
}

void MainWindow::showAbout() {
  QMessageBox::about(
      this, tr("About Allanite"),
      tr("<h3>Allanite %1</h3>"
         "<p>An Allan-variance workbench for inertial sensors: Allan-family statistics with confidence "
         "intervals, the five-term IEEE noise model, and the optimal bias-averaging time after A. V. Rudyk.</p>"
         "<p>Licence: GNU General Public License, version 3 or later.</p>"
         "<p>Built with Qt %2, QCustomPlot, Eigen, Ceres Solver, Boost.Math and FFTW.</p>")
          .arg(QStringLiteral(ALLANITE_VERSION), QString::fromLatin1(qVersion())));
}

void MainWindow::setThemeChoice(int choice) {
  theme_choice_ = choice;
  applyTheme(static_cast<ThemeChoice>(choice));
  if (QAction* a = theme_group_->actions().value(choice)) a->setChecked(true);
  QSettings().setValue(QStringLiteral("theme"), themeKey(static_cast<ThemeChoice>(choice)));
  ts_view_->setTheme(currentPlotTheme());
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
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  if (!settings.contains(QStringLiteral("window/geometry"))) resize(1400, 900);
  recent_files_ = settings.value(QStringLiteral("recentFiles")).toStringList();
  last_folder_ = settings.value(QStringLiteral("folders/open")).toString();
  rebuildRecentMenu();
  {
    const QSignalBlocker block(act_units_);
    act_units_->setChecked(settings.value(QStringLiteral("units")).toString() == QLatin1String("datasheet"));
  }
  theme_choice_ = static_cast<int>(parseThemeKey(settings.value(QStringLiteral("theme")).toString()));
  if (QAction* a = theme_group_->actions().value(theme_choice_)) a->setChecked(true);
  const QString lang = settings.value(QStringLiteral("language"), QStringLiteral("system")).toString();
  for (QAction* a : language_group_->actions())
    if (a->data().toString() == lang) a->setChecked(true);
}

void MainWindow::writeSettings() const {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  settings.setValue(QStringLiteral("folders/open"), last_folder_);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  jobs_->cancel();
  jobs_->waitForFinished();
  writeSettings();
  event->accept();
}

}  // namespace allanite::ui

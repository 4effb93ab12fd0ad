// The Allanite workbench main window.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QMainWindow>
#include <QStringList>
#include <functional>
#include <optional>

#include "allanite/bias.hpp"
#include "allanite/import.hpp"
#include "dialogs/settings_dialog.hpp"
#include "model/analysis_document.hpp"
#include "plot/plot_exporter.hpp"

class QAction;
class QActionGroup;
class QComboBox;
class QCustomPlot;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QPushButton;
class QResizeEvent;
class QToolBar;
class QSplitter;
class QTabWidget;

namespace allanite::ui {

class AnalysisDocument;
class BiasPanel;
class DataPanel;
class ExportController;
class ImportDialog;
class JobRunner;
class JobStatusWidget;
class LanguageManager;
class RegionEditor;
class RegionPanel;
class ResultTable;
class SlopeGuides;
class TimeSeriesView;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // --- state, for tests and for the reports/project code ---
  // The Allan panes, one per quantity (curve group) of the session; pane 0 always exists.
  int paneCount() const { return static_cast<int>(panes_.size()); }
  QCustomPlot* panePlot(int pane) const { return panes_.value(pane).plot; }
  SlopeGuides* paneGuides(int pane) const { return panes_.value(pane).guides; }
  RegionEditor* paneRegions(int pane) const { return panes_.value(pane).regions; }
  const AllanPlotItems& paneItems(int pane) const { return panes_.at(pane).items; }  // of the last refresh
  QCustomPlot* plot() const { return panePlot(0); }
  AnalysisDocument* document() const { return doc_; }
  JobRunner* jobs() const { return jobs_; }
  SlopeGuides* slopeGuides() const { return paneGuides(0); }
  RegionEditor* regionEditor() const { return paneRegions(0); }
  TimeSeriesView* timeSeriesView() const { return ts_view_; }
  DataPanel* dataPanel() const { return data_panel_; }
  RegionPanel* regionPanel() const { return region_panel_; }
  BiasPanel* biasPanel() const { return bias_panel_; }
  ResultTable* table2(int axis) const;            // nullptr when out of range
  int table2Count() const;
  const AllanPlotItems& plotItems() const { return paneItems(0); }
  LanguageManager* language() const { return language_; }
  QAction* slopeGuidesAction() const { return act_guides_; }
  QAction* robustAction() const { return act_robust_; }
  QAction* classicCurveAction() const { return act_classic_; }
  QAction* undoAction() const { return act_undo_; }
  QAction* unitsAction() const { return act_units_; }
  QAction* redoAction() const { return act_redo_; }
  // Analysis → Fit term Q … R (0 … 4); nullptr when out of range.
  QAction* termAction(int term) const { return term >= 0 && term < term_actions_.size() ? term_actions_[term] : nullptr; }
  // Analysis → Select terms automatically (AnalysisSettings::select_terms).
  QAction* selectTermsAction() const { return act_select_terms_; }
  // View → Proposed regions (each pane's region proposal as dotted bands) and Analysis → Adopt
  // proposed regions (adoptProposedRegions).
  QAction* proposalsAction() const { return act_proposals_; }
  QAction* adoptProposalAction() const { return act_adopt_proposal_; }
  // Above Table 2: the requested terms, model selection and the term sets the fits chose.
  QLabel* modelInfo() const { return model_info_; }
  // Enabled after an import whose motion check found the sensor moving (and not yet cut).
  QAction* staticOnlyAction() const { return act_static_only_; }
  QToolBar* mainToolBar() const { return toolbar_; }
  QToolBar* plotToolBar() const { return plot_toolbar_; }
  QComboBox* statisticBox() const { return stat_box_; }
  QComboBox* tauGridBox() const { return grid_box_; }
  QComboBox* ciBox() const { return ci_box_; }
  QComboBox* ciStyleBox() const { return ci_style_box_; }  // CiStyle order: hidden, bars, band
  // The last job failure (code, file, line), as the status bar and the dialog showed it.
  const std::optional<Error>& lastError() const { return last_error_; }
  ExportController* exportController() const { return export_controller_; }
  QPlainTextEdit* importLog() const { return import_log_; }
  double lastLoadMs() const { return last_load_ms_; }

  // Asked when files are opened while a session is loaded: add them as runs or replace the session.
  enum class OpenChoice { AddRuns, Replace, Cancel };
  using OpenPrompt = std::function<OpenChoice(const QStringList& paths)>;
  void setOpenPrompt(OpenPrompt prompt) { open_prompt_ = std::move(prompt); }
  // The Open recent entries, newest first: each is the file set opened together.
  const QList<QStringList>& recentSets() const { return recent_sets_; }
  QMenu* recentMenu() const { return recent_menu_; }
  // Opens a recent set again (through the import dialog unless `options` are given).
  void openRecent(int index);

  // How a failed job is shown besides the status bar (default: a QMessageBox; tests inject one).
  using ErrorPrompt = std::function<void(const QString& title, const QString& text)>;
  void setErrorPrompt(ErrorPrompt prompt) { error_prompt_ = std::move(prompt); }

  // Runs the import dialog built for dropped, picked or recent files; true when the user accepted it
  // (default: dialog.exec(); tests inject one that reads and accepts the real dialog).
  using ImportPrompt = std::function<bool(ImportDialog& dialog)>;
  void setImportPrompt(ImportPrompt prompt) { import_prompt_ = std::move(prompt); }

  // --- actions without dialogs (the menus call these after asking) ---
  // Loads the demo session, with the document's settings (regions cleared) or the given ones.
  void loadDemo(const std::optional<AnalysisSettings>& settings = std::nullopt);  // job
  // Opens the files as a new session (or, if the user says so, as runs added to it). The curves are
  // computed with `settings` (a project's, regions kept) or the document's with its regions cleared
  // (they belong to the data they were drawn on); the new session adopts those settings.
  void openFiles(const QStringList& paths, const ImportOptions& options = {},
                 const std::optional<AnalysisSettings>& settings = std::nullopt);  // job
  void setStatistic(Statistic stat);                                // job (recompute)
  void setTauGrid(TauGridKind grid);                                // job
  void setCiLevel(double level);                                    // job
  void setRegionTerm(const QString& term);                          // "" = pan/zoom
  // Re-imports the session's files with each run cut to its longest static stretch (the motion
  // check's offer); the regions are cleared. A no-op when no motion was found.
  void analyseStaticOnly();                                         // job
  void runMonteCarlo(int bias_row);                                 // job; fills the bias panel
  // Takes each pane's region proposal (proposalRecord: the focus curve, else its first fitted one)
  // as that pane's quantity's weighting regions, with the model's terms (one undo entry); the
  // bands are then dragged like drawn ones. A no-op without a fit.
  void adoptProposedRegions();
  bool exportPlotTo(const QString& path, QSize size = {}, double scale = 1.0, QString* error = nullptr);
  void setThemeChoice(int choice);                                  // ThemeChoice as int
  bool setLanguage(const QString& code);
  void applyPreferences(const SettingsDialog::Values& values);     // stores and applies them

 protected:
  void closeEvent(QCloseEvent* event) override;
  void changeEvent(QEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void createActions();
  void createMenus();
  void createToolBar();
  void fitToolBars();    // wraps the plot tools onto a second row when one row does not fit
  void styleToolBars();  // checked toggles visible in the current palette
  [[nodiscard]] bool motionUncut() const;  // the import found motion and the runs were not cut
  void createDocks();
  void retranslate();
  void startRecompute(const AnalysisSettings& settings);
  void showImportLog();
  void showFitStatus();
  void refreshPlot(bool rescale);
  AllanPlotOptions plotOptions(int pane, PlotTheme theme, bool rescale) const;
  void setPaneCount(int count);
  void addPane();
  QVector<int> paneAxes(int pane) const;  // the axes pane `pane` shows
  void refreshTables();
  void refreshModelInfo();
  // The settings of a released region drag, fitted in a job and adopted with one undo entry.
  void commitRefit(const AnalysisSettings& settings, const QString& description);
  void syncToolbar();
  void updateReadout(QCustomPlot* plot, QMouseEvent* event);
  void addRecentFile(const QStringList& paths);
  void rebuildRecentMenu();
  void openDialog();
  // Shows the import dialog for `paths` through the import prompt; opens them when it is accepted.
  void importThroughDialog(const QStringList& paths);
  void exportDialog();
  void showAbout();
  void readSettings();
  void writeSettings() const;

  AnalysisDocument* doc_;
  JobRunner* jobs_;
  LanguageManager* language_;
  struct Pane {
    QCustomPlot* plot = nullptr;
    SlopeGuides* guides = nullptr;
    RegionEditor* regions = nullptr;
    AllanPlotItems items;
    QVector<QPair<int, int>> curve_keys;  // (run, axis) of items.curve_graphs
  };
  QVector<Pane> panes_;
  QSplitter* pane_area_ = nullptr;
  QString region_term_;
  TimeSeriesView* ts_view_ = nullptr;
  QTabWidget* central_tabs_ = nullptr;
  DataPanel* data_panel_ = nullptr;
  RegionPanel* region_panel_ = nullptr;
  BiasPanel* bias_panel_ = nullptr;
  QTabWidget* table2_tabs_ = nullptr;
  QVector<ResultTable*> table2_;
  JobStatusWidget* job_status_ = nullptr;
  QLabel* readout_ = nullptr;
  QLabel* fit_status_ = nullptr;
  QLabel* region_label_ = nullptr;
  QLabel* model_info_ = nullptr;
  QComboBox* stat_box_ = nullptr;
  QComboBox* grid_box_ = nullptr;
  QComboBox* ci_box_ = nullptr;
  QComboBox* ci_style_box_ = nullptr;
  QMenu* file_menu_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QMenu* edit_menu_ = nullptr;
  QMenu* view_menu_ = nullptr;
  QMenu* theme_menu_ = nullptr;
  QMenu* language_menu_ = nullptr;
  QMenu* analysis_menu_ = nullptr;
  QMenu* help_menu_ = nullptr;
  QToolBar* toolbar_ = nullptr;
  QToolBar* plot_toolbar_ = nullptr;   // curve display, region tools, reset zoom
  QDockWidget* data_dock_ = nullptr;
  QDockWidget* results_dock_ = nullptr;
  QTabWidget* results_tabs_ = nullptr;
  QPlainTextEdit* import_log_ = nullptr;
  QAction* act_open_ = nullptr;
  QAction* act_demo_ = nullptr;
  QAction* act_export_ = nullptr;
  QAction* act_quit_ = nullptr;
  QAction* act_undo_ = nullptr;
  QAction* act_redo_ = nullptr;
  QAction* act_copy_ = nullptr;
  QAction* act_guides_ = nullptr;
  QAction* act_components_ = nullptr;
  QAction* act_fit_ = nullptr;
  QAction* act_reset_zoom_ = nullptr;
  QAction* act_units_ = nullptr;
  QAction* act_about_ = nullptr;
  QAction* act_settings_ = nullptr;
  QAction* act_about_qt_ = nullptr;
  QAction* act_weighted_ = nullptr;
  QAction* act_robust_ = nullptr;
  QAction* act_classic_ = nullptr;
  QAction* act_static_only_ = nullptr;
  QAction* act_select_terms_ = nullptr;
  QAction* act_proposals_ = nullptr;
  QAction* act_adopt_proposal_ = nullptr;
  QPushButton* static_button_ = nullptr;  // the status bar's offer of act_static_only_
  QActionGroup* region_group_ = nullptr;
  QVector<QAction*> region_actions_;  // pan, Q, N, B, K, R
  QActionGroup* theme_group_ = nullptr;
  QActionGroup* language_group_ = nullptr;
  QVector<QAction*> term_actions_;    // fitted terms Q..R
  int theme_choice_ = 0;
  double last_load_ms_ = 0.0;
  std::optional<Error> last_error_;
  ErrorPrompt error_prompt_;
  OpenPrompt open_prompt_;
  ImportPrompt import_prompt_;
  QList<QStringList> recent_sets_;
  ExportController* export_controller_ = nullptr;
  QString last_folder_;
  bool live_pending_ = false;
  // A new session's curvesChanged is on its way: its settingsChanged leaves the plot to it (a
  // load drew every pane twice).
  bool session_redraw_pending_ = false;
  bool commit_running_ = false;  // a committed region refit runs as a job (commitRefit)
};

}  // namespace allanite::ui

// The workbench's exports and project files: File → Export report / Export curves / Export
// coefficients / Export Kalibr / Save project / Open project. Works on the AnalysisDocument only
// (never on the window); loading a project's data goes through an injected Loader. File choice and
// questions are injectable so tests never open a modal dialog.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <optional>

#include "allanite/analysis_record.hpp"
#include "allanite/import.hpp"
#include "jobs/job_runner.hpp"
#include "model/analysis_settings.hpp"
#include "project/project_file.hpp"

class QAction;
class QMenu;
class QWidget;

namespace allanite::ui {

class AnalysisDocument;

class ExportController : public QObject {
  Q_OBJECT

 public:
  enum class SaveKind { Report, Curves, Coefficients, Kalibr, Project };
  enum class MissingDataChoice { Relink, UseStoredResults, Cancel };
  // Returns the chosen path, or "" when the user cancelled.
  using SaveChooser = std::function<QString(SaveKind kind, const QString& suggested)>;
  using OpenChooser = std::function<QString(const QString& caption)>;
  using MissingDataAsker = std::function<MissingDataChoice(const QString& problem)>;
  using ErrorSink = std::function<void(const QString& message)>;
  // Runs `work` as a background job (the window's JobRunner); false when it cannot start one now
  // (another job is running): the report is then not written (an error says why), never written
  // on the GUI thread beside a running job.
  using JobStarter = std::function<bool(const QString& title, JobWork work)>;
  // How a project's data is loaded into the document (the window runs these as jobs) with the
  // project's settings (every one: curves, fit choices, regions, the options without a control).
  struct Loader {
    std::function<void(const AnalysisSettings& settings)> demo;
    std::function<void(const QStringList& paths, const ImportOptions& options, const AnalysisSettings& settings)> files;
  };

  // Adds the actions to `file_menu` (before its last separator, if any). The defaults use
  // QFileDialog / QMessageBox with `dialog_parent` (whose LanguageChange retranslates the actions).
  ExportController(AnalysisDocument* doc, QMenu* file_menu, QWidget* dialog_parent);
  void setLoader(Loader loader) { loader_ = std::move(loader); }

  void setSaveChooser(SaveChooser f) { save_chooser_ = std::move(f); }
  void setOpenChooser(OpenChooser f) { open_chooser_ = std::move(f); }
  void setMissingDataAsker(MissingDataAsker f) { missing_asker_ = std::move(f); }
  void setErrorSink(ErrorSink f) { error_sink_ = std::move(f); }
  void setJobStarter(JobStarter f) { job_starter_ = std::move(f); }
  // While a job runs (a computation, a load, a report being written) Report is disabled: its
  // record would be the one being replaced, and its job could not start.
  void setBusy(bool busy);

  // The current analysis as a record (curves, fits, bias accuracy, provenance with the SHA-256
  // computed when the data was loaded);
  // the stored results of an opened project whose data was not available, when that was chosen.
  [[nodiscard]] AnalysisRecord record() const;
  // The current state as a project (data references, import options, settings, results).
  [[nodiscard]] Result<Project> project() const;

  // The actions' work without dialogs (the actions call these after asking for a path).
  Status exportReport(const QString& path) const;                 // .pdf or .html
  // The Report action's way: plots drawn here, the file written by a job when a JobStarter is set
  // (its errors reach the job's failed(); a starter that refuses is an error to the ErrorSink),
  // else here (errors to the ErrorSink).
  void exportReportInBackground(const QString& path);
  Status exportCurves(const QString& path) const;                 // .csv or .json
  Status exportCoefficients(const QString& path) const;           // .csv or .json
  Status exportKalibr(const QString& path) const;                 // gyro = rad/s axes, accel = m/s^2 axes
  Status saveProjectTo(const QString& path);
  // Opens a project: checks the data (asking about missing/changed files), re-imports it and applies
  // the settings. Returns false when cancelled or failed (error reported).
  bool openProject(const QString& path);

  [[nodiscard]] bool usingStoredResults() const { return stored_.has_value(); }

  QAction* reportAction() const { return act_report_; }
  QAction* curvesAction() const { return act_curves_; }
  QAction* coefficientsAction() const { return act_coefficients_; }
  QAction* kalibrAction() const { return act_kalibr_; }
  QAction* saveProjectAction() const { return act_save_; }
  QAction* openProjectAction() const { return act_open_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void retranslate();
  void updateEnabled();
  void run(SaveKind kind);
  void report(const Status& status) const;

  AnalysisDocument* doc_;
  QWidget* dialog_parent_;
  Loader loader_;
  SaveChooser save_chooser_;
  OpenChooser open_chooser_;
  MissingDataAsker missing_asker_;
  ErrorSink error_sink_;
  JobStarter job_starter_;
  QStringList project_files_;               // data files of the opened project
  std::optional<AnalysisRecord> stored_;     // stored results in use (data missing)
  bool busy_ = false;                        // setBusy
  QAction* act_report_;
  QAction* act_curves_;
  QAction* act_coefficients_;
  QAction* act_kalibr_;
  QAction* act_save_;
  QAction* act_open_;
};

}  // namespace allanite::ui

// The workbench document: the loaded session, the analysis settings (with undo/redo), the
// analysis itself as the core pipeline returns it (pipeline.hpp: curves, fits, bias accuracy,
// run-to-run summary and tables in one AnalysisRecord, the same as `allanite-cli analyze`), the
// import provenance and which runs × axes are shown. No widgets: the main window wires views to
// it, and exports, reports and projects read its record.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QMap>
#include <QObject>
#include <QString>
#include <QVector>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "allanite/analysis_record.hpp"
#include "allanite/import.hpp"
#include "allanite/progress.hpp"
#include "allanite/series.hpp"
#include "allanite/statistics.hpp"
#include "model/analysis_settings.hpp"
#include "model/curve_groups.hpp"
#include "model/envelope_index.hpp"

class QUndoStack;

namespace allanite::ui {

// Where the data came from: how it was imported, what the importer said, and the SHA-256 of every
// source file (computed in the loading job, never on the GUI thread).
struct ImportProvenance {
  bool demo = false;
  ImportOptions options;                    // stored once, here
  std::vector<ImportSummary> summaries;     // one per file
  QMap<QString, QString> sha256;            // absolute path -> hex digest
};

// The classic (non-robust) curve of every run × axis, run-major like AnalysisRecord::axes.
using ClassicCurves = std::vector<std::vector<DevPoint>>;

// Everything a loading job produces; applied on the GUI thread with AnalysisDocument::setSession.
struct LoadedSession {
  std::shared_ptr<const Session> session;
  AnalysisRecord curves;               // core computeCurves: every run × axis, not fitted
  ClassicCurves classic;               // with robust curves: the classic ones beside them (else empty)
  std::vector<RunEnvelopes> envelopes; // per run: the time-series view's indexes (empty: none built)
  AnalysisSettings computed_with;
  QString source;
  ImportProvenance provenance;
};

// The curves of a session with the workbench's settings (core computeCurves; sources and import
// from the provenance), thread-safe.
Result<AnalysisRecord> computeSessionCurves(const Session& session, const AnalysisSettings& settings,
                                            const ImportProvenance& provenance, const ProgressFn& progress);
// With settings.robust: the classic curves of the same statistic, grid and level (core
// computeStatistic, non-Gaussian points flagged), drawn beside the robust ones but never fitted.
// Empty without robust. Thread-safe; fails like computeStatistic.
Result<ClassicCurves> computeClassicCurves(const Session& session, const AnalysisSettings& settings,
                                           const ProgressFn& progress);
// The loading steps, run in jobs (thread-safe): import (or simulate) -> hash -> curves.
Result<LoadedSession> loadFiles(const std::vector<std::string>& files, const ImportOptions& options,
                                const AnalysisSettings& settings, const QString& source, const ProgressFn& progress);
Result<LoadedSession> loadDemo(const AnalysisSettings& settings, const QString& source, const ProgressFn& progress);

class AnalysisDocument : public QObject {
  Q_OBJECT

 public:
  explicit AnalysisDocument(QObject* parent = nullptr);

  [[nodiscard]] const Session* session() const { return session_.get(); }
  // The time-series envelope indexes of run `run`, built with its load (null when none were).
  [[nodiscard]] RunEnvelopes envelopes(int run) const;
  [[nodiscard]] std::shared_ptr<const Session> sharedSession() const { return session_; }
  [[nodiscard]] QString sourceName() const { return source_; }
  [[nodiscard]] int runCount() const;
  [[nodiscard]] int axisCount() const;  // of the first run (all runs share their axes)
  // The axes grouped by quantity (one plot pane, legend and Table 2 per group).
  [[nodiscard]] const QVector<CurveGroup>& groups() const { return groups_; }
  [[nodiscard]] int groupOfAxis(int axis) const;  // -1 when out of range

  // Replaces the session, its curves and provenance; adopts the settings it was loaded with
  // (regions included), clears the undo history and refits. Emits resultsChanged, sessionChanged,
  // settingsChanged (when they differ) and last curvesChanged.
  void setSession(LoadedSession loaded);
  // Appends the runs of `loaded` to the session (File → Open, "Add as runs"): the regions, settings
  // and undo history stay. Fails (Layout) when its axes (names, units) differ from the session's, or
  // (Usage) when it was imported with other options (a project replays one import for every file).
  Status addRuns(LoadedSession loaded);
  [[nodiscard]] const ImportProvenance& provenance() const { return provenance_; }
  [[nodiscard]] const std::vector<DevPoint>* curve(int run, int axis) const;
  // Replaces the curves after a recomputation (computeSessionCurves); takes over their statistic,
  // grid, level and robust choice; refits.
  void setCurves(AnalysisRecord curves, const AnalysisSettings& computed_with, ClassicCurves classic = {});
  // The classic curve of a run × axis while the record's curves are robust; nullptr otherwise.
  [[nodiscard]] const std::vector<DevPoint>* classicCurve(int run, int axis) const;
  // View choice: draw the classic curve (lighter) behind the robust one.
  [[nodiscard]] bool showClassic() const { return show_classic_; }
  void setShowClassic(bool on);

  [[nodiscard]] const AnalysisSettings& settings() const { return settings_; }
  // Records an undoable change of the fit settings: terms, method, regions (a no-op when nothing
  // changed). Statistic, τ grid and CI level change only with new curves (setCurves).
  void changeSettings(const AnalysisSettings& settings, const QString& description);
  // Applies settings without an undo entry (used by the undo commands and project loading).
  void applySettings(const AnalysisSettings& settings);
  [[nodiscard]] QUndoStack* undoStack() const { return undo_; }

  // --- results (recomputed on every settings or curve change by core fitRecord) ---
  // The whole analysis: settings, sources, import, every run × axis (run-major) with its curve,
  // fit and bias accuracy, the run-to-run summary and tables, notes.
  [[nodiscard]] const AnalysisRecord& record() const { return record_; }
  // One run × axis of the record; nullptr when out of range.
  [[nodiscard]] const AxisRecord* axisRecord(int run, int axis) const;
  // The run-to-run statistics of one axis over the runs (empty for a single run).
  [[nodiscard]] const AxisSummary* runToRun(int axis) const;
  [[nodiscard]] double runToRunAlpha() const { return record_.settings.alpha; }
  [[nodiscard]] double lastRefitMs() const { return last_refit_ms_; }
  // Refits with one region changed but without an undo entry (while a band is dragged); `scope`
  // as in AnalysisSettings::scoped_regions, "" for every curve's.
  void refitLive(const QString& scope, Term term, double tau_min, double tau_max);
  // The committed end of a region drag, fitted off the GUI thread: prepareFit copies the record's
  // curves with the settings (the curves' own choices kept), runFit fits them in a job (core
  // fitRecord, thread-safe; a fit that fails on the settings clears the fits as refit does; only
  // a cancel fails), and adoptFit takes the result on the GUI thread with one undo entry (none
  // when the settings are unchanged). adoptFit refuses (false) a fit of curves that were replaced
  // meanwhile; restoreCommittedResults then (or after a cancelled job) puts back the results of
  // the current settings that a live drag overwrote.
  struct PreparedFit {
    AnalysisRecord record;
    AnalysisSettings settings;
    quint64 curves_generation = 0;
    double ms = 0.0;
  };
  [[nodiscard]] PreparedFit prepareFit(const AnalysisSettings& settings) const;
  static Status runFit(PreparedFit& fit, const ProgressFn& progress);
  bool adoptFit(PreparedFit fit, const QString& description);
  void restoreCommittedResults();
  // The scope of a band drawn on a group's pane: an axis's ("axis:gx") for "N@gx", else the group's.
  [[nodiscard]] QString bandScope(int group, const BandKey& key) const;
  // The bands a quantity group's pane shows, keyed for its region editor: "N" (the group's own, else
  // every curve's) and "N@gx" (one axis of the group, every run).
  [[nodiscard]] RegionMap groupBands(int group) const;
  // Where an axis's band of `term` comes from: "axis:NAME", the group key, "" (every curve's), or
  // a null string when the axis has none.
  [[nodiscard]] QString regionScopeOf(int axis, Term term) const;
  // "run 1 · gx" for every run × axis whose fit uses the band (scope, term).
  [[nodiscard]] QStringList curvesOfBand(const QString& scope, Term term) const;

  [[nodiscard]] bool isShown(int run, int axis) const;
  void setShown(int run, int axis, bool shown);
  // Several run × axis at once (a grid legend's row or column): one visibilityChanged.
  void setShown(const QVector<QPair<int, int>>& curves, bool shown);
  // The run × axis whose fit components are drawn.
  [[nodiscard]] int focusRun() const { return focus_run_; }
  [[nodiscard]] int focusAxis() const { return focus_axis_; }
  void setFocus(int run, int axis);

 signals:
  void sessionChanged();
  void curvesChanged();
  // `previous` lets observers decide between a recomputation (statistic, grid, CI) and a refit.
  void settingsChanged(const allanite::AnalysisSettings& previous);
  // After every refit (fits, bias accuracy and run-to-run statistics are new). `live`: a dragged
  // region, the settings are unchanged.
  void resultsChanged(bool live);
  void visibilityChanged();

 private:
  void refit(const AnalysisSettings& settings, bool live);
  // Takes a fitted record and its settings (SettingsCommand's first redo after adoptFit).
  void adoptResults(const AnalysisSettings& settings, AnalysisRecord record, double ms);
  friend class SettingsCommand;
  [[nodiscard]] int axisIndex(int run, int axis) const;  // into record_.axes, -1 when out of range

  std::shared_ptr<const Session> session_;
  std::vector<RunEnvelopes> envelopes_;  // per run of session_
  QString source_;
  QVector<CurveGroup> groups_;
  ImportProvenance provenance_;
  AnalysisSettings settings_;
  AnalysisRecord record_;
  ClassicCurves classic_;  // parallel to record_.axes, or empty
  bool show_classic_ = true;
  double last_refit_ms_ = 0.0;
  quint64 curves_generation_ = 0;              // new curves (setSession, addRuns, setCurves)
  std::optional<AnalysisRecord> before_live_;  // the record of settings_ while a live drag runs
  QVector<QVector<bool>> shown_;
  int focus_run_ = 0;
  int focus_axis_ = 0;
  QUndoStack* undo_;
};

}  // namespace allanite::ui

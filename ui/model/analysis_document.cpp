// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/analysis_document.hpp"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QUndoStack>
#include <algorithm>
#include <atomic>
#include <exception>
#include <set>
#include <string>
#include <system_error>
#include <thread>

#include "allanite/demo.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"
#include "allanite/sha256.hpp"
#include "model/settings_command.hpp"

namespace allanite::ui {
namespace {

// Hashes every distinct source file of the session (provenance for reports and projects).
Status hashSources(const Session& session, QMap<QString, QString>* out, const ProgressFn& progress) {
  std::set<std::string> seen;
  for (const Run& run : session.runs) {
    if (run.source_path.empty() || !seen.insert(run.source_path).second) continue;
    auto h = sha256File(run.source_path, progress);
    if (!h) return h.error();
    out->insert(QFileInfo(QString::fromStdString(run.source_path)).absoluteFilePath(), QString::fromStdString(*h));
  }
  return Ok{};
}

Result<LoadedSession> finishLoad(Session session, const AnalysisSettings& settings, const QString& source,
                                 ImportProvenance provenance, const ProgressFn& progress, double from) {
  LoadedSession out;
  auto shared = std::make_shared<const Session>(std::move(session));
  // The hash reads the whole file again (4.8 GB for a 10-hour 1 kHz log, seconds on one core):
  // it runs on a thread of its own beside the curves, whose phase and noise identification leave
  // a core free much of the time, and stops when they fail or are cancelled. The time-series
  // view's envelope indexes follow on the same thread.
  std::atomic<bool> stop_hash{false};
  Status hashed = Ok{};
  auto hash = [&]() noexcept {
    try {
      hashed = hashSources(*shared, &provenance.sha256, [&](double) { return !stop_hash.load(); });
      if (hashed && !stop_hash.load()) out.envelopes = buildEnvelopes(*shared);
    } catch (const std::exception& e) {
      hashed = Error::io(std::string("cannot hash the sources: ") + e.what());
    }
  };
  std::thread hasher;
  try {
    hasher = std::thread(hash);
  } catch (const std::system_error&) {  // no thread: hash here first
    hash();
  }
  struct Join {
    std::thread& t;
    std::atomic<bool>& stop;
    ~Join() {  // every way out, a throw included, joins (a joinable thread's destructor terminates)
      if (!t.joinable()) return;
      stop = true;
      t.join();
    }
  } join{hasher, stop_hash};
  // With robust curves the classic ones follow in the same job (the last tenth of its progress).
  const double split = settings.robust ? from + 0.9 * (1.0 - from) : 1.0;
  auto curves = computeSessionCurves(*shared, settings, provenance,
                                     [&](double f) { return reportProgress(progress, from + (split - from) * f); });
  if (!curves) return curves.error();
  auto classic = computeClassicCurves(*shared, settings,
                                      [&](double f) { return reportProgress(progress, split + (1.0 - split) * f); });
  if (!classic) return classic.error();
  if (hasher.joinable()) hasher.join();
  if (!hashed) return hashed.error();
  out.classic = std::move(*classic);
  out.session = std::move(shared);
  out.curves = std::move(*curves);
  out.computed_with = settings;
  out.source = source;
  out.provenance = std::move(provenance);
  return out;
}

// One source record per input file: what the importer said, with the hash taken at loading.
std::vector<SourceRecord> sourceRecords(const ImportProvenance& provenance) {
  std::vector<SourceRecord> out;
  for (const ImportSummary& summary : provenance.summaries) {
    SourceRecord s = makeSourceRecord(summary);
    s.path = QFileInfo(QString::fromStdString(summary.path)).absoluteFilePath().toStdString();
    s.sha256 = provenance.sha256.value(QString::fromStdString(s.path)).toStdString();
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

Result<AnalysisRecord> computeSessionCurves(const Session& session, const AnalysisSettings& settings,
                                            const ImportProvenance& provenance, const ProgressFn& progress) {
  AnalysisProvenance p;
  if (!provenance.demo && !provenance.summaries.empty()) {
    p.sources = sourceRecords(provenance);
    p.import = provenance.options;
  }
  // Only the curves: the document fits them (fitRecord) on the GUI thread with the settings of the
  // moment. With a fit ahead the engine computes every point's edf even when no interval is shown.
  return allanite::computeCurves(session, settings, std::move(p), progress);
}

Result<ClassicCurves> computeClassicCurves(const Session& session, const AnalysisSettings& settings,
                                           const ProgressFn& progress) {
  ClassicCurves out;
  if (!settings.robust) return out;
  // Core computeCurves' classic branch (non-Gaussian points flagged, intervals as shown), unfitted.
  AnalysisSettings classic = settings;
  classic.robust = false;
  classic.do_fit = false;
  auto rec = allanite::computeCurves(session, classic, {}, progress);
  if (!rec) return rec.error();
  out.reserve(rec->axes.size());
  for (AxisRecord& a : rec->axes) out.push_back(std::move(a.curve));
  return out;
}

Result<LoadedSession> loadFiles(const std::vector<std::string>& files, const ImportOptions& options,
                                const AnalysisSettings& settings, const QString& source, const ProgressFn& progress) {
  ImportProvenance provenance;
  provenance.options = options;
  auto session = importFiles(files, options, &provenance.summaries, [&](double f) { return reportProgress(progress, 0.5 * f); });
  if (!session) return session.error();
  return finishLoad(std::move(*session), settings, source, std::move(provenance), progress, 0.5);
}

Result<LoadedSession> loadDemo(const AnalysisSettings& settings, const QString& source, const ProgressFn& progress) {
  ImportProvenance provenance;
  provenance.demo = true;
  auto session = makeDemoSession([&](double f) { return reportProgress(progress, 0.6 * f); });
  if (!session) return session.error();
  return finishLoad(std::move(*session), settings, source, std::move(provenance), progress, 0.6);
}

AnalysisDocument::AnalysisDocument(QObject* parent) : QObject(parent), undo_(new QUndoStack(this)) {}

RunEnvelopes AnalysisDocument::envelopes(int run) const {
  return run >= 0 && run < static_cast<int>(envelopes_.size()) ? envelopes_[static_cast<std::size_t>(run)] : RunEnvelopes{};
}

int AnalysisDocument::runCount() const { return session_ ? static_cast<int>(session_->runs.size()) : 0; }

int AnalysisDocument::axisCount() const {
  return runCount() > 0 ? static_cast<int>(session_->runs.front().axes.size()) : 0;
}

void AnalysisDocument::setSession(LoadedSession loaded) {
  const AnalysisSettings previous = settings_;
  // Every setting the load was started with (the caller cleared the regions unless they belong to
  // this data, as a project's do).
  settings_ = loaded.computed_with;
  session_ = std::move(loaded.session);
  envelopes_ = std::move(loaded.envelopes);
  envelopes_.resize(session_ ? session_->runs.size() : 0);  // none: the view scans a run itself
  source_ = loaded.source;
  groups_ = session_ ? curveGroups(*session_) : QVector<CurveGroup>{};
  provenance_ = std::move(loaded.provenance);
  record_ = std::move(loaded.curves);
  classic_ = std::move(loaded.classic);
  if (session_) record_.session = session_->name.empty() ? source_.toStdString() : session_->name;
  shown_.clear();
  for (int r = 0; r < runCount(); ++r)
    shown_.push_back(QVector<bool>(static_cast<int>(session_->runs[r].axes.size()), true));
  focus_run_ = 0;
  focus_axis_ = 0;
  undo_->clear();
  ++curves_generation_;
  refit(settings_, false);
  emit sessionChanged();
  // The settings before the curves: a view redraws once, on curvesChanged.
  if (!(previous == settings_)) emit settingsChanged(previous);
  emit curvesChanged();
}

Status AnalysisDocument::addRuns(LoadedSession loaded) {
  if (!session_ || provenance_.demo) {
    setSession(std::move(loaded));
    return Ok{};
  }
  const Session& added = *loaded.session;
  const Run& ours = session_->runs.front();
  auto describe = [](const Run& run) {
    std::string s;
    for (const Axis& a : run.axes) s += (s.empty() ? "" : ", ") + a.name + " [" + a.unit + "]";
    return s;
  };
  for (const Run& run : added.runs) {
    bool same = run.axes.size() == ours.axes.size();
    for (std::size_t a = 0; same && a < run.axes.size(); ++a)
      same = run.axes[a].name == ours.axes[a].name && run.axes[a].unit == ours.axes[a].unit;
    if (!same)
      return Error{ErrorCode::Layout,
                   QCoreApplication::translate("AnalysisDocument", "the added runs' axes (%1) differ from the session's (%2)")
                       .arg(QString::fromStdString(describe(run)), QString::fromStdString(describe(ours)))
                       .toStdString(),
                   run.source_path, 0, 0};
  }
  const ImportOptions& o = provenance_.options;
  const ImportOptions& n = loaded.provenance.options;
  if (o.delimiter != n.delimiter || o.decimal_comma != n.decimal_comma || o.rate_hz != n.rate_hz ||
      o.time_column != n.time_column || o.no_time_column != n.no_time_column || o.time_unit != n.time_unit ||
      o.columns != n.columns || o.scales != n.scales || o.units != n.units || o.kind != n.kind || o.gaps != n.gaps ||
      o.static_only != n.static_only || o.spikes.policy != n.spikes.policy || o.spikes.k != n.spikes.k ||
      o.topic != n.topic || o.datasets != n.datasets)
    return Error{ErrorCode::Usage,
                 QCoreApplication::translate("AnalysisDocument",
                                             "added runs must be imported with the session's import options")
                     .toStdString(),
                 {}, 0, 0};
  auto merged = std::make_shared<Session>(*session_);
  for (const Run& run : added.runs) merged->runs.push_back(run);
  session_ = std::move(merged);
  envelopes_.resize(session_->runs.size() - added.runs.size());
  loaded.envelopes.resize(added.runs.size());
  for (auto& e : loaded.envelopes) envelopes_.push_back(std::move(e));
  // Classic curves only while every run has them (the added runs were computed with these settings).
  if (classic_.size() + loaded.classic.size() == record_.axes.size() + loaded.curves.axes.size() && !loaded.classic.empty())
    for (auto& c : loaded.classic) classic_.push_back(std::move(c));
  else classic_.clear();
  for (auto& axis : loaded.curves.axes) record_.axes.push_back(std::move(axis));
  for (auto& src : loaded.curves.sources) record_.sources.push_back(std::move(src));
  for (const Run& run : added.runs) shown_.push_back(QVector<bool>(static_cast<int>(run.axes.size()), true));
  for (auto& s : loaded.provenance.summaries) provenance_.summaries.push_back(std::move(s));
  for (auto it = loaded.provenance.sha256.cbegin(); it != loaded.provenance.sha256.cend(); ++it)
    provenance_.sha256.insert(it.key(), it.value());
  source_ = QCoreApplication::translate("AnalysisDocument", "%n run(s)", nullptr, runCount());
  ++curves_generation_;
  refit(settings_, false);
  emit sessionChanged();
  emit curvesChanged();
  return Ok{};
}

int AnalysisDocument::groupOfAxis(int axis) const {
  for (int g = 0; g < groups_.size(); ++g)
    if (groups_[g].axes.contains(axis)) return g;
  return -1;
}

int AnalysisDocument::axisIndex(int run, int axis) const {
  if (!session_ || run < 0 || run >= runCount() || axis < 0) return -1;
  std::size_t index = 0;
  for (int r = 0; r < run; ++r) index += session_->runs[static_cast<std::size_t>(r)].axes.size();
  if (axis >= static_cast<int>(session_->runs[static_cast<std::size_t>(run)].axes.size())) return -1;
  index += static_cast<std::size_t>(axis);
  return index < record_.axes.size() ? static_cast<int>(index) : -1;
}

const AxisRecord* AnalysisDocument::axisRecord(int run, int axis) const {
  const int i = axisIndex(run, axis);
  return i < 0 ? nullptr : &record_.axes[static_cast<std::size_t>(i)];
}

const std::vector<DevPoint>* AnalysisDocument::curve(int run, int axis) const {
  const AxisRecord* a = axisRecord(run, axis);
  return a ? &a->curve : nullptr;
}

const AxisSummary* AnalysisDocument::runToRun(int axis) const {
  if (runCount() < 2 || axis < 0 || axis >= axisCount()) return nullptr;
  const std::string& name = session_->runs.front().axes[static_cast<std::size_t>(axis)].name;
  for (const AxisSummary& s : record_.summary)
    if (s.axis == name) return &s;
  return nullptr;
}

const std::vector<DevPoint>* AnalysisDocument::classicCurve(int run, int axis) const {
  const int i = axisIndex(run, axis);
  if (i < 0 || !record_.settings.robust || classic_.size() != record_.axes.size()) return nullptr;
  return &classic_[static_cast<std::size_t>(i)];
}

void AnalysisDocument::setShowClassic(bool on) {
  if (show_classic_ == on) return;
  show_classic_ = on;
  emit visibilityChanged();
}

void AnalysisDocument::setCurves(AnalysisRecord curves, const AnalysisSettings& computed_with, ClassicCurves classic) {
  settings_.curves = computed_with.curves;
  settings_.robust = computed_with.robust;
  const std::string name = record_.session;
  record_ = std::move(curves);
  record_.session = name;
  classic_ = std::move(classic);
  ++curves_generation_;
  refit(settings_, false);
  emit curvesChanged();
}

void AnalysisDocument::changeSettings(const AnalysisSettings& settings, const QString& description) {
  // Everything but the curves' choices (statistic, grid, level, robust), which follow setCurves.
  AnalysisSettings fit_only = settings;
  fit_only.curves = settings_.curves;
  fit_only.robust = settings_.robust;
  if (fit_only == settings_) return;
  undo_->push(new SettingsCommand(this, settings_, fit_only, description));
}

void AnalysisDocument::applySettings(const AnalysisSettings& settings) {
  const AnalysisSettings previous = settings_;
  // Statistic, grid, level and robust follow the curves (set by setCurves); undo covers the rest
  // (terms, method, regions, Gauss-Markov, alpha, iterations, display units).
  const StatOptions curves = settings_.curves;
  const bool robust = settings_.robust;
  settings_ = settings;
  settings_.curves = curves;
  settings_.robust = robust;
  refit(settings_, false);
  emit settingsChanged(previous);
}

void AnalysisDocument::refitLive(const QString& scope, Term term, double tau_min, double tau_max) {
  if (!before_live_) before_live_ = record_;  // the curves are small: a few hundred points per axis
  AnalysisSettings s = settings_;
  setBand(s, scope, term, TauRange{tau_min, tau_max});
  refit(s, true);
}

QString AnalysisDocument::bandScope(int group, const BandKey& key) const {
  if (!key.axis.isEmpty()) return QString::fromStdString(axisRegionKey(key.axis.toStdString()));
  return group >= 0 && group < groups_.size() ? groups_[group].key : QString();
}

RegionMap AnalysisDocument::groupBands(int group) const {
  RegionMap bands;
  const auto add = [&](const QString& scope, const QString& axis) {
    if (const RegionSet* set = regionsOf(settings_, scope))
      for (Term t : kAllTerms)
        if (const auto& r = (*set)[static_cast<std::size_t>(termIndex(t))]) bands[bandKeyText(t, axis)] = {r->tau_min, r->tau_max};
  };
  add(QString(), QString());
  if (group < 0 || group >= groups_.size()) return bands;
  const CurveGroup& g = groups_[group];
  add(g.key, QString());  // the group's own replace every curve's
  if (!session_ || session_->runs.empty()) return bands;
  for (int a : g.axes) {
    const std::string& name = session_->runs.front().axes[static_cast<std::size_t>(a)].name;
    add(bandScope(group, BandKey{Term::N, QString::fromStdString(name)}), QString::fromStdString(name));
  }
  return bands;
}

QString AnalysisDocument::regionScopeOf(int axis, Term term) const {
  if (!session_ || session_->runs.empty() || axis < 0 || axis >= axisCount()) return {};
  const Axis& a = session_->runs.front().axes[static_cast<std::size_t>(axis)];
  // Core's order (an axis's own, its quantity's, every curve's): the one the fit uses.
  const auto scope = settings_.regionScopeFor(a.name, a.unit, term);
  if (!scope) return {};
  return scope->empty() ? QStringLiteral("") : QString::fromStdString(*scope);  // "" (not null): every curve's
}

QStringList AnalysisDocument::curvesOfBand(const QString& scope, Term term) const {
  QStringList out;
  if (!session_) return out;
  for (int a = 0; a < axisCount(); ++a) {
    const QString from = regionScopeOf(a, term);
    if (from.isNull() || from != scope) continue;
    for (const Run& run : session_->runs)
      out << QStringLiteral("%1 · %2").arg(QString::fromStdString(run.name),
                                          QString::fromStdString(run.axes[static_cast<std::size_t>(a)].name));
  }
  return out;
}

AnalysisDocument::PreparedFit AnalysisDocument::prepareFit(const AnalysisSettings& settings) const {
  PreparedFit fit;
  fit.record = record_;
  fit.settings = settings;
  fit.settings.curves = settings_.curves;  // they follow the curves (setCurves)
  fit.settings.robust = settings_.robust;
  fit.curves_generation = curves_generation_;
  return fit;
}

Status AnalysisDocument::runFit(PreparedFit& fit, const ProgressFn& progress) {
  QElapsedTimer timer;
  timer.start();
  if (auto st = fitRecord(fit.record, fit.settings, progress); !st) {
    if (st.error().code == ErrorCode::Cancelled) return st;
    // As refit: invalid settings leave the curves without fits and say why.
    for (AxisRecord& a : fit.record.axes) clearAxisFit(a);
    fit.record.summary.clear();
    fit.record.tables.clear();
    fit.record.notes = {st.error().message};
  }
  fit.ms = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  return Ok{};
}

bool AnalysisDocument::adoptFit(PreparedFit fit, const QString& description) {
  if (fit.curves_generation != curves_generation_) return false;
  if (fit.settings == settings_) {
    adoptResults(settings_, std::move(fit.record), fit.ms);
    return true;
  }
  undo_->push(new SettingsCommand(this, settings_, fit.settings, description,
                                  std::make_shared<AnalysisRecord>(std::move(fit.record)), fit.ms));
  return true;
}

void AnalysisDocument::restoreCommittedResults() {
  if (!before_live_) return;
  record_ = std::move(*before_live_);
  before_live_.reset();
  emit resultsChanged(false);
}

void AnalysisDocument::adoptResults(const AnalysisSettings& settings, AnalysisRecord record, double ms) {
  const AnalysisSettings previous = settings_;
  settings_ = settings;
  settings_.curves = previous.curves;
  settings_.robust = previous.robust;
  const std::string name = record_.session;
  record_ = std::move(record);
  record_.session = name;
  before_live_.reset();
  last_refit_ms_ = ms;
  emit resultsChanged(false);
  if (!(previous == settings_)) emit settingsChanged(previous);
}

void AnalysisDocument::refit(const AnalysisSettings& settings, bool live) {
  QElapsedTimer timer;
  timer.start();
  if (!live) before_live_.reset();
  // The core pipeline's steps 2-4 (fit, bias accuracy, run-to-run summary and tables): the same
  // numbers as `allanite-cli analyze`. It fails only on invalid settings, which the controls
  // cannot produce; the record then keeps its curves and says why in its notes.
  // During a drag (live): one GLS step under the covariance of each solve's start model; the
  // full iterated fit runs when the region is committed (mouse release).
  AnalysisSettings core = settings;
  if (live) core.fit.reweight_steps = 1;
  if (auto st = fitRecord(record_, core); !st) {
    for (AxisRecord& a : record_.axes) clearAxisFit(a);
    record_.summary.clear();
    record_.tables.clear();
    record_.notes = {st.error().message};
  }
  last_refit_ms_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  emit resultsChanged(live);
}

bool AnalysisDocument::isShown(int run, int axis) const {
  return run >= 0 && run < shown_.size() && axis >= 0 && axis < shown_[run].size() && shown_[run][axis];
}

void AnalysisDocument::setShown(int run, int axis, bool shown) {
  if (run < 0 || run >= shown_.size() || axis < 0 || axis >= shown_[run].size()) return;
  if (shown_[run][axis] == shown) return;
  shown_[run][axis] = shown;
  emit visibilityChanged();
}

void AnalysisDocument::setShown(const QVector<QPair<int, int>>& curves, bool shown) {
  bool changed = false;
  for (const auto& [run, axis] : curves) {
    if (run < 0 || run >= shown_.size() || axis < 0 || axis >= shown_[run].size() || shown_[run][axis] == shown) continue;
    shown_[run][axis] = shown;
    changed = true;
  }
  if (changed) emit visibilityChanged();
}

void AnalysisDocument::setFocus(int run, int axis) {
  if (run == focus_run_ && axis == focus_axis_) return;
  focus_run_ = run;
  focus_axis_ = axis;
  emit visibilityChanged();
}

}  // namespace allanite::ui

// SPDX-License-Identifier: GPL-3.0-or-later
#include "export/export_controller.hpp"

#include <QAction>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <memory>
#include <set>

#include "allanite/bias.hpp"
#include "allanite/export.hpp"
#include "allanite/kalibr.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"
#include "export/report_writer.hpp"
#include "model/analysis_document.hpp"
#include "project/project_replay.hpp"

namespace allanite::ui {
namespace {

bool isJson(const QString& path) { return QFileInfo(path).suffix().compare(QLatin1String("json"), Qt::CaseInsensitive) == 0; }

Status writeText(const QString& path, const std::string& text) {
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly) || f.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()) ||
      !f.commit())
    return Error{ErrorCode::Io, ExportController::tr("cannot write the file: %1").arg(f.errorString()).toStdString(),
                 path.toStdString(), 0, 0};
  return Ok{};
}

}  // namespace

ExportController::ExportController(AnalysisDocument* doc, QMenu* file_menu, QWidget* dialog_parent)
    : QObject(doc),
      doc_(doc),
      dialog_parent_(dialog_parent),
      act_report_(new QAction(this)),
      act_curves_(new QAction(this)),
      act_coefficients_(new QAction(this)),
      act_kalibr_(new QAction(this)),
      act_save_(new QAction(this)),
      act_open_(new QAction(this)) {
  save_chooser_ = [this](SaveKind kind, const QString& suggested) {
    QString filter;
    switch (kind) {
      case SaveKind::Report: filter = tr("PDF report (*.pdf);;HTML report (*.html)"); break;
      case SaveKind::Curves:
      case SaveKind::Coefficients: filter = tr("CSV (*.csv);;JSON (*.json)"); break;
      case SaveKind::Kalibr: filter = tr("Kalibr IMU file (*.yaml)"); break;
      case SaveKind::Project: filter = tr("Allanite project (*.allanite)"); break;
    }
    return QFileDialog::getSaveFileName(dialog_parent_, tr("Export"), suggested, filter);
  };
  open_chooser_ = [this](const QString& caption) { return QFileDialog::getOpenFileName(dialog_parent_, caption); };
  missing_asker_ = [this](const QString& problem) {
    QMessageBox box(QMessageBox::Warning, tr("Project data"), problem, QMessageBox::NoButton, dialog_parent_);
    QPushButton* relink = box.addButton(tr("Relink…"), QMessageBox::AcceptRole);
    QPushButton* stored = box.addButton(tr("Use the stored results"), QMessageBox::ActionRole);
    box.addButton(QMessageBox::Cancel);
    box.exec();
    if (box.clickedButton() == relink) return MissingDataChoice::Relink;
    if (box.clickedButton() == stored) return MissingDataChoice::UseStoredResults;
    return MissingDataChoice::Cancel;
  };
  error_sink_ = [this](const QString& message) { QMessageBox::warning(dialog_parent_, tr("Allanite"), message); };

  connect(act_report_, &QAction::triggered, this, [this] { run(SaveKind::Report); });
  connect(act_curves_, &QAction::triggered, this, [this] { run(SaveKind::Curves); });
  connect(act_coefficients_, &QAction::triggered, this, [this] { run(SaveKind::Coefficients); });
  connect(act_kalibr_, &QAction::triggered, this, [this] { run(SaveKind::Kalibr); });
  connect(act_save_, &QAction::triggered, this, [this] { run(SaveKind::Project); });
  connect(act_open_, &QAction::triggered, this, [this] {
    const QString path = open_chooser_(tr("Open project"));
    if (!path.isEmpty()) openProject(path);
  });
  act_save_->setShortcut(QKeySequence::Save);

  if (file_menu) {
    // Before the final separator (which precedes Quit), as a group of their own.
    QAction* before = nullptr;
    const auto actions = file_menu->actions();
    for (int i = actions.size() - 1; i >= 0; --i)
      if (actions[i]->isSeparator()) {
        before = actions[i];
        break;
      }
    QList<QAction*> mine{act_open_, act_save_, nullptr, act_report_, act_curves_, act_coefficients_, act_kalibr_};
    file_menu->insertSeparator(before);
    for (QAction* a : mine) {
      if (a) file_menu->insertAction(before, a);
      else file_menu->insertSeparator(before);
    }
  }
  connect(doc_, &AnalysisDocument::sessionChanged, this, [this] {
    stored_.reset();
    updateEnabled();
  });
  if (dialog_parent_) dialog_parent_->installEventFilter(this);
  retranslate();
  updateEnabled();
}

bool ExportController::eventFilter(QObject* watched, QEvent* event) {
  if (watched == dialog_parent_ && event->type() == QEvent::LanguageChange) retranslate();
  return QObject::eventFilter(watched, event);
}

void ExportController::retranslate() {
  act_report_->setText(tr("Export &report…"));
  act_report_->setStatusTip(tr("PDF or HTML report: provenance, settings, plots, coefficients, bias accuracy"));
  act_curves_->setText(tr("Export c&urves…"));
  act_curves_->setStatusTip(tr("Every curve point with its interval, α and edf, as CSV or JSON"));
  act_coefficients_->setText(tr("Export coe&fficients…"));
  act_kalibr_->setText(tr("Export &Kalibr imu.yaml…"));
  act_save_->setText(tr("&Save project…"));
  act_open_->setText(tr("Open &project…"));
}

void ExportController::setBusy(bool busy) {
  busy_ = busy;
  updateEnabled();
}

void ExportController::updateEnabled() {
  const bool has = doc_->session() != nullptr || stored_.has_value();
  for (QAction* a : {act_curves_, act_coefficients_, act_kalibr_, act_save_}) a->setEnabled(has);
  act_report_->setEnabled(has && !busy_);
}

void ExportController::report(const Status& status) const {
  if (!status.ok() && error_sink_) error_sink_(QString::fromStdString(status.error().toString()));
}

void ExportController::run(SaveKind kind) {
  static const char* kSuffix[] = {"report.pdf", "curves.csv", "coefficients.csv", "imu.yaml", "analysis.allanite"};
  const QString path = save_chooser_(kind, QString::fromLatin1(kSuffix[static_cast<int>(kind)]));
  if (path.isEmpty()) return;
  switch (kind) {
    case SaveKind::Report: exportReportInBackground(path); break;
    case SaveKind::Curves: report(exportCurves(path)); break;
    case SaveKind::Coefficients: report(exportCoefficients(path)); break;
    case SaveKind::Kalibr: report(exportKalibr(path)); break;
    case SaveKind::Project: report(saveProjectTo(path)); break;
  }
}

AnalysisRecord ExportController::record() const {
  // The document's record is the core pipeline's (fitRecord): the same steps and numbers as
  // `allanite-cli analyze` / `run`.
  if (!doc_->session() && stored_) return *stored_;
  AnalysisRecord rec = doc_->record();
  rec.created_utc = utcNowIso8601();
  return rec;
}

Result<Project> ExportController::project() const {
  Project p;
  const AnalysisDocument* doc = doc_;
  p.name = doc->sourceName();
  p.import = doc->provenance().options;
  p.analysis = doc->settings();
  p.results = record();
  if (const Session* s = doc->session()) {
    std::set<std::string> seen;
    for (const auto& run : s->runs) {
      if (run.source_path.empty() || !seen.insert(run.source_path).second) continue;
      // The hash of the data as loaded (taken in the loading job, not here on the GUI thread).
      const QFileInfo info(QString::fromStdString(run.source_path));
      ProjectDataRef ref;
      ref.absolute_path = info.absoluteFilePath();
      ref.relative_path = info.fileName();
      ref.sha256 = doc->provenance().sha256.value(ref.absolute_path);
      ref.bytes = info.size();
      if (ref.sha256.isEmpty())
        return Error{ErrorCode::Io, tr("no hash of the loaded file").toStdString(), run.source_path, 0, 0};
      p.data.push_back(ref);
    }
    p.demo = seen.empty();
  }
  return p;
}

Status ExportController::exportReport(const QString& path) const {
  return ReportWriter::write(record(), path, {});
}

void ExportController::exportReportInBackground(const QString& path) {
  auto prepared = ReportWriter::prepare(record(), path, {});
  if (!prepared) {
    report(prepared.error());
    return;
  }
  if (!job_starter_) {
    report(ReportWriter::writePrepared(*prepared));
    return;
  }
  auto shared = std::make_shared<const PreparedReport>(std::move(*prepared));
  const bool started = job_starter_(tr("Writing the report"), [shared](const ProgressFn& progress) -> Result<JobApply> {
    Status st = ReportWriter::writePrepared(*shared, progress);
    if (!st) return st.error();
    return JobApply{};
  });
  if (!started && error_sink_)
    error_sink_(tr("The report was not written: another job is running. Export it again when that job has ended."));
}

Status ExportController::exportCurves(const QString& path) const {
  const auto c = curveExports(record());
  return writeText(path, isJson(path) ? curvesJson(c) : curvesCsv(c));
}

Status ExportController::exportCoefficients(const QString& path) const {
  const auto c = coefficientExports(record());
  return writeText(path, isJson(path) ? coefficientsJson(c) : coefficientsCsv(c));
}

Status ExportController::exportKalibr(const QString& path) const {
  const AnalysisRecord rec = record();
  std::vector<std::string> gyro, accel;
  double rate = 0.0;
  for (const auto& a : rec.axes) {
    auto& list = a.unit == "rad/s" ? gyro : accel;
    if ((a.unit == "rad/s" || a.unit == "m/s^2") && std::find(list.begin(), list.end(), a.axis) == list.end())
      list.push_back(a.axis);
    if (a.tau0 > 0) rate = 1.0 / a.tau0;
  }
  if (gyro.empty() || accel.empty())
    return Error{ErrorCode::Usage,
                 tr("Kalibr needs gyroscope axes in rad/s and accelerometer axes in m/s² (import with SI units)").toStdString(),
                 {}, 0, 0};
  auto g = kalibrNoise(rec, gyro);
  if (!g) return g.error();
  auto a = kalibrNoise(rec, accel);
  if (!a) return a.error();
  KalibrOptions o;
  o.update_rate = rate;
  o.comments.push_back("created " + rec.created_utc + " in the workbench");
  for (const auto& s : rec.sources) o.comments.push_back("data: " + s.path + " (sha256 " + s.sha256 + ")");
  auto yaml = writeKalibrYaml(*g, *a, o);
  if (!yaml) return yaml.error();
  return writeText(path, *yaml);
}

Status ExportController::saveProjectTo(const QString& path) {
  auto p = project();
  if (!p) return p.error();
  return saveProject(*p, path);
}

bool ExportController::openProject(const QString& path) {
  auto loaded = loadProject(path);
  if (!loaded) {
    report(loaded.error());
    return false;
  }
  Project p = std::move(*loaded);
  if (!p.demo) {
    auto checks = checkProjectData(p, path);
    for (int i = 0; i < checks.size(); ++i) {
      while (checks[i].state != DataCheck::State::Ok) {
        const QString problem =
            checks[i].state == DataCheck::State::Missing
                ? tr("The data file %1 of the project was not found.").arg(p.data[i].absolute_path)
                : tr("The data file %1 changed since the project was saved (its SHA-256 differs).").arg(checks[i].resolved_path);
        const MissingDataChoice choice = missing_asker_(problem);
        if (choice == MissingDataChoice::Cancel) return false;
        if (choice == MissingDataChoice::UseStoredResults) {
          if (!p.results) {
            report(Error{ErrorCode::Format, tr("the project has no stored results").toStdString(), path.toStdString(), 0, 0});
            return false;
          }
          stored_ = p.results;
          doc_->applySettings(p.analysis);
          updateEnabled();
          return true;
        }
        const QString relinked = open_chooser_(tr("Locate %1").arg(QFileInfo(p.data[i].absolute_path).fileName()));
        if (relinked.isEmpty()) return false;
        if (auto st = relinkProjectData(p, i, relinked); !st) {
          report(st);
          return false;
        }
        checks[i] = DataCheck{DataCheck::State::Ok, relinked, p.data[i].sha256};
      }
    }
    project_files_.clear();
    for (const auto& c : checks) project_files_ << c.resolved_path;
  }
  // Loading computes the curves with the project's settings and adopts all of them.
  const AnalysisSettings settings = p.analysis;
  stored_.reset();
  if (p.demo) {
    if (loader_.demo) loader_.demo(settings);
  } else if (loader_.files) {
    loader_.files(project_files_, p.import, settings);
  }
  return true;
}

}  // namespace allanite::ui

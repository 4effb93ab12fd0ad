// SPDX-License-Identifier: GPL-3.0-or-later
#include "project/project_file.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSaveFile>
#include <cmath>

#include "allanite/json.hpp"
#include "allanite/record_json.hpp"
#include "allanite/sha256.hpp"

namespace allanite::ui {
namespace {

std::string ss(const QString& s) { return s.toStdString(); }
QString qs(const std::string& s) { return QString::fromStdString(s); }

Error formatError(const QString& message, const QString& path) { return Error::format(ss(message), ss(path)); }

QString resolve(const ProjectDataRef& ref, const QString& project_path) {
  const QDir dir = QFileInfo(project_path).absoluteDir();
  if (!ref.relative_path.isEmpty()) {
    const QString rel = QDir::cleanPath(dir.absoluteFilePath(ref.relative_path));
    if (QFileInfo(rel).isFile()) return rel;
  }
  if (!ref.absolute_path.isEmpty() && QFileInfo(ref.absolute_path).isFile()) return ref.absolute_path;
  return {};
}

}  // namespace

QByteArray projectToJson(const Project& project, const QString& project_path) {
  const QDir dir = QFileInfo(project_path).absoluteDir();
  json::Value root = json::Value::object();
  root.set("format", kProjectFormat);
  root.set("schema_version", kProjectSchemaVersion);
  root.set("software", "Allanite " ALLANITE_VERSION);
  root.set("saved_utc", utcNowIso8601());
  root.set("name", ss(project.name));
  root.set("demo", project.demo);
  json::Value data = json::Value::array();
  for (const auto& d : project.data) {
    const QString abs = d.absolute_path.isEmpty() ? QString() : QFileInfo(d.absolute_path).absoluteFilePath();
    data.push(json::Value::object()
                  .set("relative_path", ss(abs.isEmpty() ? d.relative_path : dir.relativeFilePath(abs)))
                  .set("absolute_path", ss(abs))
                  .set("sha256", ss(d.sha256))
                  .set("bytes", static_cast<std::int64_t>(d.bytes)));
  }
  root.set("data", std::move(data));
  root.set("import", importToJson(project.import));
  root.set("analysis", settingsToJson(project.analysis));
  if (project.results) root.set("results", recordToJson(*project.results));
  return QByteArray::fromStdString(json::write(root));
}

Result<Project> projectFromJson(const QByteArray& bytes, const QString& project_path) {
  auto doc = json::parse(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())), ss(project_path));
  if (!doc) {
    // The parser's line and column let a hand-edited file be fixed.
    Error e = doc.error();
    e.message = ss(ProjectFile::tr("not a valid project file (%1)").arg(qs(e.message)));
    return e;
  }
  const json::Value& root = *doc;
  if (!root.isObject()) return formatError(ProjectFile::tr("not a project file (the JSON is not an object)"), project_path);
  const json::Value* format = root.find("format");
  if (!format || !format->isString() || format->asString() != kProjectFormat)
    return formatError(ProjectFile::tr("not an Allanite project (\"format\" is not \"%1\")").arg(QLatin1String(kProjectFormat)), project_path);
  const json::Value* ver = root.find("schema_version");
  if (!ver || !ver->isNumber() || ver->asNumber() != std::floor(ver->asNumber()) || ver->asNumber() < 1)
    return formatError(ProjectFile::tr("the project has no valid schema_version"), project_path);
  const int version = static_cast<int>(ver->asNumber());
  if (version > kProjectSchemaVersion) {
    const json::Value* sw = root.find("software");
    return formatError(ProjectFile::tr("the project was written by a newer Allanite (%1, schema %2); this version reads schema %3 and older")
                           .arg(sw && sw->isString() ? qs(sw->asString()) : QStringLiteral("?"))
                           .arg(version)
                           .arg(kProjectSchemaVersion),
                       project_path);
  }

  json::Reader r;
  const std::string p = "project";
  Project project;
  project.name = qs(r.string(root, "name", p, true));
  project.demo = r.boolean(root, "demo", p, true);
  const json::Value& data = r.array(root, "data", p);
  for (std::size_t i = 0; i < data.items().size() && !r.failed(); ++i) {
    const std::string dp = json::child(json::child(p, "data"), i);
    const json::Value& d = data.items()[i];
    if (!d.isObject()) {
      r.fail(dp, "expected an object");
      break;
    }
    ProjectDataRef ref;
    ref.relative_path = qs(r.string(d, "relative_path", dp));
    ref.absolute_path = qs(r.string(d, "absolute_path", dp));
    ref.sha256 = qs(r.string(d, "sha256", dp));
    ref.bytes = r.integer(d, "bytes", dp, true);
    if (!r.failed() && ref.sha256.size() != 64) r.fail(json::child(dp, "sha256"), "expected 64 hex digits");
    project.data.push_back(ref);
  }
  if (!r.failed()) project.import = importFromJson(r, r.object(root, "import", p), json::child(p, "import"));
  if (!r.failed()) project.analysis = settingsFromJson(r, r.object(root, "analysis", p), json::child(p, "analysis"));
  // Schema 1 kept the display units beside the analysis settings.
  const json::Value& units = r.object(root, "display_units", p, true);
  for (const auto& m : units.members()) {
    if (!m.value.isString()) {
      r.fail(json::child(json::child(p, "display_units"), m.key), "expected a string");
      break;
    }
    project.analysis.display_units[m.key] = m.value.asString();
  }
  if (r.failed()) return formatError(ProjectFile::tr("invalid project file: %1").arg(qs(r.error())), project_path);
  // Schema 1 results had another shape: they are recomputed (run, or opening the project), not read.
  if (const json::Value* results = root.find("results"); results && version >= 2) {
    auto rec = recordFromJson(*results, "project.results");
    if (!rec) return formatError(ProjectFile::tr("invalid project file: %1").arg(qs(rec.error().message)), project_path);
    project.results = std::move(*rec);
  }
  return project;
}

Status saveProject(const Project& project, const QString& path) {
  const QByteArray json = projectToJson(project, path);
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) {
    return Error::io(ss(ProjectFile::tr("cannot save the project: %1").arg(file.errorString())), ss(path));
  }
  if (file.write(json) != json.size()) {
    file.cancelWriting();
    return Error::io(ss(ProjectFile::tr("cannot save the project: %1").arg(file.errorString())), ss(path));
  }
  if (!file.commit()) {
    return Error::io(ss(ProjectFile::tr("cannot save the project: %1").arg(file.errorString())), ss(path));
  }
  return Ok{};
}

Result<Project> loadProject(const QString& path) {
  QFileInfo info(path);
  if (!info.exists()) return Error::io(ss(ProjectFile::tr("the project file does not exist")), ss(path));
  if (info.isDir()) return Error::io(ss(ProjectFile::tr("is a directory, not a project file")), ss(path));
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly))
    return Error::io(ss(ProjectFile::tr("cannot read the project: %1").arg(file.errorString())), ss(path));
  // Projects are small (results are curves, not data); refuse anything absurd before parsing.
  if (file.size() > (qint64{256} << 20)) return formatError(ProjectFile::tr("the file is too large to be a project"), path);
  return projectFromJson(file.readAll(), path);
}

QVector<DataCheck> checkProjectData(const Project& project, const QString& project_path) {
  QVector<DataCheck> out;
  for (const auto& ref : project.data) {
    DataCheck c;
    c.resolved_path = resolve(ref, project_path);
    if (c.resolved_path.isEmpty()) {
      c.state = DataCheck::State::Missing;
    } else {
      auto h = sha256File(ss(c.resolved_path));
      c.actual_sha256 = h ? qs(*h) : QString();
      c.state = h && c.actual_sha256.compare(ref.sha256, Qt::CaseInsensitive) == 0 ? DataCheck::State::Ok
                                                                                    : DataCheck::State::Changed;
    }
    out.push_back(c);
  }
  return out;
}

Status verifyProjectData(const Project& project, const QString& project_path) {
  const auto checks = checkProjectData(project, project_path);
  for (int i = 0; i < checks.size(); ++i) {
    const auto& ref = project.data[i];
    if (checks[i].state == DataCheck::State::Missing) {
      return Error::io(ss(ProjectFile::tr("data file %1 of the project is missing (looked for %2 and %3)")
                              .arg(i + 1)
                              .arg(QDir::toNativeSeparators(QFileInfo(project_path).absoluteDir().absoluteFilePath(ref.relative_path)),
                                   QDir::toNativeSeparators(ref.absolute_path))),
                       ss(project_path));
    }
    if (checks[i].state == DataCheck::State::Changed) {
      return Error::format(ss(ProjectFile::tr("data file %1 changed since the project was saved (SHA-256 %2, expected %3)")
                                  .arg(QDir::toNativeSeparators(checks[i].resolved_path), checks[i].actual_sha256, ref.sha256)),
                           ss(project_path));
    }
  }
  return Ok{};
}

Result<ProjectDataRef> makeDataRef(const QString& path) {
  QFileInfo info(path);
  if (!info.isFile()) return Error::io(ss(ProjectFile::tr("no such file")), ss(path));
  auto h = sha256File(ss(info.absoluteFilePath()));
  if (!h) return h.error();
  ProjectDataRef ref;
  ref.absolute_path = info.absoluteFilePath();
  ref.relative_path = info.fileName();
  ref.sha256 = qs(*h);
  ref.bytes = info.size();
  return ref;
}

Status relinkProjectData(Project& project, int index, const QString& new_path) {
  if (index < 0 || index >= project.data.size())
    return Error::usage(ss(ProjectFile::tr("no data file %1 in the project").arg(index + 1)));
  auto ref = makeDataRef(new_path);
  if (!ref) return ref.error();
  project.data[index] = *ref;
  return Ok{};
}

}  // namespace allanite::ui

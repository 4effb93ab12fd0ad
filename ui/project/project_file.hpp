// `.allanite` project files: data references, import and analysis settings (regions and display
// units included) and the results, as versioned JSON written and read by core's serializer
// (json.hpp, record_json.hpp). Saved atomically; loading never crashes on bad files.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QByteArray>
#include <QCoreApplication>
#include <QString>
#include <QVector>
#include <optional>

#include "allanite/analysis_record.hpp"
#include "allanite/analysis_settings.hpp"
#include "allanite/error.hpp"
#include "allanite/import.hpp"

namespace allanite::ui {

// Translation context of the project-file messages.
struct ProjectFile {
  Q_DECLARE_TR_FUNCTIONS(ProjectFile)
};

// The schema this build writes and the newest it reads. Bump on incompatible changes.
// 1: workbench settings only, results in the first shape (still read: settings and data; the
//    results are recomputed). 2: every analysis setting (allanite::AnalysisSettings) and the
//    results document of record_json.hpp (written and read by core).
inline constexpr int kProjectSchemaVersion = 2;
inline constexpr char kProjectFormat[] = "allanite-project";

// One input file: both paths are stored; on load the relative one (against the project's folder)
// is tried first, then the absolute one.
struct ProjectDataRef {
  QString relative_path;   // relative to the project file's folder
  QString absolute_path;
  QString sha256;          // of the file when the project was saved
  qint64 bytes = 0;
};

struct Project {
  QString name;
  bool demo = false;                       // data is the built-in demo session (no files)
  QVector<ProjectDataRef> data;
  ImportOptions import;
  allanite::AnalysisSettings analysis;     // every analysis setting, display units included
  std::optional<AnalysisRecord> results;   // the stored results (shown when data is missing)
};

// The JSON text of a project to be saved at project_path (relative paths are made against its folder).
QByteArray projectToJson(const Project& project, const QString& project_path);

// Parses project JSON read from project_path. Fails with ErrorCode::Format on invalid or
// truncated JSON, a wrong "format", a missing or newer schema_version, or ill-typed fields.
Result<Project> projectFromJson(const QByteArray& json, const QString& project_path);

// Writes atomically (QSaveFile): on any failure the previous file is left untouched (ErrorCode::Io).
Status saveProject(const Project& project, const QString& path);

// Reads and parses a project file (ErrorCode::Io when unreadable, Format as projectFromJson).
Result<Project> loadProject(const QString& path);

// The state of one data reference on this machine.
struct DataCheck {
  enum class State { Ok, Missing, Changed };
  State state = State::Ok;
  QString resolved_path;   // the file found (empty when Missing)
  QString actual_sha256;   // of the file found (empty when Missing)
};

// Looks for every data file (relative path first, then absolute) and compares SHA-256 digests.
QVector<DataCheck> checkProjectData(const Project& project, const QString& project_path);

// The first problem of checkProjectData as an Error naming the file (Io for missing, Format for
// changed data), or Ok when every file is present and unchanged.
Status verifyProjectData(const Project& project, const QString& project_path);

// Points data reference `index` to new_path and records its digest and size (relinking a moved file).
Status relinkProjectData(Project& project, int index, const QString& new_path);

// A data reference for a file (digest computed now).
Result<ProjectDataRef> makeDataRef(const QString& path);

}  // namespace allanite::ui

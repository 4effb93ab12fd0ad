// AnalysisRecord <-> QJsonObject, shared by project files and `allanite-cli run --json`.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QCoreApplication>
#include <QJsonArray>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include "allanite/analysis_record.hpp"
#include "allanite/error.hpp"

namespace allanite::ui {

// Translation context of the project-file messages.
struct ProjectFile {
  Q_DECLARE_TR_FUNCTIONS(ProjectFile)
};

// NaN and infinities are written as null and read back as NaN; every other double round-trips exactly.
QJsonObject recordToJson(const AnalysisRecord& record);

// Strict: a missing or ill-typed field fails with ErrorCode::Format naming its JSON path
// (e.g. "results.axes[1].curve[3].tau").
Result<AnalysisRecord> recordFromJson(const QJsonObject& object, const QString& where = QStringLiteral("results"));

// Reads JSON fields with type checks; the first problem is kept with its path.
class JsonReader {
 public:
  explicit JsonReader(QString where) : where_(std::move(where)) {}
  [[nodiscard]] bool failed() const { return !error_.isEmpty(); }
  [[nodiscard]] const QString& error() const { return error_; }
  void fail(const QString& path, const QString& what);

  double number(const QJsonObject& o, const QString& key, const QString& path, bool optional = false, double fallback = kNaN);
  qint64 integer(const QJsonObject& o, const QString& key, const QString& path, bool optional = false, qint64 fallback = 0);
  QString string(const QJsonObject& o, const QString& key, const QString& path, bool optional = false);
  bool boolean(const QJsonObject& o, const QString& key, const QString& path, bool optional = false, bool fallback = false);
  QJsonObject object(const QJsonObject& o, const QString& key, const QString& path, bool optional = false);
  QJsonArray array(const QJsonObject& o, const QString& key, const QString& path, bool optional = false);
  QStringList strings(const QJsonObject& o, const QString& key, const QString& path, bool optional = false);

 private:
  QString where_;
  QString error_;
};

}  // namespace allanite::ui

// SPDX-License-Identifier: GPL-3.0-or-later
#include "project/project_replay.hpp"

#include "allanite/demo.hpp"
#include "allanite/import.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"

namespace allanite::ui {

Result<AnalysisRecord> replayProject(const Project& project, const QString& project_path, const ProgressFn& progress) {
  Session session;
  AnalysisProvenance provenance;
  if (project.demo) {
    auto s = makeDemoSession(progress);
    if (!s) return s.error();
    session = std::move(*s);
  } else {
    if (auto ok = verifyProjectData(project, project_path); !ok) return ok.error();
    const auto checks = checkProjectData(project, project_path);
    std::vector<std::string> paths;
    for (const auto& c : checks) paths.push_back(c.resolved_path.toStdString());
    std::vector<ImportSummary> summaries;
    auto s = importFiles(paths, project.import, &summaries, progress);
    if (!s) return s.error();
    session = std::move(*s);
    for (std::size_t i = 0; i < summaries.size(); ++i) {
      SourceRecord src = makeSourceRecord(summaries[i]);
      if (i < static_cast<std::size_t>(checks.size())) src.sha256 = checks[static_cast<int>(i)].actual_sha256.toStdString();
      provenance.sources.push_back(std::move(src));
    }
    provenance.import = project.import;
  }
  if (!project.name.isEmpty()) session.name = project.name.toStdString();
  auto rec = analyze(session, project.analysis, std::move(provenance), progress);
  if (!rec) return rec.error();
  if (project.results && !project.results->title.empty()) rec->title = project.results->title;
  return rec;
}

QStringList compareRecords(const AnalysisRecord& stored, const AnalysisRecord& fresh, int limit) {
  QStringList out;
  for (const auto& d : allanite::compareRecords(stored, fresh, limit)) out << QString::fromStdString(d);
  return out;
}

}  // namespace allanite::ui

// SPDX-License-Identifier: GPL-3.0-or-later
#include "project/project_replay.hpp"

#include "allanite/demo.hpp"
#include "allanite/import.hpp"
#include "allanite/pipeline.hpp"
#include "allanite/record_builder.hpp"

namespace allanite::ui {

allanite::AnalysisSettings coreSettings(const AnalysisSettings& w) {
  allanite::AnalysisSettings s;
  s.curves.stat = w.stat;
  s.curves.grid = TauGrid{};
  s.curves.grid.kind = w.grid;
  s.curves.ci_level = w.ci_level > 0.0 ? w.ci_level : 0.0;
  s.robust = w.robust && (w.stat == Statistic::Adev || w.stat == Statistic::Oadev);
  s.fit.terms = w.terms;
  s.fit.method = w.weighted_fit ? FitMethod::Weighted : FitMethod::Paper;
  for (auto it = w.regions.cbegin(); it != w.regions.cend(); ++it)
    if (const auto term = parseTerm(it.key().toStdString()))
      s.fit.regions[static_cast<std::size_t>(termIndex(*term))] = TauRange{it.value().first, it.value().second};
  return s;
}

AnalysisSettings workbenchSettings(const allanite::AnalysisSettings& s) {
  AnalysisSettings w;
  w.stat = s.curves.stat;
  w.grid = s.curves.grid.kind == TauGridKind::Explicit ? TauGridKind::Many : s.curves.grid.kind;
  w.ci_level = s.curves.ci_level;
  w.robust = s.robust;
  w.terms = s.fit.terms;
  w.weighted_fit = s.fit.method == FitMethod::Weighted;
  for (Term t : kAllTerms)
    if (const auto& r = s.fit.regions[static_cast<std::size_t>(termIndex(t))])
      w.regions.insert(QString::fromStdString(std::string(termName(t))), qMakePair(r->tau_min, r->tau_max));
  return w;
}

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

// SPDX-License-Identifier: GPL-3.0-or-later
#include "project/project_replay.hpp"

#include <QDir>
#include <QFileInfo>
#include <cmath>

#include "allanite/demo.hpp"
#include "allanite/import.hpp"
#include "model/analysis_steps.hpp"
#include "project/record_json.hpp"

namespace allanite::ui {
namespace {

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace

PipelineOptions pipelineOptions(const AnalysisSettings& settings) {
  PipelineOptions o;
  o.stat = settings.statOptions();
  o.tau_grid_text = std::string(tauGridKindName(settings.grid));
  o.fit = fitOptions(settings);
  o.do_fit = statisticIsFittable(settings.stat);
  return o;
}

Result<AnalysisRecord> replayProject(const Project& project, const QString& project_path, const ProgressFn& progress) {
  Session session;
  std::vector<SourceRecord> sources;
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
      sources.push_back(std::move(src));
    }
  }
  if (!project.name.isEmpty()) session.name = project.name.toStdString();
  const PipelineOptions options = pipelineOptions(project.analysis);
  auto rec = analyzeSession(session, options, std::move(sources), progress);
  if (!rec) return rec.error();
  rec->settings = makeRecordSettings(options.stat, options.tau_grid_text, options.fit, project.demo ? nullptr : &project.import);
  if (project.demo) rec->settings.import.emplace_back("data", "built-in demo session (simulated, fixed seeds)");
  if (project.results && !project.results->title.empty()) rec->title = project.results->title;
  return rec;
}

QStringList compareRecords(const AnalysisRecord& a, const AnalysisRecord& b, int limit) {
  QStringList out;
  auto diff = [&](const QString& what) {
    if (out.size() < limit) out << what;
  };
  if (a.axes.size() != b.axes.size()) {
    diff(QStringLiteral("%1 axis records stored, %2 computed").arg(a.axes.size()).arg(b.axes.size()));
    return out;
  }
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    const AxisRecord& x = a.axes[i];
    const AxisRecord& y = b.axes[i];
    const QString name = QStringLiteral("%1/%2").arg(QString::fromStdString(x.run), QString::fromStdString(x.axis));
    if (x.axis != y.axis || x.run != y.run) diff(QStringLiteral("%1: axis order differs").arg(name));
    if (x.curve.size() != y.curve.size()) {
      diff(QStringLiteral("%1: %2 curve points stored, %3 computed").arg(name).arg(x.curve.size()).arg(y.curve.size()));
      continue;
    }
    for (std::size_t k = 0; k < x.curve.size(); ++k) {
      const auto& p = x.curve[k];
      const auto& q = y.curve[k];
      if (!same(p.tau, q.tau) || !same(p.dev, q.dev) || !same(p.dev_lo, q.dev_lo) || !same(p.dev_hi, q.dev_hi) ||
          !same(p.edf, q.edf) || !same(p.alpha, q.alpha))
        diff(QStringLiteral("%1: curve point %2 (tau %3 s) differs").arg(name).arg(k).arg(p.tau));
    }
    if (x.terms.size() != y.terms.size()) {
      diff(QStringLiteral("%1: fitted terms differ").arg(name));
      continue;
    }
    for (std::size_t k = 0; k < x.terms.size(); ++k) {
      const auto& s = x.terms[k];
      const auto& t = y.terms[k];
      if (s.term != t.term || s.determined != t.determined || !same(s.coefficient.value, t.coefficient.value) ||
          !same(s.coefficient.lo, t.coefficient.lo) || !same(s.coefficient.hi, t.coefficient.hi))
        diff(QStringLiteral("%1: coefficient %2 differs").arg(name, QString::fromStdString(std::string(termName(s.term)))));
    }
    if (x.bias.found != y.bias.found || !same(x.bias.tau_opt.value, y.bias.tau_opt.value) ||
        !same(x.bias.avar_min.value, y.bias.avar_min.value))
      diff(QStringLiteral("%1: bias accuracy differs").arg(name));
  }
  return out;
}

}  // namespace allanite::ui

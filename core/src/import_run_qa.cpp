// Run QA: the static-ness check of every imported run (motion.hpp), said as warnings, and the cut to
// the longest static stretch when the user asked for it.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <string>

#include "allanite/motion.hpp"
#include "import_internal.hpp"

namespace allanite::detail {

void runQa(std::vector<Run>& runs, const ImportOptions& options, ImportSummary& summary,
           const std::function<std::int64_t(std::size_t, std::int64_t)>& line_of) {
  for (std::size_t r = 0; r < runs.size(); ++r) {
    Run& run = runs[r];
    MotionOptions motion;
    motion.threads = parseThreads(options.threads);
    const MotionReport report = detectMotion(run, motion);
    if (!report.checked || report.isStatic()) continue;
    const std::string where = runs.size() > 1 ? "run '" + run.name + "': " : std::string();
    const std::vector<std::string> lines = describeMotion(report);
    for (std::size_t i = 0; i < report.segments.size(); ++i)
      addWarning(summary, {WarningCode::Motion, where + lines[i] + ": the sensor was not static; " +
                                         (options.static_only ? "left out" : "the static part alone can be analysed"),
                           line_of(r, report.segments[i].begin), 0});
    if (!options.static_only) continue;
    const double tau0 = run.axes.front().tau0;
    const std::int64_t kept = report.static_end - report.static_begin;
    Run cut = cutToStatic(run, report);
    cut.first_line = line_of(r, report.static_begin);
    addWarning(summary, {WarningCode::StaticOnly, where + "analysing only the longest static stretch, " +
                                            formatShort(static_cast<double>(report.static_begin) * tau0) + "–" +
                                            formatShort(static_cast<double>(report.static_end) * tau0) + " s (" +
                                            std::to_string(kept) + " of " + std::to_string(run.axes.front().size()) +
                                            " samples)",
                         cut.first_line, 0});
    run = std::move(cut);
  }
}

}  // namespace allanite::detail

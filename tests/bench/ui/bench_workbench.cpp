// The workbench on a big log, not part of ctest: opens a log in the main window (offscreen) as
// `allanite FILE` does, then times what a person does with it once it is loaded — draw the time
// series and the Allan panes, zoom the time series (whole run, an hour, a minute, a second),
// zoom an Allan pane, and drag a region (live refit: the fit and the redraw it triggers) — and
// prints each figure's median over the repeats in ms against the goal of 100 ms. It also times
// the time-series envelope of the whole run by a direct scan and from the block index in the same
// run. Usage: bench_workbench FILE [REPEATS] (scripts/bench_biglog.sh writes the 10-hour log).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <qcustomplot.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "jobs/job_runner.hpp"
#include "main_window.hpp"
#include "model/envelope_index.hpp"
#include "plot/time_series_view.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

double medianMs(int repeats, const std::function<void(int)>& step) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    QElapsedTimer t;
    t.start();
    step(r);
    ms.push_back(static_cast<double>(t.nsecsElapsed()) / 1e6);
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void say(const char* what, double ms) {
  std::printf("%-52s %9.1f ms  %s\n", what, ms, ms < 100.0 ? "(< 100 ms)" : "(OVER 100 ms)");
  std::fflush(stdout);
}

// Pending queued replots and resize/layout events, as the event loop would run them.
void settle() { QCoreApplication::processEvents(QEventLoop::AllEvents, 1000); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_workbench FILE [REPEATS]\n");
    return 2;
  }
  QStandardPaths::setTestModeEnabled(true);  // not the developer's settings
  QApplication app(argc, argv);
  const QString file = QString::fromLocal8Bit(argv[1]);
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
  MainWindow window;
  window.resize(1500, 950);
  window.show();
  QElapsedTimer load;
  load.start();
  bool done = false;
  QObject::connect(window.jobs(), &JobRunner::busyChanged, &window, [&done](bool busy) { done = !busy; });
  window.openFiles({file});
  while (!done) QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 100);
  settle();
  const double load_s = static_cast<double>(load.nsecsElapsed()) / 1e9;
  AnalysisDocument* doc = window.document();
  if (!doc->session() || doc->session()->runs.empty()) {
    std::fprintf(stderr, "bench_workbench: error: %s did not load\n", argv[1]);
    return 1;
  }
  const Run& run = doc->session()->runs.front();
  std::int64_t samples = 0;
  for (const Axis& a : run.axes) samples += static_cast<std::int64_t>(a.data.size());
  std::printf("loaded %s: %zu axes, %lld samples, %.1f s to the first analysis drawn\n", argv[1], run.axes.size(),
              static_cast<long long>(samples), load_s);

  TimeSeriesView* ts = window.timeSeriesView();
  QCustomPlot* tplot = ts->plot();
  const double t0 = run.start_time, t1 = run.start_time + run.axes.front().duration();
  if (auto* tabs = qobject_cast<QTabWidget*>(ts->parentWidget() ? ts->parentWidget()->parentWidget() : nullptr))
    tabs->setCurrentWidget(ts);  // drawn only when shown
  settle();
  say("time series: show the run (envelope from the load's index, draw)", medianMs(repeats, [&](int) {
        ts->setRun(&run, 0, doc->envelopes(0));
        tplot->replot(QCustomPlot::rpImmediateRefresh);
      }));
  std::printf("  (time-series plot %d x %d px)\n", tplot->width(), tplot->height());
  struct Zoom {
    const char* what;
    double span;
  };
  for (const Zoom z : {Zoom{"time series: zoom to the whole run", t1 - t0}, Zoom{"time series: zoom to one hour", 3600.0},
                       Zoom{"time series: zoom to one minute", 60.0}, Zoom{"time series: zoom to one second", 1.0}}) {
    say(z.what, medianMs(repeats, [&](int r) {
          const double mid = t0 + (t1 - t0) * (0.3 + 0.05 * r);
          const double lo = std::max(t0, mid - 0.5 * z.span);
          tplot->xAxis->setRange(lo, std::min(t1, lo + z.span));  // redecimates
          tplot->replot(QCustomPlot::rpImmediateRefresh);
        }));
  }
  QCustomPlot* allan = window.panePlot(0);
  say("Allan pane: draw", medianMs(repeats, [&](int) { allan->replot(QCustomPlot::rpImmediateRefresh); }));
  say("Allan pane: zoom (x range halved and back)", medianMs(repeats, [&](int r) {
        const QCPRange x = allan->xAxis->range();
        allan->xAxis->setRange(r % 2 ? QCPRange(x.lower * 2.0, x.upper / 2.0) : QCPRange(x.lower / 2.0, x.upper * 2.0));
        allan->replot(QCustomPlot::rpImmediateRefresh);
      }));
  if (!doc->groups().isEmpty()) {
    const QString scope = doc->groups().front().key;
    std::vector<double> fit_ms;
    say("live region refit (white-noise band dragged) + redraw", medianMs(repeats, [&](int r) {
          doc->refitLive(scope, Term::N, 0.01 * (1.0 + 0.1 * r), 2.0 + 0.2 * r);
          fit_ms.push_back(doc->lastRefitMs());
          settle();
          for (int p = 0; window.panePlot(p); ++p) window.panePlot(p)->replot(QCustomPlot::rpImmediateRefresh);
        }));
    std::sort(fit_ms.begin(), fit_ms.end());
    std::printf("  of which the fit (document's lastRefitMs)          %9.1f ms\n", fit_ms[fit_ms.size() / 2]);
  }

  // The envelope of the whole run, one axis, 1500 columns: direct scan against the index.
  const Axis& axis = run.axes.front();
  const EnvelopeIndex index(axis.data);
  QVector<double> keys, values;
  const auto n = static_cast<std::int64_t>(axis.data.size());
  const double direct = medianMs(repeats, [&](int) { decimateMinMax(axis.data, axis.tau0, t0, 0, n, 1500, &keys, &values); });
  const double indexed =
      medianMs(repeats, [&](int) { decimateMinMax(axis.data, axis.tau0, t0, 0, n, 1500, &keys, &values, &index); });
  const double build = medianMs(std::min(repeats, 3), [&](int) { EnvelopeIndex again(axis.data); });
  std::printf("envelope of the whole run, one axis (%lld samples): direct %.1f ms, indexed %.2f ms (%.0fx); index build %.1f ms\n",
              static_cast<long long>(n), direct, indexed, direct / std::max(indexed, 1e-3), build);
  return 0;
}

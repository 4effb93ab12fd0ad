// Waits for a main window's job in the UI tests.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QElapsedTimer>
#include <QSignalSpy>

#include "jobs/job_runner.hpp"
#include "main_window.hpp"

namespace allanite::ui::test {

// Waits until the window's job ended (true) or the timeout passed.
inline bool waitIdle(MainWindow& w, int timeout_ms = 120000) {
  if (!w.jobs()->isBusy()) return true;
  QSignalSpy spy(w.jobs(), &JobRunner::busyChanged);
  QElapsedTimer t;
  t.start();
  while (w.jobs()->isBusy() && t.elapsed() < timeout_ms) spy.wait(200);
  return !w.jobs()->isBusy();
}

}  // namespace allanite::ui::test

// What the window-driving UI tests share: a shown main window with test prompts, the CSV text
// writer (csv_text.hpp), the job wait (wait_idle.hpp) and the ALLANITE_SCREENSHOT_DIR grab.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDir>
#include <QFile>
#include <QString>
#include <QWidget>
#include <QtTest>
#include <functional>

#include "csv_text.hpp"
#include "main_window.hpp"
#include "wait_idle.hpp"

namespace allanite::ui::test {

using ErrorSink = std::function<void(const QString& title, const QString& text)>;

// An error prompt that fails the running test with the error's text.
inline ErrorSink failOnError() {
  return [](const QString&, const QString& text) { QFAIL(qPrintable(text)); };
}

// A main window of `size`, shown and exposed (nullptr when it never was): errors go to `on_error`
// (by default they fail the test) and opening into a session replaces it without asking. The
// caller owns it.
inline MainWindow* openTestWindow(QSize size = QSize(1400, 900), ErrorSink on_error = failOnError()) {
  auto* w = new MainWindow;
  w->setErrorPrompt(std::move(on_error));
  w->setOpenPrompt([](const QStringList&) { return MainWindow::OpenChoice::Replace; });
  w->resize(size);
  w->show();
  if (!QTest::qWaitForWindowExposed(w)) {
    delete w;
    return nullptr;
  }
  return w;
}

// With ALLANITE_SCREENSHOT_DIR set (scripts/screenshot.sh, the closing notes): saves the widget as
// drawn there as `name`. True when saved or not asked for.
inline bool saveScreenshot(QWidget* widget, const QString& name) {
  const QString dir = qEnvironmentVariable("ALLANITE_SCREENSHOT_DIR");
  if (dir.isEmpty()) return true;
  QDir().mkpath(dir);
  return widget->grab().save(QDir(dir).filePath(name));
}

}  // namespace allanite::ui::test

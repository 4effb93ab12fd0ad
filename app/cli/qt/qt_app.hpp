// The Qt application of the Qt-based subcommands (report, run): created only inside them, with
// the offscreen platform when no display is present.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QApplication>
#include <QString>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace allanite::cli {

class QtCommandApp {
 public:
  QtCommandApp() {
    auto set = [](const char* name) {
      const char* v = std::getenv(name);
      return v && *v;
    };
    if (!set("DISPLAY") && !set("WAYLAND_DISPLAY") && !set("QT_QPA_PLATFORM")) ::setenv("QT_QPA_PLATFORM", "offscreen", 1);
    // Headless runs have no XDG_RUNTIME_DIR; Qt's notice about it is noise on a CLI's stderr.
    qInstallMessageHandler([](QtMsgType type, const QMessageLogContext&, const QString& message) {
      if (message.contains(QLatin1String("XDG_RUNTIME_DIR"))) return;
      if (type == QtDebugMsg || type == QtInfoMsg) return;
      std::fprintf(stderr, "allanite: qt: %s\n", qPrintable(message));
    });
    app_ = std::make_unique<QApplication>(argc_, argv_);
    QApplication::setApplicationName(QStringLiteral("Allanite"));
    QApplication::setApplicationVersion(QStringLiteral(ALLANITE_VERSION));
  }

 private:
  int argc_ = 1;
  char name_[16] = "allanite-cli";
  char* argv_[2] = {name_, nullptr};
  std::unique_ptr<QApplication> app_;
};

}  // namespace allanite::cli

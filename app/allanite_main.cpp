// allanite: the desktop workbench. Opens the built-in demo session, or the logs given as arguments.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QSettings>
#include <QTimer>
#include <exception>
#include <iostream>

#include "appearance/language.hpp"
#include "appearance/theme.hpp"
#include "model/settings_keys.hpp"
#include "jobs/job_runner.hpp"
#include "main_window.hpp"

namespace {
std::string formatSeconds(const QElapsedTimer& clock) {
  return QString::number(static_cast<double>(clock.elapsed()) / 1000.0, 'f', 2).toStdString();
}
}  // namespace

int main(int argc, char** argv) {
  try {
    // The icons live in allanite_ui's .qrc; a static library's resources must be registered.
    Q_INIT_RESOURCE(allanite);
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Allanite"));
    QApplication::setOrganizationName(QStringLiteral("Allanite"));
    QApplication::setApplicationVersion(QStringLiteral(ALLANITE_VERSION));
    QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/allanite.svg")));

    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("Allan-variance workbench for inertial sensors"));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("files"), QStringLiteral("Sensor logs to open (one run each)"));
    QCommandLineOption lang({QStringLiteral("l"), QStringLiteral("language")},
                            QStringLiteral("UI language: en, uk or system"), QStringLiteral("code"));
    QCommandLineOption theme({QStringLiteral("t"), QStringLiteral("theme")},
                             QStringLiteral("Theme: light, dark or system"), QStringLiteral("name"));
    QCommandLineOption shot(QStringLiteral("screenshot"),
                            QStringLiteral("Save a PNG of the window once the data is loaded, then quit"),
                            QStringLiteral("file.png"));
    QCommandLineOption size(QStringLiteral("size"), QStringLiteral("Window size for --screenshot, WxH"),
                            QStringLiteral("WxH"), QStringLiteral("1500x950"));
    QCommandLineOption timings(QStringLiteral("timings"),
                               QStringLiteral("Print when each background job starts and ends (s since start) on stderr"));
    QCommandLineOption units(QStringLiteral("unit"),
                             QStringLiteral("Input units of the files' data columns, comma separated, as allanite-cli's "
                                            "--unit (g, mg, m/s^2, deg/s, deg/h, rad/s, ...): opens them without the "
                                            "import dialog"),
                             QStringLiteral("list"));
    parser.addOption(units);
    parser.addOption(timings);
    parser.addOption(lang);
    parser.addOption(theme);
    parser.addOption(shot);
    parser.addOption(size);
    parser.process(app);

    QSettings settings;
    const QString theme_key =
        parser.isSet(theme) ? parser.value(theme) : settings.value(allanite::ui::settings_key::kTheme, QStringLiteral("system")).toString();
    allanite::ui::applyTheme(allanite::ui::parseThemeKey(theme_key));

    allanite::ui::MainWindow window;
    const QString lang_code =
        parser.isSet(lang) ? parser.value(lang) : settings.value(allanite::ui::settings_key::kLanguage, QStringLiteral("system")).toString();
    window.setLanguage(lang_code);
    window.setThemeChoice(static_cast<int>(allanite::ui::parseThemeKey(theme_key)));
    QElapsedTimer clock;
    clock.start();
    if (parser.isSet(timings)) {
      auto say = [&clock](const char* what, const QString& title) {
        std::cerr << "allanite: timings: " << formatSeconds(clock) << " s: " << what << ' ' << title.toStdString() << '\n';
      };
      QObject::connect(window.jobs(), &allanite::ui::JobRunner::started, &window, [say](const QString& t) { say("started", t); });
      QObject::connect(window.jobs(), &allanite::ui::JobRunner::finished, &window, [say](const QString& t) { say("finished", t); });
    }
    if (parser.isSet(shot)) {
      const QStringList wh = parser.value(size).split(QLatin1Char('x'));
      if (wh.size() == 2) window.resize(wh[0].toInt(), wh[1].toInt());
      const QString path = parser.value(shot);
      QObject::connect(window.jobs(), &allanite::ui::JobRunner::busyChanged, &window, [&window, path](bool busy) {
        if (busy) return;
        QTimer::singleShot(300, &window, [&window, path]() {
          const bool ok = window.grab().save(path);
          std::cerr << (ok ? "allanite: wrote " : "allanite: error: cannot write ") << path.toStdString() << '\n';
          QApplication::exit(ok ? 0 : 2);
        });
      });
    }
    window.show();
    const QStringList files = parser.positionalArguments();
    allanite::ImportOptions import;
    for (const QString& u : parser.value(units).split(QLatin1Char(','), Qt::SkipEmptyParts))
      import.units.push_back(u.trimmed().toStdString());
    QTimer::singleShot(0, &window, [&window, files, import]() {
      if (files.isEmpty()) window.loadDemo();
      else window.openFiles(files, import);
    });
    return QApplication::exec();
  } catch (const std::exception& e) {
    std::cerr << "allanite: error: internal: " << e.what() << '\n';
    return 3;
  }
}

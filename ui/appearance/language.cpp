// SPDX-License-Identifier: GPL-3.0-or-later
#include "appearance/language.hpp"

#include <QCoreApplication>
#include <QLibraryInfo>
#include <QLocale>
#include <QTranslator>

namespace allanite::ui {

LanguageManager::LanguageManager(QObject* parent)
    : QObject(parent), app_(new QTranslator(this)), qt_(new QTranslator(this)) {}

QStringList LanguageManager::available() { return {QStringLiteral("en"), QStringLiteral("uk")}; }

QString LanguageManager::systemLanguage() {
  for (const QString& ui : QLocale::system().uiLanguages()) {
    const QString code = ui.left(2).toLower();
    if (available().contains(code)) return code;
  }
  return QStringLiteral("en");
}

bool LanguageManager::setLanguage(const QString& requested) {
  const QString code =
      (requested.isEmpty() || requested == QLatin1String("system")) ? systemLanguage() : requested;
  QCoreApplication::removeTranslator(app_);
  QCoreApplication::removeTranslator(qt_);
  current_ = QStringLiteral("en");
  if (code == QLatin1String("en")) {
    QLocale::setDefault(QLocale(QLocale::English, QLocale::UnitedStates));
    return true;
  }
  // qt_add_translations embeds the .qm files under :/i18n.
  if (!app_->load(QStringLiteral("allanite_%1").arg(code), QStringLiteral(":/i18n"))) return false;
  QCoreApplication::installTranslator(app_);
  if (qt_->load(QStringLiteral("qtbase_%1").arg(code), QLibraryInfo::path(QLibraryInfo::TranslationsPath)))
    QCoreApplication::installTranslator(qt_);
  QLocale::setDefault(QLocale(code));
  current_ = code;
  return true;
}

}  // namespace allanite::ui

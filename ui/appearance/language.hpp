// UI language: Allanite's own translation plus Qt's qtbase strings, from the system locale or a choice.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>

class QTranslator;

namespace allanite::ui {

class LanguageManager : public QObject {
  Q_OBJECT

 public:
  explicit LanguageManager(QObject* parent = nullptr);

  // "en", "uk"; the languages Allanite ships.
  static QStringList available();
  // The shipped language closest to the system locale ("en" when none matches).
  static QString systemLanguage();

  [[nodiscard]] QString current() const { return current_; }
  // Installs the translators for `code` ("" or "system": the system language). Returns false when
  // Allanite's own translation for it could not be loaded (English stays). Emits a LanguageChange
  // to every widget through QCoreApplication.
  bool setLanguage(const QString& code);

 private:
  QTranslator* app_;
  QTranslator* qt_;
  QString current_ = QStringLiteral("en");
};

}  // namespace allanite::ui

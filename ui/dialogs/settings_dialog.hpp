// Preferences: theme, language, table units and the PNG export scale (stored with QSettings).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;

namespace allanite::ui {

class SettingsDialog : public QDialog {
  Q_OBJECT

 public:
  struct Values {
    int theme = 0;                          // ThemeChoice as int
    QString language = QStringLiteral("system");
    bool datasheet_units = false;
    double export_scale = 2.0;
  };

  explicit SettingsDialog(const Values& current, QWidget* parent = nullptr);
  [[nodiscard]] Values values() const;
  void setValues(const Values& v);

  static Values load();                     // from QSettings
  static void store(const Values& v);

 private:
  QComboBox* theme_;
  QComboBox* language_;
  QComboBox* units_;
  QDoubleSpinBox* scale_;
};

}  // namespace allanite::ui

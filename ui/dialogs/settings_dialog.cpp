// SPDX-License-Identifier: GPL-3.0-or-later
#include "dialogs/settings_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSettings>

#include "appearance/theme.hpp"
#include "model/settings_keys.hpp"

namespace allanite::ui {

SettingsDialog::SettingsDialog(const Values& current, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Preferences"));
  auto* form = new QFormLayout(this);
  theme_ = new QComboBox(this);
  theme_->addItems({tr("System"), tr("Light"), tr("Dark")});
  form->addRow(tr("Theme:"), theme_);
  language_ = new QComboBox(this);
  language_->addItem(tr("System language"), QStringLiteral("system"));
  language_->addItem(QStringLiteral("English"), QStringLiteral("en"));
  language_->addItem(QStringLiteral("Українська"), QStringLiteral("uk"));
  form->addRow(tr("Language:"), language_);
  units_ = new QComboBox(this);
  units_->addItems({tr("SI (m/s², rad/s, …)"), tr("Datasheet (µg/√Hz, °/√h, …)")});
  form->addRow(tr("Table units:"), units_);
  scale_ = new QDoubleSpinBox(this);
  scale_->setRange(1.0, 6.0);
  scale_->setSingleStep(0.5);
  scale_->setSuffix(QStringLiteral(" ×"));
  scale_->setToolTip(tr("PNG exports are drawn at this multiple of the 1200 × 800 plot size"));
  form->addRow(tr("PNG export scale:"), scale_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
  setValues(current);
}

SettingsDialog::Values SettingsDialog::values() const {
  Values v;
  v.theme = theme_->currentIndex();
  v.language = language_->currentData().toString();
  v.datasheet_units = units_->currentIndex() == 1;
  v.export_scale = scale_->value();
  return v;
}

void SettingsDialog::setValues(const Values& v) {
  theme_->setCurrentIndex(v.theme);
  const int lang = language_->findData(v.language);
  language_->setCurrentIndex(lang >= 0 ? lang : 0);
  units_->setCurrentIndex(v.datasheet_units ? 1 : 0);
  scale_->setValue(v.export_scale);
}

SettingsDialog::Values SettingsDialog::load() {
  QSettings s;
  Values v;
  v.theme = static_cast<int>(parseThemeKey(s.value(settings_key::kTheme).toString()));
  v.language = s.value(settings_key::kLanguage, QStringLiteral("system")).toString();
  v.datasheet_units = s.value(settings_key::kUnits).toString() == settings_key::kUnitsDatasheet;
  v.export_scale = s.value(settings_key::kExportScale, 2.0).toDouble();
  return v;
}

void SettingsDialog::store(const Values& v) {
  QSettings s;
  s.setValue(settings_key::kTheme, themeKey(static_cast<ThemeChoice>(v.theme)));
  s.setValue(settings_key::kLanguage, v.language);
  s.setValue(settings_key::kUnits, v.datasheet_units ? settings_key::kUnitsDatasheet : settings_key::kUnitsSi);
  s.setValue(settings_key::kExportScale, v.export_scale);
}

}  // namespace allanite::ui

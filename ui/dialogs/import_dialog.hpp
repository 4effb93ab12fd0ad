// The import dialog: previews the first lines of the first file as a table, shows what the
// importer detected (delimiter, header, time column, rate) and its warnings, and lets the user map
// columns to axes (unit, scale), choose the data kind, the rate and the gap policy.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDialog>
#include <QStringList>

#include "allanite/import.hpp"

class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QLabel;
class QPlainTextEdit;
class QTableWidget;

namespace allanite::ui {

class ImportDialog : public QDialog {
  Q_OBJECT

 public:
  explicit ImportDialog(const QStringList& paths, QWidget* parent = nullptr);

  // The options built from the user's choices.
  [[nodiscard]] ImportOptions options() const;
  // What the importer made of the preview (valid after construction).
  [[nodiscard]] const ImportSummary& previewSummary() const { return summary_; }
  [[nodiscard]] QString detectionText() const;
  [[nodiscard]] QTableWidget* previewTable() const { return preview_; }
  [[nodiscard]] QTableWidget* mappingTable() const { return mapping_; }

 private:
  void analyse();

  QStringList paths_;
  QString head_;  // the first lines of the first file
  ImportSummary summary_;
  bool preview_ok_ = false;
  QLabel* detected_;
  QTableWidget* preview_;
  QTableWidget* mapping_;
  QComboBox* delimiter_;
  QComboBox* kind_;
  QComboBox* gaps_;
  QCheckBox* use_rate_;
  QDoubleSpinBox* rate_;
  QCheckBox* decimal_comma_;
  QPlainTextEdit* warnings_;
};

}  // namespace allanite::ui

// The import dialog: previews the first lines of the first file as a table, shows what the
// importer detected (delimiter, header, time column, rate) and its warnings, and lets the user pick
// the time column (or a nominal rate), map columns to axes with a unit for each (guessed from the
// column name and shown as a guess, remembered per header, checked as typed), choose the data kind
// and the gap policy. An empty unit means "as is": the values are not converted.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDialog>
#include <QHash>
#include <QStringList>

#include "allanite/import.hpp"

class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QTableWidget;

namespace allanite::ui {

class LogSourcePicker;

class ImportDialog : public QDialog {
  Q_OBJECT

 public:
  explicit ImportDialog(const QStringList& paths, QWidget* parent = nullptr);

  // Where a unit shown in the mapping came from.
  enum class UnitSource { None, Guessed, Remembered, User };

  // The options built from the user's choices.
  [[nodiscard]] ImportOptions options() const;
  // What the importer made of the preview (valid after construction).
  [[nodiscard]] const ImportSummary& previewSummary() const { return summary_; }
  [[nodiscard]] bool previewOk() const { return preview_ok_; }
  [[nodiscard]] QString detectionText() const;
  [[nodiscard]] QTableWidget* previewTable() const { return preview_; }
  [[nodiscard]] QTableWidget* mappingTable() const { return mapping_; }
  [[nodiscard]] QComboBox* unitBox(int row) const;
  [[nodiscard]] UnitSource unitSource(int row) const;
  [[nodiscard]] QComboBox* timeColumnBox() const { return time_column_; }
  [[nodiscard]] QComboBox* timeUnitBox() const { return time_unit_; }
  [[nodiscard]] QCheckBox* nominalRateBox() const { return use_rate_; }
  [[nodiscard]] QComboBox* kindBox() const { return kind_; }
  [[nodiscard]] QCheckBox* staticOnlyBox() const { return static_only_; }
  // Spike policy (keep / remove / split) and its threshold k in robust SD (>= 3).
  [[nodiscard]] QComboBox* spikePolicyBox() const { return spike_policy_; }
  [[nodiscard]] QDoubleSpinBox* spikeKBox() const { return spike_k_; }
  [[nodiscard]] QPushButton* okButton() const { return ok_; }
  // Why OK is disabled ("" when it is enabled).
  [[nodiscard]] QString problemText() const;

  // Stores the unit mapping for this header, then closes.
  void accept() override;
  // The topic/dataset picker, for a binary log (nullptr for text).
  [[nodiscard]] LogSourcePicker* logPicker() const { return picker_; }

 private:
  void analyse();
  void rebuildMapping();
  void validate();
  void setUnit(int row, const QString& unit, UnitSource source);
  [[nodiscard]] QString headerSignature() const;

  QStringList paths_;
  QString head_;  // the first lines of the first file
  ImportSummary summary_;
  bool preview_ok_ = false;
  QStringList mapped_axes_;  // the axes the mapping table shows, in order
  QHash<QString, double> raw_means_;  // preview mean of each axis before any unit, for the plausibility check
  QLabel* detected_;
  QTableWidget* preview_;
  QTableWidget* mapping_;
  QComboBox* delimiter_;
  QComboBox* kind_;
  QComboBox* gaps_;
  QComboBox* time_column_;
  QComboBox* time_unit_;
  QCheckBox* use_rate_;
  QDoubleSpinBox* rate_;
  QCheckBox* decimal_comma_;
  QCheckBox* static_only_;
  QComboBox* spike_policy_;
  QDoubleSpinBox* spike_k_;
  QPlainTextEdit* warnings_;
  QLabel* problem_;
  QPushButton* ok_ = nullptr;
  LogSourcePicker* picker_ = nullptr;
};

}  // namespace allanite::ui

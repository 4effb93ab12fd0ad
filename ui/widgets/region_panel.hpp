// The weighting-regions table: one row per term with a region; τ bounds edited numerically,
// rows removed. Edits become undoable document changes.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

class QTableWidget;
class QPushButton;

namespace allanite::ui {

class AnalysisDocument;
struct AnalysisSettings;

class RegionPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RegionPanel(AnalysisDocument* doc, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void rebuild();
  void retranslate();
  void commitRow(int row);

  AnalysisDocument* doc_;
  QTableWidget* table_;
  QPushButton* remove_;
  QPushButton* clear_;
  bool building_ = false;
};

}  // namespace allanite::ui

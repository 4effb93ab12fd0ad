// The weighting-regions table: one row per band (term and the curves it belongs to: every curve,
// a quantity, or one axis in every run); τ bounds edited numerically, the scope chosen, the fitted
// curves listed, rows removed. Edits become undoable document changes.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QStringList>
#include <QWidget>

#include "allanite/noise_model.hpp"

class QTableWidget;
class QPushButton;

namespace allanite::ui {

class AnalysisDocument;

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
  // The scope choices for a band now in `scope`: labels, and their keys in *keys.
  QStringList scopeChoices(const QString& scope, QStringList* keys) const;
  void moveBand(const QString& from, Term term, const QString& to);

  AnalysisDocument* doc_;
  QTableWidget* table_;
  QPushButton* remove_;
  QPushButton* clear_;
  bool building_ = false;
};

}  // namespace allanite::ui

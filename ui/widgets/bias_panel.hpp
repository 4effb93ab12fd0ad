// The bias-accuracy panel: τ_opt, σ²_min, σ_min per run × axis, and the averaging-time calculator
// for a target accuracy ε.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QVector>
#include <QWidget>
#include <functional>

class QDoubleSpinBox;
class QLabel;
class QComboBox;
class QPushButton;

namespace allanite::ui {

class ResultTable;

struct BiasRow {
  QString run, axis, unit;
  bool found = false;
  double tau_opt = 0.0, tau_opt_sigma = 0.0;     // s (sigma 0: unknown)
  double avar_min = 0.0, avar_min_sigma = 0.0;   // unit²
  double sigma_min = 0.0;                         // unit
  QString note;
};

class BiasPanel : public QWidget {
  Q_OBJECT

 public:
  explicit BiasPanel(QWidget* parent = nullptr);

  ResultTable* table() const { return table_; }
  void setRows(const QVector<BiasRow>& rows);
  // The calculator: (row index, target ε in the row's unit) -> text of the answer.
  void setCalculator(std::function<QString(int row, double epsilon)> calculator);
  QString calculatorText() const;
  void setTarget(int row, double epsilon);
  ResultTable* monteCarloTable() const { return mc_table_; }
  // Shows a Monte Carlo result (rows of cells under the fixed headers).
  void setMonteCarlo(const QString& caption, const QVector<QStringList>& rows);

 signals:
  void monteCarloRequested(int row);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void retranslate();
  void recalculate();

  ResultTable* table_;
  QComboBox* target_row_;
  QDoubleSpinBox* epsilon_;
  QLabel* epsilon_label_;
  QLabel* answer_;
  QPushButton* mc_button_;
  QLabel* mc_caption_;
  ResultTable* mc_table_;
  QVector<BiasRow> rows_;
  std::function<QString(int, double)> calculator_;
};

}  // namespace allanite::ui

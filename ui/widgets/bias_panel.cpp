// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/number_format.hpp"
#include "widgets/bias_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "widgets/result_table.hpp"

namespace allanite::ui {

BiasPanel::BiasPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  table_ = new ResultTable(this);
  layout->addWidget(table_);
  auto* calc = new QHBoxLayout;
  epsilon_label_ = new QLabel(this);
  target_row_ = new QComboBox(this);
  epsilon_ = new QDoubleSpinBox(this);
  epsilon_->setDecimals(9);
  epsilon_->setRange(1e-9, 1e6);
  epsilon_->setValue(1e-4);
  epsilon_->setSingleStep(1e-5);
  answer_ = new QLabel(this);
  answer_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  calc->addWidget(epsilon_label_);
  calc->addWidget(target_row_);
  calc->addWidget(epsilon_);
  calc->addWidget(answer_, 1);
  layout->addLayout(calc);
  auto* mc_row = new QHBoxLayout;
  mc_button_ = new QPushButton(this);
  mc_caption_ = new QLabel(this);
  mc_caption_->setWordWrap(true);
  mc_row->addWidget(mc_button_);
  mc_row->addWidget(mc_caption_, 1);
  layout->addLayout(mc_row);
  mc_table_ = new ResultTable(this);
  mc_table_->setMaximumHeight(170);
  layout->addWidget(mc_table_);
  connect(mc_button_, &QPushButton::clicked, this, [this]() { emit monteCarloRequested(target_row_->currentIndex()); });
  retranslate();
  connect(target_row_, &QComboBox::currentIndexChanged, this, &BiasPanel::recalculate);
  connect(epsilon_, &QDoubleSpinBox::valueChanged, this, &BiasPanel::recalculate);
}

void BiasPanel::retranslate() {
  epsilon_label_->setText(tr("Averaging time for a target accuracy ε:"));
  epsilon_->setToolTip(tr("Target 1σ accuracy of the bias estimate, in the unit of the axis"));
  mc_button_->setText(tr("Monte Carlo check"));
  mc_button_->setToolTip(tr("Simulate many realisations of the selected fitted model, estimate the bias by averaging over τ, "
                            "and compare the variance of that estimate with σ²_A(τ) (the paper's claim)"));
  setRows(rows_);
}

void BiasPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(event);
}

void BiasPanel::setRows(const QVector<BiasRow>& rows) {
  rows_ = rows;
  QVector<QStringList> cells;
  for (const BiasRow& r : rows) {
    auto withSigma = [&](double v, double s) {
      if (!r.found) return QStringLiteral("—");
      QString t = formatValue(v, 4);
      if (s > 0.0) t += QStringLiteral(" ± ") + formatValue(s, 2);
      return t;
    };
    cells.push_back({r.run, r.axis, withSigma(r.tau_opt, r.tau_opt_sigma), withSigma(r.avar_min, r.avar_min_sigma),
                     r.found ? formatValue(r.sigma_min, 4) : QStringLiteral("—"), r.note});
  }
  const QString unit = rows.isEmpty() ? QString() : rows.front().unit;
  table_->setContent({tr("Run"), tr("Axis"), tr("τ_opt (s)"), tr("σ²_min ((%1)²)").arg(unit),
                      tr("σ_min (%1)").arg(unit), tr("Note")},
                     cells);
  const int keep = target_row_->currentIndex();
  {
    const QSignalBlocker block(target_row_);
    target_row_->clear();
    for (const BiasRow& r : rows) target_row_->addItem(QStringLiteral("%1 · %2").arg(r.run, r.axis));
    if (keep >= 0 && keep < target_row_->count()) target_row_->setCurrentIndex(keep);
  }
  recalculate();
}

void BiasPanel::setCalculator(std::function<QString(int, double)> calculator) {
  calculator_ = std::move(calculator);
  recalculate();
}


void BiasPanel::setMonteCarlo(const QString& caption, const QVector<QStringList>& rows) {
  mc_caption_->setText(caption);
  mc_table_->setContent({tr("τ (s)"), tr("Var. of the bias estimate"), tr("σ²_A(τ) of the model"), tr("Ratio")}, rows);
}

QString BiasPanel::calculatorText() const { return answer_->text(); }

void BiasPanel::setTarget(int row, double epsilon) {
  target_row_->setCurrentIndex(row);
  epsilon_->setValue(epsilon);
  recalculate();
}

void BiasPanel::recalculate() {
  const int row = target_row_->currentIndex();
  if (!calculator_ || row < 0 || row >= rows_.size()) {
    answer_->clear();
    return;
  }
  answer_->setText(calculator_(row, epsilon_->value()));
}

}  // namespace allanite::ui

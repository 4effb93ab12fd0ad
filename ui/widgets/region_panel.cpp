// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/number_format.hpp"
#include "widgets/region_panel.hpp"

#include <QEvent>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "model/analysis_document.hpp"

namespace allanite::ui {

RegionPanel::RegionPanel(AnalysisDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* layout = new QVBoxLayout(this);
  table_ = new QTableWidget(this);
  table_->setColumnCount(3);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_);
  auto* buttons = new QHBoxLayout;
  remove_ = new QPushButton(this);
  clear_ = new QPushButton(this);
  buttons->addWidget(remove_);
  buttons->addWidget(clear_);
  buttons->addStretch();
  layout->addLayout(buttons);
  retranslate();
  connect(doc_, &AnalysisDocument::settingsChanged, this, &RegionPanel::rebuild);
  connect(doc_, &AnalysisDocument::sessionChanged, this, &RegionPanel::rebuild);
  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (!building_) commitRow(item->row());
  });
  connect(remove_, &QPushButton::clicked, this, [this]() {
    const int row = table_->currentRow();
    if (row < 0) return;
    AnalysisSettings s = doc_->settings();
    const QString term = table_->item(row, 0)->data(Qt::UserRole).toString();
    s.regions.remove(term);
    doc_->changeSettings(s, tr("Remove %1 region").arg(term));
  });
  connect(clear_, &QPushButton::clicked, this, [this]() {
    AnalysisSettings s = doc_->settings();
    s.regions.clear();
    doc_->changeSettings(s, tr("Remove all regions"));
  });
}

void RegionPanel::retranslate() {
  table_->setHorizontalHeaderLabels({tr("Term"), tr("τ min (s)"), tr("τ max (s)")});
  remove_->setText(tr("Remove"));
  remove_->setToolTip(tr("Remove the selected region: its term is fitted outside all regions again"));
  clear_->setText(tr("Remove all"));
  table_->setToolTip(tr("Double-click a bound to edit it; drag on the plot with a term selected to draw a region"));
}

void RegionPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(event);
}

void RegionPanel::rebuild() {
  building_ = true;
  const RegionMap& regions = doc_->settings().regions;
  table_->setRowCount(static_cast<int>(regions.size()));
  int row = 0;
  for (auto it = regions.cbegin(); it != regions.cend(); ++it, ++row) {
    auto* term = new QTableWidgetItem(tr("%1 region").arg(it.key()));
    term->setData(Qt::UserRole, it.key());
    term->setFlags(term->flags() & ~Qt::ItemIsEditable);
    table_->setItem(row, 0, term);
    table_->setItem(row, 1, new QTableWidgetItem(formatValue(it.value().first, 4)));
    table_->setItem(row, 2, new QTableWidgetItem(formatValue(it.value().second, 4)));
  }
  remove_->setEnabled(!regions.isEmpty());
  clear_->setEnabled(!regions.isEmpty());
  building_ = false;
}

void RegionPanel::commitRow(int row) {
  bool ok_lo = false, ok_hi = false;
  const double lo = parseNumber(table_->item(row, 1)->text(), &ok_lo);
  const double hi = parseNumber(table_->item(row, 2)->text(), &ok_hi);
  const QString term = table_->item(row, 0)->data(Qt::UserRole).toString();
  if (!ok_lo || !ok_hi || !(lo > 0.0) || !(hi > lo)) {
    rebuild();  // refuse: restore the previous bounds
    return;
  }
  AnalysisSettings s = doc_->settings();
  s.regions[term] = {lo, hi};
  doc_->changeSettings(s, tr("Edit %1 region").arg(term));
}

}  // namespace allanite::ui

// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/data_panel.hpp"

#include <QEvent>
#include <QHeaderView>
#include <QPainter>

#include "model/analysis_document.hpp"
#include "model/number_format.hpp"
#include "plot/allan_plot.hpp"

namespace allanite::ui {
namespace {

QIcon swatch(int axis, int run) {
  QPixmap pm(28, 12);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(QPen(axisColor(axis), 2.0, runPenStyle(run)));
  p.drawLine(1, 6, 27, 6);
  return QIcon(pm);
}

QString durationText(double s) {
  if (s >= 3600.0) return formatFixed(s / 3600.0, 2) + QStringLiteral(" h");
  if (s >= 60.0) return formatFixed(s / 60.0, 1) + QStringLiteral(" min");
  return formatValue(s, 4) + QStringLiteral(" s");
}

}  // namespace

DataPanel::DataPanel(AnalysisDocument* doc, QWidget* parent) : QTreeWidget(parent), doc_(doc) {
  setColumnCount(3);
  setRootIsDecorated(true);
  setUniformRowHeights(true);
  header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  retranslate();
  connect(doc_, &AnalysisDocument::sessionChanged, this, &DataPanel::rebuild);
  connect(this, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem* item, int column) {
    if (building_ || column != 0) return;
    QTreeWidgetItem* parent_item = item->parent();
    if (!parent_item) {  // a run: (un)check all its axes
      const int run = indexOfTopLevelItem(item);
      if (item->checkState(0) == Qt::PartiallyChecked) return;
      building_ = true;
      for (int a = 0; a < item->childCount(); ++a) item->child(a)->setCheckState(0, item->checkState(0));
      building_ = false;
      for (int a = 0; a < item->childCount(); ++a) doc_->setShown(run, a, item->checkState(0) == Qt::Checked);
      return;
    }
    const int run = indexOfTopLevelItem(parent_item);
    const int axis = parent_item->indexOfChild(item);
    doc_->setShown(run, axis, item->checkState(0) == Qt::Checked);
  });
  connect(this, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* current, QTreeWidgetItem*) {
    if (building_ || !current) return;
    QTreeWidgetItem* top = current->parent() ? current->parent() : current;
    const int run = indexOfTopLevelItem(top);
    doc_->setFocus(run, current->parent() ? top->indexOfChild(current) : doc_->focusAxis());
    emit runActivated(run);
  });
}

void DataPanel::retranslate() {
  setHeaderLabels({tr("Run / axis"), tr("Samples"), tr("Rate · duration")});
  setToolTip(tr("Tick runs and axes to show them on the plots; select a run to draw its fit components"));
}

void DataPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) {
    retranslate();
    rebuild();  // the numbers follow the new locale too
  }
  QTreeWidget::changeEvent(event);
}

void DataPanel::rebuild() {
  building_ = true;
  clear();
  const Session* session = doc_->session();
  if (session) {
    for (int r = 0; r < static_cast<int>(session->runs.size()); ++r) {
      const Run& run = session->runs[r];
      auto* top = new QTreeWidgetItem(this);
      top->setText(0, QString::fromStdString(run.name));
      top->setFlags(top->flags() | Qt::ItemIsUserCheckable | Qt::ItemIsAutoTristate);
      top->setCheckState(0, Qt::Checked);
      if (!run.source_path.empty()) top->setToolTip(0, QString::fromStdString(run.source_path));
      for (int a = 0; a < static_cast<int>(run.axes.size()); ++a) {
        const Axis& axis = run.axes[a];
        auto* item = new QTreeWidgetItem(top);
        item->setText(0, QStringLiteral("%1 [%2]").arg(QString::fromStdString(axis.name),
                                                       prettyUnit(QString::fromStdString(axis.unit))));
        item->setIcon(0, swatch(a, r));
        item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
        item->setCheckState(0, doc_->isShown(r, a) ? Qt::Checked : Qt::Unchecked);
        item->setText(1, formatCount(static_cast<qint64>(axis.size())));
        item->setText(2, QStringLiteral("%1 Hz · %2")
                             .arg(formatValue(axis.tau0 > 0 ? 1.0 / axis.tau0 : 0.0, 6),
                                  durationText(axis.duration())));
      }
      top->setExpanded(true);
    }
  }
  building_ = false;
}

}  // namespace allanite::ui

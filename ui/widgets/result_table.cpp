// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/result_table.hpp"

#include <QApplication>
#include <QClipboard>
#include <QHeaderView>
#include <QKeyEvent>
#include <QMimeData>

namespace allanite::ui {

ResultTable::ResultTable(QWidget* parent) : QTableWidget(parent) {
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setSelectionMode(QAbstractItemView::ExtendedSelection);
  setAlternatingRowColors(true);
  verticalHeader()->setVisible(false);
  horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  horizontalHeader()->setStretchLastSection(true);
  setContextMenuPolicy(Qt::ActionsContextMenu);
  auto* copy = new QAction(tr("Copy table (TSV and HTML)"), this);
  connect(copy, &QAction::triggered, this, &ResultTable::copyToClipboard);
  addAction(copy);
}

void ResultTable::setContent(const QStringList& headers, const QVector<QStringList>& rows) {
  clear();
  setColumnCount(static_cast<int>(headers.size()));
  setRowCount(static_cast<int>(rows.size()));
  setHorizontalHeaderLabels(headers);
  for (int r = 0; r < rows.size(); ++r) {
    for (int c = 0; c < headers.size(); ++c) {
      auto* item = new QTableWidgetItem(c < rows[r].size() ? rows[r][c] : QString());
      if (c > 0) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      setItem(r, c, item);
    }
  }
}

QString ResultTable::cellText(int row, int column) const {
  const QTableWidgetItem* it = item(row, column);
  return it ? it->text() : QString();
}

QString ResultTable::toTsv() const {
  QStringList lines;
  QStringList head;
  for (int c = 0; c < columnCount(); ++c)
    head << (horizontalHeaderItem(c) ? horizontalHeaderItem(c)->text() : QString());
  lines << head.join(QLatin1Char('\t'));
  for (int r = 0; r < rowCount(); ++r) {
    QStringList cells;
    for (int c = 0; c < columnCount(); ++c) cells << cellText(r, c);
    lines << cells.join(QLatin1Char('\t'));
  }
  return lines.join(QLatin1Char('\n')) + QLatin1Char('\n');
}

QString ResultTable::toHtml() const {
  QString html = QStringLiteral("<table border=\"1\" cellspacing=\"0\" cellpadding=\"3\">\n<tr>");
  for (int c = 0; c < columnCount(); ++c)
    html += QStringLiteral("<th>%1</th>")
                .arg((horizontalHeaderItem(c) ? horizontalHeaderItem(c)->text() : QString()).toHtmlEscaped());
  html += QStringLiteral("</tr>\n");
  for (int r = 0; r < rowCount(); ++r) {
    html += QStringLiteral("<tr>");
    for (int c = 0; c < columnCount(); ++c)
      html += QStringLiteral("<td>%1</td>").arg(cellText(r, c).toHtmlEscaped());
    html += QStringLiteral("</tr>\n");
  }
  return html + QStringLiteral("</table>\n");
}

void ResultTable::copyToClipboard() const {
  auto* mime = new QMimeData;
  mime->setText(toTsv());
  mime->setHtml(toHtml());
  QApplication::clipboard()->setMimeData(mime);
}

void ResultTable::keyPressEvent(QKeyEvent* event) {
  if (event->matches(QKeySequence::Copy)) {
    copyToClipboard();
    return;
  }
  QTableWidget::keyPressEvent(event);
}

}  // namespace allanite::ui

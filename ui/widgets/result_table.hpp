// A read-only results table that copies itself to the clipboard as TSV and HTML.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QStringList>
#include <QTableWidget>
#include <QVector>

namespace allanite::ui {

class ResultTable : public QTableWidget {
  Q_OBJECT

 public:
  explicit ResultTable(QWidget* parent = nullptr);

  // Replaces the content; rows are lists of cell texts (short rows are padded).
  void setContent(const QStringList& headers, const QVector<QStringList>& rows);
  [[nodiscard]] QString cellText(int row, int column) const;

  [[nodiscard]] QString toTsv() const;
  [[nodiscard]] QString toHtml() const;

 public slots:
  // Puts text/plain (TSV) and text/html on the clipboard.
  void copyToClipboard() const;

 protected:
  void keyPressEvent(QKeyEvent* event) override;
};

}  // namespace allanite::ui

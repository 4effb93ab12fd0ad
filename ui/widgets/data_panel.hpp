// The data panel: runs × axes of the session with check boxes (shown on the plot) and colours.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QTreeWidget>

namespace allanite::ui {

class AnalysisDocument;

class DataPanel : public QTreeWidget {
  Q_OBJECT

 public:
  explicit DataPanel(AnalysisDocument* doc, QWidget* parent = nullptr);

  // Top-level item of a run (children are its axes).
  QTreeWidgetItem* runItem(int run) const { return topLevelItem(run); }

 signals:
  void runActivated(int run);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void rebuild();
  void retranslate();

  AnalysisDocument* doc_;
  bool building_ = false;
};

}  // namespace allanite::ui

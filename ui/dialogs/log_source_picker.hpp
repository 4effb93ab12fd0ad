// The import dialog's part for binary logs (ROS bags, MCAP, HDF5, MAT): the file's topics or
// numeric arrays with their length, rate and type to choose from, and the first samples of the
// choice.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

#include "allanite/import.hpp"
#include "allanite/log_import.hpp"

class QLabel;
class QTableWidget;

namespace allanite::ui {

class LogSourcePicker : public QWidget {
  Q_OBJECT

 public:
  LogSourcePicker(const QString& path, LogFormat format, QWidget* parent = nullptr);

  // Sets options.topic (bags) or options.datasets (HDF5, MAT) from the ticked rows.
  void apply(ImportOptions& options) const;
  // The first samples of the choice under `options` (the dialog's other settings).
  [[nodiscard]] Result<ImportResult> preview(ImportOptions options);
  [[nodiscard]] QTableWidget* candidatesTable() const { return candidates_; }
  [[nodiscard]] QTableWidget* samplesTable() const { return samples_; }

 signals:
  void changed();

 private:
  void onItemChanged(int row);
  void showSamples(const Result<ImportResult>& r);

  QString path_;
  LogFormat format_;
  bool bag_ = false;
  QLabel* title_;
  QTableWidget* candidates_;
  QTableWidget* samples_;
};

}  // namespace allanite::ui

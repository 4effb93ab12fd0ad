// SPDX-License-Identifier: GPL-3.0-or-later
#include "dialogs/log_source_picker.hpp"
#include "model/number_format.hpp"

#include <QFile>
#include <QHeaderView>
#include <QLabel>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

namespace allanite::ui {
namespace {

constexpr int kPreviewRows = 20;

QString qs(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

LogSourcePicker::LogSourcePicker(const QString& path, LogFormat format, QWidget* parent)
    : QWidget(parent), path_(path), format_(format) {
  bag_ = format == LogFormat::Ros1Bag || format == LogFormat::Ros2Sqlite || format == LogFormat::Mcap;
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);
  candidates_ = new QTableWidget(this);
  candidates_->setColumnCount(4);
  candidates_->setHorizontalHeaderLabels(
      {bag_ ? tr("Topic (read?)") : tr("Array (read?)"), tr("Type"), tr("Length"), tr("Rate (Hz)")});
  candidates_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  candidates_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(candidates_, 1);
  samples_ = new QTableWidget(this);
  samples_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  samples_->setToolTip(tr("The first samples of the choice, in SI units"));
  layout->addWidget(samples_, 1);

  auto contents = listLog(QFile::encodeName(path).toStdString());
  if (!contents) {
    title_->setText(tr("<b>The log cannot be read:</b> %1").arg(qs(contents.error().toString()).toHtmlEscaped()));
    return;
  }
  title_->setText(bag_ ? tr("%1: tick the topic to read (sensor_msgs/Imu gives gyro and accel axes in SI units)")
                             .arg(qs(std::string(logFormatName(format))))
                       : tr("%1: tick the arrays to read; the time vector sets the stamps")
                             .arg(qs(std::string(logFormatName(format)))));
  candidates_->setRowCount(static_cast<int>(contents->candidates.size()));
  for (int r = 0; r < static_cast<int>(contents->candidates.size()); ++r) {
    const LogCandidate& c = contents->candidates[static_cast<std::size_t>(r)];
    auto* name = new QTableWidgetItem(qs(c.name));
    name->setData(Qt::UserRole, qs(c.name));
    if (!c.is_time && (c.columns > 0 || !bag_)) {
      name->setFlags(name->flags() | Qt::ItemIsUserCheckable);
      name->setCheckState(c.selected ? Qt::Checked : Qt::Unchecked);
    } else {
      name->setFlags(name->flags() & ~Qt::ItemIsEnabled);
    }
    candidates_->setItem(r, 0, name);
    candidates_->setItem(r, 1, new QTableWidgetItem(c.is_time ? tr("%1 (time)").arg(qs(c.type)) : qs(c.type)));
    candidates_->setItem(r, 2, new QTableWidgetItem(formatCount(static_cast<qint64>(c.count))));
    candidates_->setItem(r, 3, new QTableWidgetItem(c.rate_hz > 0 ? formatValue(c.rate_hz, 6) : QString()));
  }
  connect(candidates_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (item->column() == 0) onItemChanged(item->row());
  });
}

void LogSourcePicker::onItemChanged(int row) {
  if (bag_ && candidates_->item(row, 0)->checkState() == Qt::Checked) {
    // one topic at a time
    const QSignalBlocker block(candidates_);
    for (int r = 0; r < candidates_->rowCount(); ++r)
      if (r != row && (candidates_->item(r, 0)->flags() & Qt::ItemIsUserCheckable))
        candidates_->item(r, 0)->setCheckState(Qt::Unchecked);
  }
  emit changed();
}

void LogSourcePicker::apply(ImportOptions& options) const {
  options.topic.reset();
  options.datasets.clear();
  for (int r = 0; r < candidates_->rowCount(); ++r) {
    const QTableWidgetItem* item = candidates_->item(r, 0);
    if (!item || !(item->flags() & Qt::ItemIsUserCheckable) || item->checkState() != Qt::Checked) continue;
    const std::string name = item->data(Qt::UserRole).toString().toStdString();
    if (bag_) options.topic = name;
    else options.datasets.push_back(name);
  }
}

Result<ImportResult> LogSourcePicker::preview(ImportOptions options) {
  apply(options);
  options.columns.clear();  // the preview shows every axis of the choice
  options.units.clear();
  options.scales.clear();
  auto r = previewLog(QFile::encodeName(path_).toStdString(), options, kPreviewRows);
  showSamples(r);
  return r;
}

void LogSourcePicker::showSamples(const Result<ImportResult>& r) {
  samples_->clear();
  samples_->setRowCount(0);
  samples_->setColumnCount(0);
  if (!r || r->runs.empty()) return;
  const Run& run = r->runs.front();
  samples_->setColumnCount(static_cast<int>(run.axes.size()));
  QStringList headers;
  for (const Axis& a : run.axes) headers << (a.unit.empty() ? qs(a.name) : QStringLiteral("%1 [%2]").arg(qs(a.name), qs(a.unit)));
  samples_->setHorizontalHeaderLabels(headers);
  const int rows = run.axes.empty() ? 0 : static_cast<int>(run.axes[0].data.size());
  samples_->setRowCount(rows);
  for (int c = 0; c < static_cast<int>(run.axes.size()); ++c)
    for (int i = 0; i < rows; ++i)
      samples_->setItem(i, c, new QTableWidgetItem(formatValue(run.axes[static_cast<std::size_t>(c)].data[static_cast<std::size_t>(i)], 9)));
}

}  // namespace allanite::ui

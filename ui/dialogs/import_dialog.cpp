// SPDX-License-Identifier: GPL-3.0-or-later
#include "dialogs/import_dialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPlainTextEdit>
#include <QTableWidget>
#include <QVBoxLayout>
#include <zlib.h>

namespace allanite::ui {
namespace {

constexpr int kPreviewLines = 200;
constexpr int kShownLines = 20;

// The first lines of a file (".gz" decompressed), without splitting a line.
QString readHead(const QString& path) {
  QByteArray bytes;
  if (path.endsWith(QLatin1String(".gz"), Qt::CaseInsensitive)) {
    gzFile f = gzopen(QFile::encodeName(path).constData(), "rb");
    if (f) {
      bytes.resize(1 << 16);
      const int n = gzread(f, bytes.data(), static_cast<unsigned>(bytes.size()));
      bytes.resize(n > 0 ? n : 0);
      gzclose(f);
    }
  } else {
    QFile f(path);
    if (f.open(QIODevice::ReadOnly)) bytes = f.read(1 << 16);
  }
  int lines = 0, end = 0;
  for (int i = 0; i < bytes.size() && lines < kPreviewLines; ++i)
    if (bytes[i] == '\n') {
      ++lines;
      end = i + 1;
    }
  if (lines == 0) end = static_cast<int>(bytes.size());
  return QString::fromUtf8(bytes.left(end));
}

QString qs(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

ImportDialog::ImportDialog(const QStringList& paths, QWidget* parent) : QDialog(parent), paths_(paths) {
  setWindowTitle(tr("Import %n log(s)", nullptr, static_cast<int>(paths.size())));
  head_ = paths.isEmpty() ? QString() : readHead(paths.front());
  auto* layout = new QVBoxLayout(this);
  auto* files = new QLabel(this);
  QStringList names;
  for (const QString& p : paths) names << QFileInfo(p).fileName();
  files->setText(tr("Each file becomes a run: %1").arg(names.join(QStringLiteral(", "))));
  files->setWordWrap(true);
  layout->addWidget(files);
  detected_ = new QLabel(this);
  detected_->setWordWrap(true);
  layout->addWidget(detected_);

  preview_ = new QTableWidget(this);
  preview_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  preview_->setMinimumHeight(180);
  layout->addWidget(preview_, 2);

  auto* form_box = new QGroupBox(tr("Reading"), this);
  auto* form = new QFormLayout(form_box);
  delimiter_ = new QComboBox(form_box);
  delimiter_->addItem(tr("Auto-detect"), QString());
  delimiter_->addItem(tr("Comma"), QStringLiteral(","));
  delimiter_->addItem(tr("Semicolon"), QStringLiteral(";"));
  delimiter_->addItem(tr("Tab"), QStringLiteral("\t"));
  delimiter_->addItem(tr("Whitespace"), QStringLiteral(" "));
  form->addRow(tr("Delimiter:"), delimiter_);
  decimal_comma_ = new QCheckBox(tr("Decimal comma (1,5 = 1.5)"), form_box);
  form->addRow(QString(), decimal_comma_);
  kind_ = new QComboBox(form_box);
  kind_->addItem(tr("Rate (sensor output, e.g. m/s² or °/s)"), static_cast<int>(DataKind::Rate));
  kind_->addItem(tr("Increment (Δv, Δθ per sample)"), static_cast<int>(DataKind::Increment));
  kind_->addItem(tr("Phase (integrated: velocity, angle)"), static_cast<int>(DataKind::Phase));
  form->addRow(tr("Data kind:"), kind_);
  auto* rate_row = new QHBoxLayout;
  use_rate_ = new QCheckBox(tr("Nominal rate"), form_box);
  use_rate_->setToolTip(tr("Use a nominal sample rate instead of the time column"));
  rate_ = new QDoubleSpinBox(form_box);
  rate_->setRange(1e-6, 1e7);
  rate_->setDecimals(3);
  rate_->setValue(100.0);
  rate_->setSuffix(QStringLiteral(" Hz"));
  rate_row->addWidget(use_rate_);
  rate_row->addWidget(rate_);
  form->addRow(tr("Rate:"), rate_row);
  gaps_ = new QComboBox(form_box);
  gaps_->addItem(tr("Stop at the first gap"), static_cast<int>(GapPolicy::Stop));
  gaps_->addItem(tr("Split into gap-free runs"), static_cast<int>(GapPolicy::Split));
  gaps_->addItem(tr("Ignore gaps (treat as equally spaced)"), static_cast<int>(GapPolicy::Ignore));
  gaps_->setToolTip(tr("Gaps are time steps longer than 1.5 τ0; Allanite never interpolates"));
  form->addRow(tr("Gaps:"), gaps_);
  layout->addWidget(form_box);

  auto* map_box = new QGroupBox(tr("Axes"), this);
  auto* map_layout = new QVBoxLayout(map_box);
  mapping_ = new QTableWidget(map_box);
  mapping_->setColumnCount(3);
  mapping_->setHorizontalHeaderLabels({tr("Column (import?)"), tr("Input unit"), tr("Scale")});
  mapping_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  mapping_->setToolTip(tr("Tick the columns to import as axes; SI value = raw × scale × unit factor (e.g. g → 9.80665 m/s²)"));
  map_layout->addWidget(mapping_);
  layout->addWidget(map_box, 1);

  warnings_ = new QPlainTextEdit(this);
  warnings_->setReadOnly(true);
  warnings_->setMaximumHeight(90);
  warnings_->setPlaceholderText(tr("No import warnings in the preview"));
  layout->addWidget(warnings_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);

  connect(delimiter_, &QComboBox::currentIndexChanged, this, &ImportDialog::analyse);
  connect(decimal_comma_, &QCheckBox::toggled, this, &ImportDialog::analyse);
  connect(use_rate_, &QCheckBox::toggled, this, &ImportDialog::analyse);
  connect(gaps_, &QComboBox::currentIndexChanged, this, &ImportDialog::analyse);
  resize(820, 760);
  analyse();
}

ImportOptions ImportDialog::options() const {
  ImportOptions o;
  const QString d = delimiter_->currentData().toString();
  if (!d.isEmpty()) o.delimiter = d.at(0).toLatin1();
  o.decimal_comma = decimal_comma_->isChecked();
  if (use_rate_->isChecked()) {
    o.rate_hz = rate_->value();
    o.no_time_column = !summary_.time.has_time_column;
  }
  o.kind = static_cast<DataKind>(kind_->currentData().toInt());
  o.gaps = static_cast<GapPolicy>(gaps_->currentData().toInt());
  bool any_unit = false, any_scale = false;
  std::vector<std::string> columns, units;
  std::vector<double> scales;
  const QLocale loc;
  for (int r = 0; r < mapping_->rowCount(); ++r) {
    const QTableWidgetItem* col = mapping_->item(r, 0);
    if (!col || col->checkState() != Qt::Checked) continue;
    columns.push_back(col->data(Qt::UserRole).toString().toStdString());
    const QString unit = mapping_->item(r, 1) ? mapping_->item(r, 1)->text().trimmed() : QString();
    units.push_back(unit.toStdString());
    any_unit = any_unit || !unit.isEmpty();
    bool ok = false;
    const double scale = mapping_->item(r, 2) ? loc.toDouble(mapping_->item(r, 2)->text(), &ok) : 1.0;
    scales.push_back(ok && std::isfinite(scale) && scale != 0.0 ? scale : 1.0);
    any_scale = any_scale || (ok && scale != 1.0);
  }
  if (static_cast<int>(columns.size()) != mapping_->rowCount()) o.columns = columns;
  if (any_unit) {
    for (std::string& u : units)
      if (u.empty()) u = "m/s^2";  // per-axis lists must be complete; SI passes through
    o.units = units;
  }
  if (any_scale) o.scales = scales;
  return o;
}

QString ImportDialog::detectionText() const { return detected_->text(); }

void ImportDialog::analyse() {
  ImportOptions o;
  const QString d = delimiter_->currentData().toString();
  if (!d.isEmpty()) o.delimiter = d.at(0).toLatin1();
  o.decimal_comma = decimal_comma_->isChecked();
  if (use_rate_->isChecked()) o.rate_hz = rate_->value();
  o.gaps = GapPolicy::Ignore;  // the preview reports problems as warnings instead of stopping
  const std::string text = head_.toStdString();
  auto result = importBuffer(text, paths_.isEmpty() ? std::string() : QFile::encodeName(paths_.front()).toStdString(), o);
  const QLocale loc;
  warnings_->clear();
  preview_ok_ = result.ok();
  if (!result) {
    detected_->setText(tr("<b>The importer cannot read the preview:</b> %1")
                           .arg(qs(result.error().toString()).toHtmlEscaped()));
    summary_ = {};
  } else {
    summary_ = result->summary;
    QString time;
    if (summary_.time.has_time_column)
      time = tr("time column “%1” (%2)").arg(qs(summary_.time.column), qs(std::string(timeUnitName(summary_.time.unit))));
    else
      time = tr("no time column");
    detected_->setText(tr("Detected: <b>%1</b> delimiter, %2, %3, rate %4 Hz (from the first %n line(s))", nullptr,
                          static_cast<int>(summary_.lines))
                           .arg(qs(summary_.delimiter_name),
                                summary_.has_header ? tr("header on line %1").arg(summary_.header_line) : tr("no header"),
                                time, loc.toString(summary_.rate_hz, 'g', 6)));
    if (!use_rate_->isChecked() && summary_.rate_hz > 0.0) {
      const QSignalBlocker block(rate_);
      rate_->setValue(summary_.rate_hz);
    }
    QStringList w;
    for (const ImportWarning& iw : summary_.warnings)
      w << (iw.line > 0 ? tr("line %1: %2").arg(iw.line).arg(qs(iw.message)) : qs(iw.message));
    warnings_->setPlainText(w.join(QLatin1Char('\n')));
  }

  // Preview table: the first lines split by the detected delimiter.
  const QStringList lines = head_.split(QLatin1Char('\n'), Qt::SkipEmptyParts).mid(0, kShownLines);
  const char delim = summary_.delimiter;
  preview_->clear();
  preview_->setRowCount(static_cast<int>(lines.size()));
  int cols = 0;
  for (int r = 0; r < lines.size(); ++r) {
    QString line = lines[r];
    line.remove(QLatin1Char('\r'));
    const QStringList fields = delim == ' ' ? line.split(QRegularExpression(QStringLiteral("[ \t]+")), Qt::SkipEmptyParts)
                                            : line.split(QLatin1Char(delim));
    cols = std::max(cols, static_cast<int>(fields.size()));
    if (preview_->columnCount() < cols) preview_->setColumnCount(cols);
    for (int c = 0; c < fields.size(); ++c) preview_->setItem(r, c, new QTableWidgetItem(fields[c].trimmed()));
  }
  QStringList headers;
  for (int c = 0; c < cols; ++c)
    headers << (c < static_cast<int>(summary_.column_names.size()) ? qs(summary_.column_names[c]) : QString::number(c + 1));
  preview_->setHorizontalHeaderLabels(headers);

  // Axis mapping: every imported axis, checked.
  if (mapping_->rowCount() != static_cast<int>(summary_.axis_names.size())) {
    mapping_->setRowCount(static_cast<int>(summary_.axis_names.size()));
    for (int r = 0; r < static_cast<int>(summary_.axis_names.size()); ++r) {
      auto* col = new QTableWidgetItem(qs(summary_.axis_names[r]));
      col->setData(Qt::UserRole, qs(summary_.axis_names[r]));
      col->setFlags((col->flags() | Qt::ItemIsUserCheckable) & ~Qt::ItemIsEditable);
      col->setCheckState(Qt::Checked);
      mapping_->setItem(r, 0, col);
      mapping_->setItem(r, 1, new QTableWidgetItem(QString()));
      mapping_->setItem(r, 2, new QTableWidgetItem(loc.toString(1.0)));
    }
  }
}

}  // namespace allanite::ui

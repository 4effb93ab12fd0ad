// SPDX-License-Identifier: GPL-3.0-or-later
#include "dialogs/import_dialog.hpp"

#include "allanite/log_import.hpp"
#include "dialogs/log_source_picker.hpp"
#include "model/number_format.hpp"
#include "model/settings_keys.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QCryptographicHash>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <zlib.h>

#include "allanite/unit_guess.hpp"
#include "allanite/units.hpp"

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

const QString kUnitMappingsKey = QStringLiteral("import/unitMappings");  // QSettings: signature -> {axis: unit}
const QString kNoTimeColumn = QStringLiteral("\x01none");

// Units offered in the drop-downs; any other unit the importer knows may be typed.
QStringList offeredUnits(DataKind kind) {
  if (kind == DataKind::Rate)
    return {QString(), QStringLiteral("rad/s"), QStringLiteral("deg/s"), QStringLiteral("deg/h"), QStringLiteral("mrad/s"),
            QStringLiteral("m/s^2"), QStringLiteral("g"), QStringLiteral("mg"), QStringLiteral("ug"), QStringLiteral("counts")};
  return {QString(), QStringLiteral("rad"), QStringLiteral("deg"), QStringLiteral("mrad"), QStringLiteral("urad"),
          QStringLiteral("arcsec"), QStringLiteral("m/s"), QStringLiteral("mm/s"), QStringLiteral("counts")};
}

// The importer's message without the command-line hint it gives CLI users ("; give --rate HZ ...").
QString withoutCliHint(const std::string& message) {
  QString m = qs(message);
  const qsizetype cut = m.indexOf(QLatin1String("; give "));
  return cut >= 0 ? m.left(cut) : m;
}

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
  preview_->setMinimumHeight(160);
  layout->addWidget(preview_, 2);
  // binary logs: a topic/dataset picker with its own sample preview instead of the text preview
  if (const LogFormat f = paths.isEmpty() ? LogFormat::Text : detectLogFormat(QFile::encodeName(paths.front()).toStdString());
      f != LogFormat::Text) {
    head_.clear();
    picker_ = new LogSourcePicker(paths.front(), f, this);
    layout->addWidget(picker_, 2);
    preview_->hide();
  }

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

  auto* time_row = new QHBoxLayout;
  time_column_ = new QComboBox(form_box);
  time_column_->setToolTip(tr("The column that holds the time stamps; none: the samples are equally spaced at the nominal rate"));
  time_unit_ = new QComboBox(form_box);
  time_unit_->addItem(tr("Unit from the name (else s)"), -1);
  time_unit_->addItem(tr("s"), static_cast<int>(TimeUnit::Seconds));
  time_unit_->addItem(tr("ms"), static_cast<int>(TimeUnit::Milliseconds));
  time_unit_->addItem(tr("µs"), static_cast<int>(TimeUnit::Microseconds));
  time_unit_->addItem(tr("ns"), static_cast<int>(TimeUnit::Nanoseconds));
  time_row->addWidget(time_column_, 2);
  time_row->addWidget(time_unit_, 1);
  form->addRow(tr("Time column:"), time_row);

  auto* rate_row = new QHBoxLayout;
  use_rate_ = new QCheckBox(tr("Nominal rate"), form_box);
  use_rate_->setToolTip(tr("Take the sample period from a nominal rate; a time column, if any, is still checked for gaps"));
  rate_ = new QDoubleSpinBox(form_box);
  rate_->setRange(1e-6, 1e7);
  rate_->setDecimals(3);
  rate_->setValue(100.0);
  rate_->setSuffix(QStringLiteral(" Hz"));
  rate_->setEnabled(false);
  rate_row->addWidget(use_rate_);
  rate_row->addWidget(rate_);
  form->addRow(tr("Rate:"), rate_row);
  gaps_ = new QComboBox(form_box);
  gaps_->addItem(tr("Stop at the first gap"), static_cast<int>(GapPolicy::Stop));
  gaps_->addItem(tr("Split into gap-free runs"), static_cast<int>(GapPolicy::Split));
  gaps_->addItem(tr("Ignore gaps (treat as equally spaced)"), static_cast<int>(GapPolicy::Ignore));
  gaps_->setToolTip(tr("Gaps are time steps longer than 1.5 τ0; Allanite never interpolates"));
  form->addRow(tr("Gaps:"), gaps_);
  static_only_ = new QCheckBox(tr("Analyse only the longest static stretch of each run"), form_box);
  static_only_->setToolTip(tr("Every run is checked for motion, level changes and handling; this cuts each run to its "
                              "longest static stretch (the import log says what was left out)"));
  form->addRow(tr("Motion:"), static_only_);
  auto* spike_row = new QHBoxLayout;
  spike_policy_ = new QComboBox(form_box);
  spike_policy_->addItem(tr("Keep them (warn only)"), static_cast<int>(SpikePolicy::Keep));
  spike_policy_->addItem(tr("Replace each by the running median"), static_cast<int>(SpikePolicy::Remove));
  spike_policy_->addItem(tr("Split into runs at each spike cluster"), static_cast<int>(SpikePolicy::Split));
  spike_policy_->setToolTip(tr("A spike is a sample beyond k robust SD of the running median; every sample replaced or "
                               "dropped is listed in the import log"));
  spike_k_ = new QDoubleSpinBox(form_box);
  const SpikeOptions spike_defaults;
  spike_k_->setRange(3.0, 1000.0);
  spike_k_->setDecimals(1);
  spike_k_->setSingleStep(0.5);
  spike_k_->setValue(spike_defaults.k);
  spike_k_->setPrefix(tr("k = "));
  spike_k_->setSuffix(tr(" robust SD"));
  spike_k_->setToolTip(tr("Spike threshold in robust standard deviations (1.4826 × MAD); at least 3"));
  {
    // The last accepted spike choice (a lab tends to treat all its logs alike).
    const QSettings settings;
    const auto policy = parseSpikePolicy(settings.value(settings_key::kSpikePolicy).toString().toStdString());
    if (policy) spike_policy_->setCurrentIndex(spike_policy_->findData(static_cast<int>(*policy)));
    bool ok = false;
    const double k = settings.value(settings_key::kSpikeK).toDouble(&ok);
    if (ok && k >= spike_k_->minimum()) spike_k_->setValue(k);
  }
  spike_row->addWidget(spike_policy_, 2);
  spike_row->addWidget(spike_k_, 1);
  form->addRow(tr("Spikes:"), spike_row);
  layout->addWidget(form_box);

  auto* map_box = new QGroupBox(tr("Axes"), this);
  auto* map_layout = new QVBoxLayout(map_box);
  mapping_ = new QTableWidget(map_box);
  mapping_->setColumnCount(4);
  mapping_->setHorizontalHeaderLabels({tr("Column (import?)"), tr("Input unit"), tr("Scale"), tr("Note")});
  mapping_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  mapping_->setToolTip(tr("Tick the columns to import as axes; SI value = raw × scale × unit factor (e.g. g → 9.80665 m/s²). "
                          "An empty unit keeps the values as they are."));
  mapping_->setMinimumHeight(mapping_->verticalHeader()->defaultSectionSize() * 7 + 8);  // six axes visible
  map_layout->addWidget(mapping_);
  layout->addWidget(map_box, 2);

  warnings_ = new QPlainTextEdit(this);
  warnings_->setReadOnly(true);
  warnings_->setMaximumHeight(80);
  warnings_->setPlaceholderText(tr("No import warnings in the preview"));
  layout->addWidget(warnings_);
  problem_ = new QLabel(this);
  problem_->setWordWrap(true);
  problem_->setStyleSheet(QStringLiteral("color: #c0392b"));
  layout->addWidget(problem_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  connect(buttons, &QDialogButtonBox::accepted, this, &ImportDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);

  connect(delimiter_, &QComboBox::currentIndexChanged, this, &ImportDialog::analyse);
  connect(decimal_comma_, &QCheckBox::toggled, this, &ImportDialog::analyse);
  connect(use_rate_, &QCheckBox::toggled, this, [this](bool on) {
    rate_->setEnabled(on);
    analyse();
  });
  connect(rate_, &QDoubleSpinBox::valueChanged, this, &ImportDialog::analyse);
  connect(time_column_, &QComboBox::currentIndexChanged, this, [this]() {
    const bool none = time_column_->currentData().toString() == kNoTimeColumn;
    time_unit_->setEnabled(!none);
    if (none && !use_rate_->isChecked()) use_rate_->setChecked(true);  // analyses again
    else analyse();
  });
  connect(time_unit_, &QComboBox::currentIndexChanged, this, &ImportDialog::analyse);
  connect(gaps_, &QComboBox::currentIndexChanged, this, &ImportDialog::analyse);
  connect(spike_policy_, &QComboBox::currentIndexChanged, this, &ImportDialog::analyse);
  connect(spike_k_, &QDoubleSpinBox::valueChanged, this, &ImportDialog::analyse);
  connect(kind_, &QComboBox::currentIndexChanged, this, [this]() {
    // The offered units follow the data kind (rates or integrated quantities).
    for (int r = 0; r < mapping_->rowCount(); ++r) {
      QComboBox* box = unitBox(r);
      if (!box) continue;
      const QSignalBlocker block(box);
      const QString keep = box->currentText();
      box->clear();
      box->addItems(offeredUnits(static_cast<DataKind>(kind_->currentData().toInt())));
      box->setEditText(keep);
    }
    validate();
  });
  if (picker_) {
    connect(picker_, &LogSourcePicker::changed, this, &ImportDialog::analyse);
    delimiter_->setEnabled(false);
    decimal_comma_->setEnabled(false);
  }
  resize(860, 820);
  analyse();
}

QComboBox* ImportDialog::unitBox(int row) const { return qobject_cast<QComboBox*>(mapping_->cellWidget(row, 1)); }

ImportDialog::UnitSource ImportDialog::unitSource(int row) const {
  const QTableWidgetItem* note = mapping_->item(row, 3);
  return note ? static_cast<UnitSource>(note->data(Qt::UserRole).toInt()) : UnitSource::None;
}

QString ImportDialog::problemText() const { return problem_->text(); }

ImportOptions ImportDialog::options() const {
  ImportOptions o;
  const QString d = delimiter_->currentData().toString();
  if (!d.isEmpty()) o.delimiter = d.at(0).toLatin1();
  o.decimal_comma = decimal_comma_->isChecked();
  const QString time = time_column_->currentData().toString();
  if (time == kNoTimeColumn) o.no_time_column = true;
  else if (!time.isEmpty()) o.time_column = time.toStdString();
  if (time != kNoTimeColumn && time_unit_->currentData().toInt() >= 0)
    o.time_unit = static_cast<TimeUnit>(time_unit_->currentData().toInt());
  if (use_rate_->isChecked()) o.rate_hz = rate_->value();
  o.kind = static_cast<DataKind>(kind_->currentData().toInt());
  o.gaps = static_cast<GapPolicy>(gaps_->currentData().toInt());
  o.static_only = static_only_->isChecked();
  o.spikes.policy = static_cast<SpikePolicy>(spike_policy_->currentData().toInt());
  o.spikes.k = spike_k_->value();
  if (picker_) picker_->apply(o);
  bool any_unit = false, any_scale = false;
  std::vector<std::string> columns, units;
  std::vector<double> scales;
  for (int r = 0; r < mapping_->rowCount(); ++r) {
    const QTableWidgetItem* col = mapping_->item(r, 0);
    if (!col || col->checkState() != Qt::Checked) continue;
    columns.push_back(col->data(Qt::UserRole).toString().toStdString());
    const QString unit = unitBox(r) ? unitBox(r)->currentText().trimmed() : QString();
    units.push_back(unit.toStdString());  // "" = as is (no conversion), never another column's unit
    any_unit = any_unit || !unit.isEmpty();
    bool ok = false;
    const double scale = mapping_->item(r, 2) ? parseNumber(mapping_->item(r, 2)->text(), &ok) : 1.0;
    scales.push_back(ok && std::isfinite(scale) && scale != 0.0 ? scale : 1.0);
    any_scale = any_scale || (ok && scale != 1.0);
  }
  if (static_cast<int>(columns.size()) != mapping_->rowCount()) o.columns = columns;
  if (any_unit) o.units = units;
  if (any_scale) o.scales = scales;
  return o;
}

QString ImportDialog::detectionText() const { return detected_->text(); }

QString ImportDialog::headerSignature() const {
  QStringList cols;
  for (const std::string& c : summary_.column_names) cols << qs(c);
  return QString::fromLatin1(QCryptographicHash::hash(cols.join(QLatin1Char('\x1f')).toUtf8(), QCryptographicHash::Sha1).toHex());
}

void ImportDialog::accept() {
  if (!summary_.column_names.empty()) {
    QVariantMap mapping;
    for (int r = 0; r < mapping_->rowCount(); ++r)
      if (const QComboBox* box = unitBox(r))
        mapping.insert(mapping_->item(r, 0)->data(Qt::UserRole).toString(), box->currentText().trimmed());
    QSettings settings;
    QVariantMap all = settings.value(kUnitMappingsKey).toMap();
    all.insert(headerSignature(), mapping);
    settings.setValue(kUnitMappingsKey, all);
  }
  QSettings settings;
  const auto policy = static_cast<SpikePolicy>(spike_policy_->currentData().toInt());
  settings.setValue(settings_key::kSpikePolicy, QString::fromLatin1(spikePolicyName(policy).data(),
                                                                     static_cast<qsizetype>(spikePolicyName(policy).size())));
  settings.setValue(settings_key::kSpikeK, spike_k_->value());
  QDialog::accept();
}

void ImportDialog::analyse() {
  ImportOptions o = options();
  o.columns.clear();
  o.units.clear();  // the preview reads raw values; the mapping converts them for the checks
  o.scales.clear();
  o.kind = DataKind::Rate;
  o.gaps = GapPolicy::Ignore;  // the preview reports problems as warnings instead of stopping
  const std::string text = head_.toStdString();
  const std::string display = paths_.isEmpty() ? std::string() : QFile::encodeName(paths_.front()).toStdString();
  auto result = picker_ ? picker_->preview(o) : importBuffer(text, display, o);
  warnings_->clear();
  preview_ok_ = result.ok();
  if (!result) {
    QString why = withoutCliHint(result.error().message);
    if (result.error().code == ErrorCode::Time)
      why += tr(". Pick the time column above, or tick “Nominal rate” and give the sample rate.");
    detected_->setText(tr("<b>The importer cannot read the preview</b> (line %1): %2")
                           .arg(result.error().line)
                           .arg(why.toHtmlEscaped()));
    // Learn the columns anyway, so that the time column can be picked.
    ImportOptions probe = o;
    probe.no_time_column = true;
    probe.time_column.reset();
    probe.rate_hz = 1.0;
    auto columns = importBuffer(text, display, probe);
    summary_ = {};
    if (columns) summary_.column_names = columns->summary.column_names;
  } else {
    summary_ = result->summary;
    QString time;
    if (summary_.time.has_time_column)
      time = tr("time column “%1” (%2)").arg(qs(summary_.time.column), qs(std::string(timeUnitName(summary_.time.unit))));
    else
      time = tr("no time column");
    if (picker_)
      detected_->setText(tr("Detected: <b>%1</b>, %2, time “%3”, rate %4 Hz (from the first %n sample(s))", nullptr,
                            static_cast<int>(summary_.rows_read))
                             .arg(qs(summary_.format), qs(summary_.selection), qs(summary_.time.column),
                                  formatValue(summary_.rate_hz, 6)));
    else
      detected_->setText(tr("Detected: <b>%1</b> delimiter, %2, %3, rate %4 Hz (from the first %n line(s))", nullptr,
                            static_cast<int>(summary_.lines))
                             .arg(qs(summary_.delimiter_name),
                                  summary_.has_header ? tr("header on line %1").arg(summary_.header_line) : tr("no header"),
                                  time, formatValue(summary_.rate_hz, 6)));
    if (!use_rate_->isChecked() && summary_.rate_hz > 0.0) {
      const QSignalBlocker block(rate_);
      rate_->setValue(summary_.rate_hz);
    }
    QStringList w;
    for (const ImportWarning& iw : summary_.warnings)
      w << (iw.line > 0 ? tr("line %1: %2").arg(iw.line).arg(qs(iw.message)) : qs(iw.message));
    warnings_->setPlainText(w.join(QLatin1Char('\n')));
  }

  // Time column choices: auto, none, every column of the file.
  {
    const QSignalBlocker block(time_column_);
    const QString keep = time_column_->currentData().toString();
    time_column_->clear();
    time_column_->addItem(summary_.time.has_time_column
                              ? tr("Auto-detect (found “%1”)").arg(qs(summary_.time.column))
                              : tr("Auto-detect"),
                          QString());
    time_column_->addItem(tr("None: equally spaced at the nominal rate"), kNoTimeColumn);
    for (const std::string& c : summary_.column_names) time_column_->addItem(qs(c), qs(c));
    const int at = time_column_->findData(keep);
    time_column_->setCurrentIndex(at >= 0 ? at : 0);
  }

  // Preview table: the first lines split by the detected delimiter.
  // Preview rows start at the first data line (the header is the table's header).
  QStringList all_lines = head_.split(QLatin1Char('\n'));
  if (summary_.first_data_line > 1) all_lines = all_lines.mid(static_cast<qsizetype>(summary_.first_data_line - 1));
  all_lines.removeIf([](const QString& l) { return l.trimmed().isEmpty(); });
  const QStringList lines = all_lines.mid(0, kShownLines);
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

  if (result) {
    raw_means_.clear();
    if (!result->runs.empty())
      for (const Axis& a : result->runs.front().axes) {
        double sum = 0.0;
        for (double v : a.data) sum += v;
        raw_means_.insert(qs(a.name), a.data.empty() ? 0.0 : sum / static_cast<double>(a.data.size()));
      }
  }
  rebuildMapping();
  validate();
}

void ImportDialog::setUnit(int row, const QString& unit, UnitSource source) {
  QComboBox* box = unitBox(row);
  {
    const QSignalBlocker block(box);
    box->setEditText(unit);
  }
  QString note;
  switch (source) {
    case UnitSource::Guessed: note = tr("guessed from the name: check"); break;
    case UnitSource::Remembered: note = tr("as last time for this header"); break;
    case UnitSource::User:
    case UnitSource::None: break;
  }
  auto* item = new QTableWidgetItem(note);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  item->setData(Qt::UserRole, static_cast<int>(source));
  if (source == UnitSource::Guessed) {
    QFont f = item->font();
    f.setItalic(true);
    item->setFont(f);
  }
  mapping_->setItem(row, 3, item);
}

void ImportDialog::rebuildMapping() {
  QStringList axes;
  for (const std::string& a : summary_.axis_names) axes << qs(a);
  if (axes == mapped_axes_) return;
  // Keep what the user already chose for axes that stay.
  QHash<QString, QPair<QString, int>> kept;
  for (int r = 0; r < mapping_->rowCount(); ++r)
    if (const QComboBox* box = unitBox(r))
      kept.insert(mapping_->item(r, 0)->data(Qt::UserRole).toString(), {box->currentText(), static_cast<int>(unitSource(r))});
  mapped_axes_ = axes;
  const QVariantMap remembered = QSettings().value(kUnitMappingsKey).toMap().value(headerSignature()).toMap();
  const auto kind = static_cast<DataKind>(kind_->currentData().toInt());
  mapping_->setRowCount(0);
  mapping_->setRowCount(static_cast<int>(axes.size()));
  for (int r = 0; r < axes.size(); ++r) {
    auto* col = new QTableWidgetItem(axes[r]);
    col->setData(Qt::UserRole, axes[r]);
    col->setFlags((col->flags() | Qt::ItemIsUserCheckable) & ~Qt::ItemIsEditable);
    col->setCheckState(Qt::Checked);
    mapping_->setItem(r, 0, col);
    auto* box = new QComboBox(mapping_);
    box->setEditable(true);
    box->addItems(offeredUnits(kind));
    box->lineEdit()->setPlaceholderText(tr("as is"));
    box->setToolTip(tr("The unit of the values in the file; empty: keep them as they are"));
    mapping_->setCellWidget(r, 1, box);
    mapping_->setItem(r, 2, new QTableWidgetItem(formatValue(1.0)));
    if (kept.contains(axes[r])) {
      setUnit(r, kept[axes[r]].first, static_cast<UnitSource>(kept[axes[r]].second));
    } else if (remembered.contains(axes[r])) {
      setUnit(r, remembered.value(axes[r]).toString(), UnitSource::Remembered);
    } else if (const auto g = guessInputUnit(axes[r].toStdString())) {
      setUnit(r, qs(g->unit), UnitSource::Guessed);
    } else {
      setUnit(r, QString(), UnitSource::None);
    }
    connect(box, &QComboBox::currentTextChanged, this, [this, box]() {
      for (int row = 0; row < mapping_->rowCount(); ++row)
        if (unitBox(row) == box) {
          auto* item = mapping_->item(row, 3);
          if (item && item->data(Qt::UserRole).toInt() != static_cast<int>(UnitSource::User)) {
            item->setText(QString());
            item->setData(Qt::UserRole, static_cast<int>(UnitSource::User));
            QFont f = item->font();
            f.setItalic(false);
            item->setFont(f);
          }
        }
      validate();
    });
  }
}

void ImportDialog::validate() {
  QStringList problems;
  if (!preview_ok_) problems << tr("The preview cannot be read with these settings (see above).");
  const auto kind = static_cast<DataKind>(kind_->currentData().toInt());
  int checked = 0;
  double accel_sq = 0.0;
  int accel_axes = 0;
  for (int r = 0; r < mapping_->rowCount(); ++r) {
    const QTableWidgetItem* col = mapping_->item(r, 0);
    QComboBox* box = unitBox(r);
    if (!col || !box) continue;
    const QString unit = box->currentText().trimmed();
    const auto conv = unit.isEmpty() ? std::optional<UnitConversion>(UnitConversion{}) : lookupInputUnit(unit.toStdString(), kind);
    box->setStyleSheet(conv ? QString() : QStringLiteral("QComboBox { color: #c0392b; }"));
    if (col->checkState() != Qt::Checked) continue;
    ++checked;
    if (!conv) {
      problems << tr("“%1” is not a unit Allanite knows for %2 data (column %3).")
                      .arg(unit, kind_->currentText().section(QLatin1Char(' '), 0, 0).toLower(), col->text());
      continue;
    }
    if (conv->si_unit == "m/s^2" && kind == DataKind::Rate && raw_means_.contains(col->text())) {
      bool ok = false;
      const double scale = parseNumber(mapping_->item(r, 2)->text(), &ok);
      const double v = raw_means_.value(col->text()) * conv->factor * (ok ? scale : 1.0);
      accel_sq += v * v;
      ++accel_axes;
    }
  }
  if (checked == 0) problems << tr("No column is ticked for import.");
  ok_->setEnabled(problems.isEmpty());
  // A static three-axis accelerometer reads 1 g: a plausibility check of the chosen units (a hint, not a refusal).
  QString hint;
  if (problems.isEmpty() && accel_axes == 3) {
    const double g = std::sqrt(accel_sq) / kStandardGravity;
    if (g < 0.5 || g > 1.5)
      hint = tr("With these units the accelerometers read |a| = %1 g at rest; a static accelerometer reads about 1 g. "
                "Check the units.")
                 .arg(formatValue(g, 3));
  }
  problem_->setText(problems.isEmpty() ? hint : problems.join(QLatin1Char('\n')));
}

}  // namespace allanite::ui

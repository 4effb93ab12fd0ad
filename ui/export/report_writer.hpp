// PDF and HTML reports of an AnalysisRecord: provenance, settings, per-axis plots with CIs, fit and
// components (vector graphics: PDF paths, inline SVG), coefficient, bias-accuracy and run-to-run
// tables, fit residuals. Both formats are built from the same block list.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QCoreApplication>
#include <QPicture>
#include <QString>
#include <QStringList>
#include <QVector>
#include <string>

#include "allanite/analysis_record.hpp"
#include "allanite/error.hpp"
#include "allanite/import.hpp"
#include "allanite/progress.hpp"

namespace allanite::ui {

enum class ReportPageSize { A4, Letter };

struct ReportOptions {
  ReportPageSize page = ReportPageSize::A4;
  bool residuals = true;   // include the fit-residual plots
  // (The "Spikes and heavy tails" section comes from the record's sources, SourceRecord::
  // signal_shape, so the workbench, `report` and `run` write the same one.)
};

// One piece of a report, in reading order.
struct ReportBlock {
  enum class Kind { Title, Subtitle, Heading, Subheading, Paragraph, Table, Plot, ResidualPlot, Bullets };
  Kind kind = Kind::Paragraph;
  QString text;
  QStringList header;               // Table
  QVector<QStringList> rows;        // Table rows; Bullets: rows[i][0]
  QVector<bool> wrap_anywhere;      // Table: columns that may break anywhere (paths, hashes)
  int axis = -1;                    // Plot / ResidualPlot: index into record.axes
};

// A report made ready on the GUI thread, where QCustomPlot (a widget) must draw: its blocks and
// every plot drawn once, as a QPicture (PDF) or inline SVG (HTML). Writing it (page layout, fonts,
// PDF encoding, the file) touches no widget, so the workbench runs it as a job.
struct PreparedReport {
  std::string title;                // of the record: the document title and the PDF metadata
  std::string software;
  std::string created_utc;
  QString path;
  bool pdf = true;                  // else HTML
  ReportPageSize page = ReportPageSize::A4;
  QVector<ReportBlock> blocks;
  QVector<QPicture> pictures;       // PDF: per block, the plot of a Plot/ResidualPlot block
  QVector<QString> svgs;            // HTML: per block, likewise
};

class ReportWriter {
  Q_DECLARE_TR_FUNCTIONS(ReportWriter)

 public:
  // The blocks of the report (also what the tests inspect).
  static QVector<ReportBlock> blocks(const AnalysisRecord& record, const ReportOptions& options);

  // Writes the report atomically (QSaveFile), by suffix: .pdf, or .html/.htm (a self-contained
  // HTML document, CSS inline, plots as inline SVG); ErrorCode::Usage for another suffix,
  // ErrorCode::Io when the file cannot be written.
  static Status write(const AnalysisRecord& record, const QString& path, const ReportOptions& options);

  // write() in two steps: prepare() on the GUI thread (blocks and plots; ErrorCode::Usage for a
  // bad suffix), then writePrepared() on any thread; `progress` returning false cancels (nothing
  // is written, ErrorCode::Cancelled).
  static Result<PreparedReport> prepare(const AnalysisRecord& record, const QString& path, const ReportOptions& options);
  static Status writePrepared(const PreparedReport& report, const ProgressFn& progress = {});

 private:
  static void addSpikeQa(const std::vector<SourceRecord>& sources, QVector<ReportBlock>& out);
};

// Number formatting shared by the report tables: 4 significant digits, "—" for NaN.
QString reportNumber(double value, int digits = 4);
// "value ± σ" from an Estimate stored as value ∓ σ (or "value [lo, hi]" when asymmetric).
QString reportEstimate(const Estimate& e, int digits = 4);

}  // namespace allanite::ui

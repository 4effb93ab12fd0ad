// SPDX-License-Identifier: GPL-3.0-or-later
#include "qt/qt_outputs.hpp"


#include "cli_common.hpp"
#include "export/record_plot.hpp"
#include "plot/plot_exporter.hpp"

namespace allanite::cli {

bool takePageOption(Args& args, ui::ReportOptions& options) {
  if (auto v = args.value("--page")) {
    if (*v == "a4" || *v == "A4") options.page = ui::ReportPageSize::A4;
    else if (*v == "letter" || *v == "Letter") options.page = ui::ReportPageSize::Letter;
    else {
      printUsageError("--page must be a4 or letter (got '" + *v + "')");
      return false;
    }
  }
  return true;
}

int writeReportFile(const AnalysisRecord& record, const std::string& path, const ui::ReportOptions& options) {
  auto st = ui::ReportWriter::write(record, QString::fromStdString(path), options);
  if (!st) {
    printError(st.error());
    return exitCodeFor(st.error());
  }
  return kExitOk;
}

int writePlotFile(const AnalysisRecord& record, const std::string& path) {
  ui::PlotFormat format;
  const QString qpath = QString::fromStdString(path);
  if (!ui::plotFormatFromPath(qpath, &format)) {
    printUsageError("--plot must end in .png, .svg or .pdf (got '" + path + "')");
    return kExitUsage;
  }
  ui::AllanPlotOptions o;
  o.ci = ui::CiStyle::Bars;
  o.title = QString::fromStdString(record.session);
  o.y_label = ui::deviationLabel(record, record.axes.empty() ? QString() : ui::reportUnit(QString::fromStdString(record.axes.front().unit)));
  QString error;
  if (!ui::exportAllanPlot(ui::plotContentForRecord(record), o, qpath, format, QSize(1000, 700), 2.0, &error)) {
    printError(Error::io(error.toStdString(), path));
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace allanite::cli

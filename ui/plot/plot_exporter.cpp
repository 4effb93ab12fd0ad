// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/plot_exporter.hpp"

#include <qcustomplot.h>

#include <QCoreApplication>
#include <QFileInfo>
#include <QPdfWriter>
#include <QSvgGenerator>

namespace allanite::ui {

bool plotFormatFromPath(const QString& path, PlotFormat* format) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == QLatin1String("png")) *format = PlotFormat::Png;
  else if (suffix == QLatin1String("svg")) *format = PlotFormat::Svg;
  else if (suffix == QLatin1String("pdf")) *format = PlotFormat::Pdf;
  else return false;
  return true;
}

bool exportPlot(QCustomPlot* plot, const QString& path, PlotFormat format, QSize size, double scale,
                QString* error) {
  if (size.isEmpty()) size = plot->size();
  if (size.isEmpty()) size = QSize(1000, 700);
  bool ok = false;
  switch (format) {
    case PlotFormat::Png:
      ok = plot->savePng(path, size.width(), size.height(), scale);
      break;
    case PlotFormat::Pdf:
      ok = plot->savePdf(path, size.width(), size.height(), QCP::epNoCosmetic,
                         QStringLiteral("Allanite"), QCoreApplication::translate("PlotExporter", "Allan deviation"));
      break;
    case PlotFormat::Svg: {
      // QCustomPlot 2.1 has no SVG export: paint it through QSvgGenerator.
      QSvgGenerator generator;
      generator.setFileName(path);
      generator.setSize(size);
      generator.setViewBox(QRect(QPoint(0, 0), size));
      generator.setTitle(QCoreApplication::translate("PlotExporter", "Allan deviation"));
      generator.setDescription(QStringLiteral("Allanite"));
      QCPPainter painter;
      if (!painter.begin(&generator)) break;
      painter.setMode(QCPPainter::pmVectorized);
      painter.setMode(QCPPainter::pmNoCaching);
      plot->toPainter(&painter, size.width(), size.height());
      painter.end();
      ok = QFileInfo(path).size() > 0;
      break;
    }
  }
  if (!ok && error)
    *error = QCoreApplication::translate("PlotExporter", "Could not write %1").arg(QDir::toNativeSeparators(path));
  return ok;
}

bool exportPlots(const QVector<QCustomPlot*>& plots, const QString& path, PlotFormat format, QSize size,
                 double scale, QString* error) {
  if (plots.isEmpty()) return false;
  if (plots.size() == 1) return exportPlot(plots.front(), path, format, size, scale, error);
  if (size.isEmpty()) size = QSize(1000 * static_cast<int>(plots.size()), 700);
  const int n = static_cast<int>(plots.size());
  const int w = size.width() / n, h = size.height();
  // Paints every plot at its offset; vector painters keep the curves as paths.
  auto paintAll = [&](QCPPainter* painter) {
    for (int i = 0; i < n; ++i) {
      painter->save();
      painter->translate(i * w, 0);
      plots[i]->toPainter(painter, w, h);
      painter->restore();
    }
  };
  bool ok = false;
  switch (format) {
    case PlotFormat::Png: {
      QImage image(QSize(w * n, h) * scale, QImage::Format_ARGB32);
      image.fill(Qt::white);
      QCPPainter painter(&image);
      painter.scale(scale, scale);
      paintAll(&painter);
      painter.end();
      ok = image.save(path, "PNG");
      break;
    }
    case PlotFormat::Pdf: {
      QPdfWriter writer(path);
      writer.setCreator(QStringLiteral("Allanite"));
      writer.setTitle(QCoreApplication::translate("PlotExporter", "Allan deviation"));
      writer.setResolution(72);  // 1 logical pixel = 1 pt
      writer.setPageSize(QPageSize(QSizeF(w * n, h), QPageSize::Point));
      writer.setPageMargins(QMarginsF(0, 0, 0, 0));
      QCPPainter painter;
      if (!painter.begin(&writer)) break;
      painter.setMode(QCPPainter::pmVectorized);
      painter.setMode(QCPPainter::pmNoCaching);
      paintAll(&painter);
      painter.end();
      ok = QFileInfo(path).size() > 0;
      break;
    }
    case PlotFormat::Svg: {
      QSvgGenerator generator;
      generator.setFileName(path);
      generator.setSize(QSize(w * n, h));
      generator.setViewBox(QRect(0, 0, w * n, h));
      generator.setTitle(QCoreApplication::translate("PlotExporter", "Allan deviation"));
      generator.setDescription(QStringLiteral("Allanite"));
      QCPPainter painter;
      if (!painter.begin(&generator)) break;
      painter.setMode(QCPPainter::pmVectorized);
      painter.setMode(QCPPainter::pmNoCaching);
      paintAll(&painter);
      painter.end();
      ok = QFileInfo(path).size() > 0;
      break;
    }
  }
  if (!ok && error)
    *error = QCoreApplication::translate("PlotExporter", "Could not write %1").arg(QDir::toNativeSeparators(path));
  return ok;
}

bool exportAllanPlot(const AllanPlotContent& content, const AllanPlotOptions& options, const QString& path,
                     PlotFormat format, QSize size, double scale, QString* error) {
  QCustomPlot plot;
  plot.resize(size.isEmpty() ? QSize(1000, 700) : size);
  const QCPRange x = plot.xAxis->range(), y = plot.yAxis->range();
  fillAllanPlot(&plot, content, options);
  if (!options.rescale) {
    plot.xAxis->setRange(x);
    plot.yAxis->setRange(y);
  }
  plot.replot();
  return exportPlot(&plot, path, format, plot.size(), scale, error);
}

}  // namespace allanite::ui

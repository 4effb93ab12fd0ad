// SPDX-License-Identifier: GPL-3.0-or-later
#include "main_window.hpp"

#include <qcustomplot.h>

namespace allanite::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("Allanite"));
  plot_ = new QCustomPlot(this);
  auto ticker = QSharedPointer<QCPAxisTickerLog>::create();
  for (QCPAxis* axis : {plot_->xAxis, plot_->yAxis}) {
    axis->setScaleType(QCPAxis::stLogarithmic);
    axis->setTicker(ticker);
    axis->setNumberFormat(QStringLiteral("eb"));
    axis->setNumberPrecision(0);
  }
  plot_->xAxis->setLabel(tr("Averaging time τ (s)"));
  plot_->yAxis->setLabel(tr("Allan deviation σ(τ)"));
  plot_->xAxis->setRange(1e-2, 1e4);
  plot_->yAxis->setRange(1e-5, 1e-2);
  setCentralWidget(plot_);
  resize(1200, 800);
}

}  // namespace allanite::ui

// Themes and Ukrainian in the real window, offscreen (issue 13.9): checked toolbar toggles look
// checked in the dark theme; in Ukrainian every toolbar action stays on a toolbar (the plot tools
// wrap onto a second row instead of falling behind the overflow chevron); every number the window
// shows after a switch to Ukrainian uses one format (its decimal comma, never digit grouping).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QDir>
#include <QImage>
#include <QLabel>
#include <QRegularExpression>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QToolBar>
#include <QToolButton>
#include <QTreeWidget>
#include <QtTest>

#include "ui_test_main.hpp"

#include <qcustomplot.h>

#include "imu_fixture.hpp"
#include "main_window.hpp"
#include "model/analysis_document.hpp"
#include "plot/time_series_view.hpp"
#include "wait_idle.hpp"
#include "widgets/data_panel.hpp"
#include "widgets/result_table.hpp"

using namespace allanite;
using namespace allanite::ui;

namespace {

// The mean colour of a widget as drawn.
QColor meanColour(QWidget* w) {
  const QImage img = w->grab().toImage().convertToFormat(QImage::Format_RGB32);
  double r = 0, g = 0, b = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = img.pixel(x, y);
      r += qRed(p);
      g += qGreen(p);
      b += qBlue(p);
    }
  const double n = std::max(1, img.width() * img.height());
  return QColor(static_cast<int>(r / n), static_cast<int>(g / n), static_cast<int>(b / n));
}

double distance(const QColor& a, const QColor& b) {
  return std::hypot(a.red() - b.red(), a.green() - b.green(), a.blue() - b.blue());
}

// Every action of the window's toolbars whose button is not fully on its toolbar.
QStringList offToolbar(MainWindow& w) {
  QStringList off;
  for (QToolBar* bar : {w.mainToolBar(), w.plotToolBar()})
    for (QAction* a : bar->actions()) {
      QWidget* item = bar->widgetForAction(a);
      if (!item || a->isSeparator()) continue;
      if (!item->isVisible() || !bar->rect().contains(item->geometry()))
        off << (a->text().isEmpty() ? item->metaObject()->className() : a->text());
    }
  return off;
}

bool chevronShown(QToolBar* bar) {
  auto* chevron = bar->findChild<QToolButton*>(QStringLiteral("qt_toolbar_ext_button"));
  return chevron && chevron->isVisible();
}

}  // namespace

class TestToolbar : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    path_ = dir_.filePath(QStringLiteral("imu.csv"));
    allanite::test::writeImuLog(path_, 5, 20.0, 200.0);  // 4000 samples: "4 000" when grouped
    w_ = new MainWindow;
    w_->setErrorPrompt([](const QString&, const QString& text) { QFAIL(qPrintable(text)); });
    w_->resize(1400, 900);
    w_->show();
    QVERIFY(QTest::qWaitForWindowExposed(w_));
    w_->openFiles({path_}, allanite::test::imuImportOptions());
    QVERIFY(ui::test::waitIdle(*w_));
    QCOMPARE(w_->document()->axisCount(), 6);
  }

  void checkedTogglesLookCheckedInTheDarkTheme() {
    for (int theme : {2, 1}) {  // dark, then light
      w_->setThemeChoice(theme);
      QApplication::processEvents();
      QAction* fit = nullptr;  // a checked toggle ("Fitted model" is on by default)
      QAction* unchecked = nullptr;
      for (QAction* a : w_->plotToolBar()->actions()) {
        if (!a->isCheckable()) continue;
        if (a->isChecked() && !fit) fit = a;
        if (!a->isChecked() && !unchecked) unchecked = a;
      }
      QVERIFY(fit && unchecked);
      QWidget* on = w_->plotToolBar()->widgetForAction(fit);
      QWidget* off = w_->plotToolBar()->widgetForAction(unchecked);
      // Fusion's own checked look darkens the button colour by 10 %: about 5 levels on a dark palette.
      const double d = distance(meanColour(on), meanColour(off));
      QVERIFY2(d > 40.0, qPrintable(QStringLiteral("theme %1: checked and unchecked buttons differ by %2 only")
                                        .arg(theme)
                                        .arg(d)));
      if (theme == 2) shoot(QStringLiteral("toolbar-dark.png"));
    }
  }

  void englishToolbarsShareOneRowWhenTheyFit() {
    QVERIFY(w_->setLanguage(QStringLiteral("en")));
    w_->resize(1900, 900);
    QApplication::processEvents();
    QVERIFY(!w_->toolBarBreak(w_->plotToolBar()));
    QVERIFY2(offToolbar(*w_).isEmpty(), qPrintable(offToolbar(*w_).join(QStringLiteral(", "))));
  }

  void ukrainianToolbarFitsWithResetZoomOnIt() {
    QVERIFY(w_->setLanguage(QStringLiteral("uk")));
    for (int width : {1400, 1280}) {
      w_->resize(width, 900);
      QApplication::processEvents();
      QApplication::processEvents();
      const QStringList off = offToolbar(*w_);
      QVERIFY2(off.isEmpty(), qPrintable(QStringLiteral("at %1 px: %2").arg(width).arg(off.join(QStringLiteral(", ")))));
      QVERIFY(!chevronShown(w_->mainToolBar()));
      QVERIFY(!chevronShown(w_->plotToolBar()));
    }
    shoot(QStringLiteral("toolbar-uk.png"));
    // "Reset zoom" (Home) in particular.
    QAction* reset = nullptr;
    for (QAction* a : w_->plotToolBar()->actions())
      if (a->shortcut() == QKeySequence(Qt::Key_Home)) reset = a;
    QVERIFY(reset);
    QVERIFY(w_->plotToolBar()->widgetForAction(reset)->isVisible());
  }

  void oneNumberFormatThroughoutTheWindowInUkrainian() {
    QVERIFY(w_->setLanguage(QStringLiteral("uk")));
    QApplication::processEvents();
    w_->timeSeriesView()->plot()->replot();
    for (int i = 0; i < w_->paneCount(); ++i) w_->panePlot(i)->replot();
    QStringList numbers;  // every number-bearing text the window shows
    QTreeWidget* data = w_->dataPanel();
    for (int r = 0; r < data->topLevelItemCount(); ++r)
      for (int a = 0; a < data->topLevelItem(r)->childCount(); ++a)
        for (int c = 1; c < data->columnCount(); ++c) numbers << data->topLevelItem(r)->child(a)->text(c);
    for (int t = 0; t < w_->table2Count(); ++t) {
      ResultTable* table = w_->table2(t);
      for (int r = 0; r < table->rowCount(); ++r)
        for (int c = 1; c < table->columnCount(); ++c)
          if (table->item(r, c)) numbers << table->item(r, c)->text();
    }
    QCustomPlot* ts = w_->timeSeriesView()->plot();
    for (QCPAxisRect* rect : ts->axisRects())
      for (QCPAxis* axis : rect->axes()) numbers << axis->tickVectorLabels().toList();
    QVERIFY(numbers.size() > 50);
    const QRegularExpression grouped(QStringLiteral("\\d[ \\x{00a0}\\x{202f}]\\d{3}(?!\\d)"));
    const QRegularExpression point(QStringLiteral("\\d\\.\\d"));
    bool comma = false;
    for (const QString& n : std::as_const(numbers)) {
      QVERIFY2(!grouped.match(n).hasMatch(), qPrintable(QStringLiteral("digit grouping in “%1”").arg(n)));
      QVERIFY2(!point.match(n).hasMatch(), qPrintable(QStringLiteral("a decimal point in Ukrainian: “%1”").arg(n)));
      comma = comma || n.contains(QRegularExpression(QStringLiteral("\\d,\\d")));
    }
    QVERIFY(comma);  // the Ukrainian decimal comma is used
    QVERIFY(w_->setLanguage(QStringLiteral("en")));
  }

  void cleanupTestCase() { delete w_; }

 private:
  // ALLANITE_SCREENSHOT_DIR (the closing notes): the window's top, toolbars and first pane.
  void shoot(const QString& name) {
    const QString dir = qEnvironmentVariable("ALLANITE_SCREENSHOT_DIR");
    if (dir.isEmpty()) return;
    const int bottom = std::max(w_->mainToolBar()->geometry().bottom(), w_->plotToolBar()->geometry().bottom());
    QVERIFY(w_->grab(QRect(0, 0, w_->width(), bottom + 240)).save(QDir(dir).filePath(name)));
  }

  QTemporaryDir dir_;
  QString path_;
  MainWindow* w_ = nullptr;
};

ALLANITE_UI_TEST_MAIN(TestToolbar)
#include "test_toolbar.moc"

// Themes and Ukrainian in the real window, offscreen (issue 13.9): checked toolbar toggles look
// checked in the dark theme; in Ukrainian every toolbar action stays on a toolbar (the plot tools
// wrap onto a second row instead of falling behind the overflow chevron); every number the window
// shows after a switch to Ukrainian uses one format (its decimal comma, never digit grouping).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QComboBox>
#include <QDir>
#include <QImage>
#include <QLabel>
#include <QRegularExpression>
#include <QStyleOptionComboBox>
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
#include "ui_fixture.hpp"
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
    w_ = ui::test::openTestWindow();
    QVERIFY(w_);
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

  void ukrainianComboBoxesShowTheirLongestItemWhole() {
    // Before: sized once at the first show (in English), "Багато τ (~20 на декаду)" was cut short.
    QVERIFY(w_->setLanguage(QStringLiteral("uk")));
    w_->resize(1900, 900);
    QApplication::processEvents();
    QApplication::processEvents();
    const QList<QComboBox*> boxes = w_->mainToolBar()->findChildren<QComboBox*>();
    QCOMPARE(boxes.size(), 4);
    for (QComboBox* box : boxes) {
      // The text field the style leaves inside the box (where the current item is drawn, clipped).
      const auto field = [box](QSize size) {
        QStyleOptionComboBox option;
        option.initFrom(box);
        option.rect = QRect(QPoint(0, 0), size);
        option.frame = true;
        option.subControls = QStyle::SC_All;
        return box->style()->subControlRect(QStyle::CC_ComboBox, &option, QStyle::SC_ComboBoxEditField, box).width();
      };
      for (int i = 0; i < box->count(); ++i) {
        const QString text = box->itemText(i);
        const int need = box->fontMetrics().horizontalAdvance(text);
        QVERIFY2(field(box->sizeHint()) >= need,
                 qPrintable(QStringLiteral("“%1”: its hint leaves %2 px for %3").arg(text).arg(field(box->sizeHint())).arg(need)));
        QVERIFY2(field(box->size()) >= need,
                 qPrintable(QStringLiteral("“%1”: %2 px shown of %3").arg(text).arg(field(box->size())).arg(need)));
      }
    }
    QVERIFY(w_->setLanguage(QStringLiteral("en")));
  }

  void aFewCurvesKeepTheLegendOffTheDataToo() {
    // One run: 3 curves per pane. Before: the legend sat inside the axes (a corner of the data).
    QApplication::processEvents();
    QCOMPARE(w_->paneCount(), 2);
    for (int i = 0; i < w_->paneCount(); ++i) {
      QCustomPlot* plot = w_->panePlot(i);
      plot->replot();
      QVERIFY(plot->legend->visible());
      QVERIFY(plot->legend->itemCount() <= 8);
      QVERIFY2(!plot->axisRect()->rect().intersects(plot->legend->outerRect()), qPrintable(QString::number(i)));
    }
    // A hidden curve is not listed.
    const auto names = [this]() {
      QStringList out;
      QCPLegend* legend = w_->panePlot(0)->legend;
      for (int k = 0; k < legend->itemCount(); ++k)
        if (auto* item = qobject_cast<QCPPlottableLegendItem*>(legend->item(k))) out << item->plottable()->name();
      return out;
    };
    QVERIFY(names().filter(QStringLiteral(" · gx")).size() == 1);
    w_->document()->setShown(0, 0, false);
    w_->panePlot(0)->replot();
    QVERIFY2(names().filter(QStringLiteral(" · gx")).isEmpty(), qPrintable(names().join(QStringLiteral(", "))));
    QVERIFY(!w_->panePlot(0)->axisRect()->rect().intersects(w_->panePlot(0)->legend->outerRect()));
    w_->document()->setShown(0, 0, true);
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
    // The Allan panes' decades read "10⁻³" (before: "1Е-03", QCustomPlot's powers need a Latin 'e').
    const QRegularExpression decade(QStringLiteral("^10⁻?[⁰¹²³⁴⁵⁶⁷⁸⁹]+$"));
    int decades = 0;
    for (int i = 0; i < w_->paneCount(); ++i)
      for (QCPAxis* axis : {w_->panePlot(i)->xAxis, w_->panePlot(i)->yAxis})
        for (const QString& label : axis->tickVectorLabels()) {
          QVERIFY2(decade.match(label).hasMatch(), qPrintable(QStringLiteral("a decade tick “%1”").arg(label)));
          ++decades;
        }
    QVERIFY(decades >= 6);
    // No axis writes an exponent of its own ("Е", "E"): the tables' plain "e" throughout.
    for (QCPAxisRect* rect : ts->axisRects())
      for (QCPAxis* axis : rect->axes())
        for (const QString& n : axis->tickVectorLabels())
          QVERIFY2(!n.contains(QChar(u'Е')) && !n.contains(QLatin1Char('E')), qPrintable(QStringLiteral("an exponent in “%1”").arg(n)));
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

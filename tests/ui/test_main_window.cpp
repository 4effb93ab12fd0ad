// SPDX-License-Identifier: GPL-3.0-or-later
#include <QFontDatabase>
#include <QFontInfo>
#include <QtTest>

#include <qcustomplot.h>

#include "main_window.hpp"

class TestMainWindow : public QObject {
  Q_OBJECT

 private slots:
  void opensWithLogAxes() {
    allanite::ui::MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(w.plot()->xAxis->scaleType(), QCPAxis::stLogarithmic);
    QCOMPARE(w.plot()->yAxis->scaleType(), QCPAxis::stLogarithmic);
  }

  void aFontResolves() {
    // Missing fonts fail silently (boxes instead of labels): demand a real family.
    QVERIFY2(!QFontDatabase::families().isEmpty(), "no font families: install fonts-dejavu-core");
    QFontInfo info(QFont(QStringLiteral("DejaVu Sans")));
    QVERIFY2(info.family().contains(QStringLiteral("DejaVu")), qPrintable(info.family()));
  }
};

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"

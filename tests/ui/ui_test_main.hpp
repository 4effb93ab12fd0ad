// The main() of every UI test: QSettings in test mode (QStandardPaths::setTestModeEnabled, so no
// test reads or writes the developer's own settings) and cleared before the first test function.
// tests/CMakeLists.txt refuses a UI test that does not use one of these macros.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QApplication>
#include <QCoreApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QtTest>

#define ALLANITE_UI_TEST_MAIN_IMPL(AppClass, TestObject)   \
  int main(int argc, char** argv) {                        \
    QStandardPaths::setTestModeEnabled(true);              \
    AppClass app(argc, argv);                              \
    QSettings().clear();                                   \
    app.setAttribute(Qt::AA_Use96Dpi, true);               \
    TestObject tc;                                         \
    QTEST_SET_MAIN_SOURCE_PATH                             \
    return QTest::qExec(&tc, argc, argv);                  \
  }

// Widgets (QApplication).
#define ALLANITE_UI_TEST_MAIN(TestObject) ALLANITE_UI_TEST_MAIN_IMPL(QApplication, TestObject)
// No widgets (QCoreApplication).
#define ALLANITE_UI_TEST_GUILESS_MAIN(TestObject) ALLANITE_UI_TEST_MAIN_IMPL(QCoreApplication, TestObject)

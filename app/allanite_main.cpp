// allanite: the desktop workbench.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <QApplication>
#include <exception>
#include <iostream>

#include "main_window.hpp"

int main(int argc, char** argv) {
  try {
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Allanite"));
    QApplication::setOrganizationName(QStringLiteral("Allanite"));
    QApplication::setApplicationVersion(QStringLiteral(ALLANITE_VERSION));
    allanite::ui::MainWindow window;
    window.show();
    return QApplication::exec();
  } catch (const std::exception& e) {
    std::cerr << "allanite: error: internal: " << e.what() << '\n';
    return 3;
  }
}

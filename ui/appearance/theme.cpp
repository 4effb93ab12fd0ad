// SPDX-License-Identifier: GPL-3.0-or-later
#include "appearance/theme.hpp"

#include <QApplication>
#include <QPalette>
#include <QStyle>
#include <QStyleFactory>
#include <QStyleHints>

namespace allanite::ui {
namespace {

QPalette darkPalette() {
  QPalette p;
  const QColor window(45, 48, 52), base(32, 34, 37), text(225, 225, 225), disabled(127, 127, 127);
  p.setColor(QPalette::Window, window);
  p.setColor(QPalette::WindowText, text);
  p.setColor(QPalette::Base, base);
  p.setColor(QPalette::AlternateBase, QColor(40, 43, 47));
  p.setColor(QPalette::ToolTipBase, QColor(60, 63, 67));
  p.setColor(QPalette::ToolTipText, text);
  p.setColor(QPalette::PlaceholderText, disabled);
  p.setColor(QPalette::Text, text);
  p.setColor(QPalette::Button, window);
  p.setColor(QPalette::ButtonText, text);
  p.setColor(QPalette::BrightText, Qt::red);
  p.setColor(QPalette::Link, QColor(86, 180, 233));
  p.setColor(QPalette::Highlight, QColor(0, 114, 178));
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::Disabled, QPalette::Text, disabled);
  p.setColor(QPalette::Disabled, QPalette::ButtonText, disabled);
  p.setColor(QPalette::Disabled, QPalette::WindowText, disabled);
  return p;
}

}  // namespace

QString themeKey(ThemeChoice theme) {
  switch (theme) {
    case ThemeChoice::Light: return QStringLiteral("light");
    case ThemeChoice::Dark: return QStringLiteral("dark");
    case ThemeChoice::System: break;
  }
  return QStringLiteral("system");
}

ThemeChoice parseThemeKey(const QString& key) {
  if (key == QLatin1String("light")) return ThemeChoice::Light;
  if (key == QLatin1String("dark")) return ThemeChoice::Dark;
  return ThemeChoice::System;
}

void applyTheme(ThemeChoice theme) {
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  switch (theme) {
    case ThemeChoice::Dark: QApplication::setPalette(darkPalette()); break;
    case ThemeChoice::Light: QApplication::setPalette(QApplication::style()->standardPalette()); break;
    case ThemeChoice::System: QApplication::setPalette(QPalette()); break;
  }
}

QString toolBarStyleSheet(const QPalette& palette) {
  const QColor fill = palette.color(QPalette::Highlight);
  return QStringLiteral("QToolButton:checked { background-color: %1; color: %2; border: 1px solid %3; border-radius: 3px; }")
      .arg(fill.name(), palette.color(QPalette::HighlightedText).name(), fill.darker(130).name());
}

PlotTheme currentPlotTheme() {
  const QColor window = QApplication::palette().color(QPalette::Window);
  return window.lightness() < 128 ? PlotTheme::Dark : PlotTheme::Light;
}

}  // namespace allanite::ui

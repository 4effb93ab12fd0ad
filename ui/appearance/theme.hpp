// Application themes: light and dark Fusion palettes, or the platform's own.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QPalette>
#include <QString>

#include "plot/allan_plot.hpp"

namespace allanite::ui {

enum class ThemeChoice { System, Light, Dark };

QString themeKey(ThemeChoice theme);                 // "system", "light", "dark"
ThemeChoice parseThemeKey(const QString& key);       // unknown: System

// Sets the Fusion style and the palette on the running QApplication.
void applyTheme(ThemeChoice theme);
// A style sheet for toolbars that fills a checked toggle with the palette's highlight, so that it
// reads as checked in every theme (Fusion only darkens the button colour by 10 %, which a dark
// palette hides).
QString toolBarStyleSheet(const QPalette& palette);
// The plot theme that matches the current application palette.
PlotTheme currentPlotTheme();

}  // namespace allanite::ui

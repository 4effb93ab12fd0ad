// Curve groups: the axes of a session that measure the same quantity (angular rate, acceleration,
// or one other unit). Curves of different groups never share a plot axis, a legend or a Table 2.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QVector>

#include "allanite/series.hpp"
#include "allanite/units.hpp"

namespace allanite::ui {

struct CurveGroup {
  QString key;        // "gyro", "accel", or "unit:<SI unit>" for other data
  QString unit;       // the SI unit of its axes, e.g. "rad/s"
  SensorKind kind = SensorKind::Generic;
  QVector<int> axes;  // axis indices, in session order (every run has the same axes)
};

// The groups of the session's axes (from the first run's units), in order of first appearance.
QVector<CurveGroup> curveGroups(const Session& session);
QVector<CurveGroup> curveGroups(const Run& run);
// "Angular rate (rad/s)", "Acceleration (m/s²)", or the unit for other data.
QString groupTitle(const CurveGroup& group);

}  // namespace allanite::ui

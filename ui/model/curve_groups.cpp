// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/curve_groups.hpp"

#include <QCoreApplication>

#include "allanite/analysis_settings.hpp"

#include "plot/allan_plot.hpp"

namespace allanite::ui {

QVector<CurveGroup> curveGroups(const Session& session) {
  return session.runs.empty() ? QVector<CurveGroup>{} : curveGroups(session.runs.front());
}

QVector<CurveGroup> curveGroups(const Run& run) {
  QVector<CurveGroup> groups;
  for (int a = 0; a < static_cast<int>(run.axes.size()); ++a) {
    const std::string& unit = run.axes[static_cast<std::size_t>(a)].unit;
    const SensorKind kind = sensorKindForUnit(unit);
    const QString key = QString::fromStdString(quantityKey(unit));  // also the key of its regions
    auto it = std::find_if(groups.begin(), groups.end(), [&](const CurveGroup& g) { return g.key == key; });
    if (it == groups.end()) {
      groups.push_back(CurveGroup{key, QString::fromStdString(unit), kind, {}});
      it = groups.end() - 1;
    }
    it->axes.push_back(a);
  }
  return groups;
}

QString groupTitle(const CurveGroup& group) {
  const QString unit = prettyUnit(group.unit);
  switch (group.kind) {
    case SensorKind::Gyro: return QCoreApplication::translate("CurveGroups", "Angular rate (%1)").arg(unit);
    case SensorKind::Accelerometer: return QCoreApplication::translate("CurveGroups", "Acceleration (%1)").arg(unit);
    case SensorKind::Generic: break;
  }
  return unit.isEmpty() ? QCoreApplication::translate("CurveGroups", "Data") : unit;
}

}  // namespace allanite::ui

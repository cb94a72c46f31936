#include "mission_actions.hpp"

#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>

namespace mpcui {

OpenedMission openMission(const QString& path) {
  OpenedMission out;
  const mpc::MissionImport imported = mpc::importMissionFile(path.toStdString());
  if (!imported.ok) {
    out.error = QStringLiteral("%1: %2").arg(QFileInfo(path).fileName(), QString::fromStdString(imported.error));
    return out;
  }
  out.ok = true;
  out.scenario = imported.scenario;
  out.title = QStringLiteral("%1 (imported mission)").arg(QFileInfo(path).fileName());
  for (const std::string& w : imported.warnings) out.skipped << QString::fromStdString(w);
  return out;
}

QString missionSummary(const QString& fileName, const QStringList& notes) {
  if (notes.isEmpty()) return QStringLiteral("%1: every item imported").arg(fileName);
  return QStringLiteral("%1: %2 note%3").arg(fileName).arg(notes.size()).arg(notes.size() == 1 ? "" : "s");
}

// Six decimals of a degree are 0.1 m or less: finer than a pixel of the view at any usual zoom,
// and short enough to leave the status bar room for its messages.
QString geoOriginText(const std::optional<mpc::GeoPoint>& origin) {
  if (!origin) return QStringLiteral("none (local scenario)");
  return QStringLiteral("%1\u00b0, %2\u00b0, %3 m")
      .arg(origin->latitude, 0, 'f', 6)
      .arg(origin->longitude, 0, 'f', 6)
      .arg(origin->altitude, 0, 'f', 1);
}

QString pointerText(const mpc::Scenario& scenario, const std::optional<mpc::Vec3>& point) {
  if (!point) return {};
  if (!scenario.geoOrigin) {
    return QStringLiteral("x %1  y %2  z %3 m").arg(point->x(), 0, 'f', 2).arg(point->y(), 0, 'f', 2).arg(point->z(), 0, 'f', 2);
  }
  const mpc::GeoPoint g = mpc::LocalFrame(*scenario.geoOrigin).toGeo(*point);
  return QStringLiteral("%1\u00b0, %2\u00b0, %3 m")
      .arg(g.latitude, 0, 'f', 6)
      .arg(g.longitude, 0, 'f', 6)
      .arg(g.altitude, 0, 'f', 2);
}

bool askGeoOrigin(QWidget* parent, const QString& title, const std::optional<mpc::GeoPoint>& initial, bool allowNone,
                  std::optional<mpc::GeoPoint>* origin) {
  QDialog dialog(parent);
  dialog.setWindowTitle(title);
  auto* form = new QFormLayout(&dialog);
  const auto box = [&](double min, double max, int decimals, double value, const QString& suffix) {
    auto* b = new QDoubleSpinBox(&dialog);
    b->setRange(min, max);
    b->setDecimals(decimals);
    b->setValue(value);
    b->setSuffix(suffix);
    return b;
  };
  const mpc::GeoPoint start = initial.value_or(mpc::GeoPoint{});
  QDoubleSpinBox* lat = box(-90, 90, 7, start.latitude, QStringLiteral("\u00b0"));
  QDoubleSpinBox* lon = box(-180, 180, 7, start.longitude, QStringLiteral("\u00b0"));
  QDoubleSpinBox* alt = box(-1e4, 1e5, 2, start.altitude, QStringLiteral(" m"));
  lat->setObjectName(QStringLiteral("latitude"));
  lon->setObjectName(QStringLiteral("longitude"));
  alt->setObjectName(QStringLiteral("altitude"));
  form->addRow(new QLabel(QStringLiteral("Where the scenario's origin (x north, y east, z down) is on the globe."), &dialog));
  form->addRow(QStringLiteral("Latitude"), lat);
  form->addRow(QStringLiteral("Longitude"), lon);
  form->addRow(QStringLiteral("Altitude (AMSL)"), alt);
  QCheckBox* none = nullptr;
  if (allowNone) {
    none = new QCheckBox(QStringLiteral("No geo origin (a local-only scenario)"), &dialog);
    none->setChecked(!initial);
    form->addRow(none);
  }
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  form->addRow(buttons);
  if (dialog.exec() != QDialog::Accepted) return false;
  if (none && none->isChecked()) {
    origin->reset();
  } else {
    *origin = mpc::GeoPoint{lat->value(), lon->value(), alt->value()};
  }
  return true;
}

QString exportFlownPath(const mpc::Scenario& scenario, const std::vector<mpc::SampleRecord>& records,
                        const mpc::GeoPoint& origin, const QString& path, double tolerance, bool* ok) {
  *ok = false;
  std::vector<mpc::Vec3> flown;
  for (const mpc::SampleRecord& r : records) flown.push_back(r.state.position);
  const bool plan = path.endsWith(QStringLiteral(".plan"), Qt::CaseInsensitive);
  const mpc::MissionExport e = plan ? mpc::exportPlan(scenario, flown, origin, tolerance)
                                    : mpc::exportWaypoints(scenario, flown, origin, tolerance);
  std::string error = e.error;
  if (!e.ok || !mpc::writeTextFile(e.text, path.toStdString(), &error)) {
    return QStringLiteral("Export refused: %1").arg(QString::fromStdString(error));
  }
  *ok = true;
  QString message = QStringLiteral("Flown path written to %1 as %2 waypoints")
                        .arg(QFileInfo(path).fileName())
                        .arg(static_cast<int>(e.waypoints.size()) - 1);
  for (const std::string& n : e.notes) message += QStringLiteral("; ") + QString::fromStdString(n);
  return message;
}

}  // namespace mpcui

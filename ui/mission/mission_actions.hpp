#pragma once
// The planner's side of missions from QGroundControl (core/io/mission.hpp): opening a mission as a
// document, exporting the flown path, the geo origin dialog and the pointer's place on the globe.
#include <optional>
#include <vector>

#include <QString>
#include <QStringList>

#include "core/io/mission.hpp"
#include "core/sim/sample_record.hpp"

class QWidget;

namespace mpcui {

struct OpenedMission {
  bool ok = false;
  mpc::Scenario scenario;
  QString title;        // "site.plan (imported mission)": the document's name; Save asks for a file
  QStringList skipped;  // the import's warnings, one line each (items skipped, fences not enforced)
  QString error;
};
OpenedMission openMission(const QString& path);
// What the status bar says about an imported mission ("site.plan: 2 notes"; the notes are its tooltip).
QString missionSummary(const QString& fileName, const QStringList& notes);

// "47.397742°, 8.545594°, 488.0 m" (AMSL), or "none (local scenario)".
QString geoOriginText(const std::optional<mpc::GeoPoint>& origin);
// The pointer on the edit plane: "47.397892°, 8.545755°, 489.99 m" (latitude, longitude, altitude
// AMSL) with a geo origin, local coordinates without; empty off the plane.
QString pointerText(const mpc::Scenario& scenario, const std::optional<mpc::Vec3>& point);

// Asks for latitude, longitude and altitude (AMSL), starting at `initial`. Returns false on
// Cancel; `*origin` is nullopt when the operator removed the origin (`allowNone`).
bool askGeoOrigin(QWidget* parent, const QString& title, const std::optional<mpc::GeoPoint>& initial, bool allowNone,
                  std::optional<mpc::GeoPoint>* origin);

// Writes the flown positions as a mission to `path` (.plan, else QGC WPL), placed at `origin`.
// Returns the status line: where it went and its notes, or why it failed (`*ok` says which).
QString exportFlownPath(const mpc::Scenario& scenario, const std::vector<mpc::SampleRecord>& records,
                        const mpc::GeoPoint& origin, const QString& path, double tolerance, bool* ok);

}  // namespace mpcui

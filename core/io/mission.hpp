#pragma once
// Missions from QGroundControl: its JSON Plan files (".plan", the dev guide's "Plan File Format")
// and the plain-text "QGC WPL 110" waypoint files, read into a Mission (the file's items as they
// are), then mapped onto a Scenario in the local north-east-down frame about the home position
// (mission_import.cpp). Errors name the item and field ("mission.items[5]: altitude is
// terrain-relative (frame 10) ..."), warnings name each item that is skipped.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/io/geodesy.hpp"
#include "core/io/scenario.hpp"

namespace mpc {

// MAVLink MAV_CMD numbers the import understands.
enum MavCommand : int {
  kNavWaypoint = 16,
  kNavLoiterUnlimited = 17,
  kNavLoiterTime = 19,
  kNavReturnToLaunch = 20,
  kNavLand = 21,
  kNavTakeoff = 22,
  kDoChangeSpeed = 178,
};

// One MISSION_ITEM: command, MAV_FRAME and params 1..7 (5, 6, 7 = latitude, longitude, altitude);
// a null param is NaN.
struct MissionItem {
  std::string where;                     // "mission.items[3]" or "line 5 (item 4)"
  std::array<std::string, 7> paramKeys;  // each param's field, for messages ("params[6]")
  int command = kNavWaypoint;
  int frame = 3;
  std::array<double, 7> params{};
};

struct GeoFenceCircle {
  std::string where;
  double latitude = 0, longitude = 0, radius = 0;
  bool inclusion = true;
  bool homeCentered = false;  // QGroundControl's home circle: centred on home, always inclusion
};

struct GeoFencePolygon {
  std::string where;
  std::vector<std::array<double, 2>> vertices;  // latitude, longitude
  bool inclusion = true;
};

struct Mission {
  std::optional<GeoPoint> home;  // plannedHomePosition, or item 0 of a waypoint file
  std::string homeWhere = "mission.plannedHomePosition";
  double hoverSpeed = 0;  // m/s, 0 when the file has none
  std::vector<MissionItem> items;
  std::vector<GeoFenceCircle> circles;
  std::vector<GeoFencePolygon> polygons;
};

struct MissionParseResult {
  bool ok = false;
  Mission mission;
  std::string error;  // one line, when !ok
  std::vector<std::string> warnings;
};

MissionParseResult parsePlanJson(const std::string& text);
MissionParseResult parseWaypointsText(const std::string& text);
// Chooses by content: a "QGC WPL" first line is a waypoint file, anything else a Plan.
MissionParseResult parseMissionText(const std::string& text);

// What the import placed, for the planner's display and for the tests.
struct MissionTarget {
  std::string where;
  Vec3 position = Vec3::Zero();   // local north-east-down
  double acceptanceRadius = 2.0;  // m (the item's own when > 0)
};

struct MissionImport {
  bool ok = false;
  Scenario scenario;
  std::string error;
  std::vector<std::string> warnings;  // items skipped, fences not enforced, ...
  std::vector<MissionTarget> targets;
  std::string speedSource;  // where reference.speed came from, for the summary
};

// The cruise speed of a mission whose file has none (a WPL file without DO_CHANGE_SPEED, a Plan
// without hoverSpeed): by default ArduPilot's WPNAV_SPEED default, 5 m/s (500 cm/s), what an
// ArduCopter flies such a file at.
constexpr double kDefaultMissionSpeed = 5.0;
struct MissionImportOptions {
  double speed = kDefaultMissionSpeed;  // m/s
};

// The scenario flies in constraint mode with the default safety margin, from home at rest, above
// the ground at home's altitude; `base` gives every setting the mission does not (vehicle,
// controllers, sample time). Exclusion polygons become prisms from the ground up, inclusion
// circles and polygons boundaries the vehicle is kept inside (docs/world-shapes.md).
MissionImport missionToScenario(const Mission& mission, const Scenario& base = Scenario{},
                                const MissionImportOptions& options = {});
MissionImport importMissionText(const std::string& text, const Scenario& base = Scenario{},
                                const MissionImportOptions& options = {});
MissionImport importMissionFile(const std::string& path, const Scenario& base = Scenario{},
                                const MissionImportOptions& options = {});
// By name: ".plan", ".waypoints" or ".txt" with a "QGC WPL" first line.
bool looksLikeMissionFile(const std::string& path);

// Export of a flown path. `origin` places the local frame (the scenario's geo_origin or the
// operator's --origin). The path is decimated with Ramer-Douglas-Peucker at `tolerance` (m).
struct MissionExport {
  bool ok = false;
  std::string text;
  std::string error;
  std::vector<std::string> notes;  // e.g. a sphere written as its horizontal section
  std::vector<Vec3> waypoints;     // the decimated path, local frame
};

std::vector<Vec3> decimatePath(const std::vector<Vec3>& path, double tolerance);
MissionExport exportPlan(const Scenario& scenario, const std::vector<Vec3>& flownPath, const GeoPoint& origin,
                         double tolerance);
MissionExport exportWaypoints(const Scenario& scenario, const std::vector<Vec3>& flownPath, const GeoPoint& origin,
                              double tolerance);
// Writes atomically; false with *error naming the file on failure.
bool writeTextFile(const std::string& text, const std::string& path, std::string* error);

// The first time the flown path leaves an inclusion boundary; -1 when it never does.
struct BoundaryExit {
  int boundary = -1;
  double time = 0;
};
BoundaryExit firstBoundaryExit(const std::vector<Boundary>& boundaries, const std::vector<double>& times,
                               const std::vector<Vec3>& path);
bool insideBoundary(const Boundary& boundary, const Vec3& p);

}  // namespace mpc

// The flown path back to QGroundControl: decimated, as NAV_WAYPOINTs relative to home after a
// takeoff, with the reference's speeds as DO_CHANGE_SPEEDs, with every obstacle as an exclusion circle (Plan files only).
#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLocale>
#include <QString>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/io/mission.hpp"
#include "core/io/output_file.hpp"
#include "core/plant/shapes.hpp"

namespace mpc {
namespace {

// Distance from p to the segment [a, b] (to a when the segment has no length).
double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (p - a).norm();
  const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

struct PlanItem {
  int command;
  int frame;
  std::array<double, 7> params;  // NaN is written as null
};

// Where a point of the exported path falls on the reference: segment and fraction along it.
struct ReferencePlace {
  std::size_t segment = 0;
  double fraction = 0.0;
};

// The nearest place on the reference at or after `from` (the flown path follows the reference in
// order, so a path that crosses itself does not jump back); a tie goes to the earlier place.
ReferencePlace placeOnReference(const ReferenceSpec& r, const Vec3& p, const ReferencePlace& from) {
  ReferencePlace best = from;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (std::size_t k = from.segment; k + 1 < r.waypoints.size(); ++k) {
    const Vec3& a = r.waypoints[k];
    const Vec3 ab = r.waypoints[k + 1] - a;
    const double len2 = ab.squaredNorm();
    const double lowest = k == from.segment ? from.fraction : 0.0;
    const double f = len2 == 0.0 ? lowest : std::clamp((p - a).dot(ab) / len2, lowest, 1.0);
    const double d = (p - (a + f * ab)).norm();
    if (d < bestDistance) {
      bestDistance = d;
      best = {k, f};
    }
  }
  return best;
}

// The speed of each exported leg d[i-1] -> d[i] (index i, entry 0 unused): the leg's length over
// the time the reference takes, moving, between the places the two ends fall on, so that the
// exported mission takes as long as the reference (a leg that merges a long fast segment with a
// short slow one is neither stretched by the slow speed nor hurried by the fast one). The speed
// stays within the speeds of the segments the leg spans; a leg whose ends fall on one place takes
// that segment's speed. Exporting the reference's own waypoints gives back every segment's speed.
std::vector<double> legSpeeds(const ReferenceSpec& r, const std::vector<Vec3>& d) {
  std::vector<double> speeds(d.size(), r.segmentSpeed(0));
  if (r.waypoints.size() < 2 || d.empty()) return speeds;
  const auto segmentLength = [&](std::size_t k) { return (r.waypoints[k + 1] - r.waypoints[k]).norm(); };
  ReferencePlace previous = placeOnReference(r, d.front(), ReferencePlace{});
  for (std::size_t i = 1; i < d.size(); ++i) {
    const ReferencePlace here = placeOnReference(r, d[i], previous);
    double time = 0.0;
    double slowest = r.segmentSpeed(previous.segment), fastest = slowest;
    for (std::size_t k = previous.segment; k <= here.segment; ++k) {
      const double from = k == previous.segment ? previous.fraction : 0.0;
      const double to = k == here.segment ? here.fraction : 1.0;
      const double v = r.segmentSpeed(k);
      slowest = std::min(slowest, v);
      fastest = std::max(fastest, v);
      time += (to - from) * segmentLength(k) / v;
    }
    const double length = (d[i] - d[i - 1]).norm();
    double speed = time > 0.0 ? std::clamp(length / time, slowest, fastest) : r.segmentSpeed(here.segment);
    // Within rounding of a segment's own speed: write that speed, not a neighbour of it.
    for (std::size_t k = previous.segment; k <= here.segment; ++k) {
      if (std::abs(speed - r.segmentSpeed(k)) <= 1e-9 * speed) speed = r.segmentSpeed(k);
    }
    speeds[i] = speed;
    previous = here;
  }
  return speeds;
}

// Items shared by both formats: the first leg's speed, takeoff at the start to the first
// waypoint's altitude, then one waypoint per decimated point, with a DO_CHANGE_SPEED before each
// leg whose speed differs from the one before; altitudes relative to home (frame 3).
std::vector<PlanItem> missionItems(const Scenario& s, const std::vector<Vec3>& d, const LocalFrame& frame) {
  const double nan = std::nan("");
  const double home = frame.origin().altitude;
  const std::vector<double> speeds = legSpeeds(s.reference, d);
  std::vector<PlanItem> items;
  const GeoPoint start = frame.toGeo(d.front());
  const GeoPoint first = frame.toGeo(d.size() > 1 ? d[1] : d.front());
  // The speed comes before the takeoff, so that the climb is flown at the first leg's speed and
  // not at whatever default the reader has (a long climb at a slow default overran the run length).
  double current = speeds.size() > 1 ? speeds[1] : speeds.front();
  items.push_back({kDoChangeSpeed, 2, {1, current, -1, 0, 0, 0, 0}});
  items.push_back({kNavTakeoff, 3, {0, 0, 0, nan, start.latitude, start.longitude, first.altitude - home}});
  for (std::size_t i = 1; i < d.size(); ++i) {
    if (speeds[i] != current) {
      current = speeds[i];
      items.push_back({kDoChangeSpeed, 2, {1, current, -1, 0, 0, 0, 0}});
    }
    const GeoPoint g = frame.toGeo(d[i]);
    items.push_back({kNavWaypoint, 3, {0, 0, 0, nan, g.latitude, g.longitude, g.altitude - home}});
  }
  return items;
}

std::string shortest(double v) { return QByteArray::number(v, 'g', QLocale::FloatingPointShortest).toStdString(); }

MissionExport prepare(const Scenario& s, const std::vector<Vec3>& path, const GeoPoint& origin, double tolerance) {
  MissionExport out;
  if (const std::string problem = geoPointProblem(origin); !problem.empty()) {
    out.error = "geo origin: " + problem;
  } else if (!(tolerance > 0) || !std::isfinite(tolerance)) {
    out.error = "tolerance: must be > 0 m";
  } else if (path.size() < 2) {
    out.error = "no flown path to export (run the scenario first)";
  } else if (s.reference.waypoints.empty()) {
    out.error = "the scenario has no reference";
  } else {
    out.waypoints = decimatePath(path, tolerance);
    // A path that comes back to its start without ever leaving it by more than the tolerance
    // decimates to its start (once or twice): there is no leg to fly. Farther out, the farthest
    // point is kept, so the mission has a leg.
    double reach = 0.0;
    for (const Vec3& p : path) reach = std::max(reach, (p - path.front()).norm());
    if (out.waypoints.size() < 2 || !(reach > tolerance)) {
      out.error = "the flown path never leaves its start by more than the tolerance (" + shortest(tolerance) +
                  " m): nothing to export";
    } else {
      out.ok = true;
    }
  }
  return out;
}

QJsonValue jsonNumber(double v) { return std::isnan(v) ? QJsonValue(QJsonValue::Null) : QJsonValue(v); }

QJsonObject fenceJson(const Scenario& s, const LocalFrame& frame, std::vector<std::string>& notes) {
  QJsonArray circles, polygons;
  auto polygonJson = [&frame](std::vector<Eigen::Vector2d> footprint, bool inclusion) {
    // The documented winding is clockwise seen from above; x north, y east is clockwise when the
    // signed area in (x, y) is positive.
    if (signedArea(footprint) < 0) std::reverse(footprint.begin(), footprint.end());
    QJsonArray vertices;
    for (const Eigen::Vector2d& v : footprint) {
      // At home's altitude, where the importer places a footprint's corners: the polygon comes back
      // where it was (the tangent plane's point 100 km out moved corners by metres and crossed edges).
      const GeoPoint g = frame.toGeoAtAltitude(v, frame.origin().altitude);
      vertices.append(QJsonArray{g.latitude, g.longitude});
    }
    return QJsonObject{{"inclusion", inclusion}, {"polygon", vertices}, {"version", 1}};
  };
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    if (o.shape == ObstacleShape::Box || o.shape == ObstacleShape::Prism) {
      // A geofence polygon has no bottom or top: the footprint stands for the whole column.
      if (o.shape == ObstacleShape::Box || std::isfinite(o.top))
        notes.push_back("obstacles[" + std::to_string(i) + "]: a " + toString(o.shape) +
                        ", written as the exclusion polygon of its footprint (a geofence polygon has no top)");
      polygons.append(polygonJson(o.shape == ObstacleShape::Box ? convexParts(o).front().vertices : extrusion(o).vertices,
                                  false));
      continue;
    }
    const GeoPoint c = frame.toGeoAtAltitude(o.center.head<2>(), frame.origin().altitude);
    if (o.shape == ObstacleShape::Sphere) {
      notes.push_back("obstacles[" + std::to_string(i) + "]: a sphere, written as the exclusion circle of its horizontal "
                      "section through the centre (a geofence circle is a vertical cylinder: wider above and below)");
    }
    circles.append(QJsonObject{{"circle", QJsonObject{{"center", QJsonArray{c.latitude, c.longitude}}, {"radius", o.radius}}},
                               {"inclusion", false},
                               {"version", 1}});
  }
  for (const Boundary& b : s.boundaries) polygons.append(polygonJson(b.vertices, true));
  return QJsonObject{{"circles", circles}, {"polygons", polygons}, {"version", 2}};
}


}  // namespace

std::vector<Vec3> decimatePath(const std::vector<Vec3>& path, double tolerance) {
  if (path.size() < 3) return path;
  // Ramer-Douglas-Peucker, with an explicit stack: every dropped point is within `tolerance` of
  // the kept polyline, and the kept points are points of the path.
  std::vector<bool> keep(path.size(), false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, path.size() - 1}};
  while (!spans.empty()) {
    const auto [first, last] = spans.back();
    spans.pop_back();
    double worst = -1;
    std::size_t at = first;
    for (std::size_t i = first + 1; i < last; ++i) {
      const double d = distanceToSegment(path[i], path[first], path[last]);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tolerance) {
      keep[at] = true;
      spans.push_back({first, at});
      spans.push_back({at, last});
    }
  }
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (keep[i] && (out.empty() || (path[i] - out.back()).norm() > 1e-9)) out.push_back(path[i]);
  }
  return out;
}

MissionExport exportPlan(const Scenario& s, const std::vector<Vec3>& path, const GeoPoint& origin, double tolerance) {
  MissionExport out = prepare(s, path, origin, tolerance);
  if (!out.ok) return out;
  const LocalFrame frame(origin);
  QJsonArray items;
  int jumpId = 1;
  for (const PlanItem& it : missionItems(s, out.waypoints, frame)) {
    QJsonArray params;
    for (double p : it.params) params.append(jsonNumber(p));
    QJsonObject item{{"autoContinue", true}, {"command", it.command}, {"doJumpId", jumpId++},
                     {"frame", it.frame},    {"params", params},     {"type", "SimpleItem"}};
    if (it.frame == 3) {
      // What QGroundControl writes beside a relative-altitude item (its altitude mode 0).
      item.insert("AMSLAltAboveTerrain", QJsonValue(QJsonValue::Null));
      item.insert("Altitude", it.params[6]);
      item.insert("AltitudeMode", 0);
    }
    items.append(item);
  }
  const double speed = s.reference.segmentSpeed(0);
  const QJsonObject mission{{"cruiseSpeed", speed},
                            {"firmwareType", 12},  // MAV_AUTOPILOT_PX4
                            {"globalPlanAltitudeMode", 1},
                            {"hoverSpeed", speed},
                            {"items", items},
                            {"plannedHomePosition", QJsonArray{origin.latitude, origin.longitude, origin.altitude}},
                            {"vehicleType", 2},  // MAV_TYPE_QUADROTOR
                            {"version", 2}};
  const QJsonObject root{{"fileType", "Plan"},
                         {"geoFence", fenceJson(s, frame, out.notes)},
                         {"groundStation", "mpc-planner"},
                         {"mission", mission},
                         {"rallyPoints", QJsonObject{{"points", QJsonArray{}}, {"version", 2}}},
                         {"version", 1}};
  out.text = QJsonDocument(root).toJson(QJsonDocument::Indented).toStdString();
  return out;
}

MissionExport exportWaypoints(const Scenario& s, const std::vector<Vec3>& path, const GeoPoint& origin, double tolerance) {
  MissionExport out = prepare(s, path, origin, tolerance);
  if (!out.ok) return out;
  const LocalFrame frame(origin);
  const auto line = [](int index, int current, const PlanItem& it) {
    std::string text = std::to_string(index) + "\t" + std::to_string(current) + "\t" + std::to_string(it.frame) + "\t" +
                       std::to_string(it.command);
    for (double p : it.params) text += "\t" + (std::isnan(p) ? std::string("0") : shortest(p));
    return text + "\t1\n";
  };
  // Item 0 is home, above mean sea level (frame 0).
  out.text = "QGC WPL 110\n" + line(0, 1, PlanItem{kNavWaypoint, 0, {0, 0, 0, 0, origin.latitude, origin.longitude, origin.altitude}});
  int index = 1;
  for (const PlanItem& it : missionItems(s, out.waypoints, frame)) out.text += line(index++, 0, it);
  if (!s.obstacles.empty()) {
    out.notes.push_back("the " + std::to_string(s.obstacles.size()) +
                        " obstacles are not in the file: QGC WPL has no geofence (export a .plan to keep them)");
  }
  return out;
}

bool writeTextFile(const std::string& text, const std::string& path, std::string* error) {
  return writeFileAtomically(path, text, FileSync::Durable, error);
}

bool insideBoundary(const Boundary& b, const Vec3& p) {
  bool inside = false;
  const std::size_t n = b.vertices.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = b.vertices[i];
    const Eigen::Vector2d& c = b.vertices[j];
    if ((a.y() > p.y()) != (c.y() > p.y()) && p.x() < (c.x() - a.x()) * (p.y() - a.y()) / (c.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

BoundaryExit firstBoundaryExit(const std::vector<Boundary>& boundaries, const std::vector<double>& times,
                               const std::vector<Vec3>& path) {
  for (std::size_t k = 0; k < path.size() && k < times.size(); ++k) {
    for (std::size_t i = 0; i < boundaries.size(); ++i) {
      if (boundaries[i].vertices.size() >= 3 && !insideBoundary(boundaries[i], path[k])) {
        return BoundaryExit{static_cast<int>(i), times[k]};
      }
    }
  }
  return {};
}

}  // namespace mpc

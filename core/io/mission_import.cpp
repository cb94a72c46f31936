// A Mission's items mapped onto a Scenario in the local north-east-down frame about home.
//   NAV_WAYPOINT (16)     a waypoint; param1 = hold (s), param2 = acceptance radius (m)
//   NAV_TAKEOFF (22)      a vertical climb to its altitude, then its position when it has one
//   NAV_LOITER_TIME (19)  a waypoint held param1 seconds; NAV_LOITER_UNLIM (17) the mission's end
//   NAV_LAND (21)         its position at the current altitude, then straight down to its altitude
//   NAV_RETURN_TO_LAUNCH (20)  home at the current altitude, then down to home; the mission's end
//   DO_CHANGE_SPEED (178) param2 (m/s) is the reference speed from the next segment on
// Anything else is skipped with a warning. Positions are refused rather than guessed when the
// file cannot place them (terrain frames, null altitudes, frames without a position).
#include <QFileInfo>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <map>

#include "core/plant/shapes.hpp"

#include "core/io/mission.hpp"
#include "core/io/output_file.hpp"
#include "core/io/scenario_io.hpp"

namespace mpc {
namespace {

constexpr double kDefaultAcceptance = 2.0;  // m, what PX4 uses when param2 is 0
constexpr double kEndMargin = 10.0;         // s flown after the reference's end
constexpr double kMaxLocal = 1e6;           // m, the scenario's coordinate limit
constexpr double kMaxHold = 1e5;            // s
// m: an imported polygon must be at least this wide on average (its area over its extent). The
// file's coordinates come back from an export with finite decimals, and a sliver whose area is a
// rounding error could lose it on the way (a fence or a building has width).
constexpr double kMinPolygonWidth = 0.01;
constexpr qint64 kMaxFileBytes = 16 * 1024 * 1024;

struct Refusal {
  std::string message;
};

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

std::string commandName(int command) {
  static const std::map<int, const char*> names{
      {80, "NAV_ROI"},           {82, "NAV_SPLINE_WAYPOINT"}, {84, "NAV_VTOL_TAKEOFF"}, {85, "NAV_VTOL_LAND"},
      {93, "NAV_DELAY"},         {112, "CONDITION_DELAY"},    {177, "DO_JUMP"},         {179, "DO_SET_HOME"},
      {183, "DO_SET_SERVO"},     {189, "DO_LAND_START"},      {195, "DO_SET_ROI_LOCATION"},
      {201, "DO_SET_ROI"},       {203, "DO_DIGICAM_CONTROL"}, {205, "DO_MOUNT_CONTROL"},
      {206, "DO_SET_CAM_TRIGG_DIST"}, {530, "SET_CAMERA_MODE"}, {2000, "IMAGE_START_CAPTURE"},
      {2001, "IMAGE_STOP_CAPTURE"}, {2500, "VIDEO_START_CAPTURE"}, {2501, "VIDEO_STOP_CAPTURE"},
      {3000, "DO_VTOL_TRANSITION"}};
  const auto it = names.find(command);
  return it == names.end() ? "command " + std::to_string(command) : "command " + std::to_string(command) + " (" + it->second + ")";
}

class Importer {
 public:
  Importer(const Mission& mission, const Scenario& base, const MissionImportOptions& options, MissionImport& out)
      : mission_(mission), out_(out), frame_(origin(mission)), current_(Vec3::Zero()) {
    out_.scenario = base;
    ReferenceSpec& r = out_.scenario.reference;
    r.waypoints = {Vec3::Zero()};  // home, on the ground, where the vehicle starts at rest
    r.holdTimes = {0.0};
    r.segmentSpeeds.clear();
    r.speed = mission.hoverSpeed > 0 ? mission.hoverSpeed : options.speed;
    out_.speedSource = mission.hoverSpeed > 0 ? "the file's hoverSpeed" : "the import's speed option";
    speed_ = r.speed;
    // Home is on the ground: the local frame's origin, altitude 0.
    out_.scenario.environment.ground = 0.0;
  }

  void run() {
    for (std::size_t i = 0; i < mission_.items.size(); ++i) {
      if (item(mission_.items[i])) {
        if (i + 1 < mission_.items.size()) {
          out_.warnings.push_back(mission_.items[i].where + ": the mission ends here (" + commandName(mission_.items[i].command) +
                                  "); the " + std::to_string(mission_.items.size() - i - 1) + " items after it are not flown");
        }
        break;
      }
    }
    fences();
    finish();
  }

 private:
  static GeoPoint origin(const Mission& mission) {
    if (!mission.home) {
      throw Refusal{mission.homeWhere + ": missing (the home position is the geo origin and the vehicle's start)"};
    }
    if (const std::string problem = geoPointProblem(*mission.home); !problem.empty()) {
      throw Refusal{mission.homeWhere + ": " + problem};
    }
    return *mission.home;
  }

  // Returns true when the item ends the mission.
  bool item(const MissionItem& it) {
    switch (it.command) {
      case kNavWaypoint: {
        const Vec3 p = position(it);
        add(p, it, param(it, 0, "hold time", kMaxHold), param(it, 1, "acceptance radius", kMaxLocal));
        return false;
      }
      case kNavLoiterTime:
        add(position(it), it, param(it, 0, "loiter time", kMaxHold), 0.0);
        return false;
      case kNavLoiterUnlimited:
        add(position(it), it, 0.0, 0.0);
        out_.warnings.push_back(it.where + ": NAV_LOITER_UNLIM is held until the run ends");
        return true;
      case kNavTakeoff: takeoff(it); return false;
      case kNavLand: land(it); return true;
      case kNavReturnToLaunch:
        add(Vec3(0, 0, current_.z()), it, 0.0, 0.0);
        add(Vec3::Zero(), it, 0.0, 0.0);
        return true;
      case kDoChangeSpeed: changeSpeed(it); return false;
      default:
        out_.warnings.push_back(it.where + ": " + commandName(it.command) + " skipped (no effect on the flown path here)");
        return false;
    }
  }

  double param(const MissionItem& it, int index, const char* what, double max) {
    const double v = it.params[static_cast<std::size_t>(index)];
    if (std::isnan(v)) return 0.0;  // QGroundControl's "unset"
    if (!(v >= 0) || v > max) {
      throw Refusal{it.paramKeys[static_cast<std::size_t>(index)] + ": " + what + " must be in [0, " + num(max) + "] (got " + num(v) + ")"};
    }
    return v;
  }

  // The altitude (m AMSL) of a positional item, or a refusal naming why it cannot be placed.
  double altitude(const MissionItem& it) {
    const std::string& key = it.paramKeys[6];
    switch (it.frame) {
      case 10:
      case 11:
        throw Refusal{it.where + ": altitude is terrain-relative (frame " + std::to_string(it.frame) +
                      "), which needs terrain data to place; set the item's altitude relative to home or AMSL"};
      case 2:
        throw Refusal{it.where + ".frame: frame 2 (mission) gives no position, but " + commandName(it.command) + " needs one"};
      case 0:
      case 5:
      case 3:
      case 6: break;
      default:
        throw Refusal{it.where + ".frame: frame " + std::to_string(it.frame) +
                      " is not supported (0 / 5 AMSL, 3 / 6 relative to home)"};
    }
    const double a = it.params[6];
    if (std::isnan(a)) {
      throw Refusal{key + ": altitude is null (QGroundControl leaves it null when it would come from terrain data); "
                          "cannot be placed without terrain data"};
    }
    return it.frame == 3 || it.frame == 6 ? mission_.home->altitude + a : a;
  }

  Vec3 toLocal(const MissionItem& it, const GeoPoint& g) {
    if (const std::string problem = geoPointProblem(g); !problem.empty()) {
      const std::size_t k = problem.rfind("latitude", 0) == 0 ? 4 : problem.rfind("longitude", 0) == 0 ? 5 : 6;
      throw Refusal{it.paramKeys[k] + ": " + problem};
    }
    const Vec3 p = frame_.toLocal(g);
    if (!(p.cwiseAbs().maxCoeff() <= kMaxLocal)) {
      throw Refusal{it.where + ": " + num(p.norm() / 1000) + " km from home (at most " + num(kMaxLocal / 1000) + " km along an axis)"};
    }
    return p;
  }

  Vec3 position(const MissionItem& it) {
    const double alt = altitude(it);
    return toLocal(it, GeoPoint{it.params[4], it.params[5], alt});
  }

  // Whether a command without its own horizontal position (lat = lon = 0 or null) is meant.
  static bool hasHorizontalPosition(const MissionItem& it) {
    return std::isfinite(it.params[4]) && std::isfinite(it.params[5]) && !(it.params[4] == 0 && it.params[5] == 0);
  }

  void takeoff(const MissionItem& it) {
    const double alt = altitude(it);
    const GeoPoint above = frame_.toGeo(current_);
    const Vec3 climb = toLocal(it, GeoPoint{above.latitude, above.longitude, alt});
    add(climb, it, 0.0, 0.0);
    if (!hasHorizontalPosition(it)) return;
    const Vec3 spot = toLocal(it, GeoPoint{it.params[4], it.params[5], alt});
    if ((spot - climb).norm() > 1e-6) add(spot, it, 0.0, 0.0);  // PX4 takes off at the item's position
  }

  void land(const MissionItem& it) {
    const double alt = altitude(it);
    const GeoPoint here = frame_.toGeo(current_);
    const GeoPoint spot = hasHorizontalPosition(it) ? GeoPoint{it.params[4], it.params[5], alt}
                                                   : GeoPoint{here.latitude, here.longitude, alt};
    const Vec3 ground = toLocal(it, spot);
    add(toLocal(it, GeoPoint{spot.latitude, spot.longitude, here.altitude}), it, 0.0, 0.0);
    add(ground, it, 0.0, 0.0);
  }

  void changeSpeed(const MissionItem& it) {
    const double type = it.params[0], v = it.params[1];
    if (type == 2 || type == 3) {
      out_.warnings.push_back(it.where + ": DO_CHANGE_SPEED of the climb / descent rate skipped (one speed here)");
      return;
    }
    if (std::isnan(v) || v == -1 || v == -2 || v == 0) return;  // "no change" / "default"
    if (!(v > 0) || v > kMaxReferenceSpeed)
      throw Refusal{it.paramKeys[1] + ": speed must be in (0, " + num(kMaxReferenceSpeed) + "] m/s (got " + num(v) + ")"};
    speed_ = v;
  }

  void add(const Vec3& p, const MissionItem& it, double hold, double acceptance) {
    ReferenceSpec& r = out_.scenario.reference;
    out_.targets.push_back({it.where, p, acceptance > 0 ? acceptance : kDefaultAcceptance});
    if ((p - r.waypoints.back()).norm() < 1e-6) {
      r.holdTimes.back() += hold;  // the same place again: no zero-length segment, the holds add up
    } else {
      r.waypoints.push_back(p);
      r.holdTimes.push_back(hold);
      r.segmentSpeeds.push_back(speed_);
    }
    current_ = r.waypoints.back();
  }

  void fences() {
    for (const GeoFenceCircle& c : mission_.circles) {
      const GeoPoint g = c.homeCentered ? *mission_.home : GeoPoint{c.latitude, c.longitude, mission_.home->altitude};
      if (const std::string problem = geoPointProblem(g); !problem.empty()) throw Refusal{c.where + ".circle.center: " + problem};
      const Vec3 center = frame_.toLocal(g);
      if (!(center.cwiseAbs().maxCoeff() <= kMaxLocal)) throw Refusal{c.where + ": farther than 1000 km from home"};
      if (!c.inclusion) {
        out_.scenario.obstacles.push_back(Obstacle::cylinder(Vec3(center.x(), center.y(), 0.0), c.radius));
        continue;
      }
      Boundary b;
      constexpr int kSides = 72;  // inscribed polygon: within 0.1 % of the radius
      for (int k = 0; k < kSides; ++k) {
        const double a = 2 * M_PI * k / kSides;
        b.vertices.emplace_back(center.x() + c.radius * std::cos(a), center.y() + c.radius * std::sin(a));
      }
      inclusion(c.where, b);
    }
    for (const GeoFencePolygon& p : mission_.polygons) {
      Boundary b;
      for (std::size_t j = 0; j < p.vertices.size(); ++j) {
        const GeoPoint g{p.vertices[j][0], p.vertices[j][1], mission_.home->altitude};
        if (const std::string problem = geoPointProblem(g); !problem.empty()) {
          throw Refusal{p.where + ".polygon[" + std::to_string(j) + "]: " + problem};
        }
        const Vec3 v = frame_.toLocal(g);
        if (!(v.cwiseAbs().maxCoeff() <= kMaxLocal)) throw Refusal{p.where + ": farther than 1000 km from home"};
        b.vertices.emplace_back(v.x(), v.y());
      }
      if (const std::string problem = polygonProblem(b.vertices); !problem.empty())
        throw Refusal{p.where + ".polygon: " + problem};
      const double extent = polygonExtent(b.vertices), area = std::abs(signedArea(b.vertices));
      if (area < kMinPolygonWidth * extent)
        throw Refusal{p.where + ".polygon: narrower than 1 cm on average over its " + std::to_string(std::lround(extent)) +
                      " m (area " + std::to_string(area) + " m²): a sliver, not a fence"};
      if (!p.inclusion) {
        // A stay-out zone: a prism from the ground (home) up, without a top.
        out_.scenario.obstacles.push_back(Obstacle::prism(b.vertices, 0.0, std::numeric_limits<double>::infinity()));
        continue;
      }
      inclusion(p.where, b);
    }
  }

  void inclusion(const std::string& where, const Boundary& b) {
    for (const MissionTarget& t : out_.targets) {
      if (!insideBoundary(b, t.position)) out_.warnings.push_back(t.where + ": outside the inclusion fence " + where);
    }
    out_.scenario.boundaries.push_back(b);
  }

  void finish() {
    Scenario& s = out_.scenario;
    if (s.reference.waypoints.size() < 2) throw Refusal{"mission.items: no item with a position to fly to"};
    s.geoOrigin = *mission_.home;
    s.avoidance = AvoidanceMode::Constraints;
    const PolylineReference reference(s.reference);
    s.duration = std::ceil(reference.travelTime() + kEndMargin);
    if (const std::string invalid = validateScenario(s); !invalid.empty()) throw Refusal{"the imported scenario: " + invalid};
  }

  const Mission& mission_;
  MissionImport& out_;
  LocalFrame frame_;
  Vec3 current_;
  double speed_ = 0.5;
};

std::string readFile(const std::string& path, std::string* error) {
  std::string text, reason;
  if (!readRegularFile(path, kMaxFileBytes, &text, &reason)) {
    *error = "cannot load \"" + path + "\": " + reason;
    return {};
  }
  if (text.size() > static_cast<std::size_t>(kMaxFileBytes)) *error = "cannot load \"" + path + "\": file is too large (over 16 MiB)";
  return text;
}

}  // namespace

MissionImport missionToScenario(const Mission& mission, const Scenario& base, const MissionImportOptions& options) {
  MissionImport out;
  try {
    if (!(options.speed > 0) || options.speed > kMaxReferenceSpeed)
      throw Refusal{"speed: must be in (0, " + num(kMaxReferenceSpeed) + "] m/s (got " + num(options.speed) + ")"};
    Importer(mission, base, options, out).run();
    out.ok = true;
  } catch (const Refusal& r) {
    out = MissionImport{};
    out.error = r.message;
  }
  return out;
}

MissionImport importMissionText(const std::string& text, const Scenario& base, const MissionImportOptions& options) {
  const MissionParseResult parsed = parseMissionText(text);
  if (!parsed.ok) {
    MissionImport out;
    out.error = parsed.error;
    return out;
  }
  MissionImport out = missionToScenario(parsed.mission, base, options);
  out.warnings.insert(out.warnings.begin(), parsed.warnings.begin(), parsed.warnings.end());
  return out;
}

MissionImport importMissionFile(const std::string& path, const Scenario& base, const MissionImportOptions& options) {
  std::string error;
  const std::string text = readFile(path, &error);
  // A .waypoints file is QGC WPL whatever it holds: one without its header is not "JSON".
  const bool waypoints = QFileInfo(QString::fromStdString(path)).suffix().compare(QLatin1String("waypoints"), Qt::CaseInsensitive) == 0;
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (error.empty() && waypoints && (start == std::string::npos || text.compare(start, 7, "QGC WPL") != 0))
    error = parseWaypointsText(text).error;
  if (!error.empty()) {
    MissionImport out;
    out.error = error;
    return out;
  }
  return importMissionText(text, base, options);
}

bool looksLikeMissionFile(const std::string& path) {
  const QString suffix = QFileInfo(QString::fromStdString(path)).suffix().toLower();
  if (suffix == QLatin1String("plan") || suffix == QLatin1String("waypoints")) return true;
  if (suffix != QLatin1String("txt")) return false;
  // Sniffed only in a regular file: a FIFO named *.txt is refused by the loader, not opened here.
  const int fd = openRegularForReading(path, nullptr);
  if (fd < 0) return false;
  char head[7] = {};
  const bool mission = ::read(fd, head, sizeof head) == 7 && std::memcmp(head, "QGC WPL", 7) == 0;
  ::close(fd);
  return mission;
}

}  // namespace mpc

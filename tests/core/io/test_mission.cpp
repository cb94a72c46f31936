// Missions from QGroundControl (fixtures in tests/core/fixtures/missions/, written to the dev
// guide's Plan File Format and to QGC WPL 110): what is placed where, what is refused and why,
// what flies, and what comes back out.
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>
#include <limits>

#include "core/io/mission.hpp"
#include "core/io/scenario_io.hpp"
#include "core/plant/shapes.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

const GeoPoint kHome{47.3977419, 8.545594, 487.989};

std::string fixture(const std::string& name) { return std::string(MPC_TEST_FIXTURES) + "/missions/" + name; }

// The expected local position straight from GeographicLib (east-north-up), turned north-east-down.
Vec3 expected(double lat, double lon, double altAmsl) {
  const GeographicLib::LocalCartesian enu(kHome.latitude, kHome.longitude, kHome.altitude);
  double e = 0, n = 0, u = 0;
  enu.Forward(lat, lon, altAmsl, e, n, u);
  return Vec3(n, e, -u);
}

// Closest approach of the reference to p, sampled every 5 ms.
double closestApproach(const ReferenceSpec& spec, const Vec3& p) {
  const PolylineReference ref(spec);
  double best = 1e9;
  for (double t = 0; t <= ref.travelTime() + 0.01; t += 0.005) best = std::min(best, (ref.at(t).position - p).norm());
  return best;
}

bool contains(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines) {
    if (l.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

struct Expected {
  const char* where;
  Vec3 position;
  double acceptance;
};

void expectTargets(const MissionImport& m, const std::vector<Expected>& want) {
  ASSERT_EQ(m.targets.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE(want[i].where);
    EXPECT_EQ(m.targets[i].where, want[i].where);
    EXPECT_LT((m.targets[i].position - want[i].position).norm(), 1e-3);  // GeographicLib to 1 mm
    EXPECT_EQ(m.targets[i].acceptanceRadius, want[i].acceptance);
    EXPECT_LE(closestApproach(m.scenario.reference, want[i].position), want[i].acceptance);
  }
}

std::vector<Vec3> flownPath(const Scenario& s, std::vector<double>* times = nullptr) {
  Simulation sim(s);
  sim.runToEnd();
  std::vector<Vec3> path;
  for (const SampleRecord& r : sim.records()) {
    path.push_back(r.state.position);
    if (times) times->push_back(r.t);
  }
  return path;
}

}  // namespace

TEST(MissionImport, CurrentPlanFormPlacesEveryItemInBothAltitudeFrames) {
  const MissionImport m = importMissionFile(fixture("current-form.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  const double h = kHome.altitude;
  // Takeoff climbs above home; frame 3 is relative to home, frame 0 above mean sea level.
  expectTargets(m, {{"mission.items[0]", expected(47.3977419, 8.545594, h + 10), 2},
                    {"mission.items[1]", expected(47.3979219, 8.545594, h + 10), 2},
                    {"mission.items[4]", expected(47.3979219, 8.545894, 500.989), 3},
                    {"mission.items[5]", expected(47.3977419, 8.545894, h + 10), 2},
                    {"mission.items[6]", expected(47.3977419, 8.545594, h + 10), 2},
                    {"mission.items[6]", expected(47.3977419, 8.545594, h + 0), 2}});
  const Scenario& s = m.scenario;
  ASSERT_TRUE(s.geoOrigin.has_value());
  EXPECT_EQ(*s.geoOrigin, kHome);
  EXPECT_EQ(s.avoidance, AvoidanceMode::Constraints);
  EXPECT_EQ(s.positionMpc.safetyMargin, PositionMpcParams{}.safetyMargin);
  EXPECT_EQ(s.reference.waypoints.front(), Vec3::Zero());  // the vehicle starts at home
  // hoverSpeed 2 m/s until the DO_CHANGE_SPEED after items[1], then 3 m/s.
  ASSERT_EQ(s.reference.segmentSpeeds.size(), s.reference.waypoints.size() - 1);
  EXPECT_EQ(s.reference.segmentSpeeds[0], 2.0);
  EXPECT_EQ(s.reference.segmentSpeeds[1], 2.0);
  EXPECT_EQ(s.reference.segmentSpeeds[2], 3.0);
  EXPECT_EQ(s.reference.segmentSpeeds.back(), 3.0);
  // items[4] holds 2 s, the loiter 3 s.
  EXPECT_EQ(s.reference.holdTime(3), 2.0);
  EXPECT_EQ(s.reference.holdTime(4), 3.0);
  // The unknown command is skipped with one line naming its index and number.
  EXPECT_TRUE(contains(m.warnings, "mission.items[3]: command 201 (DO_SET_ROI) skipped")) << joined(m.warnings);
  EXPECT_EQ(m.warnings.size(), 1u) << joined(m.warnings);
  EXPECT_EQ(validateScenario(s), "");
  EXPECT_GT(s.duration, PolylineReference(s.reference).travelTime());
}

TEST(MissionImport, HoldsKeepTheReferenceAtTheWaypoint) {
  const MissionImport m = importMissionFile(fixture("current-form.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  // At constant speed the reference reaches the loiter point exactly, so "at it" is unambiguous.
  ReferenceSpec spec = m.scenario.reference;
  spec.profile = ReferenceProfile::Constant;
  const PolylineReference ref(spec);
  const Vec3 loiter = expected(47.3977419, 8.545894, kHome.altitude + 10);
  double atLoiter = 0;
  for (double t = 0; t < ref.travelTime(); t += 0.01) {
    if ((ref.at(t).position - loiter).norm() < 1e-6) {
      atLoiter += 0.01;
      EXPECT_EQ(ref.at(t).velocity, Vec3::Zero());
    }
  }
  EXPECT_NEAR(atLoiter, 3.0, 0.02);
}

TEST(MissionImport, OlderItemFormWithCoordinateKey) {
  const MissionImport m = importMissionFile(fixture("older-form.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  const double h = kHome.altitude;
  expectTargets(m, {{"mission.items[0]", expected(47.3977419, 8.545594, h + 15), 2},
                    {"mission.items[1]", expected(47.3978319, 8.545594, h + 15), 1.5},
                    {"mission.items[2]", expected(47.3978319, 8.545744, 502.989), 2}});
  EXPECT_EQ(m.scenario.reference.speed, 1.5);
}

TEST(MissionImport, WaypointFileWithHomeAsItemZero) {
  const MissionImport m = importMissionFile(fixture("mission.waypoints"));
  ASSERT_TRUE(m.ok) << m.error;
  const double h = kHome.altitude;
  const Vec3 top = expected(47.3977419, 8.545594, h + 8);
  // RTL: home at the current altitude (497.989 m), then down to home.
  expectTargets(m, {{"line 3 (item 1)", top, 2},
                    {"line 4 (item 2)", expected(47.3978319, 8.545594, h + 8), 2},
                    {"line 6 (item 4)", expected(47.3978319, 8.545744, 497.989), 2},
                    {"line 8 (item 6)", expected(47.3977419, 8.545594, 497.989), 2},
                    {"line 8 (item 6)", Vec3::Zero(), 2}});
  EXPECT_EQ(m.scenario.reference.holdTime(3), 1.0);
  EXPECT_EQ(m.scenario.reference.segmentSpeed(2), 1.5);
  EXPECT_TRUE(contains(m.warnings, "line 7 (item 5): command 206 (DO_SET_CAM_TRIGG_DIST) skipped")) << joined(m.warnings);
}

TEST(MissionImport, ExclusionCircleIsACylinderAndIsEvadedHorizontally) {
  const MissionImport m = importMissionFile(fixture("fence-circle.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  ASSERT_EQ(m.scenario.obstacles.size(), 1u);
  const Obstacle& o = m.scenario.obstacles[0];
  EXPECT_EQ(o.shape, ObstacleShape::Cylinder);
  EXPECT_EQ(o.radius, 2.0);
  EXPECT_LT((o.center.head<2>() - expected(47.3979219, 8.545594, kHome.altitude).head<2>()).norm(), 1e-3);
  // The reference runs straight through the circle's centre.
  EXPECT_LT(closestApproach(m.scenario.reference, Vec3(o.center.x(), o.center.y(), -5)), 0.01);

  const Scenario& s = m.scenario;
  ASSERT_EQ(s.avoidance, AvoidanceMode::Constraints);
  Simulation sim(s);
  sim.runToEnd();
  double minClearance = 1e9, maxSideways = 0, maxVertical = 0;
  for (const SampleRecord& r : sim.records()) {
    minClearance = std::min(minClearance, r.minClearance);
    if (std::abs(r.state.position.x() - o.center.x()) < 3) {  // passing the fence
      maxSideways = std::max(maxSideways, std::abs(r.state.position.y() - o.center.y()));
      maxVertical = std::max(maxVertical, std::abs(r.state.position.z() - r.referencePosition.z()));
    }
  }
  EXPECT_GT(minClearance, 0.0);               // collision-free
  EXPECT_GT(maxSideways, o.radius);           // around the cylinder ...
  EXPECT_LT(maxVertical, 0.5);                // ... not over it
  EXPECT_LT((sim.records().back().state.position - s.reference.waypoints.back()).norm(), 2.0);  // and on to the end
}

TEST(MissionImport, InclusionPolygonIsABoundaryTheFlightStaysInside) {
  const MissionImport m = importMissionFile(fixture("inclusion-polygon.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  ASSERT_EQ(m.scenario.boundaries.size(), 1u);
  const Boundary& b = m.scenario.boundaries[0];
  ASSERT_EQ(b.vertices.size(), 4u);
  EXPECT_LT((b.vertices[2] - expected(47.3979219, 8.545844, kHome.altitude).head<2>()).norm(), 1e-3);
  // items[2] lies east of the fence.
  EXPECT_TRUE(contains(m.warnings, "mission.items[2]: outside the inclusion fence geoFence.polygons[0]")) << joined(m.warnings);
  EXPECT_FALSE(contains(m.warnings, "mission.items[1]: outside"));
  std::vector<double> times;
  const std::vector<Vec3> path = flownPath(m.scenario, &times);
  // Enforced: the flight stops at the fence short of items[2] instead of following the reference
  // out (unenforced, as before, it flew out to it). The reference is held inside the fence there
  // (docs/world-shapes.md): the vehicle stays inside by the margin; pressed against the fence by a
  // reference ever farther beyond it, it had crept 0.9 m out.
  double beyond = -1e9;
  for (const Vec3& p : path) beyond = std::max(beyond, polygonSignedDistance(b.vertices, p.head<2>()));
  EXPECT_LT(beyond, -m.scenario.positionMpc.safetyMargin + 2e-3);
  EXPECT_GT((path.back() - m.targets[2].position).norm(), 5.0);  // items[2] not reached
}

TEST(MissionImport, ExclusionPolygonIsAPrismFromTheGroundUp) {
  const MissionImport m = importMissionFile(fixture("exclusion-polygon.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  ASSERT_EQ(m.scenario.obstacles.size(), 1u);
  const Obstacle& o = m.scenario.obstacles[0];
  EXPECT_EQ(o.shape, ObstacleShape::Prism);
  ASSERT_EQ(o.vertices.size(), 4u);
  EXPECT_LT((o.vertices[2] - expected(47.3979219, 8.545844, kHome.altitude).head<2>()).norm(), 1e-3);
  EXPECT_EQ(o.bottom, 0.0);  // home's altitude, the ground
  EXPECT_EQ(o.top, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.scenario.environment.ground, 0.0);
}

// QGroundControl's own test plan: items with a `coordinate`, an empty version-1 polygon (no fence).
TEST(MissionImport, QGroundControlsSectionTestPlanImportsAndFlies) {
  const MissionImport m = importMissionFile(fixture("SectionTest.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_TRUE(m.scenario.boundaries.empty());
  EXPECT_EQ(m.scenario.reference.speed, 5.0);  // its hoverSpeed
  Simulation sim(m.scenario);
  sim.runToEnd();
  const RunSummary summary = summarizeRun(m.scenario, sim.records(), sim.wallSeconds());
  EXPECT_FALSE(summary.collision);
  EXPECT_GE(summary.minGroundClearance, -1e-3);
  for (const MissionTarget& t : m.targets) {
    double nearest = 1e9;
    for (const SampleRecord& r : sim.records()) nearest = std::min(nearest, (r.state.position - t.position).norm());
    EXPECT_LT(nearest, t.acceptanceRadius) << t.where;
  }
}

// The issue's mission: a 10 m x 10 m building across the first leg, an inclusion fence 9 m east
// of the path. Flown round the building, inside the fence, above the ground, every waypoint reached,
// the margin kept less 2 mm. Riding the wall at the margin, the plan turns its command away while
// the last one still pushes the vehicle in; the loop realises about a quarter of a new command over
// its first period, the exponential lag 0.42, and with the exponential's share in the filter the
// plan expected to stop sooner and the vehicle kept 3.27 cm (docs/continuous-path.md, "Sixth pass").
TEST(MissionImport, BuildingOnThePathIsFlownRoundInsideTheFence) {
  const MissionImport m = importMissionFile(fixture("building-on-the-path.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  ASSERT_EQ(m.scenario.obstacles.size(), 1u);
  ASSERT_EQ(m.scenario.boundaries.size(), 1u);
  Simulation sim(m.scenario);
  sim.runToEnd();
  const RunSummary summary = summarizeRun(m.scenario, sim.records(), sim.wallSeconds());
  const double margin = m.scenario.positionMpc.safetyMargin;
  EXPECT_FALSE(summary.collision);
  EXPECT_GT(summary.minClearancePerObstacle[0], margin - 2e-3);
  EXPECT_GE(summary.minGroundClearance, -1e-3);  // it starts on the ground
  std::vector<Vec3> path;
  std::vector<double> times;
  double fenceClearance = 1e9;
  for (const SampleRecord& r : sim.records()) {
    path.push_back(r.state.position);
    times.push_back(r.t);
    fenceClearance = std::min(fenceClearance, -polygonSignedDistance(m.scenario.boundaries[0].vertices, r.state.position.head<2>()));
  }
  EXPECT_EQ(firstBoundaryExit(m.scenario.boundaries, times, path).boundary, -1);
  double sideways = 0;  // round the building (y from -5 to 5 between 25 and 35 m north)
  for (const Vec3& p : path)
    if (p.x() > 25 && p.x() < 35) sideways = std::max(sideways, std::abs(p.y()));
  EXPECT_GT(sideways, 5.0 + margin - 2e-3);
  EXPECT_GT(fenceClearance, margin - 2e-3);
  for (const MissionTarget& t : m.targets) {
    double nearest = 1e9;
    for (const Vec3& p : path) nearest = std::min(nearest, (p - t.position).norm());
    EXPECT_LT(nearest, t.acceptanceRadius) << t.where;
  }
  EXPECT_TRUE(summary.arrived) << summary.finalDistanceToGoal;
}

// The same mission under lag_model "decaying" (the defaults before "filtered") and command_slew
// "attitude": the plan rides the wall at the
// margin and the attitude loop's lag carries the vehicle a millimetre into it. There the rule of no
// closer than now asked what a slew-limited command cannot do in one period, SLSQP's last iterate
// on the infeasible problem turned into the wall, and once out of the margin again the face being
// followed was chosen afresh and ruled out (the straight way to the goal crosses it): the face
// behind was taken and the vehicle entered the building by 84 cm (docs/continuous-path.md).
TEST(MissionImport, BuildingOnThePathUnderTheCommandSlewIsFlownRoundCollisionFree) {
  MissionImport m = importMissionFile(fixture("building-on-the-path.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  m.scenario.positionMpc.lagModel = LagModel::Decaying;
  m.scenario.positionMpc.commandSlew = CommandSlew::Attitude;
  Simulation sim(m.scenario);
  sim.runToEnd();
  const RunSummary summary = summarizeRun(m.scenario, sim.records(), sim.wallSeconds());
  EXPECT_FALSE(summary.collision);
  EXPECT_GT(summary.minClearancePerObstacle[0], 0.0);
  std::vector<Vec3> path;
  std::vector<double> times;
  for (const SampleRecord& r : sim.records()) {
    path.push_back(r.state.position);
    times.push_back(r.t);
  }
  EXPECT_EQ(firstBoundaryExit(m.scenario.boundaries, times, path).boundary, -1);
  EXPECT_TRUE(summary.arrived) << summary.finalDistanceToGoal;
}

// A waypoint file has no speed: the import option's, by default ArduPilot's WPNAV_SPEED (5 m/s).
TEST(MissionImport, WaypointFileSpeedIsTheImportOption) {
  EXPECT_EQ(importMissionFile(fixture("mission.waypoints")).scenario.reference.speed, 5.0);
  MissionImportOptions options;
  options.speed = 2.5;
  const MissionImport m = importMissionFile(fixture("mission.waypoints"), Scenario{}, options);
  EXPECT_EQ(m.scenario.reference.speed, 2.5);
  EXPECT_EQ(m.speedSource, "the import's speed option");
  options.speed = 0;
  EXPECT_NE(importMissionFile(fixture("mission.waypoints"), Scenario{}, options).error.find("speed: must be in (0, 100]"),
            std::string::npos);
}

TEST(MissionImport, RefusalsNameTheItemAndField) {
  const std::vector<std::pair<const char*, std::vector<const char*>>> cases{
      {"bad-terrain-frame.plan", {"mission.items[5]: altitude is terrain-relative (frame 10)", "terrain data"}},
      {"bad-null-altitude.plan", {"mission.items[4].params[6]: altitude is null", "terrain data"}},
      {"bad-latitude-91.plan", {"mission.items[2].params[4]: latitude: must be in [-90, 90] (got 91)"}},
      {"bad-no-home.plan", {"mission.plannedHomePosition: missing"}},
      {"bad-complex-item.plan", {"mission.items[1]: complex item \"survey\"", "not supported"}},
      {"bad-malformed.plan", {"JSON syntax error at line 22"}},
      {"bad-terrain-frame.waypoints", {"line 5 (item 3): altitude is terrain-relative (frame 10)"}},
  };
  for (const auto& [file, fragments] : cases) {
    SCOPED_TRACE(file);
    const MissionImport m = importMissionFile(fixture(file));
    EXPECT_FALSE(m.ok);
    EXPECT_EQ(m.error.find('\n'), std::string::npos);
    for (const char* f : fragments) EXPECT_NE(m.error.find(f), std::string::npos) << m.error;
  }
}

TEST(MissionImport, MalformedInputsAreRefusedWithAReason) {
  EXPECT_NE(importMissionText("").error.find("empty file"), std::string::npos);
  EXPECT_NE(importMissionText("[1, 2]").error.find("expected a JSON object"), std::string::npos);
  EXPECT_NE(importMissionText(R"({"fileType": "Mission", "version": 1})").error.find("fileType: expected \"Plan\""),
            std::string::npos);
  EXPECT_NE(importMissionText(R"({"fileType": "Plan", "version": 1, "mission": {"items": 3}})").error.find("mission.items: expected an array"),
            std::string::npos);
  EXPECT_NE(importMissionText("QGC WPL 110\n0\t1\t0\t16\n").error.find("line 2 (item 0): expected 12 tab-separated fields"),
            std::string::npos);
  EXPECT_NE(importMissionText("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t47\t8\tx\t1\n").error.find("field 11 (altitude)"),
            std::string::npos);
  // Home only: nothing to fly.
  EXPECT_NE(importMissionText("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t47\t8\t400\t1\n").error.find("no item with a position"),
            std::string::npos);
}

TEST(MissionExport, DecimationKeepsEveryPointWithinTheTolerance) {
  std::vector<Vec3> path;
  for (int i = 0; i <= 400; ++i) {
    const double t = i * 0.05;
    path.emplace_back(t, std::sin(t) * 2, -5 - 0.1 * std::cos(3 * t));
  }
  for (double tol : {0.01, 0.05, 0.5}) {
    const std::vector<Vec3> d = decimatePath(path, tol);
    EXPECT_EQ(d.front(), path.front());
    EXPECT_EQ(d.back(), path.back());
    EXPECT_LT(d.size(), path.size());
    for (const Vec3& p : path) {
      double best = 1e9;
      for (std::size_t i = 0; i + 1 < d.size(); ++i) {
        const Vec3 ab = d[i + 1] - d[i];
        const double s = std::clamp((p - d[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (p - (d[i] + s * ab)).norm());
      }
      EXPECT_LE(best, tol + 1e-12);
    }
  }
  EXPECT_GT(decimatePath(path, 0.01).size(), decimatePath(path, 0.5).size());
}

// The flown path of the fence mission, out as a Plan and back in: the waypoints are on the flown
// path (within the tolerance) and the exclusion circles are the obstacles.
TEST(MissionExport, PlanRoundTripKeepsThePathAndTheObstacles) {
  const MissionImport m = importMissionFile(fixture("fence-circle.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  Scenario s = m.scenario;
  s.obstacles.push_back(Obstacle::sphere(Vec3(10, 8, -5), 1.5));
  const std::vector<Vec3> path = flownPath(s);
  const double tolerance = 0.05;
  const MissionExport e = exportPlan(s, path, *s.geoOrigin, tolerance);
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_TRUE(contains(e.notes, "obstacles[1]: a sphere")) << joined(e.notes);

  // The documented structure, key by key.
  const QJsonObject root = QJsonDocument::fromJson(QByteArray::fromStdString(e.text)).object();
  EXPECT_EQ(root.value("fileType").toString(), "Plan");
  EXPECT_EQ(root.value("version").toInt(), 1);
  EXPECT_TRUE(root.value("groundStation").isString());
  EXPECT_EQ(root.value("rallyPoints").toObject().value("version").toInt(), 2);
  const QJsonObject mission = root.value("mission").toObject();
  EXPECT_EQ(mission.value("version").toInt(), 2);
  for (const char* key : {"firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed", "globalPlanAltitudeMode"})
    EXPECT_TRUE(mission.value(key).isDouble()) << key;
  const QJsonArray items = mission.value("items").toArray();
  ASSERT_GE(items.size(), 3);
  // The speed first, so that the takeoff climb is flown at it too.
  EXPECT_EQ(items[0].toObject().value("command").toInt(), kDoChangeSpeed);
  EXPECT_EQ(items[0].toObject().value("params").toArray()[1].toDouble(), s.reference.segmentSpeed(0));
  EXPECT_EQ(items[1].toObject().value("command").toInt(), kNavTakeoff);
  for (const QJsonValue& v : items) {
    const QJsonObject it = v.toObject();
    EXPECT_EQ(it.value("type").toString(), "SimpleItem");
    EXPECT_EQ(it.value("params").toArray().size(), 7);
    EXPECT_TRUE(it.value("autoContinue").isBool());
    if (it.value("command").toInt() == kNavWaypoint) {
      EXPECT_EQ(it.value("frame").toInt(), 3);
    }
  }
  const QJsonObject fence = root.value("geoFence").toObject();
  EXPECT_EQ(fence.value("version").toInt(), 2);
  ASSERT_EQ(fence.value("circles").toArray().size(), 2);
  EXPECT_EQ(fence.value("circles").toArray()[0].toObject().value("inclusion").toBool(true), false);

  // Back in.
  const MissionImport back = importMissionText(e.text);
  ASSERT_TRUE(back.ok) << back.error;
  int waypoints = 0;
  for (const MissionTarget& t : back.targets) {
    double best = 1e9;
    for (const Vec3& p : path) best = std::min(best, (p - t.position).norm());
    if (t.where == "mission.items[1]") continue;  // the takeoff's vertical climb from home
    ++waypoints;
    EXPECT_LE(best, tolerance) << t.where;
  }
  EXPECT_EQ(waypoints, static_cast<int>(e.waypoints.size()) - 1);
  ASSERT_EQ(back.scenario.obstacles.size(), s.obstacles.size());
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    EXPECT_EQ(back.scenario.obstacles[i].shape, ObstacleShape::Cylinder);
    EXPECT_NEAR(back.scenario.obstacles[i].radius, s.obstacles[i].radius, 1e-12);
    EXPECT_LT((back.scenario.obstacles[i].center.head<2>() - s.obstacles[i].center.head<2>()).norm(), 1e-3);
  }
}

TEST(MissionExport, WaypointFileRoundTrip) {
  const MissionImport m = importMissionFile(fixture("mission.waypoints"));
  ASSERT_TRUE(m.ok) << m.error;
  const std::vector<Vec3> path = flownPath(m.scenario);
  const MissionExport e = exportWaypoints(m.scenario, path, *m.scenario.geoOrigin, 0.05);
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_EQ(e.text.rfind("QGC WPL 110\n0\t1\t0\t16\t", 0), 0u) << e.text.substr(0, 80);
  const MissionImport back = importMissionText(e.text);
  ASSERT_TRUE(back.ok) << back.error;
  EXPECT_EQ(*back.scenario.geoOrigin, *m.scenario.geoOrigin);
  ASSERT_GE(back.targets.size(), e.waypoints.size() - 1);
  for (std::size_t i = 1; i < e.waypoints.size(); ++i) {
    EXPECT_LT((back.targets[back.targets.size() - e.waypoints.size() + i].position - e.waypoints[i]).norm(), 1e-3) << i;
  }
}

// A mission with several speeds comes back with each leg at its own speed: exported with one
// speed, a slow first leg would slow every later leg (and a long mission would overrun its length).
TEST(MissionExport, EveryLegKeepsItsReferenceSpeed) {
  Scenario s;
  s.geoOrigin = kHome;
  s.reference.waypoints = {Vec3(0, 0, -2), Vec3(10, 0, -2), Vec3(10, 10, -2), Vec3(0, 10, -2)};
  s.reference.segmentSpeeds = {0.5, 1.5, 0.8};
  for (const bool plan : {true, false}) {
    const MissionExport e = plan ? exportPlan(s, s.reference.waypoints, kHome, 0.05)
                                 : exportWaypoints(s, s.reference.waypoints, kHome, 0.05);
    ASSERT_TRUE(e.ok) << e.error;
    const MissionImport back = importMissionText(e.text);
    ASSERT_TRUE(back.ok) << back.error;
    const ReferenceSpec& r = back.scenario.reference;
    ASSERT_GE(r.waypoints.size(), 4u);
    const std::size_t last = r.waypoints.size() - 1;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_LT((r.waypoints[last - k] - s.reference.waypoints[3 - k]).norm(), 1e-3) << "plan " << plan << " waypoint " << k;
      EXPECT_NEAR(r.segmentSpeed(last - 1 - k), s.reference.segmentSpeed(2 - k), 1e-9) << "plan " << plan << " leg " << k;
    }
  }
}

// Decimation merges collinear segments into one leg; the leg's speed keeps the reference's time
// over it. Here a 1 m stretch at 1 cm/s sits at the middle of a 100 m line flown at 10 m/s: the
// speed of the segment under the leg's midpoint would take 10,000 s, the fast one 10 s.
TEST(MissionExport, AMergedLegKeepsTheReferenceTime) {
  Scenario s;
  s.geoOrigin = kHome;
  s.reference.waypoints = {Vec3(0, 0, -2), Vec3(49.5, 0, -2), Vec3(50.5, 0, -2), Vec3(100, 0, -2)};
  s.reference.segmentSpeeds = {10, 0.01, 10};
  const double referenceTime = 49.5 / 10 + 1 / 0.01 + 49.5 / 10;
  for (const bool plan : {true, false}) {
    const MissionExport e = plan ? exportPlan(s, s.reference.waypoints, kHome, 0.05)
                                 : exportWaypoints(s, s.reference.waypoints, kHome, 0.05);
    ASSERT_TRUE(e.ok) << e.error;
    ASSERT_EQ(e.waypoints.size(), 2u) << "the collinear points are merged";
    const MissionImport back = importMissionText(e.text);
    ASSERT_TRUE(back.ok) << back.error;
    const ReferenceSpec& r = back.scenario.reference;
    const std::size_t last = r.waypoints.size() - 1;
    const double legTime = (r.waypoints[last] - r.waypoints[last - 1]).norm() / r.segmentSpeed(last - 1);
    EXPECT_NEAR(legTime, referenceTime, 1e-6 * referenceTime) << "plan " << plan;
  }
}

TEST(MissionExport, RefusesWithoutAPathOrWithABadOrigin) {
  const Scenario s;
  EXPECT_NE(exportPlan(s, {}, kHome, 0.05).error.find("no flown path"), std::string::npos);
  EXPECT_NE(exportPlan(s, {Vec3::Zero(), Vec3::Ones()}, GeoPoint{91, 0, 0}, 0.05).error.find("latitude"), std::string::npos);
  EXPECT_NE(exportPlan(s, {Vec3::Zero(), Vec3::Ones()}, kHome, 0).error.find("tolerance"), std::string::npos);
  // Out 1 cm and back: within the tolerance of its start, no leg to fly (a fuzz finding).
  const MissionExport still = exportWaypoints(s, {Vec3::Zero(), Vec3(0, 0, -0.01), Vec3::Zero()}, kHome, 0.05);
  EXPECT_FALSE(still.ok);
  EXPECT_NE(still.error.find("never leaves its start"), std::string::npos) << still.error;
  // Out 3 cm and back decimates to the start twice, a leg of no length (a fuzz finding: the
  // exported mission had no position to fly to).
  const MissionExport back = exportPlan(s, {Vec3::Zero(), Vec3(0.03, 0, 0), Vec3::Zero()}, kHome, 0.05);
  EXPECT_FALSE(back.ok);
  EXPECT_NE(back.error.find("never leaves its start"), std::string::npos) << back.error;
}

TEST(MissionScenarioKeys, GeoOriginHoldsSpeedsAndBoundariesRoundTrip) {
  const MissionImport m = importMissionFile(fixture("inclusion-polygon.plan"));
  ASSERT_TRUE(m.ok) << m.error;
  Scenario s = m.scenario;
  s.reference.holdTimes.back() = 4;
  const std::string json = scenarioToJson(s);
  EXPECT_NE(json.find("\"geo_origin\": [47.3977419, 8.545594, 487.989]"), std::string::npos) << json;
  const ScenarioLoadResult back = parseScenarioJson(json);
  ASSERT_TRUE(back.ok) << back.error;
  EXPECT_EQ(scenarioToJson(back.scenario), json);
  EXPECT_EQ(back.scenario.reference.holdTimes, s.reference.holdTimes);
  EXPECT_EQ(back.scenario.reference.segmentSpeeds, s.reference.segmentSpeeds);
  ASSERT_EQ(back.scenario.boundaries.size(), 1u);
  // A local-only scenario writes none of the new keys.
  const std::string local = scenarioToJson(Scenario{});
  for (const char* key : {"geo_origin", "hold_times", "segment_speeds", "boundaries"})
    EXPECT_EQ(local.find(key), std::string::npos) << key;
}

TEST(MissionScenarioKeys, BadValuesNameTheField) {
  EXPECT_NE(parseScenarioJson(R"({"geo_origin": [91, 8, 400]})").error.find("geo_origin: latitude: must be in [-90, 90] (got 91)"),
            std::string::npos);
  EXPECT_NE(parseScenarioJson(R"({"geo_origin": [47, 8]})").error.find("geo_origin: expected an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(parseScenarioJson(R"({"reference": {"segment_speeds": [1, -1]}})").error.find("reference.segment_speeds[1]: must be in (0, 100]"),
            std::string::npos);
  // The same ceiling as reference.speed: a segment the file flies at 122 m/s would not export again.
  EXPECT_NE(parseScenarioJson(R"({"reference": {"segment_speeds": [122]}})").error.find("reference.segment_speeds[0]: must be in (0, 100] (got 122)"),
            std::string::npos);
  EXPECT_NE(parseScenarioJson(R"({"reference": {"hold_times": [0, 1, 2]}})").error.find("reference.hold_times: has more entries (3) than waypoints (2)"),
            std::string::npos);
  EXPECT_NE(parseScenarioJson(R"({"boundaries": [{"vertices": [[0, 0], [1, 0]]}]})").error.find("boundaries[0].vertices: need at least 3"),
            std::string::npos);
}

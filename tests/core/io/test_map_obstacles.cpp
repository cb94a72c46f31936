// Obstacles from a map (GeoJSON, RFC 7946): buildings become prisms and masts cylinders in the
// scenario's frame, bad geometry is refused by feature and field, and the imported street flies.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/io/geodesy.hpp"
#include "core/io/obstacles_geojson.hpp"
#include "core/io/scenario_io.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

std::string fixture(const std::string& name) { return std::string(MPC_TEST_FIXTURES) + "/maps/" + name; }

Scenario street() {
  const ScenarioLoadResult loaded = loadScenarioFile(fixture("street.json"));
  EXPECT_TRUE(loaded.ok) << loaded.error;
  return loaded.scenario;
}

bool hasWarning(const MapObstacles& m, const std::string& text) {
  for (const std::string& w : m.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// The positions the fixture was written from (north, east in m about the origin).
const std::vector<Eigen::Vector2d> kLBuilding = {{15, -4}, {21, -4}, {21, -2.5}, {16.5, -2.5}, {16.5, 3}, {15, 3}};

}  // namespace

TEST(MapObstacles, PolygonsBecomePrismsAndPointsCylinders) {
  const Scenario s = street();
  const MapObstacles m = loadMapObstaclesFile(fixture("street.geojson"), s);
  ASSERT_TRUE(m.ok) << m.error;
  ASSERT_EQ(m.obstacles.size(), 5u);  // the L, the block, two sheds, the mast
  const Obstacle& L = m.obstacles[0];
  EXPECT_EQ(L.shape, ObstacleShape::Prism);
  ASSERT_EQ(L.vertices.size(), kLBuilding.size());  // the closing position dropped
  for (size_t i = 0; i < kLBuilding.size(); ++i) EXPECT_LT((L.vertices[i] - kLBuilding[i]).norm(), 0.01) << i;
  EXPECT_EQ(L.bottom, 0.0);  // the scenario's ground
  EXPECT_EQ(L.top, 12.0);    // "height": "12"
  EXPECT_EQ(m.obstacles[1].top, kDefaultMapHeight);
  EXPECT_EQ(m.obstacles[2].top, 3.0);
  EXPECT_EQ(m.obstacles[3].top, 3.0);  // both parts of the MultiPolygon
  const Obstacle& mast = m.obstacles[4];
  EXPECT_EQ(mast.shape, ObstacleShape::Cylinder);
  EXPECT_LT((mast.center.head<2>() - Eigen::Vector2d(10, 1.2)).norm(), 0.01);
  EXPECT_EQ(mast.radius, 0.3);
  EXPECT_EQ(mast.bottom, 0.0);
  EXPECT_EQ(mast.top, 25.0);
  EXPECT_TRUE(hasWarning(m, "features[1].geometry.coordinates: 1 hole(s) ignored"));
  EXPECT_TRUE(hasWarning(m, "features[4].geometry.type: LineString is not an obstacle"));
  EXPECT_TRUE(hasWarning(m, "features[5]: no geometry, skipped"));
  EXPECT_TRUE(hasWarning(m, "1 feature(s) without a height property: 10 m assumed"));
  // The scenario with them is valid and round-trips through its file.
  Scenario with = s;
  with.obstacles = m.obstacles;
  EXPECT_EQ(validateScenario(with), "");
  const ScenarioLoadResult back = parseScenarioJson(scenarioToJson(with));
  ASSERT_TRUE(back.ok) << back.error;
  EXPECT_EQ(back.scenario.obstacles[0].vertices, L.vertices);
}

TEST(MapObstacles, StandOnTheScenariosGround) {
  Scenario s = street();
  s.environment.ground = 5.0;
  const MapObstacles m = loadMapObstaclesFile(fixture("street.geojson"), s);
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_EQ(m.obstacles[0].bottom, 5.0);
  EXPECT_EQ(m.obstacles[0].top, 17.0);
}

TEST(MapObstacles, BadFilesAreRefusedByFeatureAndField) {
  const Scenario s = street();
  EXPECT_EQ(loadMapObstaclesFile(fixture("bad-short-ring.geojson"), s).error,
            fixture("bad-short-ring.geojson") + ": features[3].geometry.coordinates[0]: ring needs at least 4 positions (got 3)");
  EXPECT_EQ(loadMapObstaclesFile(fixture("bad-latitude.geojson"), s).error,
            fixture("bad-latitude.geojson") + ": features[0].geometry.coordinates[0][2][1]: latitude must be in [-90, 90] (got 91.5)");
  EXPECT_NE(loadMapObstaclesFile(fixture("missing.geojson"), s).error.find("cannot load"), std::string::npos);
}

TEST(MapObstacles, BadTextsNameTheProblem) {
  const Scenario s = street();
  const std::string a = "[8.5456, 47.3977]", b = "[8.5457, 47.3977]", c = "[8.5457, 47.3978]", d = "[8.5456, 47.3978]";
  auto polygon = [](const std::string& ring, const std::string& properties = "{}") {
    return R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": )" + properties +
           R"(, "geometry": {"type": "Polygon", "coordinates": [)" + ring + "]}}]}";
  };
  const std::string square = "[" + a + ", " + b + ", " + c + ", " + d + ", " + a + "]";
  struct Case {
    std::string text, error;
  };
  const std::vector<Case> cases = {
      {polygon("[" + a + ", " + b + ", " + c + ", " + d + "]"),
       "features[0].geometry.coordinates[0]: ring is not closed (its last position must repeat its first)"},
      {polygon("[" + a + ", " + c + ", " + b + ", " + d + ", " + a + "]"), "features[0].geometry.coordinates[0]: edges 0 and 2 cross"},
      {polygon(square, R"({"height": -3})"), "features[0].properties.height: must be in (0, 10000] m (got -3)"},
      {polygon(square, R"({"height": "tall"})"), R"(features[0].properties.height: expected a number of metres (got the string "tall"))"},
      {polygon("[" + a + ", [8.5457], " + c + ", " + d + ", " + a + "]"),
       "features[0].geometry.coordinates[0][1]: expected a position [longitude, latitude] (got an array of 1)"},
      {polygon("[[190, 47.3977], " + b + ", " + c + ", " + d + ", [190, 47.3977]]"),
       "features[0].geometry.coordinates[0][0][0]: longitude must be in [-180, 180] (got 190)"},
      {R"({"type": "Feature", "geometry": {"type": "Point", "coordinates": [8.5456, 47.3977]}})",
       "feature.properties.radius: a Point needs a radius in m to be a cylinder"},
      {R"({"type": "MultiPolygon", "coordinates": []})", "geometry.coordinates: a MultiPolygon needs at least one polygon"},
      {R"({"type": "FeatureCollection", "features": {}})", "features: expected an array of features"},
      {R"({"type": "Topology"})", R"(type: expected "FeatureCollection", "Feature" or a geometry (got the string "Topology"))"},
      {R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "LineString", "coordinates": []}}]})",
       "features: none is a Polygon, MultiPolygon or Point with a radius"},
      {"[1, 2]", "expected a GeoJSON object"},
      {"{\"type\": ", "JSON syntax error"},
  };
  for (const Case& k : cases) {
    const MapObstacles m = parseMapObstacles(k.text, s);
    EXPECT_FALSE(m.ok) << k.text;
    EXPECT_NE(m.error.find(k.error), std::string::npos) << "got: " << m.error << "\nwanted: " << k.error;
  }
  Scenario nowhere = s;
  nowhere.geoOrigin.reset();
  EXPECT_EQ(parseMapObstacles(polygon(square), nowhere).error.rfind("geo_origin: the scenario has none", 0), 0u);
  EXPECT_TRUE(parseMapObstacles(polygon(square), s).ok);
}

// The street flies: over nothing, round the L across its path, past the mast; collision-free with
// the margin kept on the continuous path, above the ground.
TEST(MapObstacles, TheImportedStreetFliesWithTheMarginKept) {
  Scenario s = street();
  const MapObstacles m = loadMapObstaclesFile(fixture("street.geojson"), s);
  ASSERT_TRUE(m.ok) << m.error;
  s.obstacles = m.obstacles;
  Simulation sim(s);
  sim.runToEnd();
  const RunSummary summary = summarizeRun(s, sim.records(), sim.wallSeconds());
  const double margin = s.positionMpc.safetyMargin;
  EXPECT_FALSE(summary.collision);
  for (size_t i = 0; i < s.obstacles.size(); ++i)
    EXPECT_GT(summary.minClearancePerObstacle[i], margin - 2e-3) << "obstacle " << i;
  EXPECT_LT(summary.minClearancePerObstacle[0], 0.5);  // it did pass close to the L
  EXPECT_GT(summary.minGroundClearance, margin - 2e-3);
  EXPECT_TRUE(summary.arrived) << summary.finalDistanceToGoal;
}

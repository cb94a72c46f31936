#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace mpc {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

std::string fixture(const std::string& name) { return std::string(MPC_TEST_FIXTURES) + "/" + name; }
std::string resource(const std::string& name) { return std::string(MPC_SOURCE_DIR) + "/resources/scenarios/" + name; }

void expectSameObstacle(const Obstacle& a, const Obstacle& b, const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.center, b.center);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.penaltyK, b.penaltyK);
  EXPECT_EQ(a.penaltyQ, b.penaltyQ);
  EXPECT_EQ(a.constraintP, b.constraintP);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.size, b.size);
  EXPECT_EQ(a.yaw, b.yaw);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.bottom, b.bottom);
  EXPECT_EQ(a.top, b.top);
}

// Exact comparison: the file must carry every double bit for bit.
void expectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.vehicle.mass, b.vehicle.mass);
  EXPECT_EQ(a.vehicle.inertia, b.vehicle.inertia);
  EXPECT_EQ(a.vehicle.gravity, b.vehicle.gravity);
  EXPECT_EQ(a.reference.waypoints, b.reference.waypoints);
  EXPECT_EQ(a.reference.speed, b.reference.speed);
  EXPECT_EQ(a.reference.yaw, b.reference.yaw);
  EXPECT_EQ(a.reference.profile, b.reference.profile);
  EXPECT_EQ(a.reference.acceleration, b.reference.acceleration);
  EXPECT_EQ(a.reference.start, b.reference.start);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    expectSameObstacle(a.obstacles[i], b.obstacles[i], "obstacle " + std::to_string(i));
  }
  EXPECT_EQ(a.avoidance, b.avoidance);
  EXPECT_EQ(a.sampleTime, b.sampleTime);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.detectionRange, b.detectionRange);
  const PositionMpcParams &p = a.positionMpc, &q = b.positionMpc;
  EXPECT_EQ(p.k1, q.k1);
  EXPECT_EQ(p.horizon, q.horizon);
  EXPECT_EQ(p.Q, q.Q);
  EXPECT_EQ(p.S, q.S);
  EXPECT_EQ(p.alpha, q.alpha);
  EXPECT_EQ(p.uMin, q.uMin);
  EXPECT_EQ(p.uMax, q.uMax);
  EXPECT_EQ(p.epsilon, q.epsilon);
  EXPECT_EQ(p.safetyMargin, q.safetyMargin);
  EXPECT_EQ(p.contractionState, q.contractionState);
  EXPECT_EQ(p.lagModel, q.lagModel);
  const AttitudeMpcParams &r = a.attitudeMpc, &t = b.attitudeMpc;
  EXPECT_EQ(r.lambda, t.lambda);
  EXPECT_EQ(r.horizon, t.horizon);
  EXPECT_EQ(r.Q, t.Q);
  EXPECT_EQ(r.S, t.S);
  EXPECT_EQ(r.alpha, t.alpha);
  EXPECT_EQ(r.gammaMin, t.gammaMin);
  EXPECT_EQ(r.gammaMax, t.gammaMax);
  EXPECT_EQ(a.vehicle.drag, b.vehicle.drag);
  EXPECT_EQ(a.vehicle.thrustMax, b.vehicle.thrustMax);
  EXPECT_EQ(a.vehicle.torqueMax, b.vehicle.torqueMax);
  EXPECT_EQ(p.obstacleMotion, q.obstacleMotion);
  const EnvironmentParams &e = a.environment, &f = b.environment;
  EXPECT_EQ(e.seed, f.seed);
  EXPECT_EQ(e.wind.mean, f.wind.mean);
  EXPECT_EQ(e.wind.turbulence, f.wind.turbulence);
  EXPECT_EQ(e.wind.sigma, f.wind.sigma);
  EXPECT_EQ(e.wind.length, f.wind.length);
  EXPECT_EQ(e.wind.altitude, f.wind.altitude);
  ASSERT_EQ(e.wind.gusts.size(), f.wind.gusts.size());
  for (std::size_t i = 0; i < e.wind.gusts.size(); ++i) {
    EXPECT_EQ(e.wind.gusts[i].start, f.wind.gusts[i].start);
    EXPECT_EQ(e.wind.gusts[i].duration, f.wind.gusts[i].duration);
    EXPECT_EQ(e.wind.gusts[i].amplitude, f.wind.gusts[i].amplitude);
  }
  EXPECT_EQ(a.sensors.positionSigma, b.sensors.positionSigma);
  EXPECT_EQ(a.sensors.velocitySigma, b.sensors.velocitySigma);
  EXPECT_EQ(a.sensors.attitudeSigma, b.sensors.attitudeSigma);
  EXPECT_EQ(a.sensors.rateSigma, b.sensors.rateSigma);
  EXPECT_EQ(a.modelError.mass, b.modelError.mass);
  EXPECT_EQ(a.modelError.inertia, b.modelError.inertia);
  EXPECT_EQ(a.modelError.sign, b.modelError.sign);
}

ScenarioLoadResult parseOk(const std::string& json) {
  ScenarioLoadResult result = parseScenarioJson(json);
  EXPECT_TRUE(result.ok) << result.error;
  EXPECT_TRUE(result.warnings.empty()) << result.warnings.front();
  return result;
}

// Values that a short decimal cannot carry, so a lossy writer would show.
Scenario awkwardScenario() {
  Scenario s = paperScenario();
  s.vehicle.mass = 1.0 / 3.0;
  s.vehicle.inertia = Vec3(0.1 + 0.2, 1e-7, 123.456789);
  s.reference.waypoints = {Vec3(-1.0 / 7.0, 0, 2), Vec3(5e-324, 1, 2), Vec3(999999.99999, -3, 0.5)};
  s.reference.yaw = -M_PI;
  s.reference.profile = ReferenceProfile::Constant;
  s.reference.acceleration = 1.0 / 3.0;
  s.reference.start = StartState::Moving;
  s.duration = 28.0 + 1.0 / 3.0;  // an explicit duration: "auto" would fly the 1000 km path
  s.positionMpc.lagModel = LagModel::Decaying;
  s.positionMpc.contractionState = ContractionState::Measured;
  s.obstacles.push_back(Obstacle::cylinder(Vec3(std::nextafter(1.0, 2.0), -2, 0), 0.25));
  s.obstacles[0].penaltyK = 0;
  s.avoidance = AvoidanceMode::Penalty;
  s.sampleTime = 0.05;
  s.detectionRange = 1.5;
  s.positionMpc.Q << 0, 1e-300, 2, 3, 4, 5;
  s.positionMpc.alpha = std::nextafter(1.0, 0.0);
  s.positionMpc.uMin = Vec3(-1, -2, -3);
  s.positionMpc.uMax = Vec3(-1, 2, 3);
  s.attitudeMpc.horizon = 0.05;
  s.attitudeMpc.gammaMin = Vec3(-0.5, -2, -2);
  s.vehicle.drag = Vec3(0.3, 1.0 / 3.0, 0.5);
  s.vehicle.thrustMax = 160.25;
  s.vehicle.torqueMax = Vec3(2, kInf, 1.0 / 7.0);
  s.obstacles[1].velocity = Vec3(0, 0.3, -1e-9);
  s.positionMpc.obstacleMotion = ObstacleMotion::Static;
  s.environment.seed = 9007199254740991.0;
  s.environment.wind.mean = Vec3(2, -1.0 / 3.0, 0);
  s.environment.wind.turbulence = TurbulenceLevel::Explicit;
  s.environment.wind.sigma = Vec3(1.5, 0.1 + 0.2, 0);
  s.environment.wind.length = Vec3(200, 1e-3, 50.5);
  s.environment.wind.altitude = 120;
  s.environment.wind.gusts = {Gust{6.0, 2.0, Vec3(0, 3, 0)}, Gust{0, 1.0 / 3.0, Vec3(-1, 0, 0.25)}};
  s.sensors = SensorParams{0.02, 0.05, 0.005, 1.0 / 3.0};
  s.modelError.mass = -0.1;
  s.modelError.inertia = Vec3(0.2, -0.2, 0);
  s.modelError.sign = ModelErrorSign::Fixed;
  return s;
}

TEST(ScenarioJson, PaperScenarioRoundTrips) {
  const Scenario paper = paperScenario();
  ASSERT_EQ(validateScenario(paper), "");
  const std::string json = scenarioToJson(paper);
  const ScenarioLoadResult loaded = parseOk(json);
  expectSameScenario(loaded.scenario, paper);
  EXPECT_EQ(scenarioToJson(loaded.scenario), json);
}

// Every shape, each with its own fields, and the ground and ceiling, through the file and back.
TEST(ScenarioJson, EveryShapeRoundTrips) {
  Scenario s = paperScenario();
  s.obstacles.push_back(Obstacle::box(Vec3(1, 2, -3), Vec3(4, 5.5, 6), 0.3));
  s.obstacles.push_back(Obstacle::prism({{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}}, 1.5, 30));
  s.obstacles.push_back(Obstacle::prism({{10, 0}, {16, 0}, {16, 2}}, -kInf, kInf));
  Obstacle mast = Obstacle::cylinder(Vec3(3, 4, 0), 0.3);
  mast.top = 12.25;
  s.obstacles.push_back(mast);
  s.obstacles[2].velocity = Vec3(0.1, 0, 0);
  s.environment.ground = -1.5;
  s.environment.ceiling = 120;
  const std::string text = scenarioToJson(s);
  const ScenarioLoadResult back = parseScenarioJson(text);
  ASSERT_TRUE(back.ok) << back.error;
  expectSameScenario(s, back.scenario);
  EXPECT_EQ(back.scenario.environment.ground, -1.5);
  EXPECT_EQ(back.scenario.environment.ceiling, 120);
  EXPECT_EQ(scenarioToJson(back.scenario), text);
  // Absent ends and an absent ground stay absent (today's files do not change).
  EXPECT_EQ(scenarioToJson(paperScenario()).find("ground"), std::string::npos);
  EXPECT_EQ(text.find("\"bottom\"", text.find("16, 2")), std::string::npos);
  // null is none, as the settings table says.
  const ScenarioLoadResult none = parseScenarioJson(R"({"environment": {"ground": null}})");
  ASSERT_TRUE(none.ok) << none.error;
  EXPECT_EQ(none.scenario.environment.ground, kInf);
}

TEST(ScenarioJson, AwkwardValuesRoundTripExactly) {
  const Scenario s = awkwardScenario();
  ASSERT_EQ(validateScenario(s), "");
  expectSameScenario(parseOk(scenarioToJson(s)).scenario, s);
}

TEST(ScenarioJson, OutputIsIndentedAndStartsWithTheFormat) {
  const std::string json = scenarioToJson(paperScenario());
  EXPECT_EQ(json.rfind("{\n  \"format\": \"mpc-planner-scenario\",\n  \"version\": 1,\n", 0), 0u) << json;
  EXPECT_NE(json.find("\n      [0, 0, 2],\n"), std::string::npos) << json;
  EXPECT_NE(json.find("\"avoidance\": \"constraints\""), std::string::npos);
  EXPECT_EQ(json.back(), '\n');
}

TEST(ScenarioJson, FileWithOnlyObstaclesGetsAllDefaults) {
  const ScenarioLoadResult loaded =
      parseOk(R"({"obstacles": [{"shape": "sphere", "center": [1, 2, 3], "radius": 0.4}]})");
  Scenario expected;
  expected.obstacles = {Obstacle::sphere(Vec3(1, 2, 3), 0.4)};
  expectSameScenario(loaded.scenario, expected);
}

TEST(ScenarioJson, EmptyObjectIsTheDefaultScenario) {
  expectSameScenario(parseOk("{}").scenario, Scenario{});
  expectSameScenario(parseOk(R"({"vehicle": {}, "reference": {}, "position_mpc": {}})").scenario, Scenario{});
}

TEST(ScenarioJson, ObstacleWeightsDefaultToThePapersForTheShape) {
  const Scenario s = parseOk(R"({"obstacles": [{"shape": "cylinder"}, {}, {"shape": "sphere"}]})").scenario;
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.obstacles[0].shape, ObstacleShape::Cylinder);
  EXPECT_EQ(s.obstacles[0].constraintP, Vec3(1, 1, 0));
  EXPECT_EQ(s.obstacles[0].penaltyQ, Vec3(1, 1, 0));
  EXPECT_EQ(s.obstacles[0].penaltyK, 15.0);
  for (std::size_t i : {1u, 2u}) {
    EXPECT_EQ(s.obstacles[i].shape, ObstacleShape::Sphere);
    EXPECT_EQ(s.obstacles[i].constraintP, Vec3(1, 1, 1));
    EXPECT_EQ(s.obstacles[i].penaltyQ, Vec3(1, 1, 4));
  }
}

TEST(ScenarioJson, GivenWeightsOverrideShapeDefaultsWhateverTheKeyOrder) {
  const Scenario s = parseOk(R"({"obstacles": [
      {"constraint": {"P": [2, 2, 0]}, "radius": 0.7, "penalty": {"K": 3}, "shape": "cylinder"}]})")
                         .scenario;
  ASSERT_EQ(s.obstacles.size(), 1u);
  const Obstacle& o = s.obstacles[0];
  EXPECT_EQ(o.shape, ObstacleShape::Cylinder);
  EXPECT_EQ(o.radius, 0.7);
  EXPECT_EQ(o.constraintP, Vec3(2, 2, 0));
  EXPECT_EQ(o.penaltyK, 3.0);
  EXPECT_EQ(o.penaltyQ, Vec3(1, 1, 0));
}

TEST(ScenarioJson, DurationAutoIsTheArrivalPlusTheSettlingTime) {
  const ScenarioLoadResult r = parseOk(R"({"duration": "auto", "reference": {"waypoints": [[0, 0, 2], [3, 4, 2]],
                                           "speed": 0.5, "acceleration": 0.25, "profile": "smooth"}})");
  EXPECT_EQ(r.scenario.duration, kAutoDuration);
  // 5 m at 0.5 m/s plus one ramp's time 2 v / a = 4 s more than at constant speed.
  EXPECT_NEAR(arrivalTime(r.scenario), 10.0 + 4.0, 1e-12);
  EXPECT_NEAR(runDuration(r.scenario), 14.0 + kSettlingTime, 1e-12);
  EXPECT_NE(scenarioToJson(r.scenario).find("\"duration\": \"auto\""), std::string::npos);
  // An explicit number still wins.
  EXPECT_EQ(runDuration(parseOk(R"({"duration": 7.5})").scenario), 7.5);
}

TEST(ScenarioJson, FilesWithoutTheFlightSettingsGetTheNewDefaults) {
  // As saved before the profiles existed (every other key spelled out, duration a number).
  const ScenarioLoadResult r =
      parseOk(R"({"reference": {"waypoints": [[0, 0, 2], [8, 8, 2]], "speed": 0.5, "yaw": 0}, "duration": 28,
                  "position_mpc": {"contraction_state": "nominal"}})");
  EXPECT_EQ(r.scenario.reference.profile, ReferenceProfile::Smooth);
  EXPECT_EQ(r.scenario.reference.start, StartState::Auto);
  EXPECT_EQ(r.scenario.reference.acceleration, ReferenceSpec{}.acceleration);
  EXPECT_EQ(r.scenario.positionMpc.lagModel, PositionMpcParams{}.lagModel);
  EXPECT_EQ(r.scenario.duration, 28.0);
}

TEST(ScenarioJson, FilesWithoutTheEstimatorGetTheKalmanFilter) {
  const ScenarioLoadResult r = parseOk(R"({"sensors": {"position_sigma": 0.02}})");
  EXPECT_EQ(r.scenario.estimator.kind, EstimatorKind::Kalman);
  EXPECT_EQ(r.scenario.estimator.disturbance, DisturbanceEstimate::On);
  EXPECT_EQ(r.scenario.positionMpc.collisionRisk, 0.001);
  EXPECT_EQ(r.scenario.sensors.preset, SensorPreset::Custom);
  EXPECT_EQ(r.scenario.sensors.positionSigma, 0.02);
  EXPECT_EQ(r.scenario.sensors.fixRate, 0.0);
  // null: the chance margins off; false: no disturbance estimate.
  const ScenarioLoadResult off =
      parseOk(R"({"position_mpc": {"collision_risk": null}, "estimator": {"kind": "none", "disturbance": false}})");
  EXPECT_FALSE(off.scenario.positionMpc.collisionRisk < 1.0);
  EXPECT_EQ(off.scenario.estimator.kind, EstimatorKind::None);
  EXPECT_EQ(off.scenario.estimator.disturbance, DisturbanceEstimate::Off);
  EXPECT_NE(scenarioToJson(off.scenario).find(R"("disturbance": false)"), std::string::npos);
}

TEST(ScenarioJson, APresetSetsTheSensorsAndTheFileOverridesIt) {
  const ScenarioLoadResult r = parseOk(R"({"sensors": {"velocity_sigma": 0.1, "preset": "gnss"}})");
  EXPECT_EQ(r.scenario.sensors.preset, SensorPreset::Gnss);
  EXPECT_EQ(r.scenario.sensors.positionSigma, 0.5);  // PX4 EKF2_GPS_P_NOISE
  EXPECT_EQ(r.scenario.sensors.velocitySigma, 0.1);  // the file's, whatever the key order
  EXPECT_EQ(r.scenario.sensors.fixRate, 5.0);
  const ScenarioLoadResult back = parseOk(scenarioToJson(r.scenario));
  EXPECT_EQ(scenarioToJson(back.scenario), scenarioToJson(r.scenario));
  std::string error;
  Scenario s = paperScenario();
  ASSERT_TRUE(setSetting(&s, "sensors.preset", 2, &error)) << error;  // rtk, as the panel sets it
  EXPECT_EQ(s.sensors.positionSigma, 0.02);
  EXPECT_EQ(s.sensors.accelSigma, 0.35);
}

TEST(ScenarioJson, PaperSettingsAreOneCallAway) {
  const Scenario literal = withPaperSettings(paperScenario());
  EXPECT_EQ(literal.reference.profile, ReferenceProfile::Constant);
  EXPECT_EQ(literal.positionMpc.lagModel, LagModel::None);
  EXPECT_EQ(literal.positionMpc.contractionState, ContractionState::Nominal);
  EXPECT_EQ(literal.positionMpc.Q, (Vec6() << 2, 2, 2, 5, 5, 5).finished());  // Table 1's Q1
  EXPECT_EQ(literal.positionMpc.betweenNodes, BetweenNodes::None);                // constraints at the nodes alone
  EXPECT_TRUE(PolylineReference(literal.reference).startsMoving());
  EXPECT_FALSE(PolylineReference(paperScenario().reference).startsMoving());
  // Everything else is the scenario's own.
  Scenario back = literal;
  back.reference.profile = paperScenario().reference.profile;
  back.positionMpc.lagModel = paperScenario().positionMpc.lagModel;
  back.positionMpc.contractionState = paperScenario().positionMpc.contractionState;
  back.positionMpc.Q = paperScenario().positionMpc.Q;
  EXPECT_EQ(literal.estimator.kind, EstimatorKind::None);  // the paper's full-state assumption
  EXPECT_FALSE(literal.positionMpc.collisionRisk < 1.0);   // off: only the safety margin
  back.estimator.kind = paperScenario().estimator.kind;
  back.positionMpc.collisionRisk = paperScenario().positionMpc.collisionRisk;
  back.positionMpc.betweenNodes = paperScenario().positionMpc.betweenNodes;
  EXPECT_EQ(literal.positionMpc.commandSlew, CommandSlew::None);  // commands as free as the paper's
  back.positionMpc.commandSlew = paperScenario().positionMpc.commandSlew;
  EXPECT_EQ(scenarioToJson(back), scenarioToJson(paperScenario()));
  // And back again: the defaults for exactly those settings, the rest kept.
  Scenario tuned = paperScenario();
  tuned.positionMpc.k1 = 2.5;
  EXPECT_EQ(scenarioToJson(withDefaultFlightSettings(withPaperSettings(tuned))), scenarioToJson(tuned));
}

TEST(ScenarioJson, TheIssuesUncertainWorldExampleLoads) {
  const ScenarioLoadResult r = parseOk(R"({
    "environment": {"seed": 1, "wind": {"mean": [2, 0, 0], "turbulence": "light",
                    "gusts": [{"start": 6.0, "duration": 2.0, "amplitude": [0, 3, 0]}]}},
    "vehicle": {"drag": [0.3, 0.3, 0.5], "thrust_max": 160, "torque_max": [2, 2, 1]},
    "sensors": {"position_sigma": 0.02, "velocity_sigma": 0.05, "attitude_sigma": 0.005, "rate_sigma": 0.01},
    "model_error": {"mass": 0.1, "inertia": [0.2, 0.2, 0.2]},
    "obstacles": [{"shape": "sphere", "center": [4, 0, 2], "radius": 0.5, "velocity": [0, 0.3, 0]}]})");
  const Scenario& s = r.scenario;
  EXPECT_EQ(s.environment.wind.turbulence, TurbulenceLevel::Light);
  EXPECT_EQ(s.environment.wind.gusts.size(), 1u);
  EXPECT_EQ(s.vehicle.thrustMax, 160);
  EXPECT_EQ(s.vehicle.torqueMax, Vec3(2, 2, 1));
  EXPECT_EQ(s.obstacles[0].velocity, Vec3(0, 0.3, 0));
  EXPECT_EQ(s.modelError.sign, ModelErrorSign::Random);
  // Absent: the ideal world, unlimited actuators written as null.
  const Scenario ideal = parseOk("{}").scenario;
  EXPECT_EQ(ideal.vehicle.thrustMax, kInf);
  EXPECT_FALSE(ideal.sensors.any() || ideal.modelError.any());
  EXPECT_EQ(ideal.environment.wind.turbulence, TurbulenceLevel::None);
  EXPECT_NE(scenarioToJson(ideal).find("\"torque_max\": [null, null, null]"), std::string::npos);
}

TEST(ScenarioJson, DetectionRangeNullIsInfinity) {
  EXPECT_EQ(parseOk(R"({"detection_range": null})").scenario.detectionRange, kInf);
  EXPECT_EQ(parseOk("{}").scenario.detectionRange, kInf);
  EXPECT_EQ(parseOk(R"({"detection_range": 1.5})").scenario.detectionRange, 1.5);

  Scenario s = paperScenario();
  EXPECT_NE(scenarioToJson(s).find("\"detection_range\": null"), std::string::npos);
  s.detectionRange = 2.25;
  EXPECT_NE(scenarioToJson(s).find("\"detection_range\": 2.25"), std::string::npos);
}

TEST(ScenarioJson, AllAvoidanceModesAreAccepted) {
  for (AvoidanceMode mode : {AvoidanceMode::None, AvoidanceMode::Penalty, AvoidanceMode::Constraints}) {
    const std::string json = std::string(R"({"avoidance": ")") + toString(mode) + "\"}";
    EXPECT_EQ(parseOk(json).scenario.avoidance, mode) << json;
  }
}

TEST(ScenarioJson, UnknownKeysAreWarningsNotErrors) {
  const ScenarioLoadResult r = parseScenarioJson(R"({"vehicle": {"mass": 8, "colour": "red"}, "foo": 1,
      "obstacles": [{"shape": "sphere"}, {"shape": "sphere", "label": "tree"}],
      "position_mpc": {"penalty": {"K": 1}}})");
  ASSERT_TRUE(r.ok) << r.error;
  const std::vector<std::string> expected = {
      R"(unknown key "colour" in vehicle)", R"(unknown key "label" in obstacles[1])",
      R"(unknown key "penalty" in position_mpc)", R"(unknown key "foo" at the top level)"};
  EXPECT_EQ(r.warnings, expected);
}

struct BadCase {
  const char* what;
  std::string json;
  std::string expected;  // a substring of the error: the field path, sometimes the whole message
};

std::ostream& operator<<(std::ostream& out, const BadCase& c) { return out << c.what; }

class BadScenario : public testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, ErrorNamesTheField) {
  const BadCase& c = GetParam();
  const ScenarioLoadResult r = parseScenarioJson(c.json);
  ASSERT_FALSE(r.ok) << c.json;
  EXPECT_NE(r.error.find(c.expected), std::string::npos) << "error: " << r.error << "\nexpected: " << c.expected;
  EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
}

const BadCase kBadCases[] = {
    // types and shapes
    {"mass is a string", R"({"vehicle": {"mass": "8"}})", R"(vehicle.mass: expected a number (got the string "8"))"},
    {"vehicle is an array", R"({"vehicle": [8]})", "vehicle: expected an object (got an array of 1)"},
    {"inertia too short", R"({"vehicle": {"inertia": [1, 1]}})", "vehicle.inertia: expected an array of 3 numbers"},
    {"inertia entry null", R"({"vehicle": {"inertia": [1, null, 1]}})", "vehicle.inertia[1]: expected a number"},
    {"obstacles is an object", R"({"obstacles": {"shape": "sphere"}})", "obstacles: expected an array"},
    {"obstacle is a number", R"({"obstacles": [{}, 3]})", "obstacles[1]: expected an object"},
    {"shape is a number", R"({"obstacles": [{"shape": 1}]})", "obstacles[0].shape: expected a string"},
    {"penalty is a number", R"({"obstacles": [{"penalty": 15}]})", "obstacles[0].penalty: expected an object"},
    {"waypoint of 2 numbers", R"({"reference": {"waypoints": [[0, 0, 2], [1, 1, 2], [3, 3]]}})",
     "reference.waypoints[2]: expected an array of 3 numbers"},
    {"waypoint coordinate is a string", R"({"reference": {"waypoints": [[0, 0, "2"], [1, 1, 2]]}})",
     "reference.waypoints[0][2]: expected a number"},
    {"waypoints is a number", R"({"reference": {"waypoints": 2}})", "reference.waypoints: expected an array"},
    {"detection range is a string", R"({"detection_range": "far"})", "detection_range: expected a number or null"},
    {"alpha is null", R"({"position_mpc": {"alpha": null}})", "position_mpc.alpha: expected a number (got null)"},
    {"avoidance is a bool", R"({"avoidance": true})", "avoidance: expected a string (got true)"},
    {"top level is an array", "[1, 2]", "top level"},
    // ranges
    {"negative radius",
     R"({"obstacles": [{"shape": "sphere"}, {"shape": "cylinder", "center": [6, 6, 2], "radius": -0.5}]})",
     "obstacles[1].radius: must be in [0.05, 1e+05] (got -0.5)"},
    {"zero radius", R"({"obstacles": [{"radius": 0}]})", "obstacles[0].radius: must be in [0.05, 1e+05] (got 0)"},
    {"enormous radius", R"({"obstacles": [{"radius": 2e6}]})", "obstacles[0].radius: must be in [0.05, 1e+05] (got 2e+06)"},
    {"zero mass", R"({"vehicle": {"mass": 0}})", "vehicle.mass: must be in [0.001, 10000] (got 0)"},
    {"absurd mass", R"({"vehicle": {"mass": 1e308}})", "vehicle.mass: must be in [0.001, 10000] (got 1e+308)"},
    {"absurd gravity", R"({"vehicle": {"gravity": 1e308}})", "vehicle.gravity: must be in [0, 100] (got 1e+308)"},
    {"absurd inertia", R"({"vehicle": {"inertia": [0.3, 1e300, 0.5]}})", "vehicle.inertia[1]: must be in [1e-07, 1000]"},
    {"absurd speed", R"({"reference": {"speed": 1e200}})", "reference.speed: must be in (0, 100] (got 1e+200)"},
    {"absurd thrust limit", R"({"vehicle": {"thrust_max": 1e300}})", "vehicle.thrust_max: must be in (0, 1e+07]"},
    {"absurd sensor noise", R"({"sensors": {"velocity_sigma": 1e300}})", "sensors.velocity_sigma: must be in [0, 100]"},
    {"zero inertia entry", R"({"vehicle": {"inertia": [0.3, 0.3, 0]}})", "vehicle.inertia[2]: must be in [1e-07, 1000] (got 0)"},
    {"negative gravity", R"({"vehicle": {"gravity": -9.81}})", "vehicle.gravity: must be in [0, 100] (got -9.81)"},
    {"zero speed", R"({"reference": {"speed": 0}})", "reference.speed: must be in (0, 100] (got 0)"},
    {"zero sample time", R"({"sample_time": 0})", "sample_time: must be in (0, 10] (got 0)"},
    {"negative duration", R"({"duration": -1})", "duration: must be > 0"},
    {"too many samples", R"({"sample_time": 0.0001, "duration": 1000})", "duration: must be at most 1e+06 samples"},
    {"horizon below sample time", R"({"sample_time": 0.5, "attitude_mpc": {"horizon": 0.2}})",
     "attitude_mpc.horizon: must be >= sample_time (0.5) (got 0.2)"},
    {"default horizon below a large sample time", R"({"sample_time": 2})", "attitude_mpc.horizon: must be >= sample_time"},
    {"horizon of too many samples", R"({"sample_time": 0.001, "position_mpc": {"horizon": 3}})",
     "position_mpc.horizon: must be at most 1000 samples"},
    {"alpha = 1", R"({"position_mpc": {"alpha": 1}})", "position_mpc.alpha: must be in [0, 1) (got 1)"},
    {"alpha = 1.2", R"({"position_mpc": {"alpha": 1.2}})", "position_mpc.alpha: must be in [0, 1) (got 1.2)"},
    {"negative attitude alpha", R"({"attitude_mpc": {"alpha": -0.1}})", "attitude_mpc.alpha: must be in [0, 1)"},
    {"u_min > u_max", R"({"position_mpc": {"u_min": [-6, 7, -6]}})", "position_mpc.u_min: must not exceed u_max (component 1: 7 > 6)"},
    {"gamma_min > gamma_max", R"({"attitude_mpc": {"gamma_min": [-2, -2, 1], "gamma_max": [2, 2, 0.5]}})",
     "attitude_mpc.gamma_min: must not exceed gamma_max"},
    {"negative Q entry", R"({"position_mpc": {"Q": [2, 2, 2, -5, 5, 5]}})", "position_mpc.Q[3]: must be >= 0 (got -5)"},
    {"Q of 3 entries for 6", R"({"position_mpc": {"Q": [2, 2, 2]}})", "position_mpc.Q: expected an array of 6 numbers"},
    {"zero S entry", R"({"attitude_mpc": {"S": [0, 1, 1]}})", "attitude_mpc.S[0]: must be > 0"},
    {"zero k1", R"({"position_mpc": {"k1": 0}})", "position_mpc.k1: must be > 0"},
    {"zero lambda", R"({"attitude_mpc": {"lambda": 0}})", "attitude_mpc.lambda: must be > 0"},
    {"negative K", R"({"obstacles": [{"penalty": {"K": -15}}]})", "obstacles[0].penalty.K: must be >= 0"},
    {"negative obstacle Q", R"({"obstacles": [{"penalty": {"Q": [1, -1, 0]}}]})", "obstacles[0].penalty.Q[1]: must be >= 0"},
    {"all-zero P", R"({"obstacles": [{"constraint": {"P": [0, 0, 0]}}]})", "obstacles[0].constraint.P: needs an entry > 0"},
    {"zero epsilon", R"({"position_mpc": {"epsilon": 0}})", "position_mpc.epsilon: must be > 0"},
    {"negative safety margin", R"({"position_mpc": {"safety_margin": -0.01}})", "position_mpc.safety_margin: must be in [0, 1e+06] (got -0.01)"},
    {"unknown contraction state", R"({"position_mpc": {"contraction_state": "both"}})", "position_mpc.contraction_state"},
    {"zero detection range", R"({"detection_range": 0})", "detection_range: must be > 0 (got 0)"},
    {"enormous waypoint coordinate", R"({"reference": {"waypoints": [[0, 0, 2], [2e6, 0, 2]]}})",
     "reference.waypoints[1][0]: must be in [-1e+06, 1e+06] (got 2e+06)"},
    {"enormous obstacle centre", R"({"obstacles": [{"center": [0, 0, -1e7]}]})", "obstacles[0].center[2]: must be in"},
    {"1e400 radius", R"({"obstacles": [{"radius": 1e400}]})", R"(obstacles[0].radius: JSON syntax error at line 1, column 27 (offset 26): illegal number "1e400")"},
    {"-1e400 mass", R"({"vehicle": {"mass": -1e400}})", "vehicle.mass: JSON syntax error"},
    {"1e400 in a waypoint", "{\"reference\": {\"waypoints\": [[0, 0, 2],\n  [1, 1e400, 2]]}}",
     "reference.waypoints[1][1]: JSON syntax error at line 2"},
    // names
    {"unknown shape", R"({"obstacles": [{"shape": "cube"}]})",
     R"(obstacles[0].shape: unknown shape "cube" (expected "sphere", "cylinder", "box" or "prism"))"},
    // the mission world's shapes
    {"box size zero", R"({"obstacles": [{"shape": "box", "size": [1, 0, 1]}]})", "obstacles[0].size[1]: must be in (0, 1e+06] (got 0)"},
    {"box size on a string", R"({"obstacles": [{"shape": "box", "size": "big"}]})",
     "obstacles[0].size: expected an array of 3 numbers"},
    {"prism without vertices", R"({"obstacles": [{"shape": "prism"}]})",
     "obstacles[0].vertices: need at least 3 vertices (got 0)"},
    {"prism vertex of 3 numbers", R"({"obstacles": [{"shape": "prism", "vertices": [[0, 0], [1, 0, 0], [1, 1]]}]})",
     "obstacles[0].vertices[1]: expected an array of 2 numbers"},
    {"self-crossing prism", R"({"obstacles": [{"shape": "prism", "vertices": [[0, 0], [2, 2], [2, 0], [0, 2]]}]})",
     "obstacles[0].vertices: edges 0 and 2 cross"},
    {"self-crossing fence", R"({"boundaries": [{"vertices": [[0, 0], [2, 2], [2, 0], [0, 2]]}]})",
     "boundaries[0].vertices: edges 0 and 2 cross"},
    {"prism top below bottom", R"({"obstacles": [{"shape": "prism", "vertices": [[0, 0], [1, 0], [1, 1]], "bottom": 5, "top": 2}]})",
     "obstacles[0].top: must be above bottom (5 >= 2)"},
    {"cylinder top null", R"({"obstacles": [{"shape": "cylinder", "top": null}]})", "obstacles[0].top: expected a number"},
    {"ceiling under the ground", R"({"environment": {"ground": 10, "ceiling": 5}})",
     "environment.ceiling: must be above ground (10 >= 5)"},
    {"ground a string", R"({"environment": {"ground": "sea"}})", R"(environment.ground: expected a number or null (got the string "sea"))"},
    // the uncertain world
    {"negative drag", R"({"vehicle": {"drag": [0.3, -0.3, 0.5]}})", "vehicle.drag[1]: must be in [0, 100] (got -0.3)"},
    {"zero thrust limit", R"({"vehicle": {"thrust_max": 0}})", "vehicle.thrust_max: must be in (0, 1e+07] (got 0)"},
    {"negative torque limit", R"({"vehicle": {"torque_max": [2, 2, -1]}})", "vehicle.torque_max[2]: must be in (0, 1e+06] (got -1)"},
    {"negative position sigma", R"({"sensors": {"position_sigma": -0.02}})", "sensors.position_sigma: must be in [0, 100] (got -0.02)"},
    {"negative rate sigma", R"({"sensors": {"rate_sigma": -1}})", "sensors.rate_sigma: must be in [0, 100] (got -1)"},
    {"negative turbulence sigma", R"({"environment": {"wind": {"turbulence": "explicit", "sigma": [1, -1, 1]}}})",
     "environment.wind.sigma[1]: must be in [0, 100] (got -1)"},
    {"unknown turbulence level", R"({"environment": {"wind": {"turbulence": "stormy"}}})",
     R"(environment.wind.turbulence: unknown turbulence level "stormy" (expected "none", "light", "moderate", "severe" or "explicit"))"},
    {"negative gust duration", R"({"environment": {"wind": {"gusts": [{"start": 6, "duration": -2, "amplitude": [0, 3, 0]}]}}})",
     "environment.wind.gusts[0].duration: must be > 0 (got -2)"},
    {"gust amplitude of 2 numbers", R"({"environment": {"wind": {"gusts": [{"amplitude": [0, 3]}]}}})",
     "environment.wind.gusts[0].amplitude: expected an array of 3 numbers"},
    {"wind mean is a number", R"({"environment": {"wind": {"mean": 2}}})", "environment.wind.mean: expected an array of 3 numbers (got 2)"},
    {"fractional seed", R"({"environment": {"seed": 1.5}})", "environment.seed: must be an integer"},
    {"negative seed", R"({"environment": {"seed": -1}})", "environment.seed: must be in [0, 9007199254740992] (got -1)"},
    {"velocity of 2 numbers", R"({"obstacles": [{"velocity": [0, 0.3]}]})",
     "obstacles[0].velocity: expected an array of 3 numbers (got an array of 2)"},
    {"velocity is a string", R"({"obstacles": [{"velocity": "fast"}]})", "obstacles[0].velocity: expected an array of 3 numbers"},
    {"unknown obstacle motion", R"({"position_mpc": {"obstacle_motion": "guessed"}})",
     R"(position_mpc.obstacle_motion: unknown obstacle motion "guessed" (expected "predicted" or "static"))"},
    {"model error of plus 100 %", R"({"model_error": {"mass": 1}})", "model_error.mass: must be in (-1, 1) (got 1)"},
    {"model error of minus 100 %", R"({"model_error": {"sign": "fixed", "inertia": [0, -1, 0]}})",
     "model_error.inertia[1]: must be in (-1, 1) (got -1)"},
    {"unknown model error sign", R"({"model_error": {"sign": "both"}})", "model_error.sign: unknown sign"},
    {"unknown avoidance mode", R"({"avoidance": "walls"})",
     R"(avoidance: unknown avoidance mode "walls" (expected "none", "penalty" or "constraints"))"},
    // the reference
    {"empty reference", R"({"reference": {"waypoints": []}})", "reference.waypoints: need at least 2 waypoints (got 0)"},
    {"one-point reference", R"({"reference": {"waypoints": [[0, 0, 2]]}})", "reference.waypoints: need at least 2 waypoints (got 1)"},
    {"repeated waypoints", R"({"reference": {"waypoints": [[0, 0, 2], [1, 1, 2], [1, 1, 2], [3, 3, 2]]}})",
     "reference.waypoints[2]: repeats waypoints[1] (zero-length segment)"},
    // header
    {"version 2", R"({"format": "mpc-planner-scenario", "version": 2, "new_thing": {}})",
     "version: 2 is newer than this program supports (1)"},
    {"version 0", R"({"version": 0})", "version: expected 1 (got 0)"},
    {"version 1.5", R"({"version": 1.5})", "version: expected an integer (got 1.5)"},
    {"version as a string", R"({"version": "1"})", "version: expected an integer"},
    {"wrong format", R"({"format": "something-else"})", R"(format: expected "mpc-planner-scenario")"},
    // the flight settings
    {"duration is a word", R"({"duration": "soon"})", R"(duration: expected a number or "auto" (got the string "soon"))"},
    {"duration is zero", R"({"duration": 0})", R"(duration: must be > 0 (got 0) or "auto")"},
    {"duration is negative", R"({"duration": -3})", R"(duration: must be > 0 (got -3) or "auto")"},
    {"auto duration too long", R"({"sample_time": 0.001, "reference": {"speed": 1e-6}})",
     R"(duration: must be at most 1e+06 samples (got)"},
    {"unknown profile", R"({"reference": {"profile": "wobbly"}})",
     R"(reference.profile: unknown reference profile "wobbly" (expected "smooth" or "constant"))"},
    {"zero acceleration", R"({"reference": {"acceleration": 0}})", "reference.acceleration: must be in (0, 1000] (got 0)"},
    {"unknown start", R"({"reference": {"start": "running"}})",
     R"(reference.start: unknown start state "running" (expected "auto", "rest" or "moving"))"},
    {"unknown lag model", R"({"position_mpc": {"lag_model": "guess"}})",
     R"(position_mpc.lag_model: unknown lag model "guess" (expected "none", "held", "decaying" or "filtered"))"},
    // the estimator, its sensors and the chance margins
    {"negative accelerometer sigma", R"({"sensors": {"accel_sigma": -0.1}})", "sensors.accel_sigma: must be in [0, 100] (got -0.1)"},
    {"negative fix rate", R"({"sensors": {"fix_rate": -5}})", "sensors.fix_rate: must be >= 0 (got -5)"},
    {"unknown sensor preset", R"({"sensors": {"preset": "rtk2"}})",
     R"(sensors.preset: unknown sensor preset "rtk2" (expected "custom", "ideal", "rtk" or "gnss"))"},
    {"unknown estimator kind", R"({"estimator": {"kind": "ekf"}})",
     R"(estimator.kind: unknown estimator kind "ekf" (expected "kalman" or "none"))"},
    {"disturbance as a string", R"({"estimator": {"disturbance": "true"}})",
     R"(estimator.disturbance: expected true or false (got the string "true"))"},
    {"zero noise scale", R"({"estimator": {"noise_scale": 0}})", "estimator.noise_scale: must be > 0 (got 0)"},
    {"negative noise scale", R"({"estimator": {"noise_scale": -1}})", "estimator.noise_scale: must be > 0 (got -1)"},
    {"negative fix delay", R"({"sensors": {"fix_delay": -0.1}})", "sensors.fix_delay: must be in [0, 1] (got -0.1)"},
    {"fix delay over a second", R"({"sensors": {"fix_delay": 2}})", "sensors.fix_delay: must be in [0, 1] (got 2)"},
    {"fix delay of too many samples",
     R"({"sample_time": 0.0005, "position_mpc": {"horizon": 0.5}, "attitude_mpc": {"horizon": 0.5}, "sensors": {"fix_delay": 1}})",
     "sensors.fix_delay: must be at most 1000 samples (got 1 s at sample_time"},
    {"delay compensation as a string", R"({"estimator": {"delay_compensation": "yes"}})",
     R"(estimator.delay_compensation: expected true or false (got the string "yes"))"},
    {"risk of one", R"({"position_mpc": {"collision_risk": 1}})", "position_mpc.collision_risk: must be in (0, 1) (got 1)"},
    {"risk of zero", R"({"position_mpc": {"collision_risk": 0}})", "position_mpc.collision_risk: must be in (0, 1) (got 0)"},
    // syntax and encoding
    {"truncated", "{\"reference\": {\"waypoints\": [[0, 0, 2], [8, 8", "reference.waypoints[1][1]: JSON syntax error"},
    {"truncated after a key", R"({"vehicle": {"mass")", "vehicle.mass: JSON syntax error"},
    {"missing comma", "{\"vehicle\": {\"mass\": 8\n \"gravity\": 9.81}}", "vehicle.mass: JSON syntax error at line 2"},
    {"non-UTF-8 in a string", "{\"obstacles\": [{\"shape\": \"sph\xff\xfere\"}]}", "obstacles[0].shape: JSON syntax error"},
    {"non-UTF-8 is reported as such", "{\"obstacles\": [{\"shape\": \"sph\xff\xfere\"}]}", "UTF8"},
    {"NaN literal", R"({"vehicle": {"gravity": NaN}})", R"(vehicle.gravity: JSON syntax error at line 1, column 25 (offset 24): illegal number "NaN")"},
    {"empty text", "", "empty document"},
    {"only whitespace", " \n\t ", "empty document"},
};

std::string caseName(const testing::TestParamInfo<BadCase>& param) {
  std::string name;
  for (const char* c = param.param.what; *c; ++c) name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Table, BadScenario, testing::ValuesIn(kBadCases), caseName);

TEST(ScenarioValidation, PaperScenarioAndDefaultsAreValid) {
  EXPECT_EQ(validateScenario(paperScenario()), "");
  EXPECT_EQ(validateScenario(Scenario{}), "");
}

TEST(ScenarioValidation, NamesTheFieldOfAnInMemoryScenario) {
  Scenario s = paperScenario();
  s.obstacles[1].radius = -0.5;
  EXPECT_EQ(validateScenario(s), "obstacles[1].radius: must be in [0.05, 1e+05] (got -0.5)");

  s = paperScenario();
  s.vehicle.mass = std::nan("");
  EXPECT_EQ(validateScenario(s), "vehicle.mass: must be a finite number (got nan)");

  s = paperScenario();
  s.positionMpc.uMax.z() = kInf;
  EXPECT_EQ(validateScenario(s), "position_mpc.u_max[2]: must be a finite number (got inf)");

  s = paperScenario();
  s.reference.waypoints = {Vec3(0, 0, 2)};
  EXPECT_EQ(validateScenario(s), "reference.waypoints: need at least 2 waypoints (got 1)");

  s = paperScenario();
  s.detectionRange = -kInf;
  EXPECT_EQ(validateScenario(s), "detection_range: must be a finite number (got -inf)");

  s = paperScenario();
  s.sampleTime = 0.5;  // longer than nothing but the attitude horizon of 1 s: still valid
  EXPECT_EQ(validateScenario(s), "");
  s.sampleTime = 1.5;
  EXPECT_EQ(validateScenario(s), "attitude_mpc.horizon: must be >= sample_time (1.5) (got 1)");
}

TEST(ScenarioValidation, LoaderAppliesTheSameRules) {
  // Whatever validateScenario refuses, a file carrying it is refused with the same message.
  Scenario s = paperScenario();
  s.positionMpc.alpha = 1.0;
  const std::string expected = validateScenario(s);
  ASSERT_EQ(expected, "position_mpc.alpha: must be in [0, 1) (got 1)");
  EXPECT_EQ(parseScenarioJson(scenarioToJson(s)).error, expected);
}

TEST(ScenarioValidation, NonFiniteValuesWriteNullSoTheLoaderNamesThem) {
  Scenario s = paperScenario();
  s.obstacles[0].radius = std::nan("");
  EXPECT_EQ(parseScenarioJson(scenarioToJson(s)).error, "obstacles[0].radius: expected a number (got null)");
}

class ScenarioFiles : public testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(dir_.isValid()); }
  std::string path(const std::string& name) const { return dir_.filePath(QString::fromStdString(name)).toStdString(); }
  QTemporaryDir dir_;
};

std::string readAll(const std::string& path) {
  QFile file(QString::fromStdString(path));
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path;
  return file.readAll().toStdString();
}

TEST_F(ScenarioFiles, SaveAndLoadRoundTrip) {
  const Scenario s = awkwardScenario();
  std::string error;
  ASSERT_TRUE(saveScenarioFile(s, path("a.json"), &error)) << error;
  const ScenarioLoadResult loaded = loadScenarioFile(path("a.json"));
  ASSERT_TRUE(loaded.ok) << loaded.error;
  EXPECT_TRUE(loaded.warnings.empty());
  expectSameScenario(loaded.scenario, s);
  EXPECT_EQ(readAll(path("a.json")), scenarioToJson(s));

  ASSERT_TRUE(saveScenarioFile(paperScenario(), path("a.json"), &error)) << error;  // overwrites
  expectSameScenario(loadScenarioFile(path("a.json")).scenario, paperScenario());
  EXPECT_EQ(QDir(dir_.path()).entryList(QDir::Files), QStringList{"a.json"});  // no temporary left
}

TEST_F(ScenarioFiles, SaveToAMissingDirectoryFailsAndLeavesNoFile) {
  const std::string target = path("missing/a.json");
  std::string error;
  EXPECT_FALSE(saveScenarioFile(paperScenario(), target, &error));
  EXPECT_NE(error.find(target), std::string::npos) << error;
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
  EXPECT_FALSE(QFile::exists(QString::fromStdString(target)));
  EXPECT_FALSE(saveScenarioFile(paperScenario(), target, nullptr));
}

TEST_F(ScenarioFiles, InvalidScenarioIsNotSavedAndTheOldFileSurvives) {
  std::string error;
  ASSERT_TRUE(saveScenarioFile(paperScenario(), path("a.json"), &error)) << error;
  const std::string before = readAll(path("a.json"));
  Scenario bad = paperScenario();
  bad.reference.speed = 0;
  EXPECT_FALSE(saveScenarioFile(bad, path("a.json"), &error));
  EXPECT_NE(error.find("reference.speed: must be in (0, 100] (got 0)"), std::string::npos) << error;
  EXPECT_EQ(readAll(path("a.json")), before);
  EXPECT_FALSE(saveScenarioFile(bad, path("b.json"), &error));
  EXPECT_FALSE(QFile::exists(QString::fromStdString(path("b.json"))));
}

TEST_F(ScenarioFiles, UnreadableFilesNameThePath) {
  const ScenarioLoadResult missing = loadScenarioFile(path("nope.json"));
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.error.find(path("nope.json")), std::string::npos) << missing.error;
  EXPECT_NE(missing.error.find("No such file or directory"), std::string::npos) << missing.error;

  const ScenarioLoadResult directory = loadScenarioFile(dir_.path().toStdString());
  EXPECT_FALSE(directory.ok);
  EXPECT_NE(directory.error.find("it is a folder, not a file"), std::string::npos) << directory.error;
}

TEST_F(ScenarioFiles, FilesOver16MiBAreRefusedBeforeParsing) {
  QFile file(QString::fromStdString(path("big.json")));
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  // Valid JSON padded with whitespace: only the size can make it fail.
  const QByteArray padding(16 * 1024 * 1024 - 1, ' ');
  file.write("{}");
  file.write(padding);
  file.close();
  const ScenarioLoadResult r = loadScenarioFile(path("big.json"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("file is too large"), std::string::npos) << r.error;

  ASSERT_TRUE(file.resize(16 * 1024 * 1024));  // exactly the limit is still accepted
  EXPECT_TRUE(loadScenarioFile(path("big.json")).ok);
}

TEST(ScenarioFixtures, LoadThroughTheFileReader) {
  struct Expectation {
    const char* file;
    const char* error;  // substring; nullptr when it must load
  };
  for (const Expectation& e : {Expectation{"only-obstacles.json", nullptr},
                               Expectation{"bad-truncated.json", "obstacles[1].center"},
                               Expectation{"bad-non-utf8.json", "obstacles[0].shape: JSON syntax error"},
                               Expectation{"bad-huge-number.json", "obstacles[0].radius: JSON syntax error"},
                               Expectation{"bad-version-2.json", "version: 2 is newer than this program supports (1)"}}) {
    const ScenarioLoadResult r = loadScenarioFile(fixture(e.file));
    if (e.error == nullptr) {
      EXPECT_TRUE(r.ok) << e.file << ": " << r.error;
    } else {
      EXPECT_FALSE(r.ok) << e.file;
      EXPECT_NE(r.error.find(e.error), std::string::npos) << e.file << ": " << r.error;
    }
  }
}

TEST(ScenarioFixtures, UnknownKeysFixtureWarnsOnly) {
  const ScenarioLoadResult r = loadScenarioFile(fixture("unknown-keys.json"));
  ASSERT_TRUE(r.ok) << r.error;
  const std::vector<std::string> expected = {R"(unknown key "color" in obstacles[0])",
                                             R"(unknown key "comment" at the top level)"};
  EXPECT_EQ(r.warnings, expected);
}

TEST(ScenarioResources, EveryShippedScenarioLoadsCleanly) {
  const QStringList files =
      QDir(QString::fromStdString(resource(""))).entryList({"*.json"}, QDir::Files, QDir::Name);
  EXPECT_GE(files.size(), 6);
  for (const QString& name : files) {
    const ScenarioLoadResult r = loadScenarioFile(resource(name.toStdString()));
    EXPECT_TRUE(r.ok) << name.toStdString() << ": " << r.error;
    EXPECT_TRUE(r.warnings.empty()) << name.toStdString() << ": " << r.warnings.front();
  }
}

TEST(ScenarioResources, PaperFilesAreThePapersScenario) {
  Scenario expected = paperScenario();
  expected.avoidance = AvoidanceMode::Constraints;
  expectSameScenario(loadScenarioFile(resource("paper-constraints.json")).scenario, expected);
  expected.avoidance = AvoidanceMode::Penalty;
  expectSameScenario(loadScenarioFile(resource("paper-penalty.json")).scenario, expected);

  expected.obstacles.resize(1);
  expectSameScenario(loadScenarioFile(resource("sphere-only-penalty.json")).scenario, expected);
  expected.avoidance = AvoidanceMode::Constraints;
  expectSameScenario(loadScenarioFile(resource("sphere-only-constraints.json")).scenario, expected);
}

TEST(ScenarioResources, PaperFilesSpellOutEveryKey) {
  for (const char* name : {"paper-constraints.json", "paper-penalty.json", "sphere-only-constraints.json",
                           "sphere-only-penalty.json"}) {
    const std::string text = readAll(resource(name));
    EXPECT_EQ(text, scenarioToJson(parseScenarioJson(text).scenario)) << name;
  }
}

}  // namespace
}  // namespace mpc

// Simulation::applyScenario: the one path from an edited scenario to a running simulation. It
// must decide live or restart from the settings description and, either way, fly as the new
// settings say: from the next period with the run's history and warm starts (live), or as a fresh
// simulation (restart).
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <functional>
#include <cmath>

#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

using Outcome = mpc::ApplyResult::Outcome;

// A non-finite state cannot come from a legal file (the settings' ranges): the test puts one in.
namespace mpc {
struct SimulationFaultInjection {
  static VehicleState& state(Simulation& s) { return s.state_; }
};
}  // namespace mpc

using namespace mpc;

namespace {

Scenario shortPaperScenario() {
  Scenario s = paperScenario();
  s.duration = 4.0;
  return s;
}

void expectSameRecords(const std::vector<SampleRecord>& a, const std::vector<SampleRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t) << i;
    EXPECT_EQ(a[i].state.position, b[i].state.position) << "sample " << i;
    EXPECT_EQ(a[i].u, b[i].u) << "sample " << i;
    EXPECT_EQ(a[i].torque, b[i].torque) << "sample " << i;
  }
}

}  // namespace

// A live change, made before the first step, flies as a simulation built with the new settings:
// the controllers take every changed value, not part of them.
TEST(ApplyScenario, LiveChangeAppliesEveryValueAsAFreshSimulationWould) {
  Scenario next = shortPaperScenario();
  next.positionMpc.k1 = 4.0;
  next.positionMpc.Q[0] = 0.0;
  next.attitudeMpc.alpha = 0.2;
  next.attitudeMpc.lambda = 3.0;
  Simulation viaApply(shortPaperScenario()), fresh(next);
  const ApplyResult r = viaApply.applyScenario(next);
  EXPECT_EQ(r.outcome, Outcome::Live) << toString(r.outcome);
  EXPECT_EQ(r.changed, (std::vector<std::string>{"position_mpc.k1", "position_mpc.Q[0]", "attitude_mpc.lambda",
                                                 "attitude_mpc.alpha"}));
  viaApply.runToEnd();
  fresh.runToEnd();
  expectSameRecords(viaApply.records(), fresh.records());
}

// In the middle of a run a live change keeps the time, the records and the warm starts: a change
// undone before the next period leaves the flight exactly as if nothing had happened, and one
// kept changes the flight from the next period on.
TEST(ApplyScenario, LiveChangeKeepsTheRunAndActsFromTheNextPeriod) {
  Simulation changed(shortPaperScenario()), undone(shortPaperScenario()), untouched(shortPaperScenario());
  for (int i = 0; i < 10; ++i) {
    changed.step();
    undone.step();
    untouched.step();
  }
  Scenario next = changed.scenario();
  next.positionMpc.k1 = 4.0;
  next.attitudeMpc.alpha = 0.2;
  EXPECT_EQ(changed.applyScenario(next).outcome, Outcome::Live);
  EXPECT_DOUBLE_EQ(changed.time(), 1.0);
  EXPECT_EQ(changed.records().size(), 10u);
  EXPECT_EQ(changed.scenario().positionMpc.k1, 4.0);
  EXPECT_EQ(undone.applyScenario(next).outcome, Outcome::Live);
  EXPECT_EQ(undone.applyScenario(shortPaperScenario()).outcome, Outcome::Live);
  changed.runToEnd();
  undone.runToEnd();
  untouched.runToEnd();
  expectSameRecords(undone.records(), untouched.records());
  ASSERT_EQ(changed.records().size(), untouched.records().size());
  for (size_t i = 0; i < 10; ++i) EXPECT_EQ(changed.records()[i].u, untouched.records()[i].u) << i;
  EXPECT_NE(changed.records()[10].u, untouched.records()[10].u);
}

TEST(ApplyScenario, StructureChangeRestartsAsAFreshSimulation) {
  for (const char* what : {"sample_time", "position_mpc.horizon", "attitude_mpc.horizon", "vehicle.mass"}) {
    Simulation sim(shortPaperScenario());
    for (int i = 0; i < 5; ++i) sim.step();
    Scenario next = sim.scenario();
    std::string error;
    const double value = std::string(what) == "sample_time" ? 0.05 : std::string(what) == "vehicle.mass" ? 9.0 : 0.5;
    ASSERT_TRUE(setSetting(&next, what, value, &error)) << error;
    next.positionMpc.k1 = 3.0;  // a live change in the same edit goes along
    const ApplyResult r = sim.applyScenario(next);
    EXPECT_EQ(r.outcome, Outcome::Restarted) << what;
    EXPECT_EQ(sim.time(), 0.0) << what;
    EXPECT_TRUE(sim.records().empty()) << what;
    EXPECT_EQ(scenarioToJson(sim.scenario()), scenarioToJson(next)) << what;
    Simulation fresh(next);
    for (int i = 0; i < 8; ++i) {
      sim.step();
      fresh.step();
    }
    expectSameRecords(sim.records(), fresh.records());
  }
}

TEST(ApplyScenario, TheDescriptionsFlagDecidesForEverySetting) {
  const Scenario base = shortPaperScenario();
  for (const SettingRef& ref : concreteSettings(base)) {
    const Setting& s = *ref.setting;
    if (s.kind != SettingKind::Number) continue;
    const std::string path = settingPath(ref);
    Scenario next = base;
    const double old = settingValue(base, ref);
    // A small legal change: towards the middle of the display span.
    const double value = old + 0.25 * (0.5 * (s.displayMin + s.displayMax) - old);
    setSettingValue(next, ref, std::isfinite(value) && value != old ? value : s.displayMax);
    if (!validateScenario(next).empty()) continue;  // e.g. a bound crossing its partner
    Simulation sim(base);
    sim.step();
    const ApplyResult r = sim.applyScenario(next);
    const Outcome expected = s.apply == SettingApply::Restart ? Outcome::Restarted : Outcome::Live;
    EXPECT_EQ(r.outcome, expected) << path << ": " << toString(r.outcome);
    EXPECT_EQ(r.changed, std::vector<std::string>{path});
    EXPECT_EQ(settingValue(sim.scenario(), ref), settingValue(next, ref)) << path;
  }
}

TEST(ApplyScenario, UnchangedAndRefusedScenariosChangeNothing) {
  Simulation sim(shortPaperScenario());
  for (int i = 0; i < 3; ++i) sim.step();
  ApplyResult r = sim.applyScenario(sim.scenario());
  EXPECT_EQ(r.outcome, Outcome::Unchanged);
  EXPECT_TRUE(r.changed.empty());
  Scenario bad = sim.scenario();
  bad.positionMpc.alpha = 1.0;
  bad.sampleTime = 0.05;  // would restart, if it were legal
  r = sim.applyScenario(bad);
  EXPECT_EQ(r.outcome, Outcome::Refused);
  EXPECT_EQ(r.error, "position_mpc.alpha: must be in [0, 1) (got 1)");
  EXPECT_EQ(sim.records().size(), 3u);
  EXPECT_EQ(sim.scenario().positionMpc.alpha, 0.5);
  EXPECT_EQ(sim.scenario().sampleTime, 0.1);
}

TEST(ApplyScenario, ObstaclesThatDidNotMoveStayDetected) {
  Scenario s = paperScenario();
  s.detectionRange = 2.5;
  Simulation sim(s);
  while (!(sim.detected()[0] && sim.detected()[1]) && !sim.finished()) sim.step();
  ASSERT_TRUE(sim.detected()[0] && sim.detected()[1]);
  Scenario next = sim.scenario();
  next.obstacles[1].center.x() += 1.0;
  next.obstacles[0].penaltyK = 20.0;  // a weight is not a move
  const ApplyResult r = sim.applyScenario(next);
  EXPECT_EQ(r.outcome, Outcome::Live);
  EXPECT_TRUE(sim.detected()[0]);
  EXPECT_FALSE(sim.detected()[1]);
  next.obstacles.pop_back();
  EXPECT_EQ(sim.applyScenario(next).outcome, Outcome::Live);
  EXPECT_EQ(sim.detected().size(), 1u);
}

// An imported mission's holds are not settings of the description, yet they must reach the run.
TEST(ApplyScenario, MissionHoldsApplyLive) {
  Simulation sim(shortPaperScenario());
  sim.step();
  Scenario next = sim.scenario();
  next.reference.holdTimes = {0.0, 2.0};
  const ApplyResult r = sim.applyScenario(next);
  EXPECT_EQ(r.outcome, Outcome::Live);
  EXPECT_EQ(r.changed, std::vector<std::string>{"reference.hold_times"});
  EXPECT_EQ(sim.scenario().reference.holdTimes, next.reference.holdTimes);
  EXPECT_EQ(sim.records().size(), 1u);
}

namespace {

// Calls `visit` with the whole document once per number in it, that number changed (the first of
// a few candidate values `visit` accepts); `path` names the number as the file spells it.
using Visit = std::function<bool(const QJsonValue& document, const std::string& path)>;
void forEachNumberChanged(const QJsonValue& value, const std::string& path, const Visit& visit) {
  if (value.isDouble()) {
    const double v = value.toDouble();
    for (const double candidate : {1.1 * v + 0.01, 0.9 * v - 0.01, v + 1.0, v - 1.0})
      if (visit(QJsonValue(candidate), path)) return;
  } else if (value.isObject()) {
    const QJsonObject object = value.toObject();
    for (auto it = object.begin(); it != object.end(); ++it) {
      const QString key = it.key();
      forEachNumberChanged(it.value(), path + (path.empty() ? "" : ".") + key.toStdString(),
                           [&](const QJsonValue& changed, const std::string& p) {
                             QJsonObject copy = object;
                             copy[key] = changed;
                             return visit(copy, p);
                           });
    }
  } else if (value.isArray()) {
    const QJsonArray array = value.toArray();
    for (qsizetype i = 0; i < array.size(); ++i)
      forEachNumberChanged(array[i], path + "[" + std::to_string(i) + "]", [&](const QJsonValue& changed, const std::string& p) {
        QJsonArray copy = array;
        copy[i] = changed;
        return visit(copy, p);
      });
  }
}

}  // namespace

// No change of the scenario file goes unseen: every number the file holds (settings of the
// description and an imported mission's data alike), changed to a legal value, is a change the
// run applies, live or by restarting.
TEST(ApplyScenario, EveryNumberOfTheFileIsAChangeTheRunSees) {
  Scenario rich = shortPaperScenario();
  rich.geoOrigin = GeoPoint{47.3977, 8.5456, 488.0};
  rich.boundaries = {Boundary{{Eigen::Vector2d(-1, -1), Eigen::Vector2d(12, -1), Eigen::Vector2d(12, 12)}}};
  rich.reference.holdTimes.assign(rich.reference.waypoints.size(), 0.5);
  rich.reference.segmentSpeeds.assign(rich.reference.waypoints.size() - 1, 0.4);
  rich.environment.wind.gusts = {Gust{1.0, 2.0, Vec3(0.5, 0.2, 0.1)}};
  const ScenarioLoadResult base = parseScenarioJson(scenarioToJson(rich));
  ASSERT_TRUE(base.ok) << base.error;
  const QJsonObject file = QJsonDocument::fromJson(QByteArray::fromStdString(scenarioToJson(base.scenario))).object();
  std::vector<std::string> seen;
  forEachNumberChanged(file, "", [&](const QJsonValue& document, const std::string& path) {
    const ScenarioLoadResult next = parseScenarioJson(QJsonDocument(document.toObject()).toJson().toStdString());
    if (!next.ok) return false;  // not a legal value: the next candidate
    Simulation sim(base.scenario);
    sim.step();
    const ApplyResult r = sim.applyScenario(next.scenario);
    EXPECT_NE(r.outcome, Outcome::Unchanged) << path;
    EXPECT_NE(r.outcome, Outcome::Refused) << path << ": " << r.error;
    seen.push_back(path);
    return true;
  });
  EXPECT_GT(seen.size(), 80u);
  for (const char* path : {"geo_origin[0]", "geo_origin[2]", "boundaries[0].vertices[2][1]",
                           "reference.hold_times[1]", "reference.segment_speeds[0]", "environment.wind.gusts[0].start"})
    EXPECT_NE(std::find(seen.begin(), seen.end(), path), seen.end()) << path << " was not changed";
}

// Whatever still turns non-finite (the ranges keep a file from asking for it) ends the run as a
// failure naming its cause, never as a flight with "collision: no".
TEST(NonFiniteRun, AnInjectedNaNEndsTheRunAsAFailureWithItsCause) {
  const Scenario scenario = shortPaperScenario();
  Simulation simulation(scenario);
  for (int i = 0; i < 10; ++i) simulation.step();
  SimulationFaultInjection::state(simulation).velocity.x() = std::nan("");
  simulation.runToEnd();  // flew to its end in NaN before
  EXPECT_LE(simulation.records().size(), 12u);
  const RunSummary summary = summarizeRun(scenario, simulation.records(), 1.0);
  EXPECT_NE(summary.failure.find("velocity became non-finite"), std::string::npos) << summary.failure;
  EXPECT_NE(summary.failure.find("t = 1 s"), std::string::npos) << summary.failure;
  const std::string text = formatSummary(scenario, summary);
  EXPECT_NE(text.find("FAILED"), std::string::npos) << text;
  EXPECT_EQ(text.find("collision: no"), std::string::npos) << text;
  // A sound run has no failure.
  Simulation sound(scenario);
  sound.runToEnd();
  EXPECT_EQ(summarizeRun(scenario, sound.records(), 1.0).failure, "");
}

// Collision and clearance on the continuous path: at a drone's real speeds the control samples
// are metres apart, and an obstacle between two of them must still count.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/io/avoidance_check.hpp"
#include "core/io/scenario_io.hpp"
#include "core/sim/monte_carlo.hpp"
#include "core/sim/run_batch.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

Scenario shipped(const char* file) {
  const ScenarioLoadResult r = loadScenarioFile(std::string(MPC_SOURCE_DIR) + "/resources/scenarios/" + file);
  EXPECT_TRUE(r.ok) << file << ": " << r.error;
  return r.scenario;
}

}  // namespace

TEST(ContinuousPath, ThePoleFlownThroughBetweenTwoSamplesIsACollision) {
  // 12 m/s along x through a vertical pole of radius 0.1 m on the line, no avoidance: the samples
  // are 1.2 m apart and none of them is inside the pole.
  Scenario s = shipped("fast-pole-12ms.json");
  s.avoidance = AvoidanceMode::None;
  Simulation sim(s);
  sim.runToEnd();
  double sampledLeast = std::numeric_limits<double>::infinity();
  int enteringPeriods = 0;
  for (const SampleRecord& r : sim.records()) {
    sampledLeast = std::min(sampledLeast, s.obstacles[0].signedDistance(r.state.position));
    if (r.minClearance < 0.0) ++enteringPeriods;  // the run CSV's min_clearance
  }
  EXPECT_GT(sampledLeast, 0.05);  // the samples alone see no collision
  EXPECT_EQ(enteringPeriods, 1);  // one period, one pass through
  const RunSummary summary = summarizeRun(s, sim.records(), sim.wallSeconds());
  EXPECT_TRUE(summary.collision);
  EXPECT_LT(summary.minClearancePerObstacle[0], -0.09);  // through the axis, within its 3.5 cm error
  // A Monte Carlo study counts it too (the ideal world: every realisation the same flight).
  std::vector<RunRequest> requests;
  for (const StudyRun& run : monteCarloRuns({{{}, s}}, 2, 1)) requests.push_back(run.request);
  std::vector<RunSummary> summaries;
  for (const FinishedRun& run : runBatch(requests, 2, nullptr, false)) summaries.push_back(run.summary);
  EXPECT_EQ(monteCarloStats(summaries).collision.successes, 2);
}

TEST(ContinuousPath, ARunReadBackWithoutSubstepsFallsBackToTheChordsBetweenSamples) {
  Scenario s = shipped("fast-pole-12ms.json");
  s.avoidance = AvoidanceMode::None;
  Simulation sim(s);
  sim.runToEnd();
  std::vector<SampleRecord> records = sim.records();
  for (SampleRecord& r : records) r.path.clear();
  const RunSummary chords = summarizeRun(s, records, 1.0);
  EXPECT_TRUE(chords.collision);
  EXPECT_NEAR(chords.minClearancePerObstacle[0], summarizeRun(s, sim.records(), 1.0).minClearancePerObstacle[0], 0.01);
}

namespace {

RunSummary flySummary(const Scenario& s, std::vector<SampleRecord>* records = nullptr) {
  Simulation sim(s);
  sim.runToEnd();
  if (records) *records = sim.records();
  return summarizeRun(s, sim.records(), sim.wallSeconds());
}

}  // namespace

TEST(ContinuousPath, ConstraintModePassesThePoleAt12MetresPerSecond) {
  Scenario s = shipped("fast-pole-12ms.json");
  const RunSummary chord = flySummary(s);
  EXPECT_FALSE(chord.collision) << chord.minClearance();
  EXPECT_GE(chord.minClearance(), 0.03);
  EXPECT_TRUE(chord.arrived);
  EXPECT_TRUE(chord.warnings.empty());
  // The paper's constraint at the nodes alone flies through it.
  s.positionMpc.betweenNodes = BetweenNodes::None;
  EXPECT_TRUE(flySummary(s).collision);
}

TEST(ContinuousPath, MissionsAtRealSpeedsFlyClearAndArrive) {
  for (const char* file : {"fast-field-10ms.json", "fast-slalom-5ms.json", "fast-corner-15ms.json"}) {
    Scenario s = shipped(file);
    const RunSummary summary = flySummary(s);
    EXPECT_FALSE(summary.collision) << file << ": " << summary.minClearance();
    EXPECT_GE(summary.minClearance(), 0.03) << file;
    EXPECT_TRUE(summary.arrived) << file;
    EXPECT_LE(summary.finalTrackingError, 0.01) << file;
    EXPECT_TRUE(summary.warnings.empty()) << file;
    // Each file's reference does run into its obstacles: without avoidance they are hit.
    s.avoidance = AvoidanceMode::None;
    EXPECT_TRUE(flySummary(s).collision) << file;
  }
}

TEST(ContinuousPath, PerObstacleClearancesAgreeWithAnIndependentChordCheck) {
  // 10 m/s past five small spheres and poles (radii 0.15-0.35 m); the reference runs through the
  // third. The check below walks the straight chords between consecutive samples in 1 mm steps.
  const Scenario s = shipped("fast-field-10ms.json");
  std::vector<SampleRecord> records;
  const RunSummary summary = flySummary(s, &records);
  EXPECT_FALSE(summary.collision);
  EXPECT_TRUE(summary.arrived);
  ASSERT_EQ(summary.minClearancePerObstacle.size(), 5u);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < records.size(); ++k) {
      const Vec3 a = records[k].state.position, b = records[k + 1].state.position;
      const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.001));
      for (int j = 0; j <= steps; ++j) {
        Vec3 d = a + (b - a) * (static_cast<double>(j) / steps) - o.center;
        if (o.shape == ObstacleShape::Cylinder) d.z() = 0.0;
        least = std::min(least, d.norm() - o.radius);
      }
    }
    EXPECT_NEAR(summary.minClearancePerObstacle[i], least, 0.02) << "obstacle " << i + 1;
  }
}

TEST(ContinuousPath, AReferenceTooFastForTheDetectionRangeIsNamedBeforeItFlies) {
  // 15 m/s at a pole on the line, seen 2 m ahead: swerving 0.135 m takes more than 6 m.
  Scenario s = shipped("fast-pole-12ms.json");
  s.reference.speed = 15.0;
  s.reference.acceleration = 5.0;
  s.reference.waypoints = {Vec3(0, 0, 2), Vec3(90, 0, 2)};
  s.obstacles[0].center = Vec3(45, 0, 2);
  s.detectionRange = 2.0;
  const std::vector<std::string> warnings = avoidanceWarnings(s);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("obstacles[0]: too fast to avoid"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("detection_range 2 m"), std::string::npos) << warnings[0];
  const RunSummary summary = flySummary(s);
  EXPECT_EQ(summary.warnings, warnings);
  EXPECT_NE(formatSummary(s, summary).find("warning: obstacles[0]: too fast to avoid"), std::string::npos);
  // Seen from afar, the same flight is not warned of.
  s.detectionRange = 20.0;
  EXPECT_TRUE(avoidanceWarnings(s).empty());
}

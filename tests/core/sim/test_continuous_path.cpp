// Collision and clearance on the continuous path: at a drone's real speeds the control samples
// are metres apart, and an obstacle between two of them must still count.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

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

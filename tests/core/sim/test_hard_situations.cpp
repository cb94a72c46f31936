// Situations an operator creates by accident; each has a documented outcome (docs/controllers.md,
// "Infeasibility policy"): no NaN, no hang, no silent entry into an obstacle.
#include <gtest/gtest.h>

#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

Scenario emptyPaperScenario(double duration) {
  Scenario s = paperScenario();
  s.obstacles.clear();
  s.duration = duration;
  return s;
}

struct Outcome {
  std::vector<SampleRecord> records;
  RunSummary summary;
  int infeasible = 0;
};

Outcome fly(const Scenario& s) {
  Simulation sim(s);
  sim.runToEnd();
  Outcome out{sim.records(), summarizeRun(s, sim.records(), sim.wallSeconds()), 0};
  for (const SampleRecord& r : out.records) {
    EXPECT_TRUE(r.state.position.allFinite() && r.state.velocity.allFinite() && r.state.attitude.allFinite());
    EXPECT_TRUE(std::isfinite(r.thrust) && r.thrust > 0.0 && r.torque.allFinite());
    // The sample's budget bounds SLSQP at 300 evaluations; the SQP fast path tried before each
    // SLSQP run adds its own, each run capped by its iteration limit. How many a hard sample takes
    // within that depends on rounding (210 to 370 here and in the paper's flight).
    EXPECT_LE(r.positionEvaluations, 600);
    if (r.positionStatus == SolveStatus::Infeasible) ++out.infeasible;
  }
  return out;
}

}  // namespace

TEST(HardSituations, StartInsideASphereLeavesItAndSaysSo) {
  Scenario s = emptyPaperScenario(12);
  s.obstacles = {Obstacle::sphere(Vec3(0, 0, 2), 0.5)};
  const Outcome out = fly(s);
  EXPECT_EQ(out.records.front().positionStatus, SolveStatus::Infeasible);  // reported, best effort
  EXPECT_GT(out.records.back().minClearance, 0.0);                          // and out of it
  EXPECT_LT(out.summary.finalTrackingError, 0.05);
}

TEST(HardSituations, ImpassableWallIsNeverEntered) {
  // An infinite cylinder of 50 m radius across the path, the goal behind it: the vehicle stops at
  // the wall and hovers there instead of letting the reference pull it through.
  Scenario s = emptyPaperScenario(30);
  s.obstacles = {Obstacle::cylinder(Vec3(43.14, 43.14, 2), 50)};
  const Outcome out = fly(s);
  EXPECT_GT(out.summary.minClearancePerObstacle[0], -0.005);
  EXPECT_GT(out.summary.finalTrackingError, 0.2);   // the goal is unreachable
  EXPECT_GT(out.summary.contractionViolations, 0);  // and the contraction was released, visibly
  EXPECT_LT(out.records.back().state.velocity.norm(), 0.2);
}

TEST(HardSituations, ObstacleSwallowingTheReferenceIsNotEnteredFurther) {
  Scenario s = emptyPaperScenario(10);
  s.obstacles = {Obstacle::sphere(Vec3(4, 4, 2), 20)};
  const Outcome out = fly(s);
  EXPECT_EQ(out.infeasible, static_cast<int>(out.records.size()));
  // No deeper than it started (up to the attitude-lag excursion).
  EXPECT_GT(out.summary.minClearancePerObstacle[0], out.records.front().minClearance - 0.05);
}

TEST(HardSituations, ObstacleDroppedNextToTheVehicleOverlappingObstaclesAndFiftyObstacles) {
  Scenario s = emptyPaperScenario(15);
  s.obstacles = {Obstacle::sphere(Vec3(0.3, 0.3, 2), 0.3)};
  EXPECT_FALSE(fly(s).summary.collision);

  s.obstacles = {Obstacle::sphere(Vec3(2, 2, 2), 0.5), Obstacle::sphere(Vec3(2.4, 2.4, 2), 0.5)};
  EXPECT_FALSE(fly(s).summary.collision);

  s.obstacles.clear();
  for (int i = 0; i < 50; ++i) {
    const double a = 0.3 * i;
    s.obstacles.push_back(i % 2 ? Obstacle::sphere(Vec3(1 + a, a - 1.5 + (i % 3), 2 + 0.2 * (i % 4)), 0.2)
                                : Obstacle::cylinder(Vec3(0.5 + a, a + 1.5, 2), 0.2));
  }
  const Outcome many = fly(s);
  EXPECT_FALSE(many.summary.collision);
  EXPECT_EQ(many.records.back().detected, 50);
}

TEST(HardSituations, CylinderOnTheGoalIsApproachedNotEntered) {
  Scenario s = emptyPaperScenario(15);
  s.reference.waypoints = {Vec3(0, 0, 2), Vec3(3, 3, 2)};
  s.obstacles = {Obstacle::cylinder(Vec3(3, 3, 2), 0.5)};
  const Outcome out = fly(s);
  EXPECT_FALSE(out.summary.collision);
  EXPECT_LT(out.summary.finalTrackingError, 0.7);  // parked at the cylinder's surface
}

// The paper's results (section 4, figures 2 and 3) on its scenario, end to end, under the paper's
// literal settings (withPaperSettings: constant-speed reference started on it, eq. 12, no lag
// model). What the defaults fly is in test_flight.cpp.
#include <gtest/gtest.h>

#include <limits>

#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

struct FlownRun {
  Scenario scenario;
  std::vector<SampleRecord> records;
  RunSummary summary;
};

FlownRun fly(Scenario s, AvoidanceMode mode, size_t obstacleCount = 2, const SolverOptions& attitude = {},
             const SolverOptions& position = {}) {
  s.avoidance = mode;
  s.obstacles.resize(std::min(obstacleCount, s.obstacles.size()));
  Simulation sim(s);
  sim.setSolverOptions(position, attitude);
  sim.runToEnd();
  FlownRun run{s, sim.records(), {}};
  run.summary = summarizeRun(s, run.records, sim.wallSeconds());
  return run;
}

// Deviation from the reference line through [0,0,2] along (1,1,0) while the vehicle passes an
// obstacle (its along-track position within a metre of the obstacle's): the largest vertical
// part and the largest horizontal part across the line.
struct Deviation {
  double vertical = 0.0, horizontal = 0.0;
};

Deviation deviationNear(const FlownRun& run, const Obstacle& o) {
  const Vec3 along = Vec3(1, 1, 0).normalized(), across = Vec3(1, -1, 0).normalized();
  const Vec3 origin(0, 0, 2);
  const double obstacleAlong = (o.center - origin).dot(along);
  Deviation d;
  for (const SampleRecord& r : run.records) {
    const Vec3 offset = r.state.position - origin;
    if (std::abs(offset.dot(along) - obstacleAlong) > o.radius + 0.5) continue;
    d.vertical = std::max(d.vertical, std::abs(offset.z()));
    d.horizontal = std::max(d.horizontal, std::abs(offset.dot(across)));
  }
  return d;
}

double maxErrorBetween(const FlownRun& run, double from, double to) {
  double worst = 0.0;
  for (const SampleRecord& r : run.records)
    if (r.t >= from && r.t <= to) worst = std::max(worst, (r.state.position - r.referencePosition).norm());
  return worst;
}

bool allFinite(const FlownRun& run) {
  for (const SampleRecord& r : run.records)
    if (!r.state.position.allFinite() || !r.state.attitude.allFinite() || !std::isfinite(r.thrust) || !r.torque.allFinite())
      return false;
  return true;
}

Scenario literal() { return withPaperSettings(paperScenario()); }

}  // namespace

TEST(Paper, WithoutObstaclesTrackingConverges) {
  // Started at rest while the reference leaves at its speed (this program's start before the
  // smooth profile): a real transient, from which the error still converges.
  Scenario s = literal();
  s.reference.start = StartState::Rest;
  const FlownRun run = fly(s, AvoidanceMode::None);
  ASSERT_TRUE(allFinite(run));
  EXPECT_EQ(run.summary.positionFailures + run.summary.attitudeFailures, 0);
  // Section 3.3: the error goes to zero. After the start transient it decays on the segment,
  // and the stop at [8, 8, 2] (t = 22.6 s) is anticipated, so the end is reached cleanly.
  EXPECT_GT(maxErrorBetween(run, 0.0, 5.0), 0.3);  // the start from rest is a real transient
  // Started on the reference (the literal settings' default), the error never grows to that.
  const FlownRun onReference = fly(literal(), AvoidanceMode::None);
  EXPECT_LT(onReference.summary.maxTrackingError, 0.1);
  EXPECT_LT(onReference.summary.finalTrackingError, 0.02);
  EXPECT_LT(maxErrorBetween(run, 12.0, 14.0), 0.03);
  EXPECT_LT(maxErrorBetween(run, 17.0, 19.0), 0.005);
  EXPECT_LT(run.summary.finalTrackingError, 0.02);
  EXPECT_LT(maxErrorBetween(run, 17.0, 19.0), maxErrorBetween(run, 12.0, 14.0));
}

TEST(Paper, Figure3ConstraintsAvoidTheSphereVertically) {
  const FlownRun run = fly(literal(), AvoidanceMode::Constraints, 1);
  ASSERT_TRUE(allFinite(run));
  EXPECT_FALSE(run.summary.collision);
  EXPECT_GE(run.summary.minClearancePerObstacle[0], 0.0);
  const Deviation d = deviationNear(run, run.scenario.obstacles[0]);
  EXPECT_GT(d.vertical, 0.4);
  EXPECT_GT(d.vertical, 3.0 * d.horizontal);
}

TEST(Paper, Figure3ConstraintsAvoidBothObstaclesAndReturn) {
  const FlownRun run = fly(literal(), AvoidanceMode::Constraints);
  ASSERT_TRUE(allFinite(run));
  EXPECT_FALSE(run.summary.collision);
  EXPECT_GE(run.summary.minClearancePerObstacle[0], 0.0);
  EXPECT_GE(run.summary.minClearancePerObstacle[1], 0.0);
  EXPECT_EQ(run.summary.positionFailures, 0);
  const Deviation sphere = deviationNear(run, run.scenario.obstacles[0]);
  const Deviation cylinder = deviationNear(run, run.scenario.obstacles[1]);
  EXPECT_GT(sphere.vertical, 3.0 * sphere.horizontal);      // over the sphere
  EXPECT_GT(cylinder.horizontal, 0.4);                      // around the cylinder, in the plane
  EXPECT_GT(cylinder.horizontal, 10.0 * cylinder.vertical);
  // Back towards the reference after the cylinder (slowly: see README, "Known limits").
  EXPECT_LT(run.summary.finalTrackingError, maxErrorBetween(run, 15.0, 18.0));
}

TEST(Paper, Figure2PenaltyDeflectsNearBothObstacles) {
  const FlownRun run = fly(literal(), AvoidanceMode::Penalty);
  ASSERT_TRUE(allFinite(run));
  const Deviation sphere = deviationNear(run, run.scenario.obstacles[0]);
  const Deviation cylinder = deviationNear(run, run.scenario.obstacles[1]);
  EXPECT_GT(sphere.vertical, 0.2);     // Q1obs = diag(1,1,4): vertical evasion
  EXPECT_GT(sphere.vertical, 3.0 * sphere.horizontal);
  EXPECT_GT(cylinder.horizontal, 0.2);  // Q2obs = diag(1,1,0): in the plane
  // Figure 2 at the paper's K = 15: flown as the paper reads (constant speed, started on the
  // reference and moving), the penalty path still enters obstacle 1, by about a centimetre.
  EXPECT_LT(run.summary.minClearancePerObstacle[0], 0.0);
}

TEST(Paper, Figure2PenaltyGivesNoGuaranteeAndEntersObstacle1) {
  // Figure 2: the penalty path enters obstacle 1, and a weaker penalty, K = 3, enters it deeper:
  // deflected, yet inside, where the constraint formulation of the same scenario stays out.
  Scenario s = literal();
  for (Obstacle& o : s.obstacles) o.penaltyK = 3.0;
  const FlownRun penalty = fly(s, AvoidanceMode::Penalty, 1);
  const FlownRun constraints = fly(s, AvoidanceMode::Constraints, 1);
  ASSERT_TRUE(allFinite(penalty));
  EXPECT_LT(penalty.summary.minClearancePerObstacle[0], 0.0);
  EXPECT_GT(deviationNear(penalty, s.obstacles[0]).vertical, 0.1);
  EXPECT_GE(constraints.summary.minClearancePerObstacle[0], 0.0);
}

TEST(Paper, LateDetectionStillAvoids) {
  // Online detection: the sphere becomes known only 1.5 m away.
  Scenario s = literal();
  s.detectionRange = 1.5;
  const FlownRun run = fly(s, AvoidanceMode::Constraints, 1);
  ASSERT_TRUE(allFinite(run));
  EXPECT_GE(run.summary.minClearancePerObstacle[0], 0.0);
  EXPECT_EQ(run.records.front().detected, 0);
  EXPECT_EQ(run.records.back().detected, 1);
}

TEST(Paper, MeasuredContractionStateReturnsToTheReference) {
  // The same run with the contraction taken from the measured state at every sample: the
  // attitude-lag disturbance is seen, and the path comes back onto the reference.
  Scenario s = literal();
  s.positionMpc.contractionState = ContractionState::Measured;
  const FlownRun run = fly(s, AvoidanceMode::Constraints);
  ASSERT_TRUE(allFinite(run));
  EXPECT_FALSE(run.summary.collision);
  EXPECT_LT(run.summary.finalTrackingError, 0.05);
  const FlownRun nominal = fly(literal(), AvoidanceMode::Constraints);
  EXPECT_LT(run.summary.finalTrackingError, 1.5 * nominal.summary.finalTrackingError);
  // With SLSQP alone in the attitude loop, which releases the attitude contraction on the hard
  // samples, the lag the nominal state does not see leaves the nominal run twice as far off. (SLSQP
  // alone in both loops, the previous rounds' solvers: where the nominal run ends depends on where
  // the position solver stops within its tolerance, 0.03 to 0.07 m.)
  SolverOptions slsqpOnly;
  slsqpOnly.gaussNewton = false;
  slsqpOnly.positionSqp = false;
  const FlownRun measuredSlsqp = fly(s, AvoidanceMode::Constraints, 2, slsqpOnly, slsqpOnly);
  const FlownRun nominalSlsqp = fly(literal(), AvoidanceMode::Constraints, 2, slsqpOnly, slsqpOnly);
  EXPECT_LT(measuredSlsqp.summary.finalTrackingError, 0.05);
  EXPECT_LT(measuredSlsqp.summary.finalTrackingError, 0.5 * nominalSlsqp.summary.finalTrackingError);
}

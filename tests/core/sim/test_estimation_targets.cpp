// Issue 21's targets on the paper's scenario in constraint mode, with the defaults (estimator on):
// the GNSS study of 200 runs and the RTK study of 400 themselves, and RTK on seeds that failed
// before the recovery of docs/estimation.md ("Recovery"). Each RTK seed
// listed collided or left its path by more than 2 m with the rule that held the vehicle's distance
// inside an inflated obstacle (main before the recovery), or in one of the variants the recovery
// was chosen from (a vehicle stalled in front of the cylinder, its side of evasion flipping).
#include <gtest/gtest.h>

#include <vector>

#include "core/io/scenario.hpp"
#include "core/plant/estimator.hpp"
#include "core/sim/monte_carlo.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

namespace mpc {
namespace {

RunSummary flySeed(Scenario s, int seed) {
  s.environment.seed = static_cast<std::uint64_t>(seed);
  Simulation sim(s);
  sim.runToEnd();
  return summarizeRun(s, sim.records(), 0.0);
}

// PX4's GNSS figures (the sensors preset) with collision_risk 0.01: issue 21's GNSS study.
Scenario gnssStudy() {
  Scenario s = paperScenario();
  applySensorPreset(s.sensors, SensorPreset::Gnss);
  s.positionMpc.collisionRisk = 0.01;
  return s;
}

// A GNSS flight kept clear, within 2 m of its path and ending within 1 m of it.
void expectClearAndWithItsPath(const Scenario& s, const std::vector<SampleRecord>& records) {
  const RunSummary summary = summarizeRun(s, records, 0.0);
  EXPECT_FALSE(summary.collision) << "clearance " << summary.minClearance();
  EXPECT_LE(summary.maxTrackingError, 2.0);
  EXPECT_LE(summary.finalTrackingError, 1.0);
}

// RTK-grade sensors: no collision (0 of 400 asked), the path kept within the evasion's width.
TEST(EstimationTargets, RtkSeedsThatCollidedBeforeStayClear) {
  Scenario s = paperScenario();
  applySensorPreset(s.sensors, SensorPreset::Rtk);
  for (int seed : {92, 176, 324, 317, 21, 34, 40, 329, 1, 2, 3, 4}) {
    SCOPED_TRACE(seed);
    const RunSummary r = flySeed(s, seed);
    EXPECT_FALSE(r.collision) << "clearance " << r.minClearance();
    EXPECT_GT(r.minClearance(), 0.0);
    EXPECT_LE(r.maxTrackingError, 1.0);
    EXPECT_LE(r.finalTrackingError, 0.1);
  }
}

// RTK-grade sensors, the study itself on seeds 1-400, and again on 5001-5400: none
// collides and the final error's p95 is within 5 cm (5.2 cm before the gyro's delta angle was its
// 1 kHz samples integrated and the filter's gyro bias walk EKF2's as EKF2 applies it,
// docs/estimation.md; under lag_model "filtered" 4.88 and 5.16 cm before the loop's own
// first-period share went into the filter and a contraction asked at a period's last sample was
// released, docs/continuous-path.md, "Sixth pass").
TEST(EstimationTargets, RtkStudyOfFourHundredRunsEndsWithinFiveCentimetres) {
  Scenario s = paperScenario();
  applySensorPreset(s.sensors, SensorPreset::Rtk);
  for (int first : {1, 5001}) {
    SCOPED_TRACE(first);
    MonteCarloTally tally;
    for (int seed = first; seed < first + 400; ++seed) tally.add(flySeed(s, seed));
    const MonteCarloStats stats = tally.stats();
    EXPECT_EQ(stats.collision.successes, 0);
    EXPECT_LE(stats.finalErrorP95, 0.05);
  }
}

// PX4's GNSS figures with collision_risk 0.01, the study itself on seeds 1-200: at most 4
// of 200 collide, the vehicle stays with its path (max error p99 <= 2 m) and ends within 1 m
// (p95). Seeds picked because they failed once stopped being a test when the filter changed (a
// seed's noise meets another estimate); the whole study's figures are what the operator reads.
TEST(EstimationTargets, GnssStudyOfTwoHundredRunsMeetsItsTargets) {
  Scenario s = gnssStudy();
  MonteCarloTally tally;
  for (int seed = 1; seed <= 200; ++seed) tally.add(flySeed(s, seed));
  const MonteCarloStats stats = tally.stats();
  EXPECT_LE(stats.collision.successes, 4);
  EXPECT_LE(stats.maxErrorP99, 2.0);
  EXPECT_LE(stats.finalErrorP95, 1.0);
}

// The GNSS study's samples whose position solve ran longest (10-20 ms of CPU, main 4d6cd9f), each
// SLSQP's at full rank after the SQP fast path gave up: seed 158 at t = 15.8 (an SQP creeping
// along the obstacles on the Hessian without its concave terms), 5060 at 16.1 (the same) and 16.2
// (a round started hundreds outside the bounds), 125 at 4.8 (a degenerate problem: the first
// command at its bounds and a check point that only it moves) and 31 at 14.6 (a contraction out of
// reach, its elastic miss falling only tenfold). Every iterative sample of those flights is now
// settled by the SQP (docs/estimation.md, "GNSS solve times"), and the flights stay clear. Flown
// under the lag model and slew of then, "decaying" and "none"; the defaults' are below.
TEST(EstimationTargets, GnssSamplesThatRanLongAreSettledWithoutSlsqp) {
  Scenario s = gnssStudy();
  s.positionMpc.lagModel = LagModel::Decaying;
  s.positionMpc.commandSlew = CommandSlew::None;
  for (int seed : {158, 5060, 125, 31}) {
    SCOPED_TRACE(seed);
    s.environment.seed = static_cast<std::uint64_t>(seed);
    Simulation sim(s);
    sim.runToEnd();
    int iterative = 0;
    for (const SampleRecord& r : sim.records()) {
      if (r.positionEvaluations == 0) continue;  // closed form (reported infeasible inside an inflated obstacle)
      ++iterative;
      EXPECT_TRUE(r.positionFastPath) << "t = " << r.t << " " << toString(r.positionStatus);
      EXPECT_TRUE(r.positionStatus == SolveStatus::Converged || r.positionStatus == SolveStatus::Infeasible)
          << "t = " << r.t << " " << toString(r.positionStatus);
    }
    EXPECT_GT(iterative, 20);
    expectClearAndWithItsPath(s, sim.records());
  }
}

// The same study under lag_model filtered and command_slew attitude (the defaults, set here): the
// samples whose solves ran longest (20-50 ms of CPU, main 27f60e7) went to SLSQP after an elastic
// SQP crept (seed 141 at t = 16.8, 10141 at 15.0) or proved the same problem infeasible round
// after round while growing it by its missed slew rows (17 at t = 0.1: 367 evaluations, 10173 at
// 14.8: 481). Now each iterative sample is settled by the SQP, none takes over 300 evaluations
// (docs/continuous-path.md, "Eighth pass"), and the flights stay clear.
TEST(EstimationTargets, GnssSamplesThatRanLongUnderFilteredAreSettledWithoutSlsqp) {
  Scenario s = gnssStudy();
  s.positionMpc.lagModel = LagModel::Filtered;
  s.positionMpc.commandSlew = CommandSlew::Attitude;
  for (int seed : {141, 10141, 17, 10173}) {
    SCOPED_TRACE(seed);
    s.environment.seed = static_cast<std::uint64_t>(seed);
    Simulation sim(s);
    sim.runToEnd();
    for (const SampleRecord& r : sim.records()) {
      if (r.positionEvaluations == 0) continue;
      EXPECT_TRUE(r.positionFastPath) << "t = " << r.t << " " << toString(r.positionStatus);
      EXPECT_LE(r.positionEvaluations, 300) << "t = " << r.t;
    }
    expectClearAndWithItsPath(s, sim.records());
  }
}

// The second sample (t = 0.1) of a tenth of those runs leaves its slew by tens of rows a round
// and is shown infeasible at m = 60-140 rows. Restarting each round from within the slew as well
// as the bounds settles seeds 50 and 121 in 193 and 206 evaluations (240 and 270 from the bounds
// alone; a third to a half of the instructions, docs/continuous-path.md, "Eighth pass").
TEST(EstimationTargets, GnssSecondSamplesRestartFromWithinTheSlew) {
  Scenario s = gnssStudy();
  for (int seed : {50, 121}) {
    SCOPED_TRACE(seed);
    s.environment.seed = static_cast<std::uint64_t>(seed);
    Simulation sim(s);
    sim.step();
    sim.step();
    ASSERT_EQ(sim.records().size(), 2u);
    EXPECT_LE(sim.records()[1].positionEvaluations, 215) << "t = " << sim.records()[1].t;
  }
}

}  // namespace
}  // namespace mpc

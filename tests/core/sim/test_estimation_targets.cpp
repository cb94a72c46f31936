// Issue 21's targets on the paper's scenario in constraint mode, with the defaults (estimator on),
// on seeds that failed before the recovery of docs/estimation.md ("Recovery"): the full studies
// (400 RTK runs, 200 GNSS runs) are in docs/uncertain-world.md. Each seed listed here collided or
// left its path by more than 2 m with the rule that held the vehicle's distance inside an
// inflated obstacle (main before the recovery), or in one of the variants the recovery was chosen
// from (a vehicle stalled in front of the cylinder, its side of evasion flipping with the noise).
#include <gtest/gtest.h>

#include <vector>

#include "core/io/scenario.hpp"
#include "core/plant/estimator.hpp"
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

// PX4's GNSS figures with collision_risk 0.01: no collision on these seeds (at most 4 of 200
// asked), the vehicle with its path (max error p99 <= 2 m asked: each of these within it), final
// error <= 1 m.
TEST(EstimationTargets, GnssSeedsThatCollidedOrLeftThePathBefore) {
  Scenario s = paperScenario();
  applySensorPreset(s.sensors, SensorPreset::Gnss);
  s.positionMpc.collisionRisk = 0.01;
  for (int seed : {69, 100, 102, 116, 118, 175, 176, 199, 190, 137, 156, 171, 108, 68}) {
    SCOPED_TRACE(seed);
    const RunSummary r = flySeed(s, seed);
    EXPECT_FALSE(r.collision) << "clearance " << r.minClearance();
    EXPECT_LE(r.maxTrackingError, 2.0);
    EXPECT_LE(r.finalTrackingError, 1.0);
  }
}

}  // namespace
}  // namespace mpc

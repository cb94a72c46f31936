// Built against the no-allocation variant of the core: Eigen aborts on any heap allocation inside
// a solver callback, so flying every mode through both obstacles checks the house rule.
#include <gtest/gtest.h>

#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

void flyWithoutCallbackAllocations(AvoidanceMode mode, ContractionState state, bool moving = false) {
  Scenario s = paperScenario();
  // Predicted obstacle motion evaluates each obstacle's centre per prediction point in the callbacks.
  if (moving) s.obstacles[0].velocity = Vec3(0.05, -0.1, 0);
  s.avoidance = mode;
  s.positionMpc.contractionState = state;
  s.duration = 18;  // past both obstacles
  Simulation sim(s);
  sim.runToEnd();
  EXPECT_EQ(sim.records().size(), 180u);
}

}  // namespace

TEST(NoAllocation, SolverCallbacksNeverAllocate) {
  EXPECT_FALSE(Eigen::internal::is_malloc_allowed() == false);  // the check is armed only inside callbacks
  for (AvoidanceMode mode : {AvoidanceMode::None, AvoidanceMode::Penalty, AvoidanceMode::Constraints})
    flyWithoutCallbackAllocations(mode, ContractionState::Nominal);
  flyWithoutCallbackAllocations(AvoidanceMode::Constraints, ContractionState::Measured);
  for (AvoidanceMode mode : {AvoidanceMode::Penalty, AvoidanceMode::Constraints})
    flyWithoutCallbackAllocations(mode, ContractionState::Measured, /*moving=*/true);
}

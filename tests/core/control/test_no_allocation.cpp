// Built against the no-allocation variant of the core: Eigen aborts on any heap allocation inside
// a solver callback, so flying every mode through both obstacles checks the house rule.
#include <gtest/gtest.h>

#include "core/plant/estimator.hpp"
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

// The state estimator runs at every sample: fixed-size Eigen throughout, so nothing allocates.
TEST(NoAllocation, EstimatorStepsNeverAllocate) {
  SensorParams sensors;
  applySensorPreset(sensors, SensorPreset::Gnss);
  sensors.fixDelay = 0.2;  // the delayed fusion's ring is allocated once, at construction
  StateEstimator estimator(EstimatorParams{}, sensors, 8.0, 9.81, 0.1);
  VehicleState measured;
  measured.position = Vec3(0.1, -0.2, -2.0);
  estimator.start(measured);
  ImuSample imu;
  imu.deltaAngle = Vec3(1e-3, -2e-3, 0.0);
  imu.specificForce = Vec3(0.01, 0.0, -9.7);
  const PositionFix fix{measured.position, measured.velocity};
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 20; ++k) {
    estimator.predict(78.0, imu);
    estimator.update(measured, k % 2 == 0 ? &fix : nullptr, imu, 78.0);
  }
  const double quantile = normalQuantile(0.9995);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(estimator.estimate().position.allFinite());
  EXPECT_GT(quantile, 3.0);
}

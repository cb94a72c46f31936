#pragma once
// One row of a run: the state at a control instant and what the controllers decided there.
#include <vector>

#include "core/control/controller_params.hpp"
#include "core/control/solver_status.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {

struct SampleRecord {
  double t = 0.0;
  VehicleState state;              // true state at t, before the inputs below are applied
  VehicleState measured;           // what the sensors reported at t (state plus sensor noise)
  Vec3 wind = Vec3::Zero();        // inertial wind held over [t, t + Ts], m/s
  Vec3 referencePosition = Vec3::Zero();
  double thrust = 0.0;             // T applied over [t, t + Ts] (after the actuator limits)
  Vec3 torque = Vec3::Zero();      // Gamma applied over [t, t + Ts] (after the actuator limits)
  bool thrustSaturated = false;    // the commanded thrust was outside [0, thrust_max]
  bool torqueSaturated = false;    // a commanded torque was outside +-torque_max
  Vec3 u = Vec3::Zero();           // first control of the position MPC, eq. (7)
  double L1 = 0.0;                 // L1 of the measured position error, eq. (10)
  double L1Bound = 0.0;            // right-hand side alpha1 * L1(X_k) of the contraction
  double L2 = 0.0;                 // L2 of the measured attitude error, eq. (20)
  double L2Bound = 0.0;            // right-hand side alpha2 * L2 of the contraction
  bool positionContractionOk = true;
  bool attitudeContractionOk = true;
  SolveStatus positionStatus = SolveStatus::ClosedForm;
  SolveStatus attitudeStatus = SolveStatus::ClosedForm;
  int positionEvaluations = 0;
  bool positionFastPath = false;   // solved (or shown infeasible) without NLopt (PositionMpcResult)
  int attitudeEvaluations = 0;
  double positionSolveMs = 0.0;
  double attitudeSolveMs = 0.0;
  // Least signed distance to any obstacle surface (m) over the period [t, t + Ts] this sample
  // starts, on the continuous path: the sample's position and every plant sub-step's chord.
  double minClearance = 0.0;
  int detected = 0;                // obstacles known to the controller
  // Why the contraction was not held at this sample (Held when both loops held it).
  ContractionRelease contractionRelease = ContractionRelease::Held;
  // Each obstacle's centre at t, when any obstacle moves (empty otherwise).
  std::vector<Vec3> obstacleCenters;
  // The flown path over [t, t + Ts]: the position at t and at the end of each plant sub-step
  // (equally spaced in time, the last the next sample's). Empty in a record read from a run CSV.
  std::vector<Vec3> path;
  // What the controllers flew on at t (docs/estimation.md): the estimate (the measurement under
  // estimator "none"), the disturbance estimate (m/s^2), the covariance of [position; velocity],
  // and the metres the chance constraint added to the obstacles' radii (the largest of them).
  VehicleState estimated;
  Vec3 disturbanceEstimate = Vec3::Zero();
  Eigen::Matrix<double, 6, 6> estimateCovariance = Eigen::Matrix<double, 6, 6>::Zero();
  double margin = 0.0;

  bool contractionOk() const { return positionContractionOk && attitudeContractionOk; }
};

}  // namespace mpc

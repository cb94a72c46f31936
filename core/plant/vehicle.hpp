#pragma once
// The 6-DOF VTOL plant of the paper's eq. (2).
#include <limits>
#include <vector>

#include "core/plant/so3.hpp"

namespace mpc {

struct VehicleParams {
  double mass = 8.0;                       // kg
  Vec3 inertia = Vec3(0.32, 0.32, 0.52);   // diagonal of I, kg m^2
  double gravity = 9.81;                   // m/s^2, along +e3 (down)
  // Aerodynamic drag on the air-relative velocity, diagonal in inertial axes (N per m/s):
  // F = -drag .* (v - wind). Zero: no aerodynamic force, and wind has no effect.
  Vec3 drag = Vec3::Zero();
  // Actuator limits of the plant: thrust in [0, thrustMax] (N), each torque in
  // [-torqueMax, torqueMax] (N m). Infinite: unlimited.
  double thrustMax = std::numeric_limits<double>::infinity();
  Vec3 torqueMax = Vec3::Constant(std::numeric_limits<double>::infinity());
};

// Thrust and torque clipped to the plant's limits, and whether either was.
struct ActuatorCommand {
  double thrust = 0.0;
  Vec3 torque = Vec3::Zero();
  bool thrustSaturated = false;
  bool torqueSaturated = false;
};
ActuatorCommand saturate(const VehicleParams& vehicle, double thrust, const Vec3& torque);

struct VehicleState {
  Vec3 position = Vec3::Zero();         // xi, inertial
  Vec3 velocity = Vec3::Zero();         // v, inertial
  Mat3 attitude = Mat3::Identity();     // R, body -> inertial
  Vec3 angularVelocity = Vec3::Zero();  // Omega, body axes
};

// Eq. (13)-(14): the thrust and desired attitude that realise the position controller's u, with the
// reference acceleration (the paper's "m vd" is a misprint for m dvd/dt) and the yaw reference.
struct ThrustCommand {
  double thrust = 0.0;
  Mat3 desiredAttitude = Mat3::Identity();
  bool fallback = false;  // u gave no positive thrust: hover thrust, level attitude
};
ThrustCommand thrustCommand(const VehicleParams& vehicle, double k1, const Vec3& u, const Vec3& referenceAcceleration,
                            double yaw);

// Integrates eq. (2) over `duration` with thrust and torque held constant (zero-order hold of one
// control period), using `substeps` RK4 steps and projecting R back onto SO(3) after each step.
// `wind` (inertial, m/s) is held over the period too; it acts through vehicle.drag only.
// `positions`, when given, receives the position at the end of every sub-step (the flown path).
VehicleState integratePlant(const VehicleParams& vehicle, const VehicleState& state, double thrust,
                            const Vec3& torque, double duration, int substeps, const Vec3& wind = Vec3::Zero(),
                            std::vector<Vec3>* positions = nullptr);

}  // namespace mpc

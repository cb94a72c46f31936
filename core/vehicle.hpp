#pragma once
// The 6-DOF VTOL plant of the paper's eq. (2).
#include "so3.hpp"

namespace mpc {

struct VehicleParams {
  double mass = 8.0;                       // kg
  Vec3 inertia = Vec3(0.32, 0.32, 0.52);   // diagonal of I, kg m^2
  double gravity = 9.81;                   // m/s^2, along +e3 (down)
};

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
VehicleState integratePlant(const VehicleParams& vehicle, const VehicleState& state, double thrust,
                            const Vec3& torque, double duration, int substeps);

}  // namespace mpc

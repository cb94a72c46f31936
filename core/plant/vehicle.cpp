#include "core/plant/vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace mpc {
namespace {

struct Derivative {
  Vec3 dPosition, dVelocity;
  Mat3 dAttitude;
  Vec3 dAngularVelocity;
};

Derivative plantDerivative(const VehicleParams& p, const VehicleState& s, double thrust, const Vec3& torque,
                           const Vec3& wind) {
  const Vec3 e3 = Vec3::UnitZ();
  const Vec3 inertia = p.inertia;
  const Vec3 angularMomentum = inertia.cwiseProduct(s.angularVelocity);
  Derivative d;
  d.dPosition = s.velocity;
  d.dVelocity = -(thrust / p.mass) * (s.attitude * e3) + p.gravity * e3 - p.drag.cwiseProduct(s.velocity - wind) / p.mass;
  d.dAttitude = s.attitude * skew(s.angularVelocity);
  d.dAngularVelocity = (torque - s.angularVelocity.cross(angularMomentum)).cwiseQuotient(inertia);
  return d;
}

VehicleState advance(const VehicleState& s, const Derivative& d, double h) {
  VehicleState out;
  out.position = s.position + h * d.dPosition;
  out.velocity = s.velocity + h * d.dVelocity;
  out.attitude = s.attitude + h * d.dAttitude;
  out.angularVelocity = s.angularVelocity + h * d.dAngularVelocity;
  return out;
}

}  // namespace

ThrustCommand thrustCommand(const VehicleParams& vehicle, double k1, const Vec3& u, const Vec3& referenceAcceleration,
                            double yaw) {
  const Vec3 e3 = Vec3::UnitZ();
  const double m = vehicle.mass;
  const Vec3 force = k1 * u - m * vehicle.gravity * e3 + m * referenceAcceleration;
  ThrustCommand command;
  command.thrust = force.norm();
  Vec3 b3 = -force / command.thrust;
  if (!std::isfinite(command.thrust) || command.thrust < 1e-6 || !b3.allFinite()) {
    // The input bounds are meant to keep T* > 0; should they be set too wide, hover thrust is the
    // safe choice rather than an undefined direction.
    command.thrust = m * vehicle.gravity;
    b3 = e3;
    command.fallback = true;
  }
  command.desiredAttitude = attitudeFromThrustDirection(b3, yaw);
  return command;
}

ActuatorCommand saturate(const VehicleParams& vehicle, double thrust, const Vec3& torque) {
  ActuatorCommand c;
  c.thrust = std::clamp(thrust, 0.0, vehicle.thrustMax);
  c.torque = torque.cwiseMax(-vehicle.torqueMax).cwiseMin(vehicle.torqueMax);
  c.thrustSaturated = c.thrust != thrust;
  c.torqueSaturated = c.torque != torque;
  return c;
}

VehicleState integratePlant(const VehicleParams& vehicle, const VehicleState& state, double thrust,
                            const Vec3& torque, double duration, int substeps, const Vec3& wind,
                            std::vector<Vec3>* positions) {
  const double h = duration / substeps;
  VehicleState s = state;
  for (int i = 0; i < substeps; ++i) {
    // Classical RK4 on the embedding R^3x3 of SO(3), then projection back onto SO(3): fourth
    // order accurate and orthonormal to rounding, which a plain exponential-map Euler step is not.
    const Derivative k1 = plantDerivative(vehicle, s, thrust, torque, wind);
    const Derivative k2 = plantDerivative(vehicle, advance(s, k1, 0.5 * h), thrust, torque, wind);
    const Derivative k3 = plantDerivative(vehicle, advance(s, k2, 0.5 * h), thrust, torque, wind);
    const Derivative k4 = plantDerivative(vehicle, advance(s, k3, h), thrust, torque, wind);
    s.position += (h / 6.0) * (k1.dPosition + 2.0 * k2.dPosition + 2.0 * k3.dPosition + k4.dPosition);
    s.velocity += (h / 6.0) * (k1.dVelocity + 2.0 * k2.dVelocity + 2.0 * k3.dVelocity + k4.dVelocity);
    s.attitude += (h / 6.0) * (k1.dAttitude + 2.0 * k2.dAttitude + 2.0 * k3.dAttitude + k4.dAttitude);
    s.angularVelocity += (h / 6.0) * (k1.dAngularVelocity + 2.0 * k2.dAngularVelocity +
                                      2.0 * k3.dAngularVelocity + k4.dAngularVelocity);
    s.attitude = reorthonormalise(s.attitude);
    if (positions) positions->push_back(s.position);
  }
  return s;
}

}  // namespace mpc

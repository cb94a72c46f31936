#include "core/plant/imu.hpp"

#include <algorithm>
#include <cmath>

namespace mpc {

double deltaAngleSigma(double rateSigma, double period) {
  return rateSigma * std::sqrt(period * std::min(period, kGyroSamplePeriod));
}

ImuModel::ImuModel(const SensorParams& sensors, double sampleTime, std::uint64_t seed)
    : sensors_(sensors), sampleTime_(sampleTime), rng_(seed, RandomStream::Inertial) {
  gyroBias_ = sensors.gyroBiasSigma * rng_.normal3();
  accelBias_ = sensors.accelBiasSigma * rng_.normal3();
}

ImuSample ImuModel::sample(const VehicleParams& plant, const VehicleState& before, const VehicleState& after,
                           double thrust, const Vec3& wind) {
  // Always the same draws, so the stream's position does not depend on which sigmas are zero.
  const Vec3 gyroNoise = rng_.normal3(), accelNoise = rng_.normal3(), walk = rng_.normal3();
  ImuSample s;
  s.deltaAngle = logSO3(before.attitude.transpose() * after.attitude) + sampleTime_ * gyroBias_ +
                 deltaAngleSigma(sensors_.rateSigma, sampleTime_) * gyroNoise;
  // The thrust's part in body axes directly: with no drag and the exact mass the residual the
  // estimator forms from it is exactly zero, not a rounding error.
  const Vec3 aerodynamic = -plant.drag.cwiseProduct(after.velocity - wind) / plant.mass;
  s.specificForce = -(thrust / plant.mass) * Vec3::UnitZ() + after.attitude.transpose() * aerodynamic + accelBias_ +
                    sensors_.accelSigma * accelNoise;
  accelBias_ += sensors_.accelBiasWalk * std::sqrt(sampleTime_) * walk;
  return s;
}

}  // namespace mpc

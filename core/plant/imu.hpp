#pragma once
// The inertial sensors an autopilot's estimator fuses: a gyro (white noise and a turn-on bias) and
// an accelerometer (white noise, a turn-on bias and its random walk). Drawn from their own random
// stream, so that switching them on leaves the other sensors' noise as it was.
#include <cstdint>

#include "core/plant/environment.hpp"

namespace mpc {

// The gyro's sample period (s): the IMU reads its gyro at 1 kHz, each sample with the noise
// sensors.rate_sigma, and hands the filter the delta angle integrated over the control period, as
// autopilot IMU drivers do (docs/estimation.md). At the presets' 10-15 mrad/s that is a noise
// density of 0.3-0.5 mrad/s/sqrt(Hz), a flight-controller MEMS gyro's order; one sample held
// over a 0.1 s period would be ten times that, a gyro read at 10 Hz.
inline constexpr double kGyroSamplePeriod = 1e-3;
// The delta angle's noise (rad, per axis) over `period` seconds of samples of noise `rateSigma`.
double deltaAngleSigma(double rateSigma, double period);

struct ImuSample {
  // The rotation over the control period, body axes, as the gyro integrated it (its bias and
  // noise included): log(R_k^T R_k+1) + Ts bias + deltaAngleSigma(rate_sigma, Ts) n.
  Vec3 deltaAngle = Vec3::Zero();
  // The accelerometer's sample at the period's end, body axes: the specific force, the
  // non-gravitational acceleration -T/m e3 + R^T F_aero / m, plus bias and noise.
  Vec3 specificForce = Vec3::Zero();
};

class ImuModel {
 public:
  ImuModel(const SensorParams& sensors, double sampleTime, std::uint64_t seed);
  // What the sensors report over one period from `before` to `after` under the plant's `thrust`
  // and the `wind` held over it.
  ImuSample sample(const VehicleParams& plant, const VehicleState& before, const VehicleState& after, double thrust,
                   const Vec3& wind);
  const Vec3& gyroBias() const { return gyroBias_; }
  const Vec3& accelBias() const { return accelBias_; }

 private:
  SensorParams sensors_;
  double sampleTime_;
  Rng rng_;
  Vec3 gyroBias_ = Vec3::Zero(), accelBias_ = Vec3::Zero();
};

}  // namespace mpc

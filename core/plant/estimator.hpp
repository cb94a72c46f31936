#pragma once
// The state estimator between the sensors and both controllers (docs/estimation.md): a
// multiplicative EKF on SO(3) for the attitude and the gyro's bias, and per inertial axis a linear
// Kalman filter on position, velocity, a force disturbance (as an acceleration) and the
// accelerometer's bias. The translational filter is predicted with the thrust the controllers
// applied along the estimated thrust direction, so the disturbance state collects what that model
// misses (wind and drag, a wrong mass): the offset-free MPC's d. Fixed-size Eigen throughout: no
// allocation per step.
#include <Eigen/Core>

#include "core/plant/environment.hpp"
#include "core/plant/imu.hpp"

namespace mpc {

// None: the controllers take the measurement as it is (the paper's full-state assumption).
enum class EstimatorKind { None, Kalman };
inline constexpr ChoiceNames<EstimatorKind, 2> kEstimatorKindNames{"estimator kind", {{{EstimatorKind::Kalman, "kalman"}, {EstimatorKind::None, "none"}}}};
inline const char* toString(EstimatorKind value) { return kEstimatorKindNames.name(value); }
// Whether the filter estimates the force disturbance (and the MPC uses it); the file's "false" / "true".
enum class DisturbanceEstimate { Off, On };
inline constexpr ChoiceNames<DisturbanceEstimate, 2> kDisturbanceEstimateNames{"disturbance estimate", {{{DisturbanceEstimate::On, "true"}, {DisturbanceEstimate::Off, "false"}}}};
inline const char* toString(DisturbanceEstimate value) { return kDisturbanceEstimateNames.name(value); }

struct EstimatorParams {
  EstimatorKind kind = EstimatorKind::Kalman;
  DisturbanceEstimate disturbance = DisturbanceEstimate::On;
  // The filter assumes the sensors' sigmas (and bias figures) times this: 1 is a filter that
  // knows its sensors; other values study a mismatch.
  double noiseScale = 1.0;
  // m/s^2/sqrt(s): the random walk the filter allows the disturbance acceleration.
  double disturbanceWalk = 0.03;
};

using Mat6 = Eigen::Matrix<double, 6, 6>;

class StateEstimator {
 public:
  // `mass` and `gravity` are the controllers' (the model error reaches the filter as a disturbance).
  StateEstimator(const EstimatorParams& params, const SensorParams& sensors, double mass, double gravity,
                 double sampleTime);
  // The first sample: the estimate is the measurement, its covariance the sensors'.
  void start(const VehicleState& measured);
  // Over the control period just flown, with the thrust applied and the gyro's delta angle.
  void predict(double thrust, const ImuSample& imu);
  // At the new sample: the attitude report, a position/velocity fix when `fix`, the accelerometer
  // (its sample at the end of the period flown with `thrust`) and the gyro's rate for the
  // estimated angular velocity.
  void update(const VehicleState& measured, bool fix, const ImuSample& imu, double thrust);

  // Position, velocity, attitude and the gyro's rate less its estimated bias.
  const VehicleState& estimate() const { return estimate_; }
  // The force disturbance per unit of the controllers' mass, m/s^2, inertial.
  Vec3 disturbance() const;
  Mat3 positionCovariance() const;
  Mat3 disturbanceCovariance() const;
  Mat6 positionVelocityCovariance() const;  // [position; velocity]
  Mat3 attitudeCovariance() const { return attitudeP_.topLeftCorner<3, 3>(); }

 private:
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  using Mat4 = Eigen::Matrix<double, 4, 4>;
  void predictAttitude(const Vec3& rotation);
  void updateAttitude(const Mat3& measured);
  void updateFix(const VehicleState& measured);
  void updateAccelerometer(const Vec3& residual);

  EstimatorParams params_;
  double mass_, gravity_, sampleTime_;
  // Assumed figures (the sensors' times noiseScale).
  double positionSigma_, velocitySigma_, attitudeSigma_, rateSigma_, accelSigma_, accelBiasWalk_, gyroBiasWalk_;
  VehicleState estimate_;
  Vec3 gyroBias_ = Vec3::Zero();
  Eigen::Matrix<double, 6, 6> attitudeP_ = Eigen::Matrix<double, 6, 6>::Zero();  // [rotation error; gyro bias]
  // Per inertial axis: [position, velocity, disturbance, accelerometer bias] and its covariance.
  Vec4 axis_[3];
  Mat4 axisP_[3];
};

// Phi^-1(p) of the standard normal, p in (0, 1).
double normalQuantile(double p);

}  // namespace mpc

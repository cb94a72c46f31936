#pragma once
// The state estimator between the sensors and both controllers (docs/estimation.md): one
// error-state EKF on position, velocity, the attitude (multiplicative, on SO(3)), the gyro's bias,
// a force disturbance (as an acceleration) and the accelerometer's bias. It is predicted with the
// thrust the controllers applied along the estimated thrust direction, so the disturbance state
// collects what that model misses (wind and drag, a wrong mass): the offset-free MPC's d; and the
// attitude error is a state of the translation's model, so a tilt error's push is a correlated
// acceleration the fixes and the attitude reports both correct. Fixed-size Eigen throughout: no
// allocation per step.
#include <vector>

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
// Whether the filter fuses a late fix at its time of validity (sensors.fix_delay) or as if it
// were taken now (the naive design, for studies); the file's "true" / "false".
enum class DelayCompensation { Off, On };
inline constexpr ChoiceNames<DelayCompensation, 2> kDelayCompensationNames{"delay compensation", {{{DelayCompensation::On, "true"}, {DelayCompensation::Off, "false"}}}};
inline const char* toString(DelayCompensation value) { return kDelayCompensationNames.name(value); }

struct EstimatorParams {
  EstimatorKind kind = EstimatorKind::Kalman;
  DisturbanceEstimate disturbance = DisturbanceEstimate::On;
  // The filter assumes the sensors' sigmas (and bias figures) times this: 1 is a filter that
  // knows its sensors; other values study a mismatch.
  double noiseScale = 1.0;
  // m/s^2/sqrt(s): the random walk the filter allows the disturbance acceleration.
  double disturbanceWalk = 0.01;
  DelayCompensation delayCompensation = DelayCompensation::On;
};

// A position and velocity fix, as the receiver reports it (its time of validity is the
// sensors' fix_delay before it arrives).
struct PositionFix {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
};

// Samples between a fix's time of validity and its arrival: sensors.fix_delay rounded to whole
// control samples (as the fix rate is), at most kMaxFixDelaySamples (a file asking for more is
// refused; the estimator buffers one sample per sample of delay).
inline constexpr double kMaxFixDelaySamples = 1000;
int fixDelaySamples(const SensorParams& sensors, double sampleTime);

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
  // At the new sample: the attitude report, the position/velocity fix arriving now if any (valid
  // fixDelaySamples() ago, or now without delay compensation), the accelerometer (its sample at
  // the end of the period flown with `thrust`) and the gyro's rate for the estimated angular
  // velocity. Only the attitude and rate of `measured` are read.
  void update(const VehicleState& measured, const PositionFix* fix, const ImuSample& imu, double thrust);

  // Position, velocity, attitude and the gyro's rate less its estimated bias.
  const VehicleState& estimate() const { return estimate_; }
  // The force disturbance per unit of the controllers' mass, m/s^2, inertial.
  Vec3 disturbance() const;
  Mat3 positionCovariance() const;
  Mat3 disturbanceCovariance() const;
  Mat6 positionVelocityCovariance() const;  // [position; velocity]
  Mat3 attitudeCovariance() const { return P_.block<3, 3>(6, 6); }

 private:
  static constexpr int kStates = 18;  // error: position, velocity, rotation, gyro bias, disturbance, accel bias
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;
  // The nominal state the error state is taken about.
  struct Nominal {
    Vec3 position = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    Mat3 attitude = Mat3::Identity();
    Vec3 gyroBias = Vec3::Zero();
    Vec3 disturbance = Vec3::Zero();
    Vec3 accelBias = Vec3::Zero();  // inertial axes (docs/estimation.md)
  };
  // One sample as the delayed fusion replays it: what predicted it (the thrust and the gyro's
  // delta angle over the period into it), what it measured besides the fix (the attitude report
  // and the accelerometer), and the prior before those measurements.
  struct Step {
    double thrust = 0.0;
    Vec3 deltaAngle = Vec3::Zero();
    Mat3 attitudeReport = Mat3::Identity();
    Vec3 specificForce = Vec3::Zero();
    Nominal prior;
    Covariance priorP = Covariance::Zero();
  };
  void predictWith(double thrust, const Vec3& deltaAngle);
  void updateAttitude(const Mat3& measured);
  void updateFix(const PositionFix& fix);
  void updateAccelerometer(double thrust, const Vec3& specificForce);
  void measureSample(const Step& step, const PositionFix* fix);
  void fuseDelayedFix(const PositionFix& fix);
  template <int M>
  void fuse(const Eigen::Matrix<double, M, kStates>& H, const Eigen::Matrix<double, M, 1>& innovation, double sigma);
  void inject(const StateVector& dx);
  void publishNominal();  // the estimate's position, velocity and attitude from the nominal state
  void forget(int first, int count);
  Step& stepAt(long sample) { return history_[static_cast<std::size_t>(sample % static_cast<long>(history_.size()))]; }

  EstimatorParams params_;
  double mass_, gravity_, sampleTime_;
  // Assumed figures (the sensors' times noiseScale).
  double positionSigma_, velocitySigma_, attitudeSigma_, rateSigma_, accelSigma_, accelBiasWalk_, gyroBiasWalk_;
  Nominal x_;
  Covariance P_ = Covariance::Zero();
  // Every sensor exact, a fix every sample and none late: the filter's answer is the measurement
  // itself (what its exact updates give), so it is taken without the filter's arithmetic.
  bool exact_ = false;
  VehicleState estimate_;
  // The delayed fusion horizon: the last delay + 1 samples (a ring), so that a fix valid `delay_`
  // samples ago is fused into that sample's prior and the samples since are replayed to now.
  int delay_ = 0;
  long sample_ = 0;  // samples since start()
  std::vector<Step> history_;
};

// Phi^-1(p) of the standard normal, p in (0, 1).
double normalQuantile(double p);

}  // namespace mpc

#include "core/plant/estimator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace mpc {
namespace {

// The gyro's bias walk the filter allows when the sensors have a bias at all (rad/s/sqrt(s)): PX4
// EKF2's EKF2_GYR_B_NOISE, 0.001 rad/s^2, as EKF2 applies it: a step of the bias of
// EKF2_GYR_B_NOISE times its 10 ms prediction period at every prediction, so a walk of
// 0.001 sqrt(0.01) = 1e-4 rad/s per sqrt(s). Taken as the density itself it was ten times that,
// and at the gyro's 1 kHz the bias's wander was then the attitude's largest error.
constexpr double kGyroBiasWalk = 0.001 * 0.1;  // 0.001 rad/s^2 * sqrt(0.01 s)
// The white acceleration the translational model always allows (m/s^2): what the midpoint thrust
// direction and the held thrust miss within a period.
constexpr double kModelAcceleration = 0.02;
// The prior of the disturbance acceleration (m/s^2): a tenth of g, a 10 % mass error's size.
constexpr double kDisturbancePrior = 1.0;

// Indices of the error state's blocks.
constexpr int kP = 0, kV = 3, kTheta = 6, kGyroBias = 9, kDisturbance = 12, kAccelBias = 15;

}  // namespace


StateEstimator::StateEstimator(const EstimatorParams& params, const SensorParams& sensors, double mass, double gravity,
                               double sampleTime)
    : params_(params), mass_(mass), gravity_(gravity), sampleTime_(sampleTime) {
  const double k = params.noiseScale;
  positionSigma_ = k * sensors.positionSigma;
  velocitySigma_ = k * sensors.velocitySigma;
  attitudeSigma_ = k * sensors.attitudeSigma;
  rateSigma_ = k * sensors.rateSigma;
  accelSigma_ = k * sensors.accelSigma;
  accelBiasWalk_ = k * sensors.accelBiasWalk;
  gyroBiasWalk_ = sensors.gyroBiasSigma > 0.0 ? k * kGyroBiasWalk : 0.0;
  const bool disturbance = params.disturbance == DisturbanceEstimate::On;
  StateVector prior;
  prior << Vec3::Constant(positionSigma_), Vec3::Constant(velocitySigma_), Vec3::Constant(attitudeSigma_),
      Vec3::Constant(k * sensors.gyroBiasSigma), Vec3::Constant(disturbance ? kDisturbancePrior : 0.0),
      Vec3::Constant(disturbance ? k * sensors.accelBiasSigma : 0.0);
  P_ = prior.cwiseAbs2().asDiagonal();
  if (params.delayCompensation == DelayCompensation::On) delay_ = fixDelaySamples(sensors, sampleTime);
  history_.resize(static_cast<std::size_t>(delay_) + 1);
  const bool fixEverySample = !(sensors.fixRate > 0.0) || std::lround(1.0 / (sensors.fixRate * sampleTime)) <= 1;
  exact_ = positionSigma_ == 0.0 && velocitySigma_ == 0.0 && attitudeSigma_ == 0.0 && rateSigma_ == 0.0 &&
           accelSigma_ == 0.0 && accelBiasWalk_ == 0.0 && sensors.accelBiasSigma == 0.0 &&
           sensors.gyroBiasSigma == 0.0 && fixEverySample && fixDelaySamples(sensors, sampleTime) == 0;
}

int fixDelaySamples(const SensorParams& sensors, double sampleTime) {
  return static_cast<int>(std::lround(std::min(sensors.fixDelay / sampleTime, kMaxFixDelaySamples)));
}

void StateEstimator::start(const VehicleState& measured) {
  sample_ = 0;
  estimate_ = measured;
  x_.position = measured.position;
  x_.velocity = measured.velocity;
  x_.attitude = measured.attitude;
  estimate_.angularVelocity = measured.angularVelocity - x_.gyroBias;
}

void StateEstimator::predict(double thrust, const ImuSample& imu) {
  if (exact_) return;
  Step& next = stepAt(sample_ + 1);
  next.thrust = thrust;
  next.deltaAngle = imu.deltaAngle;
  predictWith(thrust, imu.deltaAngle);
  publishNominal();
}

void StateEstimator::predictWith(double thrust, const Vec3& deltaAngle) {
  const double Ts = sampleTime_;
  const Vec3 rotation = deltaAngle - Ts * x_.gyroBias;
  // The thrust's direction at the period's middle, from the gyro: a second-order error, not the
  // first-order one of the start's attitude held over the period.
  const Mat3 middle = x_.attitude * expSO3(0.5 * rotation);
  const Vec3 acceleration = -(thrust / mass_) * (middle * Vec3::UnitZ()) + gravity_ * Vec3::UnitZ() + x_.disturbance;
  x_.position += Ts * x_.velocity + 0.5 * Ts * Ts * acceleration;
  x_.velocity += Ts * acceleration;
  x_.attitude = reorthonormalise(x_.attitude * expSO3(rotation));

  // The error's dynamics. With R = R_hat exp(dtheta) the thrust's direction is off by
  // -R_hat [e3]x dtheta, so a tilt error pushes the vehicle by (T/m) R_hat [e3]x dtheta: the
  // coupling that makes the attitude's error a correlated acceleration of the translation.
  const Mat3 tiltPush = (thrust / mass_) * middle * skew(Vec3::UnitZ());
  Covariance F = Covariance::Identity();
  F.block<3, 3>(kP, kV) = Ts * Mat3::Identity();
  F.block<3, 3>(kP, kTheta) = 0.5 * Ts * Ts * tiltPush;
  F.block<3, 3>(kP, kDisturbance) = 0.5 * Ts * Ts * Mat3::Identity();
  F.block<3, 3>(kV, kTheta) = Ts * tiltPush;
  F.block<3, 3>(kV, kDisturbance) = Ts * Mat3::Identity();
  F.block<3, 3>(kTheta, kTheta) = expSO3(rotation).transpose();
  F.block<3, 3>(kTheta, kGyroBias) = -Ts * Mat3::Identity();
  Covariance Q = Covariance::Zero();
  const double a2 = kModelAcceleration * kModelAcceleration;
  Q.block<3, 3>(kP, kP) = (a2 * Ts * Ts * Ts * Ts / 4) * Mat3::Identity();
  Q.block<3, 3>(kP, kV) = Q.block<3, 3>(kV, kP) = (a2 * Ts * Ts * Ts / 2) * Mat3::Identity();
  Q.block<3, 3>(kV, kV) = (a2 * Ts * Ts) * Mat3::Identity();
  Q.block<3, 3>(kTheta, kTheta) = std::pow(deltaAngleSigma(rateSigma_, Ts), 2) * Mat3::Identity();
  Q.block<3, 3>(kGyroBias, kGyroBias) = (gyroBiasWalk_ * gyroBiasWalk_ * Ts) * Mat3::Identity();
  if (params_.disturbance == DisturbanceEstimate::On) {
    Q.block<3, 3>(kDisturbance, kDisturbance) = (params_.disturbanceWalk * params_.disturbanceWalk * Ts) * Mat3::Identity();
    Q.block<3, 3>(kAccelBias, kAccelBias) = (accelBiasWalk_ * accelBiasWalk_ * Ts) * Mat3::Identity();
  }
  P_ = F * P_ * F.transpose() + Q;
}

// The Kalman update with z = H dx + noise of sigma^2 I, and the correction moved into the nominal
// state. The covariance takes the short form P - K H P, made symmetric again: the Joseph form's
// two 18x18 products per measurement were a third of a whole run's instructions, and a
// measurement this filter takes with sigma 0 has its states forgotten anyway (forget()). An
// innovation covariance that is singular (an exact measurement of an exactly known state) changes
// nothing: the caller then sets the measured components themselves.
template <int M>
void StateEstimator::fuse(const Eigen::Matrix<double, M, kStates>& H, const Eigen::Matrix<double, M, 1>& innovation,
                          double sigma) {
  const Eigen::Matrix<double, M, kStates> HP = H * P_;
  const Eigen::Matrix<double, M, M> S = HP * H.transpose() + Eigen::Matrix<double, M, M>::Identity() * (sigma * sigma);
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-300)) return;
  const Eigen::Matrix<double, kStates, M> K = ldlt.solve(HP).transpose();
  P_.noalias() -= K * HP;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  inject(K * innovation);
}

void StateEstimator::publishNominal() {
  estimate_.position = x_.position;
  estimate_.velocity = x_.velocity;
  estimate_.attitude = x_.attitude;
}

void StateEstimator::inject(const StateVector& dx) {
  x_.position += dx.segment<3>(kP);
  x_.velocity += dx.segment<3>(kV);
  // Untouched when the rotation is known exactly (its gain is zero): re-orthonormalising would move
  // an exact attitude report by rounding.
  if (!dx.segment<3>(kTheta).isZero(0.0)) x_.attitude = reorthonormalise(x_.attitude * expSO3(dx.segment<3>(kTheta)));
  x_.gyroBias += dx.segment<3>(kGyroBias);
  x_.disturbance += dx.segment<3>(kDisturbance);
  x_.accelBias += dx.segment<3>(kAccelBias);
}

// An exactly measured state (count states from `first`) is known: no variance, no covariance
// with the others, rather than the rounding error the update leaves.
void StateEstimator::forget(int first, int count) {
  P_.middleRows(first, count).setZero();
  P_.middleCols(first, count).setZero();
}

void StateEstimator::updateAttitude(const Mat3& measured) {
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kTheta).setIdentity();
  fuse<3>(H, logSO3(x_.attitude.transpose() * measured), attitudeSigma_);
  if (attitudeSigma_ == 0.0) {  // an exact report is the attitude, known exactly
    x_.attitude = measured;
    forget(kTheta, 3);
  }
}

void StateEstimator::updateFix(const PositionFix& fix) {
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kP).setIdentity();
  fuse<3>(H, fix.position - x_.position, positionSigma_);
  if (positionSigma_ == 0.0) {
    x_.position = fix.position;
    forget(kP, 3);
  }
  H.setZero();
  H.block<3, 3>(0, kV).setIdentity();
  fuse<3>(H, fix.velocity - x_.velocity, velocitySigma_);
  if (velocitySigma_ == 0.0) {
    x_.velocity = fix.velocity;
    forget(kV, 3);
  }
}

void StateEstimator::updateAccelerometer(double thrust, const Vec3& specificForce) {
  if (params_.disturbance != DisturbanceEstimate::On) return;
  // The specific force less the thrust's share, turned to inertial axes: the non-thrust force
  // per unit of the controllers' mass, which is the disturbance (a wrong mass included), plus the
  // accelerometer's bias (taken in inertial axes: docs/estimation.md).
  const Vec3 residual = x_.attitude * (specificForce + (thrust / mass_) * Vec3::UnitZ());
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kDisturbance).setIdentity();
  H.block<3, 3>(0, kAccelBias).setIdentity();
  fuse<3>(H, residual - x_.disturbance - x_.accelBias, accelSigma_);
  if (accelSigma_ == 0.0 && P_.block<3, 3>(kAccelBias, kAccelBias).isZero(0.0)) {  // the bias known: so is the disturbance
    x_.disturbance = residual - x_.accelBias;
    forget(kDisturbance, 3);
  }
}

void StateEstimator::update(const VehicleState& measured, const PositionFix* fix, const ImuSample& imu, double thrust) {
  ++sample_;
  if (exact_ && fix) {
    x_.position = fix->position;
    x_.velocity = fix->velocity;
    x_.attitude = measured.attitude;
    if (params_.disturbance == DisturbanceEstimate::On)
      x_.disturbance = measured.attitude * (imu.specificForce + (thrust / mass_) * Vec3::UnitZ());
    P_.setZero();
    publishNominal();
    estimate_.angularVelocity = measured.angularVelocity;
    return;
  }
  Step& now = stepAt(sample_);
  now.attitudeReport = measured.attitude;
  now.specificForce = imu.specificForce;
  now.thrust = thrust;
  now.prior = x_;
  now.priorP = P_;
  if (fix && delay_ > 0) {
    fuseDelayedFix(*fix);
  } else {
    measureSample(now, fix);
  }
  publishNominal();
  estimate_.angularVelocity = measured.angularVelocity - x_.gyroBias;
}

void StateEstimator::measureSample(const Step& step, const PositionFix* fix) {
  updateAttitude(step.attitudeReport);
  if (fix) updateFix(*fix);
  updateAccelerometer(step.thrust, step.specificForce);
}

void StateEstimator::fuseDelayedFix(const PositionFix& fix) {
  // The filter's answer to a late measurement: back to the prior at the fix's time of validity,
  // fuse it there with that sample's own measurements, and replay the buffered thrusts, delta
  // angles and measurements to now (the samples' priors rewritten, so that the next fix builds on
  // this one). A fix valid at or before start() is the start's own measurement: already in the
  // estimate.
  const long valid = sample_ - delay_;
  if (valid < 1) {
    measureSample(stepAt(sample_), nullptr);
    return;
  }
  for (long k = valid; k <= sample_; ++k) {
    Step& step = stepAt(k);
    if (k == valid) {
      x_ = step.prior;
      P_ = step.priorP;
    } else {
      predictWith(step.thrust, step.deltaAngle);
      step.prior = x_;
      step.priorP = P_;
    }
    measureSample(step, k == valid ? &fix : nullptr);
  }
}

Vec3 StateEstimator::disturbance() const { return x_.disturbance; }

Mat3 StateEstimator::positionCovariance() const { return P_.block<3, 3>(kP, kP); }

Mat3 StateEstimator::disturbanceCovariance() const { return P_.block<3, 3>(kDisturbance, kDisturbance); }

Mat6 StateEstimator::positionVelocityCovariance() const { return P_.topLeftCorner<6, 6>(); }

double normalQuantile(double p) {
  // Bisection on Phi(x) = erfc(-x / sqrt 2) / 2, monotone: 90 halvings of [-40, 40] reach the
  // doubles' resolution, and no starting guess can make it diverge in the tails.
  constexpr double kSqrt2 = 1.41421356237309504880;
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 90; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / kSqrt2) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace mpc

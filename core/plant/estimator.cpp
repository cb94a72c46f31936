#include "core/plant/estimator.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace mpc {
namespace {

// The gyro's bias walk the filter allows when the sensors have a bias at all: PX4 EKF2's
// EKF2_GYR_B_NOISE, 0.001 rad/s^2.
constexpr double kGyroBiasWalk = 0.001;
// The white acceleration the translational model always allows (m/s^2): what the midpoint thrust
// direction and the held thrust miss within a period.
constexpr double kModelAcceleration = 0.02;
// The prior of the disturbance acceleration (m/s^2): a tenth of g, a 10 % mass error's size.
constexpr double kDisturbancePrior = 1.0;

// The Kalman update of (x, P) with z = H x + noise of covariance Rn, in Joseph form (it keeps P
// symmetric and positive). Returns false, changing nothing, when the innovation's covariance is
// singular (an exact measurement of an exactly known state): the caller then sets the measured
// components themselves.
template <int N, int M>
bool kalmanUpdate(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, M, N>& H,
                  const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, M>& Rn) {
  const Eigen::Matrix<double, M, M> S = H * P * H.transpose() + Rn;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-300)) return false;
  const Eigen::Matrix<double, N, M> K = ldlt.solve(H * P).transpose();
  x += K * innovation;
  const Eigen::Matrix<double, N, N> IKH = Eigen::Matrix<double, N, N>::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * Rn * K.transpose();
  return true;
}

// An exactly measured state (count states from `first`) is known: no variance, no covariance
// with the others, rather than the rounding error the update leaves.
template <int N>
void forgetVariance(Eigen::Matrix<double, N, N>& P, int first, int count) {
  P.middleRows(first, count).setZero();
  P.middleCols(first, count).setZero();
}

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
  attitudeP_.setZero();
  attitudeP_.topLeftCorner<3, 3>() = Mat3::Identity() * attitudeSigma_ * attitudeSigma_;
  attitudeP_.bottomRightCorner<3, 3>() = Mat3::Identity() * std::pow(k * sensors.gyroBiasSigma, 2);
  const bool disturbance = params.disturbance == DisturbanceEstimate::On;
  for (int i = 0; i < 3; ++i) {
    axis_[i].setZero();
    axisP_[i] = Vec4(positionSigma_ * positionSigma_, velocitySigma_ * velocitySigma_,
                     disturbance ? kDisturbancePrior * kDisturbancePrior : 0.0,
                     disturbance ? std::pow(k * sensors.accelBiasSigma, 2) : 0.0)
                    .asDiagonal();
  }
  if (params.delayCompensation == DelayCompensation::On) delay_ = fixDelaySamples(sensors, sampleTime);
  history_.resize(static_cast<std::size_t>(delay_) + 1);
}

int fixDelaySamples(const SensorParams& sensors, double sampleTime) {
  return static_cast<int>(std::lround(sensors.fixDelay / sampleTime));
}

void StateEstimator::start(const VehicleState& measured) {
  sample_ = 0;
  estimate_ = measured;
  for (int i = 0; i < 3; ++i) {
    axis_[i](0) = measured.position(i);
    axis_[i](1) = measured.velocity(i);
  }
  estimate_.angularVelocity = measured.angularVelocity - gyroBias_;
}

void StateEstimator::predict(double thrust, const ImuSample& imu) {
  const Vec3 rotation = imu.deltaAngle - sampleTime_ * gyroBias_;
  // The thrust's direction at the period's middle, from the gyro: a second-order error, not the
  // first-order one of the start's attitude held over the period.
  lastAcceleration_ = -(thrust / mass_) * (estimate_.attitude * expSO3(0.5 * rotation) * Vec3::UnitZ()) +
                      gravity_ * Vec3::UnitZ();
  // What the attitude's uncertainty does to the thrust's direction, as white acceleration.
  const Mat3 tilt = attitudeCovariance();
  lastAccelerationVariance_ = std::pow(thrust / mass_, 2) * 0.5 * (tilt(0, 0) + tilt(1, 1)) +
                              kModelAcceleration * kModelAcceleration;
  predictTranslation(lastAcceleration_, lastAccelerationVariance_);
  predictAttitude(rotation);
  for (int i = 0; i < 3; ++i) {
    estimate_.position(i) = axis_[i](0);
    estimate_.velocity(i) = axis_[i](1);
  }
}

void StateEstimator::predictTranslation(const Vec3& acceleration, double variance) {
  const double Ts = sampleTime_;
  Mat4 F = Mat4::Identity();
  F(0, 1) = Ts;
  F(0, 2) = 0.5 * Ts * Ts;
  F(1, 2) = Ts;
  const Vec4 G(0.5 * Ts * Ts, Ts, 0.0, 0.0);
  Mat4 Q = Mat4::Zero();
  Q.topLeftCorner<2, 2>() << Ts * Ts * Ts * Ts / 4, Ts * Ts * Ts / 2, Ts * Ts * Ts / 2, Ts * Ts;
  Q.topLeftCorner<2, 2>() *= variance;
  if (params_.disturbance == DisturbanceEstimate::On) {
    Q(2, 2) = params_.disturbanceWalk * params_.disturbanceWalk * Ts;
    Q(3, 3) = accelBiasWalk_ * accelBiasWalk_ * Ts;
  }
  for (int i = 0; i < 3; ++i) {
    axis_[i] = F * axis_[i] + G * acceleration(i);
    axisP_[i] = F * axisP_[i] * F.transpose() + Q;
  }
}

void StateEstimator::predictAttitude(const Vec3& rotation) {
  const double Ts = sampleTime_;
  estimate_.attitude = reorthonormalise(estimate_.attitude * expSO3(rotation));
  // The error R = R_hat exp(dtheta), in body axes: dtheta' = exp(-rotation) dtheta - Ts dbias.
  Mat6 F = Mat6::Identity();
  F.topLeftCorner<3, 3>() = expSO3(rotation).transpose();
  F.topRightCorner<3, 3>() = -Ts * Mat3::Identity();
  Mat6 Q = Mat6::Zero();
  Q.topLeftCorner<3, 3>() = Mat3::Identity() * std::pow(Ts * rateSigma_, 2);
  Q.bottomRightCorner<3, 3>() = Mat3::Identity() * gyroBiasWalk_ * gyroBiasWalk_ * Ts;
  attitudeP_ = F * attitudeP_ * F.transpose() + Q;
}

void StateEstimator::updateAttitude(const Mat3& measured) {
  Eigen::Matrix<double, 6, 1> dx = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>().setIdentity();
  const Vec3 innovation = logSO3(estimate_.attitude.transpose() * measured);
  if (kalmanUpdate<6, 3>(dx, attitudeP_, H, innovation, Mat3::Identity() * attitudeSigma_ * attitudeSigma_)) {
    estimate_.attitude = reorthonormalise(estimate_.attitude * expSO3(dx.head<3>()));
    gyroBias_ += dx.tail<3>();
  }
  if (attitudeSigma_ == 0.0) {  // an exact report is the attitude, known exactly
    estimate_.attitude = measured;
    forgetVariance(attitudeP_, 0, 3);
  }
}

void StateEstimator::updateFix(const PositionFix& fix) {
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Matrix2d Rn = Eigen::Vector2d(positionSigma_ * positionSigma_, velocitySigma_ * velocitySigma_).asDiagonal();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d z(fix.position(i), fix.velocity(i));
    kalmanUpdate<4, 2>(axis_[i], axisP_[i], H, z - H * axis_[i], Rn);
    if (positionSigma_ == 0.0) {
      axis_[i](0) = z(0);
      forgetVariance(axisP_[i], 0, 1);
    }
    if (velocitySigma_ == 0.0) {
      axis_[i](1) = z(1);
      forgetVariance(axisP_[i], 1, 1);
    }
  }
}

void StateEstimator::updateAccelerometer(const Vec3& residual) {
  // The accelerometer's residual measures the disturbance plus the accelerometer's bias (taken in
  // inertial axes: docs/estimation.md).
  const Eigen::Matrix<double, 1, 4> H(0.0, 0.0, 1.0, 1.0);
  const Eigen::Matrix<double, 1, 1> Rn(accelSigma_ * accelSigma_);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Matrix<double, 1, 1> innovation(residual(i) - H * axis_[i]);
    kalmanUpdate<4, 1>(axis_[i], axisP_[i], H, innovation, Rn);
    if (accelSigma_ == 0.0 && axisP_[i](3, 3) == 0.0) {  // the bias known: so is the disturbance
      axis_[i](2) = residual(i) - axis_[i](3);
      forgetVariance(axisP_[i], 2, 1);
    }
  }
}

void StateEstimator::update(const VehicleState& measured, const PositionFix* fix, const ImuSample& imu, double thrust) {
  ++sample_;
  updateAttitude(measured.attitude);
  Step& now = stepAt(sample_);
  now.acceleration = lastAcceleration_;
  now.accelerationVariance = lastAccelerationVariance_;
  // The specific force less the thrust's share, turned to inertial axes: the non-thrust force
  // per unit of the controllers' mass, which is the disturbance (a wrong mass included).
  now.residual = estimate_.attitude * (imu.specificForce + (thrust / mass_) * Vec3::UnitZ());
  for (int i = 0; i < 3; ++i) {
    now.prior[i] = axis_[i];
    now.priorP[i] = axisP_[i];
  }
  if (fix && delay_ > 0) {
    fuseDelayedFix(*fix);
  } else {
    if (fix) updateFix(*fix);
    if (params_.disturbance == DisturbanceEstimate::On) updateAccelerometer(now.residual);
  }
  for (int i = 0; i < 3; ++i) {
    estimate_.position(i) = axis_[i](0);
    estimate_.velocity(i) = axis_[i](1);
  }
  estimate_.angularVelocity = measured.angularVelocity - gyroBias_;
}

void StateEstimator::fuseDelayedFix(const PositionFix& fix) {
  // The linear filter's exact answer to a late measurement: back to the prior at the fix's time
  // of validity, fuse it there, and replay the buffered thrust accelerations and accelerometer
  // residuals to now (the samples' priors rewritten, so that the next fix builds on this one).
  // A fix valid at or before start() is the start's own measurement: already in the estimate.
  const long valid = sample_ - delay_;
  if (valid < 1) {
    if (params_.disturbance == DisturbanceEstimate::On) updateAccelerometer(stepAt(sample_).residual);
    return;
  }
  for (long k = valid; k <= sample_; ++k) {
    Step& step = stepAt(k);
    if (k == valid) {
      for (int i = 0; i < 3; ++i) {
        axis_[i] = step.prior[i];
        axisP_[i] = step.priorP[i];
      }
      updateFix(fix);
    } else {
      predictTranslation(step.acceleration, step.accelerationVariance);
      for (int i = 0; i < 3; ++i) {
        step.prior[i] = axis_[i];
        step.priorP[i] = axisP_[i];
      }
    }
    if (params_.disturbance == DisturbanceEstimate::On) updateAccelerometer(step.residual);
  }
}

Vec3 StateEstimator::disturbance() const { return Vec3(axis_[0](2), axis_[1](2), axis_[2](2)); }

Mat3 StateEstimator::positionCovariance() const {
  return Vec3(axisP_[0](0, 0), axisP_[1](0, 0), axisP_[2](0, 0)).asDiagonal();
}

Mat3 StateEstimator::disturbanceCovariance() const {
  return Vec3(axisP_[0](2, 2), axisP_[1](2, 2), axisP_[2](2, 2)).asDiagonal();
}

Mat6 StateEstimator::positionVelocityCovariance() const {
  Mat6 P = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    P(i, i) = axisP_[i](0, 0);
    P(i, i + 3) = P(i + 3, i) = axisP_[i](0, 1);
    P(i + 3, i + 3) = axisP_[i](1, 1);
  }
  return P;
}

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

#include "core/plant/so3.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace mpc {

Vec3 vee(const Mat3& s) { return Vec3(s(2, 1) - s(1, 2), s(0, 2) - s(2, 0), s(1, 0) - s(0, 1)) * 0.5; }

Mat3 rotationFromEuler(double roll, double pitch, double yaw) {
  const double cf = std::cos(roll), sf = std::sin(roll);
  const double ct = std::cos(pitch), st = std::sin(pitch);
  const double cp = std::cos(yaw), sp = std::sin(yaw);
  Mat3 R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return R;
}

Vec3 eulerFromRotation(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) > 1.0 - 1e-12) {
    // Gimbal lock: only yaw - roll (or yaw + roll) is defined; put it all in yaw.
    return Vec3(0.0, pitch, std::atan2(-R(0, 1), R(1, 1)));
  }
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

Mat3 expSO3(const Vec3& w) {
  const double theta = w.norm();
  const Mat3 W = skew(w);
  if (theta < 1e-8) return Mat3::Identity() + W + 0.5 * W * W;
  return Mat3::Identity() + (std::sin(theta) / theta) * W +
         ((1.0 - std::cos(theta)) / (theta * theta)) * W * W;
}

Vec3 logSO3(const Mat3& R) {
  const double cosTheta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double theta = std::acos(cosTheta);
  if (theta < 1e-6) return vee(R - R.transpose());  // first order, exact enough near identity
  if (M_PI - theta < 1e-6) {
    // Near a half turn the antisymmetric part vanishes: take the axis from R + I.
    const Mat3 B = 0.5 * (R + Mat3::Identity());
    Eigen::Index col = 0;
    B.diagonal().maxCoeff(&col);
    Vec3 axis = B.col(col).normalized();
    return theta * axis;
  }
  return (theta / (2.0 * std::sin(theta))) * Vec3(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
}

Mat3 projectToSO3(const Mat3& M) {
  Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Mat3 reorthonormalise(const Mat3& nearlyRotation) {
  if (!(orthonormalityError(nearlyRotation) < 1e-4)) return projectToSO3(nearlyRotation);
  Mat3 R = nearlyRotation;
  for (int i = 0; i < 2; ++i) R = 0.5 * (R + R.inverse().transpose());
  return R;
}

double orthonormalityError(const Mat3& R) { return (R.transpose() * R - Mat3::Identity()).norm(); }

Mat3 attitudeFromThrustDirection(const Vec3& b3, double yaw) {
  const Vec3 b1c(std::cos(yaw), std::sin(yaw), 0.0);
  Vec3 b2 = b3.cross(b1c);
  if (b2.norm() < 1e-9) b2 = b3.cross(Vec3::UnitX());  // thrust along the heading: any b2 will do
  b2.normalize();
  Mat3 R;
  R.col(0) = b2.cross(b3);
  R.col(1) = b2;
  R.col(2) = b3;
  return R;
}

}  // namespace mpc

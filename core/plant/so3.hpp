#pragma once
// Rotation helpers on SO(3). Frame: the paper's inertial frame (e1, e2, e3) with e3 pointing down;
// R maps body coordinates to inertial coordinates.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mpc {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Inline: it sits in the attitude MPC's stage Jacobian, evaluated 80 times per cost evaluation.
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}
Vec3 vee(const Mat3& skewSymmetric);

// Euler ZYX: R = Rz(yaw) * Ry(pitch) * Rx(roll), as in the paper's eq. (1) (corrected).
Mat3 rotationFromEuler(double roll, double pitch, double yaw);
// Returns (roll, pitch, yaw); pitch in [-pi/2, pi/2].
Vec3 eulerFromRotation(const Mat3& R);

Mat3 expSO3(const Vec3& rotationVector);
Vec3 logSO3(const Mat3& R);
// Nearest rotation matrix in the Frobenius norm.
Mat3 projectToSO3(const Mat3& M);
// The same for a matrix within 1e-4 of a rotation (an integrator's step drifts by far less), by
// Newton's iteration for the polar factor (quadratic: two steps reach rounding); farther off,
// projectToSO3.
Mat3 reorthonormalise(const Mat3& nearlyRotation);
double orthonormalityError(const Mat3& R);

// The rotation whose third column is the unit thrust direction b3 = R e3 (eq. 14), with heading
// `yaw`: b2 = b3 x [cos yaw, sin yaw, 0] normalised, b1 = b2 x b3.
Mat3 attitudeFromThrustDirection(const Vec3& b3, double yaw);

}  // namespace mpc

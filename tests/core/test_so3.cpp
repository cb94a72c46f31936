#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/so3.hpp"

using namespace mpc;

TEST(So3, EulerMatchesZyxComposition) {
  const double roll = 0.3, pitch = -0.4, yaw = 1.2;
  const Mat3 expected = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                         Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  EXPECT_LT((rotationFromEuler(roll, pitch, yaw) - expected).norm(), 1e-14);
}

TEST(So3, EulerRoundTrips) {
  for (double roll = -3.0; roll <= 3.0; roll += 0.5)
    for (double pitch = -1.5; pitch <= 1.5; pitch += 0.25)
      for (double yaw = -3.0; yaw <= 3.0; yaw += 0.5) {
        const Vec3 e = eulerFromRotation(rotationFromEuler(roll, pitch, yaw));
        EXPECT_NEAR(e.x(), roll, 1e-9);
        EXPECT_NEAR(e.y(), pitch, 1e-9);
        EXPECT_NEAR(e.z(), yaw, 1e-9);
      }
}

TEST(So3, ExpAndLogAreInverse) {
  for (const Vec3& w : {Vec3(0.1, -0.2, 0.3), Vec3(1e-9, 0, 0), Vec3(0, 3.1, 0), Vec3(2.0, 1.0, -0.5)}) {
    const Mat3 R = expSO3(w);
    EXPECT_LT(orthonormalityError(R), 1e-12);
    EXPECT_LT((logSO3(R) - w).norm(), 1e-7) << w.transpose();
  }
}

TEST(So3, ProjectionRestoresOrthonormality) {
  Mat3 M = rotationFromEuler(0.2, 0.1, -0.3);
  M(0, 1) += 1e-3;
  const Mat3 R = projectToSO3(M);
  EXPECT_LT(orthonormalityError(R), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_LT((R - M).norm(), 2e-3);
}

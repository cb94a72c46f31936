#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "core/plant/so3.hpp"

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

// The plant's per-step projection: the same nearest rotation as the SVD for an integrator's
// drift, and the SVD's answer for a matrix too far off for Newton's iteration.
TEST(So3, ReorthonormaliseIsTheNearestRotation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double drift : {1e-9, 1e-6, 1e-4, 0.3}) {
    for (int k = 0; k < 20; ++k) {
      Mat3 M = expSO3(Vec3(u(rng), u(rng), u(rng)));
      for (int i = 0; i < 9; ++i) M.data()[i] += drift * u(rng);
      const Mat3 R = reorthonormalise(M);
      EXPECT_LT((R - projectToSO3(M)).norm(), 1e-14) << "drift " << drift;
      EXPECT_LT(orthonormalityError(R), 1e-14) << "drift " << drift;
    }
  }
}

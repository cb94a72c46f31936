#include <gtest/gtest.h>

#include "core/plant/vehicle.hpp"

using namespace mpc;

TEST(Plant, HoverIsAnEquilibrium) {
  VehicleParams p;
  VehicleState s;
  s.position = Vec3(1, 2, 3);
  for (int i = 0; i < 100; ++i) s = integratePlant(p, s, p.mass * p.gravity, Vec3::Zero(), 0.1, 10);
  EXPECT_LT((s.position - Vec3(1, 2, 3)).norm(), 1e-9);
  EXPECT_LT(s.velocity.norm(), 1e-9);
  EXPECT_LT((s.attitude - Mat3::Identity()).norm(), 1e-12);
}

TEST(Plant, FreeFallMatchesClosedForm) {
  VehicleParams p;
  VehicleState s;
  s.velocity = Vec3(1.0, -0.5, -2.0);
  const double t = 1.7;
  s = integratePlant(p, VehicleState(s), 0.0, Vec3::Zero(), t, 17);
  const Vec3 expected = Vec3(1.0, -0.5, -2.0) * t + 0.5 * p.gravity * t * t * Vec3::UnitZ();  // e3 is down
  EXPECT_LT((s.position - expected).norm(), 1e-9);
  EXPECT_LT((s.velocity - (Vec3(1.0, -0.5, -2.0) + p.gravity * t * Vec3::UnitZ())).norm(), 1e-9);
}

TEST(Plant, ConstantThrustClimbMatchesClosedForm) {
  VehicleParams p;
  VehicleState s;
  const double thrust = 1.5 * p.mass * p.gravity, t = 2.0;
  s = integratePlant(p, s, thrust, Vec3::Zero(), t, 20);
  const double acceleration = p.gravity - thrust / p.mass;  // negative: up, against e3
  EXPECT_NEAR(s.position.z(), 0.5 * acceleration * t * t, 1e-9);
  EXPECT_LT(s.position.z(), 0.0);
  EXPECT_NEAR(s.velocity.z(), acceleration * t, 1e-9);
}

TEST(Plant, SpinAboutPrincipalAxisMatchesClosedForm) {
  VehicleParams p;
  VehicleState s;
  s.angularVelocity = Vec3(0, 0, 0.8);
  s = integratePlant(p, s, p.mass * p.gravity, Vec3::Zero(), 2.0, 200);
  EXPECT_LT((s.attitude - rotationFromEuler(0, 0, 1.6)).norm(), 1e-9);
}

TEST(Plant, AttitudeStaysOrthonormalOverALongTumblingRun) {
  VehicleParams p;
  VehicleState s;
  s.angularVelocity = Vec3(1.0, 2.0, -3.0);
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    s = integratePlant(p, s, 60.0, Vec3(0.1, -0.2, 0.05), 0.1, 10);
    worst = std::max(worst, orthonormalityError(s.attitude));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(s.attitude.determinant(), 1.0, 1e-9);
}

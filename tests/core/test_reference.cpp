#include <gtest/gtest.h>

#include "core/reference.hpp"

using namespace mpc;

TEST(Reference, PolylineIsFlownAtConstantSpeedThenHeld) {
  ReferenceSpec spec;
  spec.waypoints = {Vec3(0, 0, 2), Vec3(3, 0, 2), Vec3(3, 4, 2)};
  spec.speed = 0.5;
  const PolylineReference ref(spec);
  EXPECT_DOUBLE_EQ(ref.travelTime(), 14.0);
  EXPECT_LT((ref.at(2.0).position - Vec3(1, 0, 2)).norm(), 1e-12);
  EXPECT_LT((ref.at(2.0).velocity - Vec3(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((ref.at(8.0).position - Vec3(3, 1, 2)).norm(), 1e-12);
  EXPECT_LT((ref.at(8.0).velocity - Vec3(0, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT((ref.at(20.0).position - Vec3(3, 4, 2)).norm(), 1e-12);
  EXPECT_EQ(ref.at(20.0).velocity, Vec3::Zero());
}

TEST(Reference, RepeatedWaypointsDoNotProduceNaN) {
  ReferenceSpec spec;
  spec.waypoints = {Vec3(0, 0, 2), Vec3(0, 0, 2), Vec3(1, 0, 2)};
  const PolylineReference ref(spec);
  for (double t = 0.0; t < 3.0; t += 0.1) EXPECT_TRUE(ref.at(t).position.allFinite() && ref.at(t).velocity.allFinite());
}

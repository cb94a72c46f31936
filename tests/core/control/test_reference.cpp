#include <gtest/gtest.h>

#include "core/control/reference.hpp"

#include <algorithm>
#include <cmath>

using namespace mpc;

TEST(Reference, PolylineIsFlownAtConstantSpeedThenHeld) {
  ReferenceSpec spec;
  spec.profile = ReferenceProfile::Constant;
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

TEST(Reference, ConstantProfileIsThePapersReading) {
  ReferenceSpec spec;
  spec.profile = ReferenceProfile::Constant;
  spec.waypoints = {Vec3(0, 0, 2), Vec3(3, 0, 2)};
  const PolylineReference ref(spec);
  EXPECT_DOUBLE_EQ(ref.travelTime(), 6.0);
  EXPECT_EQ(ref.at(0.0).velocity, Vec3(0.5, 0, 0));  // moving from t = 0
  EXPECT_TRUE(ref.startsMoving());
  EXPECT_EQ(ref.at(3.0).acceleration, Vec3::Zero());
}

// The smooth profile's velocity and acceleration are the exact derivatives of its position, its
// acceleration never exceeds the limit, and it is at rest at the start, at every corner and at
// the end.
TEST(Reference, SmoothProfileIsExactBoundedAndRestsAtCorners) {
  for (double acceleration : {0.25, 0.5, 2.0}) {
    ReferenceSpec spec;
    spec.waypoints = {Vec3(0, 0, 2), Vec3(3, 0, 2), Vec3(3, 4, 2), Vec3(3, 4.1, 2)};  // the last too short to reach speed
    spec.acceleration = acceleration;
    const PolylineReference ref(spec);
    EXPECT_FALSE(ref.startsMoving());
    EXPECT_EQ(ref.at(0.0).velocity, Vec3::Zero());
    const double h = 1e-5;
    double maxAcceleration = 0.0, maxSpeed = 0.0;
    for (double t = h; t < ref.travelTime() - h; t += 0.01) {
      const ReferenceSample r = ref.at(t);
      const Vec3 v = (ref.at(t + h).position - ref.at(t - h).position) / (2 * h);
      const Vec3 a = (ref.at(t + h).velocity - ref.at(t - h).velocity) / (2 * h);
      ASSERT_LT((v - r.velocity).norm(), 1e-6) << "t = " << t;
      ASSERT_LT((a - r.acceleration).norm(), 1e-4) << "t = " << t;
      maxAcceleration = std::max(maxAcceleration, r.acceleration.norm());
      maxSpeed = std::max(maxSpeed, r.velocity.norm());
    }
    EXPECT_LE(maxAcceleration, acceleration * (1 + 1e-9));
    EXPECT_GT(maxAcceleration, 0.99 * acceleration);
    EXPECT_NEAR(maxSpeed, spec.speed, 1e-3);
    // Rest at each waypoint: 3 m then 4 m at 0.5 m/s, each with one ramp time 2 v / a more; the
    // 0.1 m segment at the speed it can reach, sqrt(L a / 2).
    const double ramp = 2 * spec.speed / acceleration;
    const double v3 = std::min(spec.speed, std::sqrt(0.1 * acceleration / 2));
    EXPECT_NEAR(ref.travelTime(), 6 + ramp + 8 + ramp + 0.1 / v3 + 2 * v3 / acceleration, 1e-9);
    for (double corner : {6 + ramp, 14 + 2 * ramp}) {
      EXPECT_LT(ref.at(corner).velocity.norm(), 1e-9);
      EXPECT_LT(ref.at(corner).acceleration.norm(), 1e-9);
    }
    EXPECT_LT((ref.at(ref.travelTime() - 1e-9).position - spec.waypoints.back()).norm(), 1e-6);
    EXPECT_EQ(ref.at(ref.travelTime() + 1).velocity, Vec3::Zero());
    EXPECT_NEAR(ref.length(), 3 + 4 + 0.1, 1e-12);
  }
}

// Mission timing: a hold keeps the reference at rest at its waypoint, a segment speed applies to
// its own segment only, and lists shorter than the waypoints mean "no hold" / `speed`.
TEST(Reference, HoldsAndSegmentSpeeds) {
  ReferenceSpec spec;
  spec.profile = ReferenceProfile::Constant;
  spec.waypoints = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 3, 0), Vec3(2, 3, -1)};
  spec.speed = 0.5;
  spec.holdTimes = {1.0, 2.0};      // 1 s at the start, 2 s at the second waypoint
  spec.segmentSpeeds = {1.0, 3.0};  // the last segment flies at `speed`
  const PolylineReference ref(spec);
  EXPECT_DOUBLE_EQ(ref.travelTime(), 1.0 + 2.0 + 2.0 + 1.0 + 2.0);
  EXPECT_EQ(ref.at(0.0).velocity, Vec3::Zero());  // held at the start
  EXPECT_EQ(ref.at(0.5).position, Vec3(0, 0, 0));
  EXPECT_LT((ref.at(2.0).position - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((ref.at(2.0).velocity - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((ref.at(4.0).position - Vec3(2, 0, 0)).norm(), 1e-12);  // holding 3..5 s
  EXPECT_EQ(ref.at(4.0).velocity, Vec3::Zero());
  EXPECT_LT((ref.at(5.5).position - Vec3(2, 1.5, 0)).norm(), 1e-12);
  EXPECT_LT((ref.at(5.5).velocity - Vec3(0, 3, 0)).norm(), 1e-12);
  EXPECT_LT((ref.at(7.0).velocity - Vec3(0, 0, -0.5)).norm(), 1e-12);
  EXPECT_EQ(ref.at(9.0).position, Vec3(2, 3, -1));
}

TEST(Reference, WaypointEditsKeepHoldsAndSpeedsWithTheirPlaces) {
  ReferenceSpec spec;
  spec.waypoints = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  spec.holdTimes = {0, 5, 0};
  spec.segmentSpeeds = {1, 2};
  insertWaypoint(spec, 2, Vec3(1.5, 1, 0));  // cuts the 2 m/s segment
  EXPECT_EQ(spec.holdTimes, (std::vector<double>{0, 5, 0, 0}));
  EXPECT_EQ(spec.segmentSpeeds, (std::vector<double>{1, 2, 2}));
  removeWaypoint(spec, 1);  // the held waypoint: its hold goes, segments 0 and 1 merge
  EXPECT_EQ(spec.holdTimes, (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(spec.segmentSpeeds, (std::vector<double>{1, 2}));
  removeWaypoint(spec, 2);  // the last one
  EXPECT_EQ(spec.waypoints.size(), 2u);
  EXPECT_EQ(spec.segmentSpeeds, (std::vector<double>{1}));
}

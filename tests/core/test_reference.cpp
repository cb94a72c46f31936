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

// Mission timing: a hold keeps the reference at rest at its waypoint, a segment speed applies to
// its own segment only, and lists shorter than the waypoints mean "no hold" / `speed`.
TEST(Reference, HoldsAndSegmentSpeeds) {
  ReferenceSpec spec;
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

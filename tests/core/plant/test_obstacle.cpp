// Closest approach of a flown segment to each obstacle shape: the continuous-path clearance
// that the collision check, the summaries and the planner's trail rest on.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/plant/obstacle.hpp"

using namespace mpc;

namespace {
// Brute force: the least signed distance at many points along the segment (obstacle moving).
double sampled(const Obstacle& o, const Vec3& a, double ta, const Vec3& b, double tb, int n = 20000) {
  double best = 1e300;
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    best = std::min(best, o.at(ta + s * (tb - ta)).signedDistance(a + s * (b - a)));
  }
  return best;
}
}  // namespace

TEST(ObstacleSegment, SphereClosestApproachIsInsideTheSegment) {
  const Obstacle o = Obstacle::sphere(Vec3(0, 0, 0), 0.5);
  // A chord 1.2 m long passing 0.3 m from the centre: both ends 0.67 m out, yet it enters by 0.2 m.
  const Vec3 a(-0.6, 0.3, 0), b(0.6, 0.3, 0);
  EXPECT_GT(o.signedDistance(a), 0.1);
  EXPECT_GT(o.signedDistance(b), 0.1);
  EXPECT_NEAR(o.signedDistanceAlong(a, 0.0, b, 0.1), -0.2, 1e-12);
  EXPECT_NEAR(o.signedDistanceAlong(a, 0.0, b, 0.1), sampled(o, a, 0.0, b, 0.1), 1e-6);
  // The closest point beyond an end: the end point's own distance.
  EXPECT_NEAR(o.signedDistanceAlong(Vec3(1, 0, 0), 0.0, Vec3(2, 0, 0), 0.1), 0.5, 1e-12);
  // A degenerate segment is its point.
  EXPECT_NEAR(o.signedDistanceAlong(Vec3(0, 0, 2), 0.0, Vec3(0, 0, 2), 0.1), 1.5, 1e-12);
}

TEST(ObstacleSegment, CylinderIgnoresTheVerticalAndCatchesAPassThroughItsAxis) {
  // The pole: radius 0.1 m, flown through at 12 m/s sampled every 0.1 s.
  const Obstacle pole = Obstacle::cylinder(Vec3(30, 0, -5), 0.1);
  const Vec3 a(29.4, 0.0, -1.0), b(30.6, 0.0, -1.3);
  EXPECT_GT(pole.signedDistance(a), 0.49);  // the samples see half a metre of clearance
  EXPECT_GT(pole.signedDistance(b), 0.49);
  EXPECT_NEAR(pole.signedDistanceAlong(a, 5.5, b, 5.6), -0.1, 1e-12);
  // Oblique, vertical extent irrelevant.
  const Vec3 c(29.0, -1.0, 3.0), d(31.0, 0.5, -7.0);
  EXPECT_NEAR(pole.signedDistanceAlong(c, 0.0, d, 1.0), sampled(pole, c, 0.0, d, 1.0), 1e-6);
}

TEST(ObstacleSegment, MovingSphereUsesTheRelativeMotion) {
  // The vehicle hovers; a sphere crosses it between two samples: the sampled distances are 0.4 m
  // at both instants, the relative motion passes straight through.
  Obstacle o = Obstacle::sphere(Vec3(-0.9, 0, 0), 0.5);
  o.velocity = Vec3(18.0, 0, 0);  // 1.8 m in 0.1 s
  const Vec3 p(0, 0, 0);
  EXPECT_NEAR(o.at(0.0).signedDistance(p), 0.4, 1e-12);
  EXPECT_NEAR(o.at(0.1).signedDistance(p), 0.4, 1e-12);
  EXPECT_NEAR(o.signedDistanceAlong(p, 0.0, p, 0.1), -0.5, 1e-12);
  // Both moving, in parallel at the same velocity: the clearance stays what it is.
  const Vec3 q0(-0.9, 1.0, 0), q1 = q0 + 0.1 * o.velocity;
  EXPECT_NEAR(o.signedDistanceAlong(q0, 0.0, q1, 0.1), 0.5, 1e-12);
  // An oblique crossing against brute force, with a time offset (ta != 0).
  o.velocity = Vec3(3.0, -2.0, 1.0);
  const Vec3 a(1.0, 2.0, -1.0), b(-1.0, -0.5, 0.8);
  EXPECT_NEAR(o.signedDistanceAlong(a, 2.0, b, 2.7), sampled(o, a, 2.0, b, 2.7), 1e-6);
}

TEST(ObstacleSegment, PathMinimumAndTheBroadPhaseAgreeWithTheExhaustiveOne) {
  std::vector<Obstacle> field;
  for (int i = 0; i < 400; ++i) {
    Obstacle o = (i % 2) ? Obstacle::cylinder(Vec3(0.37 * i - 70, 0.11 * (i % 17) - 1, 0), 0.05 + 0.01 * (i % 7))
                         : Obstacle::sphere(Vec3(0.29 * i - 60, 0.07 * (i % 13) - 0.5, -1.0 + 0.05 * (i % 5)), 0.1 + 0.02 * (i % 9));
    if (i % 3 == 0) o.velocity = Vec3(0.5 * (i % 4) - 1, 0.2, 0.0);
    field.push_back(o);
  }
  std::vector<Vec3> points;
  for (int j = 0; j <= 10; ++j) points.push_back(Vec3(-5.0 + 0.15 * j, 0.02 * j * j, -1.0));
  for (double shift = -40; shift <= 40; shift += 2.5) {
    std::vector<Vec3> moved = points;
    for (Vec3& p : moved) p.x() += shift;
    const FlownPath path{moved.data(), static_cast<int>(moved.size()), 3.0, 0.01};
    double exhaustive = 1e300;
    for (const Obstacle& o : field) exhaustive = std::min(exhaustive, signedDistanceAlong(o, path));
    EXPECT_EQ(minSignedDistanceAlong(field, path), exhaustive) << shift;
  }
  EXPECT_EQ(minSignedDistanceAlong({}, FlownPath{points.data(), 11, 0.0, 0.01}), std::numeric_limits<double>::infinity());
}

// The shapes' path minimum skips segments by a Lipschitz bound and a convex shape's segment search
// by a subgradient at its ends: both against brute force over every segment, for paths that dip
// past corners between their points (the ends far, the middle near), still and moving shapes (a
// climbing cylinder's ends climb with it: Obstacle::at moves the altitudes too).
TEST(ObstacleSegment, ShapesPathMinimumMatchesBruteForce) {
  std::vector<Obstacle> shapes = {Obstacle::box(Vec3(0, 0, -2), Vec3(2, 1, 3), 0.4),
                                  Obstacle::prism({{-1, -1}, {1, -1}, {1, -0.5}, {-0.5, -0.5}, {-0.5, 1}, {-1, 1}}, 0.5, 3.0),
                                  Obstacle::prism({{-1, -1}, {-1, 1}, {1, 1}, {1, -1}}, 0.0, 2.0),  // clockwise
                                  Obstacle::cylinder(Vec3(0, 0, 0), 0.7)};
  shapes[3].bottom = 1.0;
  shapes[3].top = 2.5;
  int dips = 0;
  for (int moving = 0; moving < 2; ++moving) {
    for (Obstacle o : shapes) {
      if (moving) o.velocity = Vec3(0.8, -0.3, 0.1);
      for (double offset = -2.0; offset <= 2.0; offset += 0.25) {
        // Ten 0.3 m segments bending past the shape at a height inside its vertical extent.
        std::vector<Vec3> points;
        for (int j = 0; j <= 10; ++j) points.push_back(Vec3(-1.5 + 0.3 * j, offset + 0.03 * j * j - 1.0, -1.8 + 0.02 * j));
        const FlownPath path{points.data(), 11, 1.0, 0.05};
        double brute = 1e300, atPoints = 1e300;
        for (int j = 0; j <= 10; ++j) atPoints = std::min(atPoints, o.at(1.0 + 0.05 * j).signedDistance(points[j]));
        for (int j = 1; j <= 10; ++j)
          brute = std::min(brute, sampled(o, points[j - 1], 1.0 + 0.05 * (j - 1), points[j], 1.0 + 0.05 * j, 4000));
        // At most the sampled least (nothing missed; to the search tolerance), at least it less the samples' spacing.
        const double along = signedDistanceAlong(o, path);
        EXPECT_LE(along, brute + 2e-7) << toString(o.shape) << " offset " << offset << " moving " << moving;
        EXPECT_GE(along, brute - 1e-4) << toString(o.shape) << " offset " << offset << " moving " << moving;
        if (brute < atPoints - 1e-3) ++dips;
      }
    }
  }
  EXPECT_GT(dips, 10);  // the paths do dip between their points
}

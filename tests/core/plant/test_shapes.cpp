// The mission world's shapes: signed distances and gradients against finite differences, convex
// parts of non-convex footprints, supporting planes that hold no point of their part, fences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/plant/shapes.hpp"

namespace mpc {
namespace {

using Vec2 = Eigen::Vector2d;

const std::vector<Vec2> kL{{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}};  // an L, counter-clockwise

std::vector<Obstacle> shapes() {
  std::vector<Obstacle> all;
  all.push_back(Obstacle::box(Vec3(1, 2, -3), Vec3(4, 2, 3), 0.6));
  all.push_back(Obstacle::prism(kL, 1.0, 5.0));
  std::vector<Vec2> clockwise(kL.rbegin(), kL.rend());
  all.push_back(Obstacle::prism(clockwise, -std::numeric_limits<double>::infinity(), 4.0));
  Obstacle mast = Obstacle::cylinder(Vec3(3, -1, 0), 1.5);
  mast.bottom = 0.5;
  mast.top = 3.0;
  all.push_back(mast);
  return all;
}

// Central differences agree with the analytic gradient wherever the distance is smooth: points
// are kept away from the kinks (where a small step changes the nearest face).
TEST(Shapes, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4.0, 9.0);
  const double h = 1e-6;
  for (const Obstacle& o : shapes()) {
    int checked = 0;
    for (int k = 0; k < 4000 && checked < 300; ++k) {
      const Vec3 p(u(rng), u(rng), -u(rng) * 0.8);
      Vec3 g;
      const double d = o.signedDistance(p, &g);
      Vec3 fd;
      bool smooth = true;
      for (int a = 0; a < 3; ++a) {
        Vec3 e = Vec3::Zero();
        e(a) = h;
        fd(a) = (o.signedDistance(p + e) - o.signedDistance(p - e)) / (2 * h);
        Vec3 g1, g2;
        o.signedDistance(p + 1e3 * e, &g1);
        o.signedDistance(p - 1e3 * e, &g2);
        smooth = smooth && (g1 - g2).norm() < 1e-3;
      }
      if (!smooth) continue;
      ++checked;
      EXPECT_NEAR((g - fd).norm(), 0.0, 1e-6) << toString(o.shape) << " at " << p.transpose() << " d=" << d;
      EXPECT_NEAR(g.norm(), 1.0, 1e-12);
    }
    EXPECT_GT(checked, 100) << toString(o.shape);
  }
}

TEST(Shapes, SignedDistanceKnownValues) {
  const Obstacle box = Obstacle::box(Vec3(0, 0, -2), Vec3(2, 4, 2), 0.0);  // altitudes 1 to 3
  EXPECT_NEAR(box.signedDistance(Vec3(0, 0, -2)), -1.0, 1e-12);
  EXPECT_NEAR(box.signedDistance(Vec3(3, 0, -2)), 2.0, 1e-12);
  EXPECT_NEAR(box.signedDistance(Vec3(4, 5, -2)), std::hypot(3.0, 3.0), 1e-12);
  const Obstacle turned = Obstacle::box(Vec3(0, 0, -2), Vec3(2, 4, 2), M_PI / 2);  // long side along x now
  EXPECT_NEAR(turned.signedDistance(Vec3(3, 0, -2)), 1.0, 1e-12);
  const Obstacle l = Obstacle::prism(kL, 1.0, 5.0);
  EXPECT_NEAR(l.signedDistance(Vec3(4, 4, -3)), 2.0, 1e-12);  // in the L's notch
  EXPECT_NEAR(l.signedDistance(Vec3(7, 3, -3)), std::hypot(1.0, 1.0), 1e-12);  // off its corner
  EXPECT_NEAR(l.signedDistance(Vec3(1, 1, -3)), -1.0, 1e-12);
  EXPECT_NEAR(l.signedDistance(Vec3(1, 1, -7)), 2.0, 1e-12);  // 2 m above its top
  EXPECT_NEAR(l.signedDistance(Vec3(1, 1, 0)), 1.0, 1e-12);   // under its bottom
  Obstacle mast = Obstacle::cylinder(Vec3(0, 0, 0), 1.0);
  mast.top = 4.0;
  EXPECT_NEAR(mast.signedDistance(Vec3(0, 0, -5)), 1.0, 1e-12);
  EXPECT_NEAR(mast.signedDistance(Vec3(0, 0, 100)), -1.0, 1e-12);  // no bottom: down forever
}

TEST(Shapes, ConvexPiecesCoverTheFootprint) {
  for (const std::vector<Vec2>& polygon : {kL, std::vector<Vec2>(kL.rbegin(), kL.rend())}) {
    const std::vector<ConvexPart> parts = convexPieces(polygon, 0, 1);
    EXPECT_EQ(parts.size(), 2u);  // an L is two rectangles
    double area = 0;
    for (const ConvexPart& p : parts) {
      EXPECT_TRUE(isConvex(p.vertices));
      area += signedArea(p.vertices);
      int internal = 0;
      for (char e : p.external) internal += e ? 0 : 1;
      EXPECT_EQ(internal, 1);  // the diagonal between them
    }
    EXPECT_NEAR(area, 20.0, 1e-12);
  }
  // A star-like footprint with several reflex corners: the pieces' union is the polygon.
  const std::vector<Vec2> comb{{0, 0}, {10, 0}, {10, 6}, {8, 6}, {8, 2}, {6, 2}, {6, 6}, {4, 6}, {4, 2}, {2, 2}, {2, 6}, {0, 6}};
  const std::vector<ConvexPart> parts = convexPieces(comb, 0, 1);
  double area = 0;
  for (const ConvexPart& p : parts) {
    EXPECT_TRUE(isConvex(p.vertices));
    area += signedArea(p.vertices);
  }
  EXPECT_NEAR(area, signedArea(comb), 1e-9);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 11.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p(u(rng), u(rng), -0.5);
    double nearest = std::numeric_limits<double>::infinity();
    for (const ConvexPart& part : parts) nearest = std::min(nearest, part.signedDistance(p));
    const double whole = polygonSignedDistance(comb, p.head<2>());
    // Outside, the union's distance is the nearest part's; inside, a point is inside some part.
    if (whole > 0) EXPECT_NEAR(nearest, whole, 1e-9);
    else EXPECT_LE(nearest, 1e-12);
  }
}

// The halfspace of a supporting plane contains no corner of its part (so none of its points: the
// part is their convex hull), and the plane passes at the part's distance when p is outside.
TEST(Shapes, SupportPlanesHoldNoPointOfTheirPart) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 9.0);
  for (const Obstacle& o : shapes()) {
    for (const ConvexPart& part : convexParts(o)) {
      std::vector<Vec3> corners;
      if (part.disc) {
        for (int k = 0; k < 64; ++k)
          corners.push_back(Vec3(part.centre.x() + part.radius * std::cos(k * M_PI / 32),
                                 part.centre.y() + part.radius * std::sin(k * M_PI / 32), 0));
      } else {
        for (const Vec2& v : part.vertices) corners.push_back(Vec3(v.x(), v.y(), 0));
      }
      const double lowZ = std::isfinite(part.top) ? -part.top : -50, highZ = std::isfinite(part.bottom) ? -part.bottom : 50;
      for (int k = 0; k < 500; ++k) {
        const Vec3 p(u(rng), u(rng), -u(rng));
        const SupportPlane plane = part.support(p);
        EXPECT_NEAR(plane.normal.norm(), 1.0, 1e-12);
        for (const Vec3& c : corners)
          for (double z : {lowZ, highZ}) EXPECT_LE(plane.value(Vec3(c.x(), c.y(), z)), 1e-9);
        const double d = part.signedDistance(p);
        if (d > 0) EXPECT_NEAR(plane.value(p), d, 1e-9);
        else EXPECT_LE(plane.value(p), 1e-12);
      }
    }
  }
}

TEST(Shapes, PolygonProblemsAreNamed) {
  EXPECT_EQ(polygonProblem(kL), "");
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}}), "need at least 3 vertices (got 2)");
  EXPECT_EQ(polygonProblem({{0, 0}, {2, 2}, {2, 0}, {0, 2}}), "edges 0 and 2 cross");
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}, {2, 0}}), "has no area (its vertices are collinear)");
  EXPECT_EQ(polygonProblem({{0, 0}, {1, 0}, {0, 0}, {0, 1}}), "vertices 0 and 2 coincide");
}

// The fence's planes and pockets together admit exactly the inside of the polygon.
TEST(Shapes, FenceConstraintsAreTheInside) {
  const std::vector<Vec2> fence{{-10, -10}, {10, -10}, {10, 10}, {0, 2}, {-10, 10}};  // a notch at the top
  const FenceConstraints c = fenceConstraints(fence);
  EXPECT_EQ(c.planes.size(), 4u);
  EXPECT_EQ(c.pockets.size(), 1u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-14.0, 14.0);
  for (int k = 0; k < 3000; ++k) {
    const Vec3 p(u(rng), u(rng), 0);
    bool admitted = true;
    for (const SupportPlane& plane : c.planes) admitted = admitted && plane.value(p) >= 0;
    for (const ConvexPart& pocket : c.pockets) admitted = admitted && pocket.signedDistance(p) >= 0;
    EXPECT_EQ(admitted, polygonSignedDistance(fence, p.head<2>()) <= 0) << p.transpose();
  }
  // Inside the notch the pocket's plane faces back into the fence, not out through the hull edge.
  const SupportPlane back = c.pockets[0].support(Vec3(0, 8, 0));
  EXPECT_LT(back.normal.y(), 0.0);
}

}  // namespace
}  // namespace mpc

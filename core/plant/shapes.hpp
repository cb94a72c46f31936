#pragma once
// Geometry of the mission world's shapes (docs/world-shapes.md): signed distances with their
// gradients, convex parts of a non-convex footprint, and the supporting plane of a convex part
// nearest a point, which the position MPC enforces as a linear constraint per prediction node.
#include <vector>

#include "core/plant/obstacle.hpp"

namespace mpc {

// The halfspace normal . (x - point) >= 0 (normal a unit vector) holds no point of the part it
// was made for: a linear inner approximation of the free space around a convex set.
struct SupportPlane {
  Vec3 normal = Vec3::UnitX();
  Vec3 point = Vec3::Zero();
  double value(const Vec3& x) const { return normal.dot(x - point); }
};

// A convex set: a convex polygon (counter-clockwise in x, y) or a disc, extruded between the
// altitudes bottom and top (-z; infinite = none). `external[i]` flags edge i (vertices[i] to
// vertices[i + 1]) as part of the original shape's boundary; an edge shared with another part
// of the same footprint is internal.
struct ConvexPart {
  std::vector<Eigen::Vector2d> vertices;
  std::vector<char> external;
  bool disc = false;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // of a disc
  double radius = 0.0;                                // of a disc
  double bottom = -std::numeric_limits<double>::infinity();
  double top = std::numeric_limits<double>::infinity();

  double signedDistance(const Vec3& p, Vec3* gradient = nullptr) const;
  // Outside: the plane through the nearest point, facing p. Inside: the external face whose plane
  // p is least deep behind (an internal edge would push p into the neighbouring part, whose own
  // plane pushes it back: the two would contradict each other).
  SupportPlane support(const Vec3& p) const;
  // The flat faces a point inside may leave through: the external edges' planes (all edges' when
  // none is external) and the finite ends. A disc's side is curved: sidePlane() at a point.
  std::vector<SupportPlane> faces() const;
  SupportPlane sidePlane(const Vec3& p) const;
};

// A footprint (convex or not) extruded between two altitudes, as one part: its signed distance is
// exact either way (the support planes are not, unless it is convex).
ConvexPart extrusion(const Obstacle& obstacle);
// extrusion(obstacle).signedDistance(p, gradient) without building the part (no allocation).
double extrusionSignedDistance(const Obstacle& obstacle, const Vec3& p, Vec3* gradient = nullptr);

// What bounds the vehicle besides the obstacles: the ground, a ceiling (altitudes, -z; infinite:
// none) and inclusion fences (polygons in x, y the vehicle stays inside).
struct WorldLimits {
  double ground = -std::numeric_limits<double>::infinity();
  double ceiling = std::numeric_limits<double>::infinity();
  std::vector<std::vector<Eigen::Vector2d>> fences;
};

// Polygons in the horizontal plane.
double signedArea(const std::vector<Eigen::Vector2d>& polygon);
bool isConvex(const std::vector<Eigen::Vector2d>& polygon);  // counter-clockwise, no reflex corner
// Empty when the footprint is a usable polygon (>= 3 corners, no repeated corner, non-zero area,
// no two edges crossing), else the problem ("edges 0 and 2 cross").
std::string polygonProblem(const std::vector<Eigen::Vector2d>& polygon);
// The largest distance of a corner from the first: the polygon's scale for area tolerances.
double polygonExtent(const std::vector<Eigen::Vector2d>& polygon);
// Signed distance (negative inside) to a simple polygon, with its gradient.
double polygonSignedDistance(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p,
                             Eigen::Vector2d* gradient = nullptr);
// Convex hull, counter-clockwise, without collinear corners.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);
// Convex pieces of a simple polygon (either orientation; ear clipping, then Hertel-Mehlhorn's
// merge of pieces across diagonals while the union stays convex: at most four times the optimum
// count). `external` (one flag per edge, empty = all) is carried over to the pieces' edges.
std::vector<ConvexPart> convexPieces(const std::vector<Eigen::Vector2d>& polygon, double bottom, double top,
                                     const std::vector<char>& external = {});

// The convex parts of an obstacle that is no quadric (box, prism, cylinder with an end).
std::vector<ConvexPart> convexParts(const Obstacle& obstacle);

// An inclusion fence as linear constraints and exclusion parts: the vehicle stays inside the
// convex hull (its edges' planes, facing in) and out of the pockets between hull and polygon
// (infinite prisms whose external edges are the fence's).
struct FenceConstraints {
  std::vector<SupportPlane> planes;
  std::vector<ConvexPart> pockets;
};
FenceConstraints fenceConstraints(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace mpc

#pragma once
// Obstacles: the paper's convex ones of section 4 (spheres, infinite vertical cylinders) and the
// world of missions (boxes, footprints extruded between two altitudes, cylinders with ends). The
// new shapes' geometry (signed distance, convex parts, supporting planes) is in shapes.hpp.
#include <limits>
#include <string>
#include <vector>

#include "core/plant/choice_names.hpp"
#include "core/plant/so3.hpp"

namespace mpc {

enum class ObstacleShape { Sphere, Cylinder, Box, Prism };

inline constexpr ChoiceNames<ObstacleShape, 4> kObstacleShapeNames{
    "shape", {{{ObstacleShape::Sphere, "sphere"}, {ObstacleShape::Cylinder, "cylinder"}, {ObstacleShape::Box, "box"}, {ObstacleShape::Prism, "prism"}}}};
inline const char* toString(ObstacleShape value) { return kObstacleShapeNames.name(value); }

struct Obstacle {
  ObstacleShape shape = ObstacleShape::Sphere;
  Vec3 center = Vec3::Zero();  // for a cylinder: any point of its vertical axis
  double radius = 0.5;         // m
  // Penalty mode, eq. (22): K / (epsilon + ||xi - c||^2_Q), Q diagonal.
  double penaltyK = 15.0;
  Vec3 penaltyQ = Vec3(1, 1, 4);
  // Constraint mode, eq. (23): (xi - c)^T P (xi - c) >= (radius + margin)^2, P diagonal.
  Vec3 constraintP = Vec3(1, 1, 1);
  // Constant velocity (m/s): `center` is where the obstacle is at t = 0.
  Vec3 velocity = Vec3::Zero();
  // Box: edge lengths along its own x, y, z (m) and the heading of its x edge (rad about z).
  Vec3 size = Vec3::Ones();
  double yaw = 0.0;
  // Prism: the footprint's corners (x, y; either orientation, convex or not, not self-crossing),
  // offset by center's x, y (zero unless the prism moves).
  std::vector<Eigen::Vector2d> vertices;
  // Cylinder, prism: altitudes (-z, m) of the lower and upper end; -inf / +inf: none.
  double bottom = -std::numeric_limits<double>::infinity();
  double top = std::numeric_limits<double>::infinity();

  bool moves() const { return velocity != Vec3::Zero(); }
  // This obstacle where it is at time t: all of it translated, its altitudes too (-z).
  Obstacle at(double t) const {
    Obstacle o = *this;
    o.center += t * velocity;
    o.bottom -= t * velocity.z();
    o.top -= t * velocity.z();
    return o;
  }

  // The paper's defaults for each shape (sphere: P = I, Q = diag(1,1,4); cylinder: P = Q = diag(1,1,0)).
  static Obstacle sphere(const Vec3& center, double radius);
  static Obstacle cylinder(const Vec3& axisPoint, double radius);
  static Obstacle box(const Vec3& center, const Vec3& size, double yaw);
  static Obstacle prism(std::vector<Eigen::Vector2d> vertices, double bottom, double top);

  // Spheres and infinite cylinders: the paper's quadric forms, eq. (22)-(23). The others are
  // treated through their convex parts (shapes.hpp).
  bool quadric() const {
    return shape == ObstacleShape::Sphere ||
           (shape == ObstacleShape::Cylinder && bottom == -std::numeric_limits<double>::infinity() &&
            top == std::numeric_limits<double>::infinity());
  }

  // Signed distance (m) from p to the true surface, negative inside; `gradient` (optional) gets
  // its gradient, the unit outward direction (a choice of the nearest face where it has none).
  double signedDistance(const Vec3& p, Vec3* gradient = nullptr) const;

  // The least signed distance over the straight segment flown from a (at time ta) to b (at time
  // tb), this obstacle moving at its velocity meanwhile: the exact closest approach of the
  // relative motion, negative when the segment enters, however short its stay inside.
  double signedDistanceAlong(const Vec3& a, double ta, const Vec3& b, double tb) const;
  // A cheap lower bound of signedDistanceAlong for any path that stays within `reach` of `centre`
  // over [ta, tb] (the broad phase): the signed distance is 1-Lipschitz in the point and in the
  // obstacle's translation, so this holds for every convex shape.
  double lowerBoundNear(const Vec3& centre, double reach, double ta, double tb) const;
};

// A path flown as straight segments between `points`, point j at time t0 + j * dt (a plant
// sub-step's chord: over 10 ms its curvature moves it well under a millimetre off the chord).
struct FlownPath {
  const Vec3* points = nullptr;
  int count = 0;  // >= 1; one point is the instant alone
  double t0 = 0.0, dt = 0.0;

  double endTime() const { return t0 + (count - 1) * dt; }
  // How far the path strays from its first point: its bounding sphere, for the broad phase.
  double reach() const;
};
// The least signed distance of the obstacle over the path's segments (exact per segment).
double signedDistanceAlong(const Obstacle& obstacle, const FlownPath& path);
// The least of `below` and that over every obstacle, skipping those whose broad-phase bound
// cannot beat the best so far; +infinity without obstacles (and `below` left at its default).
double minSignedDistanceAlong(const std::vector<Obstacle>& obstacles, const FlownPath& path,
                              double below = std::numeric_limits<double>::infinity());

// Signed distance to the nearest obstacle surface; +infinity when there are none.
double minSignedDistance(const std::vector<Obstacle>& obstacles, const Vec3& p);
bool anyMoves(const std::vector<Obstacle>& obstacles);

}  // namespace mpc

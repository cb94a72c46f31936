#pragma once
// Convex obstacles of the paper's section 4: spheres and infinite vertical cylinders.
#include <string>
#include <vector>

#include "core/plant/so3.hpp"

namespace mpc {

enum class ObstacleShape { Sphere, Cylinder };

const char* toString(ObstacleShape shape);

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

  bool moves() const { return velocity != Vec3::Zero(); }
  // This obstacle where it is at time t.
  Obstacle at(double t) const {
    Obstacle o = *this;
    o.center += t * velocity;
    return o;
  }

  // The paper's defaults for each shape (sphere: P = I, Q = diag(1,1,4); cylinder: P = Q = diag(1,1,0)).
  static Obstacle sphere(const Vec3& center, double radius);
  static Obstacle cylinder(const Vec3& axisPoint, double radius);

  // Signed distance (m) from p to the true surface, negative inside.
  double signedDistance(const Vec3& p) const;
};

// Signed distance to the nearest obstacle surface; +infinity when there are none.
double minSignedDistance(const std::vector<Obstacle>& obstacles, const Vec3& p);
bool anyMoves(const std::vector<Obstacle>& obstacles);

}  // namespace mpc

#include "core/plant/obstacle.hpp"

#include <algorithm>
#include <limits>

namespace mpc {

const char* toString(ObstacleShape shape) { return shape == ObstacleShape::Sphere ? "sphere" : "cylinder"; }

Obstacle Obstacle::sphere(const Vec3& center, double radius) {
  Obstacle o;
  o.shape = ObstacleShape::Sphere;
  o.center = center;
  o.radius = radius;
  o.penaltyQ = Vec3(1, 1, 4);
  o.constraintP = Vec3(1, 1, 1);
  return o;
}

Obstacle Obstacle::cylinder(const Vec3& axisPoint, double radius) {
  Obstacle o;
  o.shape = ObstacleShape::Cylinder;
  o.center = axisPoint;
  o.radius = radius;
  o.penaltyQ = Vec3(1, 1, 0);
  o.constraintP = Vec3(1, 1, 0);
  return o;
}

double Obstacle::signedDistance(const Vec3& p) const {
  const Vec3 d = p - center;
  if (shape == ObstacleShape::Sphere) return d.norm() - radius;
  return d.head<2>().norm() - radius;
}

double minSignedDistance(const std::vector<Obstacle>& obstacles, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : obstacles) best = std::min(best, o.signedDistance(p));
  return best;
}

bool anyMoves(const std::vector<Obstacle>& obstacles) {
  return std::any_of(obstacles.begin(), obstacles.end(), [](const Obstacle& o) { return o.moves(); });
}

}  // namespace mpc

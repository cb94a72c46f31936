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

namespace {

// The least distance from the origin to the segment [a, b]: the closest point's parameter
// clamped to the segment (a degenerate segment is its end point).
template <int N>
double originToSegment(const Eigen::Matrix<double, N, 1>& a, const Eigen::Matrix<double, N, 1>& b) {
  const Eigen::Matrix<double, N, 1> d = b - a;
  const double length2 = d.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp(-a.dot(d) / length2, 0.0, 1.0) : 0.0;
  return (a + s * d).norm();
}

// One function per shape, on the segment relative to the obstacle held still at its centre.
double sphereAlong(const Obstacle& o, const Vec3& a, const Vec3& b) { return originToSegment<3>(a, b) - o.radius; }
double cylinderAlong(const Obstacle& o, const Vec3& a, const Vec3& b) {
  return originToSegment<2>(a.head<2>(), b.head<2>()) - o.radius;
}

}  // namespace

double Obstacle::signedDistanceAlong(const Vec3& a, double ta, const Vec3& b, double tb) const {
  // Relative motion: the obstacle's own translation is taken off both ends, and a point moving
  // at constant velocity against a constant-velocity obstacle is again a straight segment.
  const Vec3 ra = a - (center + ta * velocity), rb = b - (center + tb * velocity);
  return shape == ObstacleShape::Sphere ? sphereAlong(*this, ra, rb) : cylinderAlong(*this, ra, rb);
}

double Obstacle::lowerBoundNear(const Vec3& centre, double reach, double ta, double tb) const {
  const double half = 0.5 * (tb - ta);
  return at(ta + half).signedDistance(centre) - reach - velocity.norm() * half;
}

double FlownPath::reach() const {
  double r = 0.0;
  for (int j = 1; j < count; ++j) r = std::max(r, (points[j] - points[0]).norm());
  return r;
}

double signedDistanceAlong(const Obstacle& obstacle, const FlownPath& path) {
  double best = obstacle.at(path.t0).signedDistance(path.points[0]);
  for (int j = 1; j < path.count; ++j)
    best = std::min(best, obstacle.signedDistanceAlong(path.points[j - 1], path.t0 + (j - 1) * path.dt,
                                                       path.points[j], path.t0 + j * path.dt));
  return best;
}

double minSignedDistanceAlong(const std::vector<Obstacle>& obstacles, const FlownPath& path, double below) {
  const double reach = path.reach(), t1 = path.endTime();
  double best = below;
  for (const Obstacle& o : obstacles)
    if (o.lowerBoundNear(path.points[0], reach, path.t0, t1) < best) best = std::min(best, signedDistanceAlong(o, path));
  return best;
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

#include "core/plant/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/plant/shapes.hpp"

namespace mpc {

const char* toString(ObstacleShape shape) {
  switch (shape) {
    case ObstacleShape::Sphere: return "sphere";
    case ObstacleShape::Cylinder: return "cylinder";
    case ObstacleShape::Box: return "box";
    case ObstacleShape::Prism: return "prism";
  }
  return "sphere";
}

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

// The new shapes take the sphere's weights (their penalty and constraint forms use the signed
// distance, not P and Q).
Obstacle Obstacle::box(const Vec3& center, const Vec3& size, double yaw) {
  Obstacle o = sphere(center, 0.5 * size.minCoeff());
  o.shape = ObstacleShape::Box;
  o.size = size;
  o.yaw = yaw;
  return o;
}

Obstacle Obstacle::prism(std::vector<Eigen::Vector2d> vertices, double bottom, double top) {
  Obstacle o = sphere(Vec3::Zero(), 0.5);
  o.shape = ObstacleShape::Prism;
  o.vertices = std::move(vertices);
  o.bottom = bottom;
  o.top = top;
  return o;
}

double Obstacle::signedDistance(const Vec3& p, Vec3* gradient) const {
  const Vec3 d = p - center;
  if (shape == ObstacleShape::Sphere) {
    const double r = d.norm();
    if (gradient) *gradient = r > 1e-12 ? Vec3(d / r) : Vec3(-Vec3::UnitZ());
    return r - radius;
  }
  if (quadric()) {
    const double r = d.head<2>().norm();
    if (gradient) *gradient = r > 1e-12 ? Vec3(d.x() / r, d.y() / r, 0.0) : Vec3(Vec3::UnitX());
    return r - radius;
  }
  if (shape == ObstacleShape::Box) {
    // In the box's own frame: the textbook box distance, then the gradient turned back.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    const Vec3 q = R.transpose() * d;
    const Vec3 excess = q.cwiseAbs() - 0.5 * size;
    const Vec3 sign = q.unaryExpr([](double x) { return x < 0.0 ? -1.0 : 1.0; });
    Vec3 local;
    double value;
    if (excess.maxCoeff() > 0.0) {
      const Vec3 out = excess.cwiseMax(0.0);
      value = out.norm();
      local = sign.cwiseProduct(out) / value;
    } else {
      Eigen::Index k;
      value = excess.maxCoeff(&k);
      local = Vec3::Zero();
      local(k) = sign(k);
    }
    if (gradient) *gradient = R * local;
    return value;
  }
  // Finite cylinder or prism: the footprint's signed distance extruded (exact, convex or not).
  return extrusion(*this).signedDistance(p, gradient);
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

#include "core/plant/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/plant/shapes.hpp"

namespace mpc {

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
  return extrusionSignedDistance(*this, p, gradient);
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

// A simple polygon whose corners all turn the same way is convex (either orientation).
bool convexFootprint(const std::vector<Eigen::Vector2d>& v) {
  bool left = false, right = false;
  for (size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d e = v[(i + 1) % v.size()] - v[i], f = v[(i + 2) % v.size()] - v[(i + 1) % v.size()];
    const double turn = e.x() * f.y() - e.y() * f.x();
    left = left || turn > 0.0;
    right = right || turn < 0.0;
  }
  return !(left && right);
}

// A box, prism or cylinder with ends: the least signed distance along the relative segment by
// golden-section search between its end points, to 1e-7 m of the segment (the distance is
// 1-Lipschitz, so to 1e-7 m of the least value). Exact to that for the convex shapes, whose signed
// distance is convex along a line: there the search is skipped when a subgradient at an end points
// away from the segment (the end is the least). For a non-convex footprint it finds a local
// minimum of the segment, which a plant sub-step (<= 15 cm at 15 m/s) keeps to the nearest
// corner's neighbourhood.
double shapeAlong(const Obstacle& o, const Vec3& a, const Vec3& b) {
  const auto at = [&](double s) { return o.signedDistance(o.center + a + s * (b - a)); };
  const double length = (b - a).norm();
  Vec3 ga, gb;
  const double fa = o.signedDistance(o.center + a, &ga), fb = o.signedDistance(o.center + b, &gb);
  if (length == 0.0) return fa;
  const bool convex = o.shape != ObstacleShape::Prism || convexFootprint(o.vertices);
  if (convex && ga.dot(b - a) >= 0.0) return fa;
  if (convex && gb.dot(a - b) >= 0.0) return fb;
  constexpr double kInvPhi = 0.6180339887498949, kTolerance = 1e-7;
  const int iterations = static_cast<int>(std::ceil(std::log(kTolerance / length) / std::log(kInvPhi)));
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo), f1 = at(x1), f2 = at(x2);
  for (int k = 0; k < iterations; ++k) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - kInvPhi * (hi - lo), f1 = at(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + kInvPhi * (hi - lo), f2 = at(x2);
    }
  }
  return std::min({fa, fb, f1, f2});
}

}  // namespace

double Obstacle::signedDistanceAlong(const Vec3& a, double ta, const Vec3& b, double tb) const {
  // Relative motion: the obstacle's own translation is taken off both ends, and a point moving
  // at constant velocity against a constant-velocity obstacle is again a straight segment.
  const Vec3 ra = a - (center + ta * velocity), rb = b - (center + tb * velocity);
  if (shape == ObstacleShape::Sphere) return sphereAlong(*this, ra, rb);
  if (quadric()) return cylinderAlong(*this, ra, rb);
  return shapeAlong(*this, ra, rb);
}

double Obstacle::lowerBoundNear(const Vec3& centre, double reach, double ta, double tb) const {
  const double half = 0.5 * (tb - ta);
  // The obstacle at a time is its t = 0 self seen from the point moved back (no copy).
  return signedDistance(centre - (ta + half) * velocity) - reach - velocity.norm() * half;
}

double FlownPath::reach() const {
  double r = 0.0;
  for (int j = 1; j < count; ++j) r = std::max(r, (points[j] - points[0]).norm());
  return r;
}

double signedDistanceAlong(const Obstacle& obstacle, const FlownPath& path) {
  auto relative = [&](int j) { return Vec3(path.points[j] - (path.t0 + j * path.dt) * obstacle.velocity); };
  if (obstacle.quadric()) {
    double best = obstacle.signedDistance(relative(0));
    for (int j = 1; j < path.count; ++j)
      best = std::min(best, obstacle.signedDistanceAlong(path.points[j - 1], path.t0 + (j - 1) * path.dt,
                                                         path.points[j], path.t0 + j * path.dt));
    return best;
  }
  // The other shapes search each segment: first the points, then only the segments whose
  // 1-Lipschitz bound, (d(a) + d(b) - |b - a|) / 2, could beat the best point (exactly what the
  // search of every segment gives, at a fraction of its cost).
  constexpr int kStack = 32;
  double stack[kStack];
  std::vector<double> heap;
  double* d = path.count <= kStack ? stack : (heap.resize(static_cast<size_t>(path.count)), heap.data());
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j < path.count; ++j) best = std::min(best, d[j] = obstacle.signedDistance(relative(j)));
  for (int j = 1; j < path.count; ++j)
    if (0.5 * (d[j - 1] + d[j] - (relative(j) - relative(j - 1)).norm()) < best)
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

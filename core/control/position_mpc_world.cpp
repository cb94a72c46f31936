// The position MPC's treatment of the mission world (docs/world-shapes.md): boxes, prisms and
// cylinders with ends as supporting planes per end point (constraint mode) or signed-distance
// penalties (penalty mode); the ground, a ceiling and inclusion fences as planes and pockets.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/control/position_mpc.hpp"
#include "core/control/position_mpc_problem.hpp"

namespace mpc {
namespace {

using position_detail::ControllerObstacle;

// How far along the reference (s, past the horizon's end) a part is looked past for the side
// the path continues on, and in what steps.
constexpr double kGoalSearch = 120.0;
constexpr double kGoalStep = 1.0;

bool sameGeometry(const Obstacle& a, const Obstacle& b) {
  return a.shape == b.shape && a.center == b.center && a.radius == b.radius && a.size == b.size && a.yaw == b.yaw &&
         a.bottom == b.bottom && a.top == b.top && a.vertices == b.vertices;
}

// The axes the planes' normals use (the check points' metric P).
void planeAxes(ControllerObstacle& o) {
  o.P = Vec3::Zero();
  for (const Vec3& n : o.normals)
    for (int axis = 0; axis < 3; ++axis)
      if (n(axis) != 0.0) o.P(axis) = 1.0;
}

// The chord guarantee for planes that change from node to node (docs/world-shapes.md): a chord is
// on the safe side of a plane when both its ends are. Where two nodes' planes differ (past a
// corner), the chord between them gets one plane of its own, applied to both its ends: the part's
// supporting plane at the previous plan's chord midpoint (the corner's diagonal), or the end's
// plane when that midpoint was inside. The first chord starts at the vehicle: node 0 is held by the
// plane at the vehicle too when its own plane does not hold the vehicle. `p` are the previous
// plan's nodes in the part's frame.
void chordPlanes(const ConvexPart& part, const ControllerObstacle& o, const std::vector<Vec3>& p, const Vec3& vehicle,
                 double margin, std::vector<ControllerObstacle>& out) {
  const size_t Pp = p.size();
  std::vector<SupportPlane> chord(Pp);
  bool any = false;
  for (size_t j = 0; j < Pp; ++j) {
    const SupportPlane own{o.normals[j], o.points[j]};
    chord[j] = own;
    if (j == 0) {
      if (own.value(vehicle) < margin) chord[j] = part.support(vehicle), any = true;
    } else if (own.normal != o.normals[j - 1] || own.point != o.points[j - 1]) {
      const Vec3 m = 0.5 * (p[j - 1] + p[j]);
      if (part.signedDistance(m) > 0.0) chord[j] = part.support(m);
      any = true;
    }
  }
  if (!any) return;
  // Each chord's plane at its end node and (for all but the first) at its start node.
  ControllerObstacle ends = o, starts = o;
  for (size_t j = 0; j < Pp; ++j) {
    ends.normals[j] = chord[j].normal;
    ends.points[j] = chord[j].point;
    if (j + 1 < Pp) {
      starts.normals[j] = chord[j + 1].normal;
      starts.points[j] = chord[j + 1].point;
    }
  }
  planeAxes(ends);
  planeAxes(starts);
  out.push_back(std::move(ends));
  out.push_back(std::move(starts));
}

// What a part's escape face is kept by: its place at t = 0 (first corner or centre, bottom, top).
Eigen::Vector4d escapeKey(const ConvexPart& part, const Vec3& velocity, double t) {
  const Eigen::Vector2d corner = (part.disc ? part.centre : part.vertices.front()) - t * velocity.head<2>();
  return {corner.x(), corner.y(), part.bottom, part.top};
}

}  // namespace

// The obstacles come in the same order from sample to sample: the entry after the last one
// matched is tried first. The reference is valid until the next call.
const std::vector<ConvexPart>& PositionMpc::partsOf(const Obstacle& o) {
  const size_t n = partsCache_.size(), hint = nextPartsCache_.size();
  for (size_t k = 0; k < n; ++k) {
    CachedParts& entry = partsCache_[(hint + k) % n];
    if (!entry.parts.empty() && sameGeometry(entry.obstacle, o)) {
      nextPartsCache_.push_back(std::move(entry));
      entry.parts.clear();
      return nextPartsCache_.back().parts;
    }
  }
  nextPartsCache_.push_back(CachedParts{o, convexParts(o)});
  return nextPartsCache_.back().parts;
}


void PositionMpc::setWorld(const WorldLimits& world) {
  world_ = world;
  fences_.clear();
  for (const auto& fence : world_.fences) fences_.push_back(fenceConstraints(fence));
}

// Adds one convex part as a supporting-plane check of every end point. `q` are the end points
// the planes are made at (the previous plan's, shifted), in the part's frame at time t.
void PositionMpc::addPartChecks(const ConvexPart& part, const Vec3& velocity, double margin, const WorldContext& c) {
  const int Pp = model_.steps();
  ControllerObstacle o;
  o.plane = true;
  o.center = Vec3::Zero();
  o.velocity = velocity;
  o.squaredRadius = 0.0;
  o.Q = Vec3::Zero();
  o.K = 0.0;
  o.normals.resize(Pp);
  o.points.resize(Pp);
  o.levels.assign(Pp, margin);
  const double vehicleDistance = part.signedDistance(c.vehicle);
  if (vehicleDistance < margin) {
    // Within the margin already: every end point no closer to the part's plane at the vehicle
    // than the vehicle is now (always feasible; the full margin as the vehicle leaves).
    const SupportPlane plane = part.support(c.vehicle);
    std::fill(o.normals.begin(), o.normals.end(), plane.normal);
    std::fill(o.points.begin(), o.points.end(), plane.point);
    std::fill(o.levels.begin(), o.levels.end(), plane.value(c.vehicle));
    o.within = true;
    if (vehicleDistance < margin - c.insideTolerance) *c.inside = true;
    // The face being passed is still the one to leave by once the vehicle is out of the margin
    // again: chosen afresh there, the straight way to the goal crosses it and rules it out.
    const Eigen::Vector4d key = escapeKey(part, velocity, c.t);
    for (const auto& entry : escapes_)
      if (entry.first == key) {
        nextEscapes_.push_back(entry);
        break;
      }
  } else if (vehicleDistance > margin + c.reach + c.horizon * velocity.norm()) {
    // Farther than any end point of the previous plan or the reference can be: the plane at the
    // vehicle holds them all beyond the margin, and it is as safe as any supporting plane.
    const SupportPlane plane = part.support(c.vehicle);
    std::fill(o.normals.begin(), o.normals.end(), plane.normal);
    std::fill(o.points.begin(), o.points.end(), plane.point);
  } else {
    // An end point outside the part whose reference is on the same side of the part's nearest
    // plane keeps that plane. The others (inside, or with the part between them and their
    // reference) leave through one escape face: the nearest plane of a point in front of a wall
    // the reference goes through would hold the path there for good.
    std::vector<Vec3> p(Pp);
    std::vector<int> inside;
    for (int i = 0; i < Pp; ++i) {
      const Vec3 shift = (i + 1) * sampleTime_ * velocity;
      p[i] = c.planPoints[i] - shift;
      const SupportPlane plane = part.support(p[i]);
      if (plane.value(p[i]) > 0.0 && plane.value(c.referencePoints[i] - shift) > 0.0) {
        o.normals[i] = plane.normal;
        o.points[i] = plane.point;
      } else {
        inside.push_back(i);
      }
    }
    if (!inside.empty()) {
      const Face face = escapeFace(part, velocity, p, inside, margin, c);
      for (int i : inside) {
        const SupportPlane plane = face.at(part, p[i]);
        o.normals[i] = plane.normal;
        o.points[i] = plane.point;
      }
    }
    if (params_.betweenNodes == BetweenNodes::Chord) chordPlanes(part, o, p, c.vehicle, margin, problem_->obstacles);
  }
  planeAxes(o);
  problem_->obstacles.push_back(std::move(o));
}

// The face the end points inside a part are sent out through: of those the straight way from the
// vehicle to where the reference continues past the part does not cross (leaving through it
// would mean turning back), and that the ground, ceiling and fences leave room beyond, the one
// that moves the deepest of them least. A local choice per node (the nearest face) would send a path
// that crosses a wall half-way through it.
PositionMpc::Face PositionMpc::escapeFace(const ConvexPart& part, const Vec3& velocity, const std::vector<Vec3>& p,
                                          const std::vector<int>& inside, double margin, const WorldContext& c) {
  int deepest = inside.front();
  for (int i : inside)
    if (part.signedDistance(p[i]) < part.signedDistance(p[deepest])) deepest = i;
  auto admissibleFace = [&](const Face& f) {
    const SupportPlane plane = f.at(part, p[deepest]);
    return admissible(p[deepest] + (margin - plane.value(p[deepest])) * plane.normal, margin);
  };
  // Kept once chosen: near the face it follows, the vehicle's straight way to the goal crosses
  // that very face, and the choice below would turn it back.
  const Eigen::Vector4d key = escapeKey(part, velocity, c.t);
  for (const auto& [known, face] : escapes_)
    if (known == key && admissibleFace(face)) {
      nextEscapes_.emplace_back(key, face);
      return face;
    }
  std::vector<Face> faces;
  if (part.disc) faces.push_back(Face{true, {}});
  for (const SupportPlane& plane : part.faces()) faces.push_back(Face{false, plane});
  std::optional<Vec3> goal;
  for (double tau = c.horizon; tau <= c.horizon + kGoalSearch && !goal; tau += kGoalStep) {
    const Vec3 g = c.reference->at(c.t + tau).position;
    if (part.signedDistance(g) > margin) goal = g;
  }
  const Face* best = nullptr;
  bool bestAllowed = false;
  double bestCost = std::numeric_limits<double>::infinity();
  for (const Face& f : faces) {
    double cost = 0.0;
    for (int i : inside) cost = std::max(cost, margin - f.at(part, p[i]).value(p[i]));
    bool allowed = true;
    if (goal) {
      // Through the face itself on the straight way from the vehicle to the goal: the near or far
      // side of a wall, not a way round it.
      const SupportPlane at = f.at(part, c.vehicle);
      const double a = at.value(c.vehicle), b = at.value(*goal);
      if ((a > 0.0) != (b > 0.0)) allowed = part.signedDistance(c.vehicle + (a / (a - b)) * (*goal - c.vehicle)) > margin;
    }
    // Where the deepest end point would go must be open: above the ground, below the ceiling,
    // inside the fences.
    allowed = allowed && admissibleFace(f);
    if ((allowed && !bestAllowed) || (allowed == bestAllowed && cost < bestCost)) {
      best = &f;
      bestAllowed = allowed;
      bestCost = cost;
    }
  }
  nextEscapes_.emplace_back(key, *best);
  return *best;
}

bool PositionMpc::admissible(const Vec3& x, double margin) const {
  const double altitude = -x.z();
  if (altitude - world_.ground < margin || world_.ceiling - altitude < margin) return false;
  for (const FenceConstraints& fence : fences_) {
    for (const SupportPlane& plane : fence.planes)
      if (plane.value(x) < margin) return false;
    for (const ConvexPart& pocket : fence.pockets)
      if (pocket.signedDistance(x) < margin) return false;
  }
  return true;
}

// A fixed plane (the ground, a ceiling, a fence's hull edge) at every end point.
void PositionMpc::addFixedPlane(const SupportPlane& plane, double margin, const WorldContext& c) {
  const int Pp = model_.steps();
  ControllerObstacle o;
  o.plane = true;
  o.center = Vec3::Zero();
  o.velocity = Vec3::Zero();
  o.squaredRadius = 0.0;
  o.Q = Vec3::Zero();
  o.K = 0.0;
  o.normals.assign(Pp, plane.normal);
  o.points.assign(Pp, plane.point);
  const double now = plane.value(c.vehicle);
  o.levels.assign(Pp, std::min(margin, now));
  o.within = now < margin;
  // Within the margin is where a mission starts (on the ground at home): not a failure, only
  // beyond the plane is.
  if (now < -c.insideTolerance) *c.inside = true;
  o.P = plane.normal.cwiseAbs().unaryExpr([](double x) { return x > 0.0 ? 1.0 : 0.0; });
  problem_->obstacles.push_back(std::move(o));
}

void PositionMpc::worldObstacles(const std::vector<Obstacle>& obstacles, AvoidanceMode mode, const WorldContext& c) {
  Problem& pb = *problem_;
  pb.shapes.clear();
  nextEscapes_.clear();
  nextPartsCache_.clear();
  worldChecks(obstacles, mode, c);
  std::swap(escapes_, nextEscapes_);
  std::swap(partsCache_, nextPartsCache_);
}

void PositionMpc::worldChecks(const std::vector<Obstacle>& obstacles, AvoidanceMode mode, const WorldContext& c) {
  Problem& pb = *problem_;
  if (mode == AvoidanceMode::None) return;
  const bool constrained = mode == AvoidanceMode::Constraints;
  const double margin = constrained ? params_.safetyMargin : 0.0;
  for (const Obstacle& o : obstacles) {
    if (o.quadric()) continue;
    const Vec3 velocity = params_.obstacleMotion == ObstacleMotion::Predicted ? o.velocity : Vec3::Zero();
    if (!constrained) {
      pb.shapes.push_back(PenaltyShape{o, extrusion(o), velocity});
      continue;
    }
    for (const ConvexPart& part : partsOf(o)) addPartChecks(part, velocity, margin, c);
  }
  if (!constrained) return;
  // The world's limits: constraint mode only (docs/world-shapes.md).
  if (std::isfinite(world_.ground)) addFixedPlane({-Vec3::UnitZ(), Vec3(0, 0, -world_.ground)}, margin, c);
  if (std::isfinite(world_.ceiling)) addFixedPlane({Vec3::UnitZ(), Vec3(0, 0, -world_.ceiling)}, margin, c);
  for (const FenceConstraints& fence : fences_) {
    for (const SupportPlane& plane : fence.planes) addFixedPlane(plane, margin, c);
    for (const ConvexPart& pocket : fence.pockets) addPartChecks(pocket, Vec3::Zero(), margin, c);
  }
}

}  // namespace mpc

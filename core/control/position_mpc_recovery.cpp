// Recovery when the vehicle's estimate is already within, or heading into faster than it can stop,
// an obstacle's inflated radius (safety margin plus the chance margin of its estimate's uncertainty): the constraint at
// each end point is relaxed to what a recovery plan reaches there, so the problem stays feasible
// and its solution continuous in the state (docs/estimation.md, "Recovery").
#include <cmath>
#include <limits>

#include "core/control/position_mpc_problem.hpp"

namespace mpc::position_detail {

namespace {

// The largest multiple of the unit vector `push` within the input bounds (0 or infinite: none).
double scaleToBounds(const Vec3& push, const Vec3& uMin, const Vec3& uMax) {
  double scale = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (push(k) > 0.0) scale = std::min(scale, uMax(k) / push(k));
    if (push(k) < 0.0) scale = std::min(scale, uMin(k) / push(k));
  }
  return scale;
}

// The recovery plan: every command `target`, within its period's bounds and, under the command
// slew, reached from `slewFrom` by at most the slew per period (a plan the problem admits).
void recoveryPlan(const PositionMpc::Problem& pb, const Vec3& target, const Vec3* slewFrom, Eigen::VectorXd& plan) {
  for (int i = 0; i < pb.model->steps(); ++i) {
    Vec3 u = target;
    if (slewFrom) u = u.cwiseMax(*slewFrom - (i + 1.0) * pb.slew).cwiseMin(*slewFrom + (i + 1.0) * pb.slew);
    plan.segment<3>(3 * i) = u.cwiseMax(pb.lower.segment<3>(3 * i)).cwiseMin(pb.upper.segment<3>(3 * i));
  }
}

// A plane within whose margin the vehicle is: its level at each end point lowered to what the
// plan pushing along its normal reaches there.
bool relaxPlane(PositionMpc::Problem& pb, ControllerObstacle& o, const Vec3& uMin, const Vec3& uMax, const Vec3* slewFrom,
                Eigen::VectorXd& plan) {
  const Vec3 n = o.normals.front();
  const double scale = scaleToBounds(n, uMin, uMax);
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  recoveryPlan(pb, scale * n, slewFrom, plan);
  pb.endPositionsFromPlan(plan);
  bool lowered = false;
  for (int i = 0; i < pb.model->steps(); ++i) {
    const auto k = static_cast<size_t>(i);
    const double floor = o.normals[k].dot(Vec3(pb.endPositions.segment<3>(3 * i)) - pb.anchorAtStep(o, i));
    if (floor < o.levels[k]) o.levels[k] = floor, lowered = true;
  }
  return lowered;
}

}  // namespace

bool relaxToReachable(PositionMpc::Problem& pb, const Vec3& vehicle, const Vec3& uMin, const Vec3& uMax,
                      double recoveryRate, const Vec3* slewFrom, bool withinOnly) {
  const int steps = pb.model->steps();
  bool lowered = false;
  Eigen::VectorXd plan(3 * steps);
  for (ControllerObstacle& o : pb.obstacles) {
    o.reachable.clear();
    if (withinOnly && !o.within) continue;
    if (o.plane) {
      // Under the slew only: without it a plane's level at the vehicle is reached in one period.
      if (slewFrom && o.within) lowered = relaxPlane(pb, o, uMin, uMax, slewFrom, plan) || lowered;
      continue;
    }
    // In the P-metric's coordinates y = P^1/2 (x - c) the distance is |y|; the unit vector n of
    // the vehicle's y now gives the lower bound n . y <= |y| at every end point, affine in the plan.
    const Vec3 root = o.P.cwiseSqrt();
    const Vec3 y = root.cwiseProduct(vehicle - o.center);
    if (!(y.norm() > 1e-9)) continue;
    const double radius = std::sqrt(o.squaredRadius), violation = std::max(0.0, radius - y.norm());
    const Vec3 n = y.normalized();
    Vec3 push = root.cwiseProduct(n);  // raises n . y fastest per unit of input
    if (!(push.norm() > 1e-12)) continue;
    push.normalize();
    const double scale = scaleToBounds(push, uMin, uMax);
    if (!(scale > 0.0) || !std::isfinite(scale)) continue;
    recoveryPlan(pb, scale * push, slewFrom, plan);
    pb.endPositionsFromPlan(plan);
    // n . y ignores the way round, so this is pessimistic for a fast vehicle that could still
    // pass beside the obstacle: it is used only when flying on an estimate (the caller), where an
    // infeasible problem's best effort is what made the plans jump, and under the slew for an
    // obstacle the vehicle is already within the margin of.
    // Inside already, the violation is asked to decay as exp(-rate t): not at once (leaving at the
    // bounds kicks the attitude loop), and not never (the old rule, no closer than now, let the
    // reference hold the vehicle inside the margin while the estimate's error carried it into
    // the obstacle). At the radius itself nothing is relaxed: the constraint is continuous there.
    std::vector<double> reachable(static_cast<size_t>(steps));
    bool below = violation > 0.0;
    for (int i = 0; i < steps; ++i) {
      const double floor = n.dot(root.cwiseProduct(Vec3(pb.endPositions.segment<3>(3 * i)) - pb.centreAtStep(o, i)));
      const double asked = radius - violation * std::exp(-recoveryRate * (i + 1) * pb.stepTime);
      const double kept = std::max(0.0, std::min(floor, asked));
      reachable[static_cast<size_t>(i)] = std::min(kept * kept, o.squaredRadius);
      below = below || floor < radius;
    }
    if (!below) continue;
    o.reachable = std::move(reachable);
    lowered = true;
  }
  return lowered;
}

// The side the last plan passes `o` on: from the centre to the plan's end point nearest to it (in
// the P-metric), less its component along the reference's motion, when that is clearly off the
// centre; else `fallback`. Kept from sample to sample, the side of evasion does not flip with the
// estimate's noise once it is taken (a vehicle stalled in front of a cylinder otherwise).
Vec3 sideOfPlan(const Obstacle& o, const std::vector<Vec3>& plan, const Vec3& heading, double Ts, const Vec3& fallback) {
  double nearest = std::numeric_limits<double>::infinity();
  Vec3 side = Vec3::Zero();
  for (size_t i = 0; i < plan.size(); ++i) {
    const Vec3 d = o.constraintP.cwiseProduct(plan[i] - o.center - (static_cast<double>(i) + 1.0) * Ts * o.velocity);
    const double distance = d.norm();
    if (distance < nearest) {
      nearest = distance;
      side = d;
    }
  }
  if (heading.norm() > 1e-9) side -= side.dot(heading.normalized()) * heading.normalized();
  if (!(nearest < 2.0 * o.radius + 1.0) || side.norm() < 0.25 * o.radius) return fallback;
  return side.normalized();
}

}  // namespace mpc::position_detail

// The command slew (position_mpc.command_slew "attitude"): each horizontal command of the plan
// changes by at most what the attitude loop can turn the thrust by in one period, so that the
// plans are ones the cascade can fly (docs/continuous-path.md, "The command slew").
#include "core/control/position_mpc.hpp"
#include "core/control/position_mpc_problem.hpp"

#include <cmath>
#include <limits>

namespace mpc {

namespace {
// Directions at which the end state's distance from the slew's reach is bounded below.
constexpr int kDirections = 64;
}  // namespace

Vec3 PositionMpc::commandSlew() const {
  Vec3 slew = Vec3::Constant(std::numeric_limits<double>::infinity());
  if (params_.commandSlew == CommandSlew::None) return slew;
  // A tilt of theta turns m g theta of the hover thrust sideways: theta m g / k1 in u.
  for (int k = 0; k < 3; ++k)
    if (attitudeTurn_(k) > 0.0 && std::isfinite(attitudeTurn_(k)))
      slew(k) = attitudeTurn_(k) * vehicle_.mass * vehicle_.gravity / params_.k1;
  return slew;
}

void PositionMpc::limitSlew() {
  Problem& pb = *problem_;
  pb.slew = commandSlew();
  if (!pb.slew.array().isFinite().any()) return;
  freeFirstBounds_ = {pb.lower.head<3>(), pb.upper.head<3>()};
  widenSlew(1.0);
}

void PositionMpc::widenSlew(double factor) {
  Problem& pb = *problem_;
  pb.slew *= factor;
  pb.lower.head<3>() = freeFirstBounds_.first;
  pb.upper.head<3>() = freeFirstBounds_.second;
  if (!havePlan_) return;
  // The first control from the one applied last (within the bounds it had).
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(pb.slew(k))) continue;
    pb.lower(k) = std::min(std::max(pb.lower(k), lastU_(k) - pb.slew(k)), pb.upper(k));
    pb.upper(k) = std::max(std::min(pb.upper(k), lastU_(k) + pb.slew(k)), pb.lower(k));
  }
}

bool PositionMpc::obstaclesWithinWiderSlew(Eigen::VectorXd& U, const Eigen::VectorXd& warm,
                                           const std::function<void(Eigen::VectorXd&)>& solveFrom,
                                           const ContractionRelease* before) {
  Problem& pb = *problem_;
  auto clamped = [&](const Eigen::VectorXd& plan) { return plan.cwiseMax(pb.lower).cwiseMin(pb.upper); };
  auto violation = [&](const Eigen::VectorXd& plan) {
    return plan.allFinite() ? pb.maxObstacleViolation(clamped(plan), nullptr) : std::numeric_limits<double>::infinity();
  };
  auto holdFor = [&](const Eigen::VectorXd& plan) { return violation(plan) == 0.0; };
  auto hold = [&] { return holdFor(U); };
  if (!pb.slew.array().isFinite().any() || hold()) return true;
  widenSlew(kSlewWidening);
  if (before) {
    // The release did not keep the obstacles within the slew, so the slew gives way (obstacles
    // outrank it); within the wider slew the contraction may hold with them, and a release it does
    // not need is not made (the slalom's last pole: one release, 19 samples of its period).
    const ContractionRelease released = released_;
    released_ = *before;
    pb.contractionActive = true;
    Eigen::VectorXd held = U.allFinite() ? U : warm;
    solveFrom(held);
    if (holdFor(held) && pb.contractionExcess(clamped(held)) <= kConstraintTolerance) {
      U = held;
      return true;
    }
    released_ = released;
    pb.contractionActive = false;
  }
  if (!U.allFinite()) U = warm;
  solveFrom(U);
  if (hold()) return true;
  // No plan within the slew keeps the obstacles. SLSQP's last iterate on an infeasible problem is
  // no least violation (it trades the obstacles for the cost: a plan along a wall was seen turned
  // into the wall); of it and the last plan shifted, the one that violates them least is flown.
  if (violation(warm) < violation(U)) U = warm;
  return false;
}

bool PositionMpc::contractionOutOfSlew() const {
  const Problem& pb = *problem_;
  if (!havePlan_ || !pb.contractionActive || !pb.slew.array().isFinite().any()) return false;
  // Per axis, the end state (its position and velocity rows) is e + sum_j c_j U_j with U_j = last +
  // sum_(k <= j) delta_k and |delta_k| <= slew: e' + sum_k delta_k m_k, m_k the suffix sums of c_j,
  // a zonotope about e'. Its distance from the origin is at least d . (-e') - slew sum_k |m_k . d|
  // for every unit d (the support function), so a few directions prove it out of reach.
  const int remaining = pb.remaining;
  const Eigen::MatrixXd C = model_.contractionMap(remaining);
  const Vec6 e = model_.contractionFree(remaining) * pb.nominal + pb.contractionOffset;
  double least = 0.0;  // a lower bound of 1/2 |X_end|^2 over every plan within the slew
  for (int axis = 0; axis < 3; ++axis) {
    const double s = pb.slew(axis);
    if (!std::isfinite(s)) continue;
    Eigen::Matrix2Xd m(2, remaining);
    Eigen::Vector2d suffix = Eigen::Vector2d::Zero();
    for (int j = remaining - 1; j >= 0; --j) {
      suffix += Eigen::Vector2d(C(axis, 3 * j + axis), C(axis + 3, 3 * j + axis));
      m.col(j) = suffix;
    }
    const Eigen::Vector2d centre = Eigen::Vector2d(e(axis), e(axis + 3)) + lastU_(axis) * m.col(0);
    double distance = 0.0;
    for (int q = 0; q < kDirections; ++q) {
      const double angle = 2.0 * M_PI * q / kDirections;
      const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
      distance = std::max(distance, -d.dot(centre) - s * (d.transpose() * m).cwiseAbs().sum());
    }
    least += 0.5 * distance * distance;
  }
  return least > pb.bound + kConstraintTolerance;
}

}  // namespace mpc

#pragma once
// Pieces both MPCs share: a plan is a stacked sequence of 3-vectors, one per sample.
#include <Eigen/Core>

#include "core/plant/so3.hpp"

namespace mpc {

// Warm start for the next sample: drop the first control, repeat the last; zeros without a plan.
inline Eigen::VectorXd shiftedPlan(const Eigen::VectorXd& plan, bool havePlan) {
  const Eigen::Index n = plan.size();
  Eigen::VectorXd warm = Eigen::VectorXd::Zero(n);
  if (havePlan && n >= 3) {
    warm.head(n - 3) = plan.tail(n - 3);
    warm.tail<3>() = plan.tail<3>();
  }
  return warm;
}

// The same per-sample bound repeated over `steps` samples.
inline Eigen::VectorXd stackedBound(const Vec3& bound, int steps) { return bound.replicate(steps, 1); }

}  // namespace mpc

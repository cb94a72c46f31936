#include "core/control/position_sqp.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/control/position_mpc_problem.hpp"

namespace mpc {
namespace {

constexpr int kMaxIterations = 20;
constexpr int kMaxHalvings = 12;
constexpr double kArmijo = 1e-4;
// Acceptance: the remaining step (y is in sqrt(cost) units, like SLSQP's 1e-6 xtol), the KKT
// residual (gradient of the Lagrangian, same units) and every constraint of the problem, tighter
// than the 1e-7 the controller verifies afterwards so the verification never sees a borderline plan.
constexpr double kStepTolerance = 1e-8;
constexpr double kKktTolerance = 1e-7;
constexpr double kFeasibilityTolerance = 0.1 * kConstraintTolerance;
// A linearised constraint counts as met by the programme within this (constraint units).
constexpr double kQpTolerance = 1e-12;
// Pivots of the Schur complement below this fraction of its largest: dependent active constraints.
constexpr double kSingularPivot = 1e-12;
// A constraint joining the active set with less than this fraction of its pivot left after the
// active ones depends on them (looser than kSingularPivot: the pivot is a difference of rounded
// products, and the factorisation must stay well clear of singular).
constexpr double kDependentPivot = 1e-8;
// A multiplier this large means the linearised constraints are barely compatible: SLSQP decides.
constexpr double kMaxMultiplier = 1e8;
// Weight of the active constraints' gradients added to an indefinite Hessian (relative to |a|^2,
// so in the units of the identity of the objective's Hessian).
constexpr double kAugmentations[] = {10.0, 1e3, 1e5};
// Weights of the squared violations in the elastic problem: the input bounds and the command slew
// all but hard (a plan outside them is clamped afterwards and would not be the plan optimised;
// always a hundred times the others' weight), the obstacles and the contraction (rows in m^2 and
// in cost units, against the objective's sqrt(cost) units) first at 1e4, then at 100 times that,
// and once more where the miss shrank but the SQP still fails from that answer. A penalty is never
// exact: its answer misses each constraint by its multiplier over its weight even where a plan
// meeting them all exists (a merely degenerate problem). Only a miss that does not shrink with the
// weight proves that none exists (see solve()). The contraction is not weighted lower although
// the infeasibility policy (docs/controllers.md) gives it up first: the policy does that itself,
// on an answer that misses it.
constexpr double kElasticBoundWeight = 1e8;
constexpr double kElasticBoundRatio = 100.0;
constexpr double kElasticWeights[] = {1e4, 1e6, 1e8};
// The miss must keep this fraction of itself when the weight grows a hundredfold (a feasible
// problem's falls to a hundredth), and exceed a rounding error.
constexpr double kElasticPersistence = 0.1;
constexpr double kElasticFloor = 1e-7;

}  // namespace

void PositionSqp::evaluate(PositionMpc::Problem& problem, const Eigen::VectorXd& y) {
  problem.reducedConstraints(static_cast<unsigned>(m_), c_.data(), y.data(), A_.data());
}

bool PositionSqp::factorise(const PositionMpc::Problem& problem) {
  const Eigen::MatrixXd& M = problem.reducedMap;
  // The constraints' Hessians are low-rank: 1/2 |e|^2 with e affine in y has M' M (convex), a check
  // point r^2 - d'Pd has -2 M' P M (concave). Their rows, scaled by the square roots of the
  // multipliers (and of P >= 0), are stacked so that each sum is one matrix product.
  Eigen::Index convexRows = 0, concaveRows = 0;
  int c = 0;
  Eigen::Index r = 0;
  stackedRows_.resize(6 + 3 * static_cast<Eigen::Index>(problem.checks.size()), k_);
  if (problem.contractionActive) {
    if (multipliers_(c) > 0.0) {
      stackedRows_.topRows<6>() = std::sqrt(multipliers_(c)) * M.middleRows<6>(r);
      convexRows = 6;
    }
    ++c;
    r += 6;
  }
  for (const CheckPoint& check : problem.checks) {
    const double weight = multipliers_(c);
    if (weight > 0.0 && !problem.obstacles[check.obstacle].plane) {  // a plane has no curvature
      const Vec3 scale = (2.0 * weight * problem.obstacles[check.obstacle].P).cwiseSqrt();
      stackedRows_.middleRows<3>(convexRows + concaveRows) = scale.asDiagonal() * M.middleRows<3>(r);
      concaveRows += 3;
    }
    ++c;
    r += 3;
  }
  convexHessian_.setIdentity(k_, k_);
  if (convexRows > 0) convexHessian_.noalias() += stackedRows_.topRows(convexRows).transpose() * stackedRows_.topRows(convexRows);
  // First the exact Hessian of the Lagrangian, then that made convex (see below), then without the
  // concave obstacle terms (the step stays a descent direction of the merit function, only the
  // convergence is slower).
  H_ = convexHessian_;
  if (concaveRows > 0) {
    const auto rows = stackedRows_.middleRows(convexRows, concaveRows);
    H_.noalias() -= rows.transpose() * rows;
  }
  llt_.compute(H_);
  if (llt_.info() == Eigen::Success) return true;
  if (concaveRows == 0) return false;
  // Adding sigma a a' for the constraints active at the last programme leaves its solution
  // unchanged while they stay active (a'd is fixed there), and makes H positive definite when the
  // Hessian of the Lagrangian is so on their null space (second-order sufficiency) and sigma is
  // large enough: the concave terms grow with the multipliers (tens on a GNSS sample pressed
  // against an obstacle), so sigma grows until it suffices. Dropping the concave terms instead
  // leaves H = I, whose steps converge only linearly (a ratio of about a half): 20 programmes
  // then end short of the tolerances and SLSQP took over at full rank.
  Eigen::Index activeRows = 0;
  for (int j = 0; j < m_; ++j)
    if (multipliers_(j) > 0.0) ++activeRows;
  if (activeRows > 0) {
    normalisedRows_.resize(m_, k_);  // sized as A_, so that a new active count allocates nothing
    Eigen::Index row = 0;
    for (int j = 0; j < m_; ++j)
      if (multipliers_(j) > 0.0) normalisedRows_.row(row++) = A_.row(j) / std::max(A_.row(j).norm(), 1e-150);
    const auto rows = normalisedRows_.topRows(activeRows);
    augmentation_.noalias() = rows.transpose() * rows;
    exactHessian_ = H_;
    for (double sigma : kAugmentations) {
      H_ = exactHessian_;
      H_.noalias() += sigma * augmentation_;
      llt_.compute(H_);
      if (llt_.info() == Eigen::Success) return true;
    }
  }
  H_ = convexHessian_;
  llt_.compute(H_);
  return llt_.info() == Eigen::Success;
}

void PositionSqp::needColumn(int j) {
  if (!columnwise_ || haveColumn_[j]) return;
  haveColumn_[j] = 1;
  column_ = llt_.solve(A_.row(j).transpose());
  G_.col(j).noalias() = A_ * column_;
}

const Eigen::VectorXd& PositionSqp::activeStep(const Eigen::VectorXd& lambda) {
  if (columnwise_) {
    column_.setZero(k_);
    for (size_t a = 0; a < active_.size(); ++a) column_.noalias() += lambda(static_cast<Eigen::Index>(a)) * A_.row(active_[a]).transpose();
    step_ = llt_.solve(column_);
    return step_;
  }
  step_.setZero(k_);
  for (size_t a = 0; a < active_.size(); ++a) step_.noalias() += lambda(static_cast<Eigen::Index>(a)) * E_.col(active_[a]);
  llt_.matrixU().solveInPlace(step_);
  return step_;
}

bool PositionSqp::exchangeDependent(int add) {
  // The new constraint's gradient against the active ones' (in the H^-1 metric): G_WW r = G_W,add,
  // and what is left of its pivot after them. A degenerate problem has such constraints at its
  // solution: a check point on the first end point, which only the first command moves, with
  // that command at its bounds on all three axes (the recovery radius is what those bounds
  // reach). Its Schur complement is then singular; the programme stays solvable by exchanging the
  // new constraint for an active one it depends on (Goldfarb and Idnani's dual step: the multiplier
  // of the new constraint grows at the expense of the others by r until the first reaches zero).
  const int w = static_cast<int>(active_.size());
  needColumn(add);
  rhsW_.resize(w);
  for (int a = 0; a < w; ++a) rhsW_(a) = G_(active_[a], add);
  dependence_ = schur_.solve(rhsW_);
  const double pivot = G_(add, add) - rhsW_.dot(dependence_);
  if (pivot > kDependentPivot * G_(add, add)) return true;
  int blocking = -1;
  for (int a = 0; a < w; ++a)
    if (dependence_(a) > kSingularPivot &&
        (blocking < 0 || lambdaW_(a) * dependence_(blocking) < lambdaW_(blocking) * dependence_(a)))
      blocking = a;
  if (blocking < 0) return false;  // no active constraint to give way: the linearisation has no solution
  inActive_[active_[blocking]] = 0;
  active_.erase(active_.begin() + blocking);
  return true;
}

bool PositionSqp::solveQp(const Eigen::VectorXd& y) {
  // With V = H^-1 A' and G = A V, an active set W gives the multipliers from G_WW l = c_W - (A p)_W
  // (p = H^-1 y), the step d = -p - V_W l and the linearised constraints c - A p - G_:W l: the
  // whole active-set search runs on m-sized data. With H = L L', G = E'E for E = L^-1 A', and V_W l
  // = L^-T (E_W l) is formed for the final l only: one triangular solve with m columns, not two.
  p_ = llt_.solve(y);
  if (columnwise_) {
    G_.resize(m_, m_);
    haveColumn_.assign(m_, 0);
  } else {
    E_ = A_.transpose();
    llt_.matrixL().solveInPlace(E_);
    G_.noalias() = E_.transpose() * E_;
  }
  q_.noalias() = A_ * p_;
  slack_ = c_ - q_;  // the linearised constraints at the unconstrained step
  inActive_.assign(m_, 0);
  for (int j : active_) inActive_[j] = 1;
  for (int j : active_) needColumn(j);
  const int maxChanges = 4 * m_ + 10;
  for (int change = 0; change <= maxChanges; ++change) {
    const int w = static_cast<int>(active_.size());
    lambdaW_.resize(w);
    if (w > 0) {
      Gw_.resize(w, w);
      rhsW_.resize(w);
      for (int a = 0; a < w; ++a) {
        rhsW_(a) = slack_(active_[a]);
        for (int b = 0; b < w; ++b) Gw_(a, b) = G_(active_[a], active_[b]);
      }
      if (elastic_)
        for (int a = 0; a < w; ++a) Gw_(a, a) += 1.0 / elasticWeights_(active_[a]);
      schur_.compute(Gw_);
      const Eigen::VectorXd pivots = schur_.vectorD();
      if (schur_.info() != Eigen::Success || !(pivots.minCoeff() > kSingularPivot * std::max(1.0, pivots.maxCoeff()))) {
        // The previous programme's active set, taken as this one's start, can have become
        // dependent at the new point: start again from an empty set.
        if (change == 0) {
          active_.clear();
          inActive_.assign(m_, 0);
          continue;
        }
        return false;
      }
      lambdaW_ = schur_.solve(rhsW_);
    }
    // Drop the most negative multiplier first, then add the most violated constraint.
    int drop = -1;
    for (int a = 0; a < w; ++a)
      if (lambdaW_(a) < 0.0 && (drop < 0 || lambdaW_(a) < lambdaW_(drop))) drop = a;
    if (drop >= 0) {
      inActive_[active_[drop]] = 0;
      active_.erase(active_.begin() + drop);
      continue;
    }
    int add = -1;
    double worst = kQpTolerance;
    for (int j = 0; j < m_; ++j) {
      if (inActive_[j]) continue;
      double value = slack_(j);
      for (int a = 0; a < w; ++a) value -= G_(j, active_[a]) * lambdaW_(a);
      if (value > worst) {
        worst = value;
        add = j;
      }
    }
    if (add >= 0) {
      if (w > 0 && !elastic_ && !exchangeDependent(add)) return false;
      needColumn(add);
      active_.push_back(add);
      inActive_[add] = 1;
      continue;
    }
    multipliers_.setZero(m_);
    for (int a = 0; a < w; ++a) multipliers_(active_[a]) = lambdaW_(a);
    d_ = -p_ - activeStep(lambdaW_);
    return d_.allFinite() && (elastic_ || multipliers_.maxCoeff() <= kMaxMultiplier);
  }
  return false;
}

double PositionSqp::merit(const Eigen::VectorXd& y, const Eigen::VectorXd& c, double rho) const {
  if (elastic_) return 0.5 * y.squaredNorm() + 0.5 * elasticWeights_.dot(c.cwiseMax(0.0).cwiseAbs2());
  return 0.5 * y.squaredNorm() + rho * c.cwiseMax(0.0).sum();
}

PositionSqpOutcome PositionSqp::solve(PositionMpc::Problem& problem, Eigen::VectorXd& y) {
  Eigen::VectorXd elasticY = y;  // the elastic runs start where this one did
  PositionSqpOutcome out = run(problem, y, 0.0);
  if (out.solved) return out;
  // The programme failing at once is how an infeasible problem shows itself (its linearisation
  // has no solution: a dependent active set or unbounded multipliers). If the elastic problem
  // shows that no plan meets the constraints, its answer is the best effort; if not, the problem
  // may be only degenerate, and SLSQP (the caller) decides.
  double miss = 0.0;
  const size_t weights = std::size(kElasticWeights);
  for (size_t i = 0; i < weights; ++i) {
    const PositionSqpOutcome elastic = run(problem, elasticY, kElasticWeights[i]);
    out.evaluations += elastic.evaluations;
    out.iterations += elastic.iterations;
    if (elastic.solved) {
      y = elasticY;
      out.solved = true;
      return out;
    }
    const double violation = c_.maxCoeff();
    // The first weight's answer must have settled. At the next, a run that cannot move from it
    // (its line search fails at once) has not shrunk the miss either.
    if (!elastic.infeasible && miss == 0.0) return out;
    const bool shrinking = violation <= kElasticFloor || (miss > 0.0 && violation < kElasticPersistence * miss);
    if (miss > 0.0 && !shrinking) break;
    if (shrinking) {
      // Shrinking with the weight: a plan meeting every constraint may be near. The SQP from
      // there (its active set mostly settled).
      Eigen::VectorXd polished = elasticY;
      const PositionSqpOutcome again = run(problem, polished, 0.0);
      out.evaluations += again.evaluations;
      out.iterations += again.iterations;
      if (again.solved) {
        y = polished;
        out.solved = true;
        return out;
      }
      // A miss that fell tenfold for a hundredfold weight may still be a floor approached slowly
      // (an infeasible contraction whose miss the obstacles share at the lower weights): the next
      // weight judges. After the last, SLSQP from the elastic answer rather than from the start.
      if (i + 1 == weights || violation <= kElasticFloor) {
        y = elasticY;
        out.betterStart = true;
        return out;
      }
    }
    miss = violation;
  }
  y = elasticY;
  out.infeasible = true;
  return out;
}

PositionSqpOutcome PositionSqp::run(PositionMpc::Problem& problem, Eigen::VectorXd& y, double elasticWeight) {
  PositionSqpOutcome out;
  elastic_ = elasticWeight > 0.0;
  if (elastic_) {
    elasticWeights_.setConstant(problem.constraintCount(), std::max(kElasticBoundWeight, kElasticBoundRatio * elasticWeight));
    const auto soft = (problem.contractionActive ? 1 : 0) + static_cast<Eigen::Index>(problem.checks.size());
    elasticWeights_.head(soft).setConstant(elasticWeight);
  }
  k_ = static_cast<int>(y.size());
  m_ = problem.constraintCount();
  c_.resize(m_);
  trialValues_.resize(m_);
  A_.resize(m_, k_);
  multipliers_.setZero(m_);
  active_.clear();
  evaluate(problem, y);
  ++out.evaluations;
  if (!c_.allFinite() || !A_.allFinite()) return out;
  double rho = 0.0;  // weight of the l1 merit function 1/2 |y|^2 + rho sum max(0, c)
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    if (!factorise(problem) || !solveQp(y)) return out;
    ++out.iterations;
    if (elastic_ && d_.lpNorm<Eigen::Infinity>() <= elasticStepTolerance_) {
      out.infeasible = true;  // settled; solve() judges the miss
      return out;
    }
    // Gradient of the Lagrangian at y with the programme's multipliers (all >= 0).
    const double residual = (y + A_.transpose() * multipliers_).lpNorm<Eigen::Infinity>();
    out.kktResidual = residual;
    const double violation = c_.cwiseMax(0.0).sum();
    if (c_.maxCoeff() <= kFeasibilityTolerance && d_.lpNorm<Eigen::Infinity>() <= kStepTolerance &&
        residual <= kKktTolerance) {
      out.solved = true;
      return out;
    }
    rho = std::max(rho, 2.0 * multipliers_.maxCoeff());
    const double current = merit(y, c_, rho);
    // The l1 merit's directional derivative is at most y'd - rho |c+|_1 for the programme's step;
    // the elastic merit's is exact.
    if (elastic_) constraintSlopes_.noalias() = A_ * d_;
    const double slope = elastic_ ? y.dot(d_) + elasticWeights_.cwiseProduct(c_.cwiseMax(0.0)).dot(constraintSlopes_)
                                  : y.dot(d_) - rho * violation;
    if (!(slope < 0.0)) return out;
    bool accepted = false;
    double t = 1.0;
    auto acceptable = [&](double step) {
      problem.reducedConstraints(static_cast<unsigned>(m_), trialValues_.data(), trial_.data(), nullptr);
      ++out.evaluations;
      return trialValues_.allFinite() && merit(trial_, trialValues_, rho) <= current + kArmijo * step * slope;
    };
    for (int halving = 0; halving <= kMaxHalvings && !accepted; ++halving, t *= 0.5) {
      trial_ = y + t * d_;
      accepted = acceptable(t);
      if (accepted || halving > 0 || active_.empty() || !trialValues_.allFinite() || elastic_) continue;
      // Second-order correction of a rejected full step (the Maratos effect: along a curved
      // obstacle surface the full step's O(|d|^2) violation outweighs its decrease): the
      // minimum-norm step in the H metric back onto the active constraints, on the programme's
      // final Schur complement.
      for (size_t a = 0; a < active_.size(); ++a) rhsW_(static_cast<Eigen::Index>(a)) = trialValues_(active_[a]);
      lambdaW_ = schur_.solve(rhsW_);
      trial_ -= activeStep(lambdaW_);
      accepted = acceptable(1.0);
    }
    if (!accepted) return out;
    y = trial_;
    evaluate(problem, y);
    ++out.evaluations;
  }
  return out;
}

}  // namespace mpc

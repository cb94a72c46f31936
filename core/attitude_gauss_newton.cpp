#include "attitude_gauss_newton.hpp"
#include "attitude_mpc.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace mpc {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat69 = Eigen::Matrix<double, 6, 9>;

constexpr int kMaxIterations = 20;           // quadratic programmes per solve
constexpr int kMaxHalvings = 4;             // backtracking steps on the merit function
constexpr int kMaxActiveSetIterations = 12;
// Converged when the step the model still asks for is below a hundredth of a mN m of torque (SLSQP
// stops at 0.1 mN m) and the exact gradient of the Lagrangian, projected on the bounds, is small.
constexpr double kStepTolerance = 1e-5;
constexpr double kKktTolerance = 1e-4;
constexpr double kArmijo = 1e-4;
// A contraction multiplier beyond this means the linearised contraction can barely be met (it is
// typically out of reach): SLSQP decides, and releases it if it cannot meet it either.
constexpr double kMaxMultiplier = 2e3;

// Eq. (18) linearised at the error z in the tangent coordinates (dtheta, dW), R~ = R~bar
// exp([dtheta]x), with the input: d/dt (dtheta, dW) = A (dtheta, dW) + B dgamma, as the 9 x 9
// matrix's top rows [A B]. dtheta' = dW - W x dtheta; a = R~' Wd moves by a x dtheta (likewise b), so
// the torque terms follow from the same partial derivatives as the model's stage adjoint.
Mat69 tangentLinearisation(const Vec12& z, const Vec3& inertia, const Vec3& omegaD, const Vec3& omegaDotD) {
  const Eigen::Map<const Mat3> R(z.data());
  const Vec3 W = z.tail<3>();
  const Vec3 a = R.transpose() * omegaD;
  const Vec3 b = R.transpose() * omegaDotD;
  const Vec3 w = W + a;
  const Mat3 D = skew(inertia.cwiseProduct(w)) - skew(w) * inertia.asDiagonal();
  const Mat3 dTorqueDW = D - inertia.asDiagonal() * skew(a);
  const Mat3 dTorqueDa = D + inertia.asDiagonal() * skew(W);
  const Vec3 inverse = inertia.cwiseInverse();
  Mat69 M = Mat69::Zero();
  M.block<3, 3>(0, 0) = -skew(W);
  M.block<3, 3>(0, 3).setIdentity();
  M.block<3, 3>(3, 0) = inverse.asDiagonal() * (dTorqueDa * skew(a) - inertia.asDiagonal() * skew(b));
  M.block<3, 3>(3, 3) = inverse.asDiagonal() * dTorqueDW;
  M.block<3, 3>(3, 6) = inverse.asDiagonal();
  return M;
}

// The Hessian of 3 - tr(R exp[dtheta]x) at dtheta = 0: tr R I - sym R, eigenvalues 2 cos(angle)
// along the rotation axis and 1 + cos(angle) across it. Beyond 90 degrees the axis direction is
// concave; Gauss-Newton wants a convex model, so that eigenvalue is clamped at zero there.
Mat3 rotationCurvature(const Mat3& R) {
  const Mat3 C = R.trace() * Mat3::Identity() - 0.5 * (R + R.transpose());
  if (R.trace() >= 1.0) return C;
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(C);
  return eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
}

// The top six rows of exp(h M), M = [A B; 0 0], to fourth order (Horner): [phi gamma], the
// sample's transition and its input matrix under the zero-order hold. The bottom rows of every
// Horner factor stay [0 I], so each factor costs one 6 x 6 by 6 x 9 product.
Eigen::Matrix<double, 6, 9> sampleTransition(const Eigen::Matrix<double, 6, 9>& M, double h) {
  Eigen::Matrix<double, 6, 9> unit = Eigen::Matrix<double, 6, 9>::Zero();
  unit.leftCols<6>().setIdentity();
  Eigen::Matrix<double, 6, 9> E = unit + (h / 4.0) * M;
  for (double k : {3.0, 2.0, 1.0}) {
    Eigen::Matrix<double, 6, 9> ME = M.leftCols<6>().lazyProduct(E);
    ME.rightCols<3>() += M.rightCols<3>();
    E = unit + (h / k) * ME;
  }
  return E;
}

}  // namespace

AttitudeGaussNewton::AttitudeGaussNewton(int variables)
    : n_(variables),
      g_(Eigen::VectorXd::Zero(variables)),
      a_(Eigen::VectorXd::Zero(variables)),
      H_(Eigen::MatrixXd::Zero(variables, variables)),
      phi_(static_cast<size_t>(variables / 3)),
      stageHessian_(static_cast<size_t>(variables / 3)),
      input_(static_cast<size_t>(variables / 3)),
      projected_(static_cast<size_t>(variables / 3)),
      K_(Eigen::MatrixXd::Zero(variables, variables)),
      llt_(variables),
      d_(Eigen::VectorXd::Zero(variables)),
      rhs_(Eigen::VectorXd::Zero(variables)),
      v_(Eigen::VectorXd::Zero(variables)),
      masked_(Eigen::VectorXd::Zero(variables)),
      boundMultipliers_(Eigen::VectorXd::Zero(variables)),
      lo_(Eigen::VectorXd::Zero(variables)),
      hi_(Eigen::VectorXd::Zero(variables)),
      trial_(Eigen::VectorXd::Zero(variables)),
      fixedStep_(Eigen::VectorXd::Zero(variables)),
      state_(Eigen::VectorXi::Zero(variables)) {
  // Eigen's LLT leaves its status unset until the first factorisation, and copying or moving the
  // workspace (AttitudeMpc::setParams rebuilds it) reads that status: factorise once so that the
  // workspace is fully defined from construction on.
  llt_.compute(Eigen::MatrixXd::Identity(variables, variables));
}

AttitudeGaussNewton::Point AttitudeGaussNewton::evaluate(AttitudeMpcModel& model, const Eigen::VectorXd& x,
                                                          bool contraction, int remaining, double bound) {
  Point p;
  p.f = model.cost(x.data(), g_.data());
  p.c = contraction ? model.lyapunovAtStep(x.data(), remaining, a_.data()) - bound : 0.0;
  return p;
}

// Per sample k: the transition phi_k and input matrix gamma_k of the tangent error from boundary
// k to k + 1 (eq. (18) linearised at the middle of the sample, exp to fourth order), and the stage
// cost's Hessian at boundary k + 1 with the trapezoid's weight: lambda rotationCurvature(R~) in
// dtheta, 2 Q in dW; and the Hessian of L2 at the contraction's boundary. False if not finite.
bool AttitudeGaussNewton::linearise(const AttitudeMpcModel& model, int remaining) {
  const int steps = model.steps(), sub = AttitudeMpcModel::kSubsteps;
  const double Ts = model.sampleTime();
  const AttitudeMpcParams& p = model.params();
  bool finite = true;
  for (int k = 0; k < steps; ++k) {
    const Mat69 E = sampleTransition(
        tangentLinearisation(model.boundary(k * sub + sub / 2), model.inertia(), model.omegaD(), model.omegaDotD()), Ts);
    phi_[k] = E.leftCols<6>();
    input_[k] = E.rightCols<3>();
    const Vec12& z = model.boundary((k + 1) * sub);
    const Mat3 curvature = rotationCurvature(Eigen::Map<const Mat3>(z.data()));
    const double weight = k + 1 == steps ? 0.5 * Ts : Ts;
    stageHessian_[k].setZero();
    stageHessian_[k].topLeftCorner<3, 3>() = (weight * p.lambda) * curvature;
    stageHessian_[k].bottomRightCorner<3, 3>() = (2.0 * weight) * p.Q.asDiagonal();
    if (k + 1 == remaining) {
      // 1/2 (3 - tr R~) + 1/2 W~' I W~ at the period's end.
      contractionHessian_.setZero();
      contractionHessian_.topLeftCorner<3, 3>() = 0.5 * curvature;
      contractionHessian_.bottomRightCorner<3, 3>() = model.inertia().asDiagonal();
    }
    finite = finite && E.allFinite() && curvature.allFinite();
  }
  contractionSample_ = remaining - 1;
  return finite;
}

// The condensed Hessian of f + mu L2 without forming the sensitivities: with P_m the backward
// sum of the stage Hessians propagated through the transitions (P_Pr = Q_Pr, P_m = Q_m +
// phi_m' P_m+1 phi_m), block (i, j), i >= j, is gamma_i' P_i+1 phi_i ... phi_j+1 gamma_j; plus
// 2 Ts S on the diagonal. Fixed-size 6 x 6 and 6 x 3 products only, O(Pr^2).
void AttitudeGaussNewton::assembleHessian(int steps, double sampleTime, const Vec3& S, double multiplier,
                                          double costWeight) {
  Mat6 P = Mat6::Zero();
  for (int i = steps - 1; i >= 0; --i) {
    // P becomes P_i+1: the stage at boundary i + 1 plus everything after it.
    if (i + 1 == steps) P = costWeight * stageHessian_[i];
    else P = costWeight * stageHessian_[i] + phi_[i + 1].transpose() * P * phi_[i + 1];
    if (i == contractionSample_ && multiplier > 0.0) P += multiplier * contractionHessian_;
    projected_[i] = input_[i].transpose() * P;
  }
  for (int j = 0; j < steps; ++j) {
    Eigen::Matrix<double, 6, 3> G = input_[j];
    for (int i = j; i < steps; ++i) {
      if (i > j) G = phi_[i] * G;
      const Mat3 block = projected_[i] * G;
      H_.block<3, 3>(3 * i, 3 * j) = block;
      if (i > j) H_.block<3, 3>(3 * j, 3 * i) = block.transpose();
    }
    H_.block<3, 3>(3 * j, 3 * j) += (2.0 * costWeight * sampleTime) * S.asDiagonal();
  }
}

// min 1/2 d'Hd + g'd subject to lo <= d <= hi and, if useConstraint, a'd <= rhs: primal-dual
// active set on the bounds; for each bound set the constraint is either inactive at the reduced
// optimum or held as an equality with multiplier mu > 0 (Schur complement of one row). Exact for
// the final active set; false if the set does not settle or H is not positive definite.
bool AttitudeGaussNewton::solveQp(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, bool useConstraint,
                                  double constraintRhs) {
  constexpr double eps = 1e-12;
  for (int iteration = 0; iteration < kMaxActiveSetIterations; ++iteration) {
    rhs_ = -g_;
    if (state_.isZero()) {
      llt_.compute(H_);  // no bound active: the reduced Hessian is H itself
    } else {
      for (int i = 0; i < n_; ++i) fixedStep_(i) = state_(i) < 0 ? lo(i) : state_(i) > 0 ? hi(i) : 0.0;
      rhs_.noalias() -= H_ * fixedStep_;
      K_ = H_;
      for (int i = 0; i < n_; ++i) {
        if (state_(i) == 0) continue;
        K_.row(i).setZero();
        K_.col(i).setZero();
        K_(i, i) = 1.0;
        rhs_(i) = fixedStep_(i);
      }
      llt_.compute(K_);
    }
    if (llt_.info() != Eigen::Success) return false;
    d_ = rhs_;
    llt_.solveInPlace(d_);
    multiplier_ = 0.0;
    if (useConstraint) {
      const double excess = a_.dot(d_) - constraintRhs;
      if (excess > 0.0) {
        for (int i = 0; i < n_; ++i) masked_(i) = state_(i) == 0 ? a_(i) : 0.0;
        v_ = masked_;
        llt_.solveInPlace(v_);
        const double curvature = masked_.dot(v_);
        if (!(curvature > 1e-300)) return false;  // the free variables cannot move the constraint
        multiplier_ = excess / curvature;
        d_ -= multiplier_ * v_;
      }
    }
    boundMultipliers_ = g_ + multiplier_ * a_;
    boundMultipliers_.noalias() += H_ * d_;
    bool changed = false;
    for (int i = 0; i < n_; ++i) {
      int next = state_(i);
      if (state_(i) == 0 && d_(i) < lo(i) - eps) next = -1;
      else if (state_(i) == 0 && d_(i) > hi(i) + eps) next = 1;
      else if (state_(i) < 0 && boundMultipliers_(i) < 0.0) next = 0;
      else if (state_(i) > 0 && boundMultipliers_(i) > 0.0) next = 0;
      changed = changed || next != state_(i);
      state_(i) = next;
    }
    if (!changed) {
      d_ = d_.cwiseMax(lo).cwiseMin(hi);
      return d_.allFinite();
    }
  }
  return false;
}

GaussNewtonOutcome AttitudeGaussNewton::solve(AttitudeMpcModel& model, Eigen::VectorXd& x,
                                              const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                              bool enforceContraction, int remaining, double bound, double tolerance) {
  GaussNewtonOutcome out;
  const int steps = model.steps();
  Point current = evaluate(model, x, enforceContraction, remaining, bound);
  ++out.evaluations;
  if (!std::isfinite(current.f) || !std::isfinite(current.c)) return out;
  for (int i = 0; i < n_; ++i)
    state_(i) = x(i) <= lower(i) && g_(i) > 0.0 ? -1 : x(i) >= upper(i) && g_(i) < 0.0 ? 1 : 0;
  double rho = 0.0;  // penalty weight of the merit function f + rho max(0, c)
  double mu = 0.0;   // the contraction's multiplier estimate, for the Hessian of the Lagrangian
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    lo_ = lower - x;
    hi_ = upper - x;
    // With no estimate yet, a first programme on the cost's Hessian gives one; then the step is
    // taken on the Hessian of the Lagrangian f + mu L2.
    if (!linearise(model, remaining)) return out;
    for (int pass = 0; pass < 2; ++pass) {
      assembleHessian(steps, model.sampleTime(), model.params().S, enforceContraction ? mu : 0.0);
      if (!solveQp(lo_, hi_, enforceContraction, -current.c)) return out;
      const bool estimated = mu > 0.0 || multiplier_ == 0.0;
      mu = multiplier_;
      if (estimated) break;
    }
    ++out.iterations;
    // KKT residual at x: the exact gradient of the Lagrangian with the programme's multipliers,
    // with the components that push against an active bound removed.
    double residual = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double r = g_(i) + multiplier_ * a_(i);
      residual = std::max(residual, state_(i) < 0 ? std::max(0.0, -r) : state_(i) > 0 ? std::max(0.0, r) : std::abs(r));
    }
    out.kktResidual = residual;
    const bool feasible = !enforceContraction || current.c <= tolerance;
    if (feasible && d_.lpNorm<Eigen::Infinity>() <= kStepTolerance && residual <= kKktTolerance) {
      out.solved = true;
      return out;
    }
    if (multiplier_ > kMaxMultiplier) return out;
    rho = std::max(rho, 2.0 * multiplier_);
    const double violation = std::max(0.0, current.c);
    const double merit = current.f + rho * violation;
    const double slope = g_.dot(d_) - rho * violation;
    if (!(slope < 0.0)) return out;
    bool accepted = false;
    bool fullStep = false;
    double t = 1.0;
    for (int halving = 0; halving <= kMaxHalvings && !accepted; ++halving, t *= 0.5) {
      trial_ = (x + t * d_).cwiseMax(lower).cwiseMin(upper);
      const Point p = evaluate(model, trial_, enforceContraction, remaining, bound);
      ++out.evaluations;
      if (!std::isfinite(p.f) || !std::isfinite(p.c)) continue;
      if (p.f + rho * std::max(0.0, p.c) <= merit + kArmijo * t * slope) {
        accepted = true;
        fullStep = halving == 0;
        current = p;
      }
    }
    if (!accepted) return out;
    x = trial_;
    // After a full step, the programme just solved usually holds at x as well: with its active set
    // and multiplier, the exact gradient at x and the model Hessian already factorised, the step
    // the next programme would take is two triangular solves away. When that step and the KKT
    // residual are within tolerance, x is verified without linearising again.
    if (fullStep && (!enforceContraction || current.c <= tolerance) && verifiedWithoutAnotherStep(current.c, &out)) {
      out.solved = true;
      return out;
    }
  }
  return out;
}

bool AttitudeGaussNewton::verifiedWithoutAnotherStep(double constraintValue, GaussNewtonOutcome* out) {
  double residual = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double r = g_(i) + multiplier_ * a_(i);
    residual = std::max(residual, state_(i) < 0 ? std::max(0.0, -r) : state_(i) > 0 ? std::max(0.0, r) : std::abs(r));
    masked_(i) = state_(i) == 0 ? a_(i) : 0.0;
    rhs_(i) = state_(i) == 0 ? -g_(i) : 0.0;
  }
  if (residual > kKktTolerance) return false;
  d_ = rhs_;
  llt_.solveInPlace(d_);
  if (multiplier_ > 0.0) {
    // The contraction stays active: the step keeps its linearisation at zero.
    v_ = masked_;
    llt_.solveInPlace(v_);
    const double curvature = masked_.dot(v_);
    if (!(curvature > 1e-300)) return false;
    const double next = (masked_.dot(d_) + constraintValue) / curvature;
    if (!(next >= 0.0)) return false;  // the contraction would leave the active set: not this step's set
    d_ -= next * v_;
  }
  if (!(d_.lpNorm<Eigen::Infinity>() <= kStepTolerance)) return false;
  out->kktResidual = residual;
  return true;
}

bool AttitudeGaussNewton::contractionOutOfReach(AttitudeMpcModel& model, const Eigen::VectorXd& x,
                                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                                int remaining, double bound, double tolerance,
                                                int* evaluations) {
  const int steps = model.steps();
  trial_ = x;
  double value = model.lyapunovAtStep(trial_.data(), remaining, a_.data());
  ++*evaluations;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    if (!std::isfinite(value) || value <= bound + tolerance) return false;
    g_ = a_;
    lo_ = lower - trial_;
    hi_ = upper - trial_;
    // The certificate: on the box, L2's Gauss-Newton model (convex) is at least value + g'd, whose
    // minimum over the box is the sum below. Above the bound, no step the model knows of meets it.
    double lowest = value;
    for (int i = 0; i < n_; ++i) lowest += std::min(g_(i) * lo_(i), g_(i) * hi_(i));
    if (lowest > bound + tolerance) return true;
    for (int i = 0; i < n_; ++i)
      state_(i) = trial_(i) <= lower(i) && g_(i) > 0.0 ? -1 : trial_(i) >= upper(i) && g_(i) < 0.0 ? 1 : 0;
    if (!linearise(model, remaining)) return false;
    assembleHessian(steps, model.sampleTime(), model.params().S, 1.0, 0.0);
    // L2 at one sample has curvature in six directions of the 3 Pr controls only: a proximal
    // weight makes the programme strictly convex and its active set settle. It shortens the steps
    // towards L2's minimum on the box; the certificate above does not depend on it.
    H_.diagonal().array() += 1e-12 + 1e-1 * H_.diagonal().maxCoeff();
    if (!solveQp(lo_, hi_, false, 0.0)) return false;
    v_.noalias() = H_ * d_;
    const double decrease = -(g_.dot(d_) + 0.5 * d_.dot(v_));
    if (!(decrease > 0.0)) return false;
    bool accepted = false;
    double t = 1.0;
    for (int halving = 0; halving <= kMaxHalvings && !accepted; ++halving, t *= 0.5) {
      fixedStep_ = (trial_ + t * d_).cwiseMax(lower).cwiseMin(upper);
      const double next = model.lyapunovAtStep(fixedStep_.data(), remaining, a_.data());
      ++*evaluations;
      if (std::isfinite(next) && next <= value - kArmijo * t * decrease) {
        accepted = true;
        value = next;
      }
    }
    if (!accepted) return false;
    trial_ = fixedStep_;
  }
  return false;
}

}  // namespace mpc

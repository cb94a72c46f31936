#include "core/control/attitude_gauss_newton.hpp"
#include "core/control/attitude_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

// A X for A the left 6 x 6 block of a tangentLinearisation, whose top rows are [-Wx I]: the top
// rows of the product are -Wx X_top + X_bottom (a third of the general product's work saved).
Mat6 applyTangentDynamics(const Mat69& M, const Mat6& X) {
  Mat6 Y;
  Y.topRows<3>() = X.bottomRows<3>();
  Y.topRows<3>().noalias() += M.topLeftCorner<3, 3>() * X.topRows<3>();
  Y.bottomRows<3>().noalias() = M.block<3, 6>(3, 0) * X;
  return Y;
}

// The top six rows of exp(h M), M = [A B; 0 0], to fourth order: [phi gamma], the sample's
// transition and its input matrix under the zero-order hold. With Psi = I + h/2 A (I + h/3 A (I +
// h/4 A)) (Horner), phi = I + h A Psi and gamma = h Psi B: three products of A with 6 x 6 factors.
Mat69 sampleTransition(const Mat69& M, double h) {
  Mat6 factor = Mat6::Identity() + (h / 4.0) * M.leftCols<6>();
  factor = Mat6::Identity() + (h / 3.0) * applyTangentDynamics(M, factor);
  const Mat6 psi = Mat6::Identity() + (h / 2.0) * applyTangentDynamics(M, factor);
  Mat69 E;
  E.leftCols<6>() = Mat6::Identity() + h * applyTangentDynamics(M, psi);
  // B is zero but for its bottom 3 x 3 block.
  E.rightCols<3>().noalias() = h * (psi.rightCols<3>() * M.block<3, 3>(3, 6));
  return E;
}

// The Cholesky factor L of a symmetric positive definite 3 x 3 matrix (its lower triangle), written
// out: Eigen's fixed-size LLT solves a 3 x 6 right-hand side through its general blocked triangular
// solver, about 1300 instructions a stage. False unless positive definite.
bool choleskyFactor3(const Mat3& A, Mat3& L) {
  L.setZero();
  if (!(A(0, 0) > 0.0)) return false;
  L(0, 0) = std::sqrt(A(0, 0));
  L(1, 0) = A(1, 0) / L(0, 0);
  L(2, 0) = A(2, 0) / L(0, 0);
  const double pivot1 = A(1, 1) - L(1, 0) * L(1, 0);
  if (!(pivot1 > 0.0)) return false;
  L(1, 1) = std::sqrt(pivot1);
  L(2, 1) = (A(2, 1) - L(2, 0) * L(1, 0)) / L(1, 1);
  const double pivot2 = A(2, 2) - L(2, 0) * L(2, 0) - L(2, 1) * L(2, 1);
  if (!(pivot2 > 0.0)) return false;
  L(2, 2) = std::sqrt(pivot2);
  return true;
}

// (L L')^-1 B, column by column.
template <int Cols>
Eigen::Matrix<double, 3, Cols> choleskySolve3(const Mat3& L, const Eigen::Matrix<double, 3, Cols>& B) {
  Eigen::Matrix<double, 3, Cols> X;
  for (int j = 0; j < Cols; ++j) {
    const double y0 = B(0, j) / L(0, 0);
    const double y1 = (B(1, j) - L(1, 0) * y0) / L(1, 1);
    const double y2 = (B(2, j) - L(2, 0) * y0 - L(2, 1) * y1) / L(2, 2);
    X(2, j) = y2 / L(2, 2);
    X(1, j) = (y1 - L(2, 1) * X(2, j)) / L(1, 1);
    X(0, j) = (y0 - L(1, 0) * X(1, j) - L(2, 0) * X(2, j)) / L(0, 0);
  }
  return X;
}

}  // namespace

AttitudeGaussNewton::AttitudeGaussNewton(int variables)
    : n_(variables),
      g_(Eigen::VectorXd::Zero(variables)),
      a_(Eigen::VectorXd::Zero(variables)),
      phi_(static_cast<size_t>(variables / 3)),
      stageHessian_(static_cast<size_t>(variables / 3)),
      input_(static_cast<size_t>(variables / 3)),
      costToGoInput_(static_cast<size_t>(variables / 3)),
      inputHessian_(static_cast<size_t>(variables / 3)),
      inputFactor_(static_cast<size_t>(variables / 3), Eigen::Matrix3d::Identity()),
      coupling_(static_cast<size_t>(variables / 3)),
      gain_(static_cast<size_t>(variables / 3)),
      feedForward_(static_cast<size_t>(variables / 3)),
      states_(static_cast<size_t>(variables / 3)),
      d_(Eigen::VectorXd::Zero(variables)),
      v_(Eigen::VectorXd::Zero(variables)),
      masked_(Eigen::VectorXd::Zero(variables)),
      lo_(Eigen::VectorXd::Zero(variables)),
      hi_(Eigen::VectorXd::Zero(variables)),
      trial_(Eigen::VectorXd::Zero(variables)),
      fixedStep_(Eigen::VectorXd::Zero(variables)),
      product_(Eigen::VectorXd::Zero(variables)),
      state_(Eigen::VectorXi::Zero(variables)) {}

AttitudeGaussNewton::Point AttitudeGaussNewton::evaluate(AttitudeMpcModel& model, const Eigen::VectorXd& x,
                                                          bool contraction, int remaining, double bound) {
  Point p;
  if (!contraction) {
    p.f = model.cost(x.data(), g_.data());
    return p;
  }
  double lyapunov = 0.0;
  p.f = model.costAndLyapunov(x.data(), g_.data(), remaining, a_.data(), &lyapunov);
  p.c = lyapunov - bound;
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

// The Hessian of f + mu L2 in the controls is that of the linear-quadratic problem with states
// x_k+1 = phi_k x_k + gamma_k u_k (x_0 = 0), stage weights Q_k = costWeight stageHessian_k (+ mu
// the Hessian of L2 at the contraction's sample) on x_k+1 and 2 Ts S costWeight on u_k. It is kept
// in that form: the programmes factorise it by a Riccati recursion over the samples (fixed-size
// 6 x 6 and 6 x 3 products, O(Pr)) instead of condensing it into a dense 3 Pr x 3 Pr matrix and
// factorising that (O(Pr^3)).
void AttitudeGaussNewton::setHessian(double sampleTime, const Vec3& S, double multiplier, double costWeight) {
  costWeight_ = costWeight;
  contractionWeight_ = multiplier > 0.0 ? multiplier : 0.0;
  inputWeight_ = (2.0 * costWeight * sampleTime) * S;
  proximal_ = 0.0;
}

Mat6 AttitudeGaussNewton::stageWeight(int k) const {
  Mat6 Q = costWeight_ * stageHessian_[k];
  if (k == contractionSample_ && contractionWeight_ > 0.0) Q += contractionWeight_ * contractionHessian_;
  return Q;
}

// Backward over the samples: with P the Hessian of the cost-to-go at boundary k + 1 (its stage
// weight plus the later samples, their free inputs eliminated), the inputs of sample k have the
// Hessian R + gamma' P gamma and couple to x_k through M = gamma' P phi; eliminating the free ones
// leaves phi' P phi - M' (R + gamma' P gamma)_FF^-1 M for boundary k. These are the block pivots
// of the reduced condensed Hessian (last sample first), so it is positive definite exactly when
// every input Hessian is on its free inputs.
bool AttitudeGaussNewton::factorise() {
  const int steps = n_ / 3;
  Mat6 eliminated = Mat6::Zero();  // what the later samples add to P
  for (int k = steps - 1; k >= 0; --k) {
    Mat6 P = stageWeight(k);
    if (k + 1 < steps) P += eliminated;
    costToGoInput_[k].noalias() = P * input_[k];
    Eigen::Matrix3d& inputs = inputHessian_[k];
    inputs.noalias() = input_[k].transpose() * costToGoInput_[k];
    inputs.diagonal() += inputWeight_ + Vec3::Constant(proximal_);
    Eigen::Matrix3d reduced = inputs;
    for (int r = 0; r < 3; ++r) {
      if (state_(3 * k + r) == 0) continue;
      reduced.row(r).setZero();
      reduced.col(r).setZero();
      reduced(r, r) = 1.0;
    }
    if (!choleskyFactor3(reduced, inputFactor_[k])) return false;
    if (k == 0) break;  // x_0 is given: nothing couples to it
    const Mat6 costToGoState = P * phi_[k];
    Mat36& coupling = coupling_[k];
    coupling.noalias() = input_[k].transpose() * costToGoState;
    for (int r = 0; r < 3; ++r)
      if (state_(3 * k + r) != 0) coupling.row(r).setZero();
    gain_[k] = -choleskySolve3<6>(inputFactor_[k], coupling);
    eliminated.noalias() = phi_[k].transpose() * costToGoState;
    eliminated.noalias() += coupling.transpose() * gain_[k];
  }
  return true;
}

// The linear term -b goes backward as the cost-to-go's gradient p (zero at the horizon's end)
// and gives each sample its feed-forward input; forward from x_0 = 0 each input is its
// feed-forward plus gain times state, the fixed ones their values.
void AttitudeGaussNewton::solveFactorised(const Eigen::VectorXd& b, const Eigen::VectorXd& fixed,
                                          Eigen::VectorXd& out) {
  const int steps = n_ / 3;
  Vec6 p = Vec6::Zero();
  for (int k = steps - 1; k >= 0; --k) {
    Vec3 fixedInputs = Vec3::Zero();
    for (int r = 0; r < 3; ++r)
      if (state_(3 * k + r) != 0) fixedInputs(r) = fixed(3 * k + r);
    Vec3 c = inputHessian_[k] * fixedInputs + input_[k].transpose() * p - b.segment<3>(3 * k);
    for (int r = 0; r < 3; ++r)
      if (state_(3 * k + r) != 0) c(r) = 0.0;
    feedForward_[k] = -choleskySolve3<1>(inputFactor_[k], c);
    if (k == 0) break;
    p = phi_[k].transpose() * (costToGoInput_[k] * fixedInputs + p) + coupling_[k].transpose() * feedForward_[k];
  }
  Vec6 x = Vec6::Zero();
  for (int k = 0; k < steps; ++k) {
    Vec3 u = feedForward_[k];
    if (k > 0) u.noalias() += gain_[k] * x;
    for (int r = 0; r < 3; ++r)
      if (state_(3 * k + r) != 0) u(r) = fixed(3 * k + r);
    out.segment<3>(3 * k) = u;
    if (k + 1 < steps) x = phi_[k] * x + input_[k] * u;
  }
}

// H d without condensing: the states d drives forward, their weighted adjoint backward.
void AttitudeGaussNewton::applyHessian(const Eigen::VectorXd& d, Eigen::VectorXd& out) {
  const int steps = n_ / 3;
  Vec6 x = Vec6::Zero();
  for (int k = 0; k < steps; ++k) {
    x = phi_[k] * x + input_[k] * d.segment<3>(3 * k);
    states_[k] = x;  // x_k+1
  }
  Vec6 adjoint = Vec6::Zero();
  for (int k = steps - 1; k >= 0; --k) {
    if (k + 1 < steps) adjoint = phi_[k + 1].transpose() * adjoint;
    adjoint.noalias() += stageWeight(k) * states_[k];
    out.segment<3>(3 * k) = (inputWeight_ + Vec3::Constant(proximal_)).cwiseProduct(d.segment<3>(3 * k)) +
                            input_[k].transpose() * adjoint;
  }
}

// The condensed Hessian's diagonal blocks are gamma_k' P_k+1 gamma_k + R, with P the cost-to-go
// Hessian of fixed later inputs: P_k+1 = Q_k + phi_k+1' P_k+2 phi_k+1.
double AttitudeGaussNewton::largestHessianDiagonal() const {
  const int steps = n_ / 3;
  double largest = -std::numeric_limits<double>::infinity();
  Mat6 P = Mat6::Zero();
  for (int k = steps - 1; k >= 0; --k) {
    if (k + 1 < steps) P = stageWeight(k) + phi_[k + 1].transpose() * P * phi_[k + 1];
    else P = stageWeight(k);
    const Mat63 PG = P * input_[k];
    for (int r = 0; r < 3; ++r)
      largest = std::max(largest, input_[k].col(r).dot(PG.col(r)) + inputWeight_(r) + proximal_);
  }
  return largest;
}

// min 1/2 d'Hd + g'd subject to lo <= d <= hi and, if useConstraint, a'd <= rhs: primal-dual
// active set on the bounds; for each bound set the constraint is either inactive at the reduced
// optimum or held as an equality with multiplier mu > 0 (Schur complement of one row). Exact for
// the final active set; false if the set does not settle or H is not positive definite.
bool AttitudeGaussNewton::solveQp(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, bool useConstraint,
                                  double constraintRhs) {
  constexpr double eps = 1e-12;
  for (int iteration = 0; iteration < kMaxActiveSetIterations; ++iteration) {
    // The fixed variables sit at their bounds; the free ones solve H_FF d_F = -g_F - H_F,fixed d_fixed.
    for (int i = 0; i < n_; ++i) fixedStep_(i) = state_(i) < 0 ? lo(i) : state_(i) > 0 ? hi(i) : 0.0;
    if (!factorise()) return false;
    v_ = -g_;
    solveFactorised(v_, fixedStep_, d_);
    multiplier_ = 0.0;
    if (useConstraint) {
      const double excess = a_.dot(d_) - constraintRhs;
      if (excess > 0.0) {
        for (int i = 0; i < n_; ++i) masked_(i) = state_(i) == 0 ? a_(i) : 0.0;
        fixedStep_.setZero();
        solveFactorised(masked_, fixedStep_, v_);
        const double curvature = masked_.dot(v_);
        if (!(curvature > 1e-300)) return false;  // the free variables cannot move the constraint
        multiplier_ = excess / curvature;
        d_ -= multiplier_ * v_;
      }
    }
    bool changed = false;
    if (!state_.isZero()) applyHessian(d_, product_);
    for (int i = 0; i < n_; ++i) {
      int next = state_(i);
      if (state_(i) == 0) {
        if (d_(i) < lo(i) - eps) next = -1;
        else if (d_(i) > hi(i) + eps) next = 1;
      } else {
        // The bound's multiplier: the programme's gradient there.
        const double boundMultiplier = g_(i) + multiplier_ * a_(i) + product_(i);
        if (state_(i) < 0 && boundMultiplier < 0.0) next = 0;
        else if (state_(i) > 0 && boundMultiplier > 0.0) next = 0;
      }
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
      setHessian(model.sampleTime(), model.params().S, enforceContraction ? mu : 0.0);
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
    v_(i) = state_(i) == 0 ? -g_(i) : 0.0;
  }
  if (residual > kKktTolerance) return false;
  fixedStep_.setZero();
  solveFactorised(v_, fixedStep_, d_);
  if (multiplier_ > 0.0) {
    // The contraction stays active: the step keeps its linearisation at zero.
    solveFactorised(masked_, fixedStep_, v_);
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
    setHessian(model.sampleTime(), model.params().S, 1.0, 0.0);
    // L2 at one sample has curvature in six directions of the 3 Pr controls only: a proximal
    // weight makes the programme strictly convex and its active set settle. It shortens the steps
    // towards L2's minimum on the box; the certificate above does not depend on it.
    proximal_ = 1e-12 + 1e-1 * largestHessianDiagonal();
    if (!solveQp(lo_, hi_, false, 0.0)) return false;
    applyHessian(d_, v_);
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

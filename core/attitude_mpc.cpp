#include "attitude_mpc.hpp"
#include "nlopt_support.hpp"
#include "receding_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>


namespace mpc {
namespace {

constexpr double kL2Floor = 1e-6;  // about a milliradian: below the solver tolerances
constexpr int kMaxEvaluations = 120;
constexpr double kConstraintTolerance = 1e-8;

// Right-hand side of eq. (18), with gamma = Gamma - Wd x I Wd - I dWd substituted, so that the
// equilibrium (R~ = I, W~ = 0) holds for gamma = 0 whatever Omega_d and its derivative. With
// a = R~' Wd, b = R~' dWd, w = W~ + a:  I dW~/dt = -w x I w + Wd x I Wd + gamma + I dWd + I (W~ x a) - I b.
Vec12 evaluateStage(const Vec12& z, const Vec3& gamma, const Vec3& inertia, const Vec3& omegaD,
                    const Vec3& omegaDotD) {
  const Eigen::Map<const Mat3> R(z.data());
  const Vec3 W = z.tail<3>();
  const Vec3 a = R.transpose() * omegaD;
  const Vec3 b = R.transpose() * omegaDotD;
  const Vec3 w = W + a;
  const Vec3 torque = -w.cross(inertia.cwiseProduct(w)) + omegaD.cross(inertia.cwiseProduct(omegaD)) + gamma +
                      inertia.cwiseProduct(omegaDotD) + inertia.cwiseProduct(W.cross(a)) - inertia.cwiseProduct(b);
  Vec12 dz;
  Eigen::Map<Mat3>(dz.data()) = R * skew(W);
  dz.tail<3>() = torque.cwiseQuotient(inertia);
  return dz;
}

// The adjoint of evaluateStage at z: for the adjoint v of its result, v' df/dz (returned) and
// v' df/dgamma (added to *gammaAdjoint). Written out from the partial derivatives instead of
// storing the 12 x 15 Jacobian per stage (the sweep reads 12 numbers a stage instead of 180):
//  d(R Wx): dR Wx, and R [dW]x;  d(-w x I w)/dw = (I w)x - wx I;  a_j = sum_i R_ij Wd_i, so
//  da/dR_ij = e_j Wd_i (likewise b with dWd);  torque / I is linear in gamma.
Vec12 stageAdjoint(const Vec12& z, const Vec12& v, const Vec3& inertia, const Vec3& omegaD, const Vec3& omegaDotD,
                   Vec3* gammaAdjoint) {
  const Eigen::Map<const Mat3> R(z.data());
  const Eigen::Map<const Mat3> V(v.data());  // adjoint of R Wx
  const Vec3 W = z.tail<3>();
  const Vec3 a = R.transpose() * omegaD;
  const Vec3 w = W + a;
  const Vec3 c = v.tail<3>().cwiseQuotient(inertia);  // adjoint of the torque
  *gammaAdjoint += c;
  // The torque's partials D = d(-w x I w)/dw = (I w)x - wx I, dTorque/dW = D - I ax and
  // dTorque/da = D + I Wx, applied transposed to c as cross products (ux' c = c x u).
  const Vec3 viaB = inertia.cwiseProduct(c);
  const Vec3 viaD = c.cross(inertia.cwiseProduct(w)) - inertia.cwiseProduct(c.cross(w));
  const Vec3 viaA = viaD + viaB.cross(W);
  Vec12 out;
  // R: tr(V' dR Wx) gives V Wx' = -V Wx, whose row r is (W x V_r)'; through a and b,
  // Wd viaA' - dWd viaB'.
  Eigen::Map<Mat3> outR(out.data());
  for (int r = 0; r < 3; ++r) outR.row(r) = W.cross(Vec3(V.row(r).transpose())).transpose();
  outR.noalias() += omegaD * viaA.transpose();
  outR.noalias() -= omegaDotD * viaB.transpose();
  // W: tr(V' R [e_l]x) = <R'V, [e_l]x>, the axial part of R'V; and dTorque/dW' c.
  const Mat3 M = R.transpose().lazyProduct(V);
  out.tail<3>() = Vec3(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1)) + viaD - viaB.cross(a);
  return out;
}

Vec12 pack(const AttitudeError& e) {
  Vec12 z;
  Eigen::Map<Mat3>(z.data()) = e.R;
  z.tail<3>() = e.omega;
  return z;
}

AttitudeError unpack(const Vec12& z) {
  AttitudeError e;
  e.R = Eigen::Map<const Mat3>(z.data());
  e.omega = z.tail<3>();
  return e;
}

}  // namespace

AttitudeMpcModel::AttitudeMpcModel(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime)
    : vehicle_(vehicle), params_(params), sampleTime_(sampleTime), steps_(horizonSteps(params.horizon, sampleTime)) {
  const int boundaries = steps_ * kSubsteps + 1;
  lastX_.assign(size(), 0.0);
  boundaries_.assign(boundaries, Vec12::Zero());
  stageInputs_.assign(4 * (boundaries - 1), Vec12::Zero());
  seeds_.assign(boundaries, Vec12::Zero());
}

double AttitudeMpcModel::lyapunov(const AttitudeError& e) const {
  return 0.5 * (3.0 - e.R.trace()) + 0.5 * e.omega.dot(vehicle_.inertia.cwiseProduct(e.omega));
}

void AttitudeMpcModel::setProblem(const AttitudeError& initial, const Vec3& omegaD, const Vec3& omegaDotD) {
  initial_ = initial;
  omegaD_ = omegaD;
  omegaDotD_ = omegaDotD;
  forwardValid_ = false;
}

void AttitudeMpcModel::forward(const double* x) {
  const size_t bytes = sizeof(double) * static_cast<size_t>(size());
  if (forwardValid_ && std::memcmp(lastX_.data(), x, bytes) == 0) return;
  std::memcpy(lastX_.data(), x, bytes);
  forwardValid_ = true;
  const double h = sampleTime_ / kSubsteps;
  const Vec3& I = vehicle_.inertia;
  Vec12 z = pack(initial_);
  boundaries_[0] = z;
  int n = 0;
  for (int i = 0; i < steps_; ++i) {
    const Vec3 gamma(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    for (int s = 0; s < kSubsteps; ++s, ++n) {
      Vec12* stage = &stageInputs_[4 * n];
      stage[0] = z;
      const Vec12 k1 = evaluateStage(stage[0], gamma, I, omegaD_, omegaDotD_);
      stage[1] = z + 0.5 * h * k1;
      const Vec12 k2 = evaluateStage(stage[1], gamma, I, omegaD_, omegaDotD_);
      stage[2] = z + 0.5 * h * k2;
      const Vec12 k3 = evaluateStage(stage[2], gamma, I, omegaD_, omegaDotD_);
      stage[3] = z + h * k3;
      const Vec12 k4 = evaluateStage(stage[3], gamma, I, omegaD_, omegaDotD_);
      z += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      boundaries_[n + 1] = z;
    }
  }
}

void AttitudeMpcModel::backward(const std::vector<Vec12>& seeds, int lastBoundary, double* grad) const {
  const double h = sampleTime_ / kSubsteps;
  const Vec3& I = vehicle_.inertia;
  Vec12 a = seeds[lastBoundary];
  for (int n = lastBoundary - 1; n >= 0; --n) {
    // Reverse sweep through z_{n+1} = z_n + h/6 (k1 + 2 k2 + 2 k3 + k4), k_s = f(stage_s).
    const Vec12* stage = &stageInputs_[4 * n];
    Vec12 ak1 = (h / 6.0) * a, ak2 = (h / 3.0) * a, ak3 = (h / 3.0) * a;
    const Vec12 ak4 = (h / 6.0) * a;
    Vec12 az = a;
    Vec3 ag = Vec3::Zero();
    const Vec12 t4 = stageAdjoint(stage[3], ak4, I, omegaD_, omegaDotD_, &ag);
    az += t4;
    ak3 += h * t4;
    const Vec12 t3 = stageAdjoint(stage[2], ak3, I, omegaD_, omegaDotD_, &ag);
    az += t3;
    ak2 += 0.5 * h * t3;
    const Vec12 t2 = stageAdjoint(stage[1], ak2, I, omegaD_, omegaDotD_, &ag);
    az += t2;
    ak1 += 0.5 * h * t2;
    az += stageAdjoint(stage[0], ak1, I, omegaD_, omegaDotD_, &ag);
    const int sample = n / kSubsteps;
    for (int k = 0; k < 3; ++k) grad[3 * sample + k] += ag(k);
    a = az + seeds[n];
  }
}

double AttitudeMpcModel::cost(const double* x, double* grad) {
  forward(x);
  const double h = sampleTime_ / kSubsteps;
  const int last = steps_ * kSubsteps;
  double value = 0.0;
  for (int n = 0; n <= last; ++n) {
    const Vec12& z = boundaries_[n];
    const Vec3 W = z.tail<3>();
    const double trapezoid = (n == 0 || n == last) ? 0.5 * h : h;
    const double trace = z(0) + z(4) + z(8);
    value += trapezoid * (params_.lambda * (3.0 - trace) + W.dot(params_.Q.cwiseProduct(W)));
    if (grad) {
      seeds_[n].setZero();
      seeds_[n](0) = seeds_[n](4) = seeds_[n](8) = -trapezoid * params_.lambda;
      seeds_[n].tail<3>() = 2.0 * trapezoid * params_.Q.cwiseProduct(W);
    }
  }
  for (int i = 0; i < steps_; ++i) {
    const Eigen::Map<const Vec3> gamma(x + 3 * i);
    value += sampleTime_ * gamma.dot(params_.S.cwiseProduct(gamma));
    if (grad) Eigen::Map<Vec3>(grad + 3 * i) = 2.0 * sampleTime_ * params_.S.cwiseProduct(gamma);
  }
  if (grad) backward(seeds_, last, grad);
  return value;
}

double AttitudeMpcModel::lyapunovAtStep(const double* x, int remaining, double* grad) {
  forward(x);
  const int boundary = remaining * kSubsteps;
  const Vec12& z = boundaries_[boundary];
  const Vec3 W = z.tail<3>();
  if (grad) {
    std::fill(grad, grad + size(), 0.0);
    for (int n = 0; n <= boundary; ++n) seeds_[n].setZero();
    seeds_[boundary](0) = seeds_[boundary](4) = seeds_[boundary](8) = -0.5;
    seeds_[boundary].tail<3>() = vehicle_.inertia.cwiseProduct(W);
    backward(seeds_, boundary, grad);
  }
  return lyapunov(unpack(z));
}

AttitudeError AttitudeMpcModel::predicted(const double* x, int sample) {
  forward(x);
  return unpack(boundaries_[sample * kSubsteps]);
}

// ---------------------------------------------------------------------------------------------

namespace {

struct AttitudeProblem {
  AttitudeMpcModel* model;
  int remaining;
  double bound;
  bool finiteDifferences;
  int evaluations = 0;
  std::vector<double> fdPoint;  // scratch of the finite-difference gradients
};

double attitudeObjective(unsigned n, const double* x, double* grad, void* data) {
  const SolverCallbackScope scope;
  auto* p = static_cast<AttitudeProblem*>(data);
  ++p->evaluations;
  if (!grad || !p->finiteDifferences) return p->model->cost(x, grad);
  p->fdPoint.assign(x, x + n);
  centralDifferenceGradient([p](const double* y) { return p->model->cost(y, nullptr); }, p->fdPoint.data(), n, grad);
  return p->model->cost(x, nullptr);
}

double attitudeContraction(unsigned n, const double* x, double* grad, void* data) {
  const SolverCallbackScope scope;
  auto* p = static_cast<AttitudeProblem*>(data);
  if (!grad || !p->finiteDifferences) return p->model->lyapunovAtStep(x, p->remaining, grad) - p->bound;
  p->fdPoint.assign(x, x + n);
  centralDifferenceGradient([p](const double* y) { return p->model->lyapunovAtStep(y, p->remaining, nullptr); },
                            p->fdPoint.data(), n, grad);
  return p->model->lyapunovAtStep(x, p->remaining, nullptr) - p->bound;
}

}  // namespace

AttitudeMpc::AttitudeMpc(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime)
    : vehicle_(vehicle),
      params_(params),
      sampleTime_(sampleTime),
      model_(vehicle, params, sampleTime),
      gaussNewton_(model_.size()) {
  reset();
}

void AttitudeMpc::setParams(const AttitudeMpcParams& params) {
  params_ = params;
  model_ = AttitudeMpcModel(vehicle_, params_, sampleTime_);
  gaussNewton_ = AttitudeGaussNewton(model_.size());
  if (plan_.size() != model_.size()) reset();
}

void AttitudeMpc::reset() {
  plan_ = Eigen::VectorXd::Zero(model_.size());
  havePlan_ = false;
  periodStep_ = 0;
  contractionReleased_ = false;
}

AttitudeMpcResult AttitudeMpc::solve(const Mat3& R, const Vec3& omega, const Mat3& Rd, const Vec3& omegaD,
                                     const Vec3& omegaDotD) {
  const int Pr = model_.steps();
  AttitudeError error;
  error.R = Rd.transpose() * R;
  error.omega = omega - error.R.transpose() * omegaD;
  model_.setProblem(error, omegaD, omegaDotD);

  if (periodStep_ == 0) {
    periodStartR_ = R;
    periodStartOmega_ = omega;
    contractionReleased_ = false;
  }
  // Rd jumps at every position sample, so the period's start is re-referenced to the current Rd
  // and Omega_d before alpha2 * L2 is taken (see README, "The contraction of the attitude loop").
  AttitudeError start;
  start.R = Rd.transpose() * periodStartR_;
  start.omega = periodStartOmega_ - start.R.transpose() * omegaD;

  AttitudeMpcResult result;
  result.L2 = model_.lyapunov(error);
  result.L2Bound = std::max(params_.alpha * model_.lyapunov(start), kL2Floor);
  const int remaining = Pr - periodStep_;

  const Eigen::VectorXd lower = stackedBound(params_.gammaMin, Pr), upper = stackedBound(params_.gammaMax, Pr);
  Eigen::VectorXd warm = shiftedPlan(plan_, havePlan_);
  warm = warm.cwiseMax(lower).cwiseMin(upper);
  Eigen::VectorXd x = warm;
  const bool fastPath = options_.gaussNewton && !options_.finiteDifferenceGradients;
  // The fast path is verified on the nonlinear prediction or not used; when it fails, SLSQP starts
  // from its last accepted iterate (inside the bounds, and of lower merit than the warm start:
  // on the paper's run this halves SLSQP's evaluations on those samples, with the same flight). A
  // contraction SLSQP cannot meet either is released, as before, and the released problem (bounds
  // only) goes to the fast path again, from the warm start.
  auto tryFastPath = [&]() {
    if (!fastPath) return false;
    x = warm;
    const GaussNewtonOutcome fast = gaussNewton_.solve(model_, x, lower, upper, !contractionReleased_, remaining,
                                                       result.L2Bound, kConstraintTolerance);
    result.evaluations += fast.evaluations;
    if (!x.allFinite()) x = warm;
    return fast.solved;
  };
  bool solved = tryFastPath();
  // A contraction whose minimum over the bounds is above its bound cannot be met by any solver:
  // released here, without SLSQP's hundred evaluations (which ended in the same release on every
  // such sample of the paper's run).
  if (!solved && !contractionReleased_ && fastPath &&
      gaussNewton_.contractionOutOfReach(model_, x, lower, upper, remaining, result.L2Bound, kConstraintTolerance,
                                         &result.evaluations)) {
    contractionReleased_ = true;
    solved = tryFastPath();
  }
  if (!solved && !contractionReleased_) {
    result.status = solveWithNlopt(x, warm, lower, upper, remaining, result.L2Bound, true, &result.evaluations);
    solved = !contractionReleased_;
    if (contractionReleased_ && tryFastPath()) {
      result.status = SolveStatus::Converged;
      result.fastPath = true;
      solved = true;
    }
  } else if (solved) {
    result.status = SolveStatus::Converged;
    result.fastPath = true;
  }
  if (!solved) result.status = solveWithNlopt(x, warm, lower, upper, remaining, result.L2Bound, false, &result.evaluations);
  x = x.cwiseMax(lower).cwiseMin(upper);
  result.contractionOk = !contractionReleased_ &&
                         model_.lyapunovAtStep(x.data(), remaining, nullptr) <= result.L2Bound + kConstraintTolerance;
  result.gamma = x.head<3>();
  plan_ = x;
  havePlan_ = true;
  periodStep_ = (periodStep_ + 1) % Pr;
  return result;
}

SolveStatus AttitudeMpc::solveWithNlopt(Eigen::VectorXd& x, const Eigen::VectorXd& warm, const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper, int remaining, double bound, bool contraction,
                                        int* evaluations) {
  const int n = model_.size();
  AttitudeProblem problem{&model_, remaining, bound, options_.finiteDifferenceGradients, 0, {}};
  problem.fdPoint.reserve(n);  // so that the callbacks never allocate

  nlopt_opt opt = createOptimizer(options_, static_cast<unsigned>(n));
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, attitudeObjective, &problem);
  nlopt_set_xtol_abs1(opt, 1e-4);  // 0.1 mN m of torque
  nlopt_set_ftol_rel(opt, 1e-7);
  nlopt_set_maxeval(opt, options_.maxEvaluations > 0 ? options_.maxEvaluations : kMaxEvaluations);
  if (contraction) nlopt_add_inequality_constraint(opt, attitudeContraction, &problem, kConstraintTolerance);
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  *evaluations += problem.evaluations;
  if (contraction && (!x.allFinite() ||
                      model_.lyapunovAtStep(x.data(), remaining, nullptr) > bound + kConstraintTolerance)) {
    // Same policy as the position loop: release the contraction for the rest of the period; the
    // caller solves the released problem from here.
    contractionReleased_ = true;
    if (!x.allFinite()) x = warm;
    return SolveStatus::Converged;
  }
  if (!x.allFinite() || code == NLOPT_INVALID_ARGS || code == NLOPT_OUT_OF_MEMORY) {
    x = warm;
    return SolveStatus::Fallback;
  }
  return code == NLOPT_MAXEVAL_REACHED ? SolveStatus::IterationCap : SolveStatus::Converged;
}

}  // namespace mpc

#include "core/control/attitude_mpc.hpp"
#include "core/control/nlopt_support.hpp"
#include "core/control/receding_horizon.hpp"

#include <algorithm>
#include <array>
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
// `constantTorque` is Wd x I Wd + I dWd, the same at every stage of a problem.
Vec12 evaluateStage(const Vec12& z, const Vec3& gamma, const Vec3& inertia, const Vec3& omegaD,
                    const Vec3& omegaDotD, const Vec3& constantTorque) {
  // Written out on scalars (R(i, j) is z[i + 3 j]): Eigen's 3-vector expressions do not vectorise
  // and cost twice the arithmetic in instructions here.
  const double W0 = z(9), W1 = z(10), W2 = z(11);
  double a[3], b[3];
  for (int j = 0; j < 3; ++j) {
    a[j] = z(3 * j) * omegaD(0) + z(3 * j + 1) * omegaD(1) + z(3 * j + 2) * omegaD(2);
    b[j] = z(3 * j) * omegaDotD(0) + z(3 * j + 1) * omegaDotD(1) + z(3 * j + 2) * omegaDotD(2);
  }
  const double w0 = W0 + a[0], w1 = W1 + a[1], w2 = W2 + a[2];
  const double Iw0 = inertia(0) * w0, Iw1 = inertia(1) * w1, Iw2 = inertia(2) * w2;
  Vec12 dz;
  // I dW~/dt = -w x I w + (Wd x I Wd + I dWd) + gamma + I (W~ x a) - I b.
  dz(9) = (-(w1 * Iw2 - w2 * Iw1) + constantTorque(0) + gamma(0) + inertia(0) * (W1 * a[2] - W2 * a[1]) -
           inertia(0) * b[0]) / inertia(0);
  dz(10) = (-(w2 * Iw0 - w0 * Iw2) + constantTorque(1) + gamma(1) + inertia(1) * (W2 * a[0] - W0 * a[2]) -
            inertia(1) * b[1]) / inertia(1);
  dz(11) = (-(w0 * Iw1 - w1 * Iw0) + constantTorque(2) + gamma(2) + inertia(2) * (W0 * a[1] - W1 * a[0]) -
            inertia(2) * b[2]) / inertia(2);
  // R Wx, row by row: row r of R times Wx is (R_r x W)'.
  for (int r = 0; r < 3; ++r) {
    const double R0 = z(r), R1 = z(r + 3), R2 = z(r + 6);
    dz(r) = R1 * W2 - R2 * W1;
    dz(r + 3) = R2 * W0 - R0 * W2;
    dz(r + 6) = R0 * W1 - R1 * W0;
  }
  return dz;
}

// An adjoint vector of the 12 states, in lanes: T = double for one adjoint, Eigen::Array2d for the
// cost's and L2's side by side (one SIMD register holds both, and the stage's own terms are computed
// once for the two).
template <typename T>
using Adjoint = std::array<T, 12>;

// The adjoint of evaluateStage at z: for the adjoint v of its result, v' df/dz (out) and
// v' df/dgamma (added to gammaAdjoint). Written out from the partial derivatives instead of
// storing the 12 x 15 Jacobian per stage (the sweep reads 12 numbers a stage instead of 180):
//  d(R Wx): dR Wx, and R [dW]x;  d(-w x I w)/dw = (I w)x - wx I;  a_j = sum_i R_ij Wd_i, so
//  da/dR_ij = e_j Wd_i (likewise b with dWd);  torque / I is linear in gamma.
template <typename T>
void stageAdjoint(const Vec12& z, const Adjoint<T>& v, const Vec3& inertia, const Vec3& omegaD,
                  const Vec3& omegaDotD, Adjoint<T>& out, T* gammaAdjoint) {
  const Eigen::Map<const Mat3> R(z.data());
  const Vec3 W = z.tail<3>();
  const Vec3 a = R.transpose() * omegaD;
  const Vec3 w = W + a;
  const Vec3 Iw = inertia.cwiseProduct(w);
  // c: the adjoint of the torque.
  const T c0 = v[9] / inertia(0), c1 = v[10] / inertia(1), c2 = v[11] / inertia(2);
  gammaAdjoint[0] += c0;
  gammaAdjoint[1] += c1;
  gammaAdjoint[2] += c2;
  // The torque's partials D = d(-w x I w)/dw = (I w)x - wx I, dTorque/dW = D - I ax and
  // dTorque/da = D + I Wx, applied transposed to c as cross products (ux' c = c x u).
  const T viaB0 = inertia(0) * c0, viaB1 = inertia(1) * c1, viaB2 = inertia(2) * c2;
  const T viaD0 = (c1 * Iw(2) - c2 * Iw(1)) - inertia(0) * (c1 * w(2) - c2 * w(1));
  const T viaD1 = (c2 * Iw(0) - c0 * Iw(2)) - inertia(1) * (c2 * w(0) - c0 * w(2));
  const T viaD2 = (c0 * Iw(1) - c1 * Iw(0)) - inertia(2) * (c0 * w(1) - c1 * w(0));
  const T viaA0 = viaD0 + (viaB1 * W(2) - viaB2 * W(1));
  const T viaA1 = viaD1 + (viaB2 * W(0) - viaB0 * W(2));
  const T viaA2 = viaD2 + (viaB0 * W(1) - viaB1 * W(0));
  // R: tr(V' dR Wx) gives V Wx' = -V Wx, whose row r is (W x V_r)'; through a and b,
  // Wd viaA' - dWd viaB'. V(r, j) is v[r + 3 j].
  for (int r = 0; r < 3; ++r) {
    const T& V0 = v[r];
    const T& V1 = v[r + 3];
    const T& V2 = v[r + 6];
    out[r] = (W(1) * V2 - W(2) * V1) + (omegaD(r) * viaA0 - omegaDotD(r) * viaB0);
    out[r + 3] = (W(2) * V0 - W(0) * V2) + (omegaD(r) * viaA1 - omegaDotD(r) * viaB1);
    out[r + 6] = (W(0) * V1 - W(1) * V0) + (omegaD(r) * viaA2 - omegaDotD(r) * viaB2);
  }
  // W: tr(V' R [e_l]x) = <R'V, [e_l]x>, the axial part of M = R'V (M_ij = R_i . V_j, columns), and
  // dTorque/dW' c.
  auto M = [&](int i, int j) { return R(0, i) * v[3 * j] + R(1, i) * v[3 * j + 1] + R(2, i) * v[3 * j + 2]; };
  out[9] = (M(2, 1) - M(1, 2)) + viaD0 - (viaB1 * a(2) - viaB2 * a(1));
  out[10] = (M(0, 2) - M(2, 0)) + viaD1 - (viaB2 * a(0) - viaB0 * a(2));
  out[11] = (M(1, 0) - M(0, 1)) + viaD2 - (viaB0 * a(1) - viaB1 * a(0));
}

// One boundary of the reverse sweep through z_{n+1} = z_n + h/6 (k1 + 2 k2 + 2 k3 + k4),
// k_s = f(stage_s): from the adjoint a of z_{n+1} to that of z_n (before z_n's own seed), adding
// the sample's input adjoint to gammaAdjoint.
template <typename T>
void sweepBoundary(const Vec12* stage, double h, const Vec3& inertia, const Vec3& omegaD, const Vec3& omegaDotD,
                   Adjoint<T>& a, T* gammaAdjoint) {
  Adjoint<T> ak1, ak2, ak3, ak4, t;
  for (int i = 0; i < 12; ++i) {
    ak1[i] = (h / 6.0) * a[i];
    ak2[i] = (h / 3.0) * a[i];
    ak3[i] = (h / 3.0) * a[i];
    ak4[i] = (h / 6.0) * a[i];
  }
  stageAdjoint(stage[3], ak4, inertia, omegaD, omegaDotD, t, gammaAdjoint);
  for (int i = 0; i < 12; ++i) {
    a[i] += t[i];
    ak3[i] += h * t[i];
  }
  stageAdjoint(stage[2], ak3, inertia, omegaD, omegaDotD, t, gammaAdjoint);
  for (int i = 0; i < 12; ++i) {
    a[i] += t[i];
    ak2[i] += (0.5 * h) * t[i];
  }
  stageAdjoint(stage[1], ak2, inertia, omegaD, omegaDotD, t, gammaAdjoint);
  for (int i = 0; i < 12; ++i) {
    a[i] += t[i];
    ak1[i] += (0.5 * h) * t[i];
  }
  stageAdjoint(stage[0], ak1, inertia, omegaD, omegaDotD, t, gammaAdjoint);
  for (int i = 0; i < 12; ++i) a[i] += t[i];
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
  constantTorque_ = omegaD.cross(vehicle_.inertia.cwiseProduct(omegaD)) + vehicle_.inertia.cwiseProduct(omegaDotD);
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
      // One call site, so that the stage is inlined.
      Vec12 k[4];
      for (int r = 0; r < 4; ++r) {
        k[r] = evaluateStage(stage[r], gamma, I, omegaD_, omegaDotD_, constantTorque_);
        if (r < 3) stage[r + 1] = z + (r < 2 ? 0.5 * h : h) * k[r];
      }
      z += (h / 6.0) * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
      boundaries_[n + 1] = z;
    }
  }
}

void AttitudeMpcModel::backward(const std::vector<Vec12>& seeds, int lastBoundary, double* grad) const {
  const double h = sampleTime_ / kSubsteps;
  Adjoint<double> a;
  for (int i = 0; i < 12; ++i) a[i] = seeds[lastBoundary](i);
  for (int n = lastBoundary - 1; n >= 0; --n) {
    double ag[3] = {0.0, 0.0, 0.0};
    sweepBoundary(&stageInputs_[4 * n], h, vehicle_.inertia, omegaD_, omegaDotD_, a, ag);
    const int sample = n / kSubsteps;
    for (int k = 0; k < 3; ++k) grad[3 * sample + k] += ag[k];
    for (int i = 0; i < 12; ++i) a[i] += seeds[n](i);
  }
}

double AttitudeMpcModel::costAndSeeds(const double* x, double* grad) {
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
  return value;
}

double AttitudeMpcModel::cost(const double* x, double* grad) {
  const double value = costAndSeeds(x, grad);
  if (grad) backward(seeds_, steps_ * kSubsteps, grad);
  return value;
}

double AttitudeMpcModel::costAndLyapunov(const double* x, double* grad, int remaining, double* lyapunovGrad,
                                         double* lyapunovValue) {
  const double value = costAndSeeds(x, grad);
  const int boundary = remaining * kSubsteps;
  const Vec12& end = boundaries_[boundary];
  *lyapunovValue = lyapunov(unpack(end));
  std::fill(lyapunovGrad, lyapunovGrad + size(), 0.0);
  // The cost's adjoint alone down to the contraction's boundary, then both side by side: the
  // same arithmetic, lane by lane, as cost() and lyapunovAtStep() each, in one sweep.
  const double h = sampleTime_ / kSubsteps;
  const int last = steps_ * kSubsteps;
  Adjoint<double> single;
  for (int i = 0; i < 12; ++i) single[i] = seeds_[last](i);
  for (int n = last - 1; n >= boundary; --n) {
    double ag[3] = {0.0, 0.0, 0.0};
    sweepBoundary(&stageInputs_[4 * n], h, vehicle_.inertia, omegaD_, omegaDotD_, single, ag);
    const int sample = n / kSubsteps;
    for (int k = 0; k < 3; ++k) grad[3 * sample + k] += ag[k];
    for (int i = 0; i < 12; ++i) single[i] += seeds_[n](i);
  }
  Vec12 endSeed = Vec12::Zero();
  endSeed(0) = endSeed(4) = endSeed(8) = -0.5;
  endSeed.tail<3>() = vehicle_.inertia.cwiseProduct(end.tail<3>());
  Adjoint<Eigen::Array2d> both;
  for (int i = 0; i < 12; ++i) both[i] = Eigen::Array2d(single[i], endSeed(i));
  for (int n = boundary - 1; n >= 0; --n) {
    Eigen::Array2d ag[3] = {Eigen::Array2d::Zero(), Eigen::Array2d::Zero(), Eigen::Array2d::Zero()};
    sweepBoundary(&stageInputs_[4 * n], h, vehicle_.inertia, omegaD_, omegaDotD_, both, ag);
    const int sample = n / kSubsteps;
    for (int k = 0; k < 3; ++k) {
      grad[3 * sample + k] += ag[k](0);
      lyapunovGrad[3 * sample + k] += ag[k](1);
    }
    for (int i = 0; i < 12; ++i) both[i](0) += seeds_[n](i);
  }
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

#include "position_mpc.hpp"
#include "nlopt_support.hpp"
#include "receding_horizon.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace mpc {
namespace {

constexpr double kGaussNodes[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};  // sqrt(3/5)
constexpr double kGaussWeights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

// A contraction bound below this (1 mm / 1 mm/s scale in L1) is treated as this: it is the
// resolution of the solver tolerances, not a physical requirement.
constexpr double kL1Floor = 1e-6;
// Obstacle check points whose gap exceeds this band (m) in the warm start and in the relaxation's
// plan are left out of the problem; the solution is verified against all of them afterwards and
// the problem grown by any it violates. At the solutions of the paper's run one to a few check
// points of an obstacle are active out of the 30 within 0.6 m, so a narrow band keeps the span of
// the constraint gradients, and with it SLSQP's dense subproblem, small (from up to 90 variables
// to 10-45); a missed one costs a second, warm-started round.
constexpr double kConstraintBand = 0.01;
// The controller's copy of each obstacle is moved this far away from the preferred side of
// evasion and inflated by as much, so it still contains the true obstacle. It breaks the tie of a
// reference through the obstacle's centre, where the constraint's gradient vanishes.
constexpr double kTieBreakShift = 1e-3;
// Budgets of one sample's NLopt runs together (the first try, the problem grown by missed check
// points, the run without contraction): evaluations, which keep runs deterministic, and a
// wall-clock safety net far above what they take, for machines much slower than this one.
constexpr int kMaxEvaluations = 300;
constexpr double kMaxSolveSeconds = 1.0;
// One SLSQP run stops here. It converges on these problems within about 60 evaluations when it
// converges at all; past that it creeps along an obstacle's surface by less than 1e-4 in u per
// step (its quasi-Newton model of the constraints' curvature has gone bad), and the best feasible
// point it has found is kept. So the sample's budget always leaves room for the verification
// rounds and for the run without the contraction.
constexpr int kMaxEvaluationsPerRun = 100;
// Verification rounds of one solve: each adds the check points and bounds the last one violated.
constexpr int kMaxRounds = 8;
// Deeper than this inside the inflated obstacle, a sample is reported infeasible (best effort).
constexpr double kInsideTolerance = 0.005;
constexpr double kConstraintTolerance = 1e-7;

}  // namespace

PositionMpcModel::PositionMpcModel(double mass, const PositionMpcParams& params, double sampleTime)
    : steps_(horizonSteps(params.horizon, sampleTime)), sampleTime_(sampleTime) {
  const int n = size();
  const double c = params.k1 / mass;
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  A_.setZero();
  A_.topLeftCorner<3, 3>() = -c * I3;
  A_.topRightCorner<3, 3>() = c * I3;
  A_.bottomLeftCorner<3, 3>() = -c * I3;
  A_.bottomRightCorner<3, 3>() = c * I3;
  Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
  B.bottomRows<3>() = I3;
  const double Ts = sampleTime;
  // A^2 = 0, so exp(A s) = I + A s and the ZOH input map is (s I + A s^2 / 2) B, exactly.
  Ad_ = Mat6::Identity() + A_ * Ts;
  Bd_ = (Ts * Mat6::Identity() + 0.5 * Ts * Ts * A_) * B;

  const Mat6 Q = params.Q.asDiagonal();
  H_ = Eigen::MatrixXd::Zero(n, n);
  F_ = Eigen::MatrixXd::Zero(n, 6);
  C0_.setZero();
  endMap_ = Eigen::MatrixXd::Zero(3 * steps_, n);
  endFree_ = Eigen::MatrixXd::Zero(3 * steps_, 6);
  nodeMap_ = Eigen::MatrixXd::Zero(9 * steps_, n);
  nodeFree_ = Eigen::MatrixXd::Zero(9 * steps_, 6);
  nodeTimes_.clear();
  nodeWeights_.clear();
  contractionFree_.assign(steps_ + 1, Mat6::Identity());
  contractionMap_.assign(steps_ + 1, Eigen::MatrixXd::Zero(6, n));

  periodLinear_.assign(steps_, Eigen::MatrixXd::Zero(n, 6));
  Mat6 Phi = Mat6::Identity();                           // X_i = Phi X0 + Gamma U
  Eigen::MatrixXd Gamma = Eigen::MatrixXd::Zero(6, n);
  Eigen::MatrixXd G(6, n);
  for (int i = 0; i < steps_; ++i) {
    for (int q = 0; q < 3; ++q) {
      const double s = 0.5 * Ts * (1.0 + kGaussNodes[q]);
      const double w = 0.5 * Ts * kGaussWeights[q];
      const Mat6 flow = Mat6::Identity() + A_ * s;
      const Mat6 P = flow * Phi;
      G.noalias() = flow * Gamma;
      G.middleCols<3>(3 * i) += (s * Mat6::Identity() + 0.5 * s * s * A_) * B;
      H_.noalias() += w * G.transpose() * Q * G;
      F_.noalias() += w * G.transpose() * Q * P;
      C0_.noalias() += w * P.transpose() * Q * P;
      periodLinear_[i].noalias() += w * G.transpose() * Q * flow;
      const int node = 3 * i + q;
      nodeMap_.middleRows<3>(3 * node) = G.topRows<3>();
      nodeFree_.middleRows<3>(3 * node) = P.topRows<3>();
      nodeTimes_.push_back(i * Ts + s);
      nodeWeights_.push_back(w);
    }
    Phi = Ad_ * Phi;
    Gamma = Ad_ * Gamma;
    Gamma.middleCols<3>(3 * i) += Bd_;
    endMap_.middleRows<3>(3 * i) = Gamma.topRows<3>();
    endFree_.middleRows<3>(3 * i) = Phi.topRows<3>();
    contractionFree_[i + 1] = Phi;
    contractionMap_[i + 1] = Gamma;
  }
  for (int i = 0; i < steps_; ++i) H_.diagonal().segment<3>(3 * i) += Ts * params.S;
  llt_.compute(H_);
  K_ = -llt_.solve(F_);
  Lt_ = llt_.matrixU();
  T_ = llt_.matrixU().solve(Eigen::MatrixXd::Identity(n, n));
  whiteLinear_ = T_.transpose() * F_;
  endMapWhite_ = endMap_ * T_;
  nodeMapWhite_ = nodeMap_ * T_;
  contractionMapWhite_.resize(contractionMap_.size());
  for (size_t r = 0; r < contractionMap_.size(); ++r) contractionMapWhite_[r] = contractionMap_[r] * T_;
}

Vec6 PositionMpcModel::predictState(const Vec6& X0, const Eigen::VectorXd& U, double tau) const {
  Vec6 X = X0;
  const double Ts = sampleTime_;
  int i = 0;
  for (; i < steps_ && (i + 1) * Ts <= tau; ++i) X = Ad_ * X + Bd_ * U.segment<3>(3 * i);
  const double s = tau - i * Ts;
  if (i >= steps_ || s <= 0.0) return X;
  Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
  B.bottomRows<3>().setIdentity();
  return (Mat6::Identity() + A_ * s) * X + (s * Mat6::Identity() + 0.5 * s * s * A_) * B * U.segment<3>(3 * i);
}

double PositionMpcModel::trackingCost(const Eigen::Ref<const Eigen::VectorXd>& U, const Vec6& X0,
                                      double* gradient) const {
  const int n = size();
  Eigen::Map<Eigen::VectorXd> g(gradient, gradient ? n : 0);
  // g doubles as scratch for H U + F X0 when the caller wants the gradient.
  if (gradient) {
    g.noalias() = H_ * U;
    g.noalias() += F_ * X0;
    const double value = U.dot(g) + U.dot(F_ * X0) + X0.dot(C0_ * X0);
    g *= 2.0;
    return value;
  }
  return U.dot(H_ * U) + 2.0 * U.dot(F_ * X0) + X0.dot(C0_ * X0);
}

// ---------------------------------------------------------------------------------------------

namespace {

struct ControllerObstacle {
  Vec3 center;
  double squaredRadius;  // (r + margin + tie-break)^2 in the P-metric
  Vec3 P, Q;
  double K;
};

struct CheckPoint {
  int obstacle;
  int step;
};

}  // namespace

struct BoundRow {
  int index;   // component of U
  bool upper;  // U_index <= upper bound, else >= lower bound
};

// The NLopt problem in whitened variables w (U = T w). The objective is half the tracking cost
// (Hessian exactly I) plus half the penalty terms.
struct PositionMpc::Problem {
  const PositionMpcModel* model = nullptr;
  AvoidanceMode mode = AvoidanceMode::None;
  double epsilon = 0.01;
  Vec6 X0 = Vec6::Zero();
  bool contractionActive = false;
  int remaining = 0;
  Vec6 nominal = Vec6::Zero();
  double bound = 0.0;
  std::vector<ControllerObstacle> obstacles;
  std::vector<CheckPoint> checks;   // obstacle check points in the problem
  std::vector<BoundRow> boundRows;  // input bounds in the problem (the others are verified after)
  Eigen::VectorXd referenceEnd, referenceNodes;  // inertial reference at end points and nodes
  Eigen::VectorXd lower, upper;
  Eigen::VectorXd linearTerm;                    // b = T^T (F X0 + sum_i L_i D_i)
  Eigen::VectorXd endOffsets, nodeOffsets;       // position part of the exogenous offsets
  Vec6 contractionOffset = Vec6::Zero();
  Eigen::VectorXd endPositions, nodePositions, U;  // scratch
  int evaluations = 0;   // of the objective, finite-difference probes included
  int solverCalls = 0;   // NLopt's evaluations, which the sample's budget counts
  bool finiteDifferences = false;
  std::vector<double> fdPoint, fdUp, fdDown;  // scratch of the finite-difference gradients
  // Subspace reduction: w = -b + Z y (Z orthonormal, n x k), with scratch for the mapping.
  Eigen::MatrixXd Z;
  Eigen::VectorXd wFull, gFull;
  std::vector<double> jacobianFull;
  Eigen::MatrixXd reducedMap;
  Eigen::VectorXd reducedOffset, reducedValues;
  double reducedConstant = 0.0;

  // Orthonormal basis of the gradients' span of every constraint now in the problem.
  void buildSubspace() {
    const int n = model->size();
    std::vector<Eigen::VectorXd> generators;
    if (contractionActive) {
      const Eigen::MatrixXd& C = model->contractionMapWhite(remaining);
      for (int r = 0; r < 6; ++r) generators.push_back(C.row(r).transpose());
    }
    for (const CheckPoint& c : checks)
      for (int axis = 0; axis < 3; ++axis)
        if (obstacles[c.obstacle].P(axis) != 0.0)
          generators.push_back(model->endPositionMapWhite().row(3 * c.step + axis).transpose());
    for (const BoundRow& b : boundRows) generators.push_back(model->whitening().row(b.index).transpose());
    if (generators.empty()) {
      Z.resize(n, 0);  // no constraint: the caller runs over all of w
      return;
    }
    Eigen::MatrixXd A(n, static_cast<Eigen::Index>(generators.size()));
    for (size_t j = 0; j < generators.size(); ++j) A.col(static_cast<Eigen::Index>(j)) = generators[j];
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    const Eigen::Index rank = qr.rank();
    Z = (qr.householderQ() * Eigen::MatrixXd::Identity(n, rank));
    buildReducedMaps();
  }

  // Every constraint of the reduced problem is a function of an affine image of y: the contraction
  // of the period's end state (6 rows), a check point of its position minus the obstacle's centre
  // (3 rows), a bound row of one control (1 row). Composed with Z once per problem, so that an
  // evaluation costs O(rows k) instead of the O(n^2) of the maps in w. And since Z'Z = I, the
  // objective 1/2 |w|^2 + b'w is 1/2 |y|^2 - 1/2 |b|^2 (+ the constant of the cost).
  void buildReducedMaps() {
    const Eigen::Index rows = (contractionActive ? 6 : 0) + 3 * static_cast<Eigen::Index>(checks.size()) +
                              static_cast<Eigen::Index>(boundRows.size());
    reducedMap.resize(rows, Z.cols());
    reducedOffset.resize(rows);
    reducedValues.resize(rows);
    Eigen::Index r = 0;
    auto append = [&](const auto& map, const auto& offset) {
      const Eigen::Index count = map.rows();
      reducedMap.middleRows(r, count).noalias() = map * Z;
      reducedOffset.segment(r, count) = offset;
      reducedOffset.segment(r, count).noalias() -= map * linearTerm;
      r += count;
    };
    if (contractionActive)
      append(model->contractionMapWhite(remaining),
             Vec6(contractionOffset + model->contractionFree(remaining) * nominal));
    for (const CheckPoint& c : checks) {
      const Vec3 free = model->endPositionFree().middleRows<3>(3 * c.step) * X0 +
                        referenceEnd.segment<3>(3 * c.step) + endOffsets.segment<3>(3 * c.step) -
                        obstacles[c.obstacle].center;
      append(model->endPositionMapWhite().middleRows<3>(3 * c.step), free);
    }
    for (const BoundRow& b : boundRows) append(model->whitening().row(b.index), Eigen::Matrix<double, 1, 1>::Zero());
    reducedConstant = -0.5 * linearTerm.squaredNorm() + 0.5 * X0.dot(model->constantCost() * X0);
  }

  double reducedObjective(const double* y, double* grad) {
    ++evaluations;
    const Eigen::Map<const Eigen::VectorXd> yv(y, Z.cols());
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, Z.cols()) = yv;
    return 0.5 * yv.squaredNorm() + reducedConstant;
  }

  void reducedConstraints(unsigned m, double* result, const double* y, double* grad) {
    const Eigen::Index k = Z.cols();
    reducedValues.noalias() = reducedMap * Eigen::Map<const Eigen::VectorXd>(y, k);
    reducedValues += reducedOffset;
    auto gradRow = [&](unsigned row) { return Eigen::Map<Eigen::VectorXd>(grad + static_cast<size_t>(row) * k, k); };
    unsigned c = 0;
    Eigen::Index r = 0;
    if (contractionActive && c < m) {
      const Vec6 end = reducedValues.segment<6>(r);
      result[c] = 0.5 * end.squaredNorm() - bound;
      if (grad) gradRow(c).noalias() = reducedMap.middleRows<6>(r).transpose() * end;
      ++c;
      r += 6;
    }
    for (const CheckPoint& check : checks) {
      if (c >= m) break;
      const ControllerObstacle& o = obstacles[check.obstacle];
      const Vec3 d = reducedValues.segment<3>(r);
      const Vec3 Pd = o.P.cwiseProduct(d);
      result[c] = o.squaredRadius - d.dot(Pd);
      if (grad) gradRow(c).noalias() = -2.0 * reducedMap.middleRows<3>(r).transpose() * Pd;
      ++c;
      r += 3;
    }
    for (const BoundRow& b : boundRows) {
      if (c >= m) break;
      const double Ui = reducedValues(r);
      result[c] = b.upper ? Ui - upper(b.index) : lower(b.index) - Ui;
      if (grad) gradRow(c) = (b.upper ? 1.0 : -1.0) * reducedMap.row(r).transpose();
      ++c;
      ++r;
    }
  }

  void endPositionsFromWhite(const double* w) {
    const Eigen::Map<const Eigen::VectorXd> wv(w, model->size());
    endPositions.noalias() = model->endPositionMapWhite() * wv;
    endPositions.noalias() += model->endPositionFree() * X0;
    endPositions += referenceEnd + endOffsets;
  }
  void endPositionsFromPlan(const Eigen::VectorXd& plan) {
    endPositions.noalias() = model->endPositionMap() * plan;
    endPositions.noalias() += model->endPositionFree() * X0;
    endPositions += referenceEnd + endOffsets;
  }

  double objective(const double* w, double* grad) {
    ++evaluations;
    const int n = model->size();
    const Eigen::Map<const Eigen::VectorXd> wv(w, n);
    double value = 0.5 * wv.squaredNorm() + wv.dot(linearTerm) + 0.5 * X0.dot(model->constantCost() * X0);
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = wv + linearTerm;
    if (mode != AvoidanceMode::Penalty || obstacles.empty()) return value;
    nodePositions.noalias() = model->nodePositionMapWhite() * wv;
    nodePositions.noalias() += model->nodePositionFree() * X0;
    nodePositions += referenceNodes + nodeOffsets;
    const auto& weights = model->nodeWeights();
    const int nodes = static_cast<int>(weights.size());
    for (const ControllerObstacle& o : obstacles) {
      for (int q = 0; q < nodes; ++q) {
        const Vec3 d = nodePositions.segment<3>(3 * q) - o.center;
        const double denominator = epsilon + d.dot(o.Q.cwiseProduct(d));
        value += 0.5 * weights[q] * o.K / denominator;
        if (grad) {
          const Vec3 dPosition = (-weights[q] * o.K / (denominator * denominator)) * o.Q.cwiseProduct(d);
          Eigen::Map<Eigen::VectorXd>(grad, n).noalias() +=
              model->nodePositionMapWhite().middleRows<3>(3 * q).transpose() * dPosition;
        }
      }
    }
    return value;
  }

  int constraintCount() const {
    return (contractionActive ? 1 : 0) + static_cast<int>(checks.size() + boundRows.size());
  }

  void constraints(unsigned m, double* result, const double* w, double* grad) {
    const int n = model->size();
    const Eigen::Map<const Eigen::VectorXd> wv(w, n);
    endPositionsFromWhite(w);
    unsigned k = 0;
    auto gradRow = [&](unsigned row) { return Eigen::Map<Eigen::VectorXd>(grad + static_cast<size_t>(row) * n, n); };
    if (contractionActive && k < m) {
      const Eigen::MatrixXd& map = model->contractionMapWhite(remaining);
      // Accumulated in place: a dynamic-size product inside a sum would be evaluated into a
      // heap-allocated temporary, here inside the solver's callback.
      Vec6 end = contractionOffset;
      end.noalias() += model->contractionFree(remaining) * nominal;
      end.noalias() += map * wv;
      result[k] = 0.5 * end.squaredNorm() - bound;
      if (grad) gradRow(k).noalias() = map.transpose() * end;
      ++k;
    }
    for (const CheckPoint& c : checks) {
      if (k >= m) break;
      const ControllerObstacle& o = obstacles[c.obstacle];
      const Vec3 d = endPositions.segment<3>(3 * c.step) - o.center;
      const Vec3 Pd = o.P.cwiseProduct(d);
      result[k] = o.squaredRadius - d.dot(Pd);
      if (grad) gradRow(k).noalias() = -2.0 * model->endPositionMapWhite().middleRows<3>(3 * c.step).transpose() * Pd;
      ++k;
    }
    const Eigen::MatrixXd& T = model->whitening();
    for (const BoundRow& b : boundRows) {
      if (k >= m) break;
      // T is upper triangular: U_i depends on w_j for j >= i only.
      const int i = b.index;
      const double Ui = T.row(i).tail(n - i).dot(wv.tail(n - i));
      result[k] = b.upper ? Ui - upper(i) : lower(i) - Ui;
      if (grad) {
        auto g = gradRow(k);
        g.head(i).setZero();
        g.tail(n - i) = (b.upper ? 1.0 : -1.0) * T.row(i).tail(n - i).transpose();
      }
      ++k;
    }
  }

  // True when every plan that meets the contraction ends its period inside one obstacle. The
  // contraction holds the end state's error within sqrt(2 beta) of zero, and the check point at the
  // period's end is that error plus the reference there plus the measured state's offset from the
  // nominal one, propagated: a ball of positions. Inside an obstacle's region as a whole, no control
  // sequence meets both (notes, section 7: the paper's reference at 6 s is inside the sphere).
  bool contractionEndsInsideAnObstacle() const {
    const int step = remaining - 1;
    const Vec3 centre = referenceEnd.segment<3>(3 * step) +
                        (model->contractionFree(remaining) * (X0 - nominal)).head<3>();
    const double reach = std::sqrt(2.0 * bound);
    for (const ControllerObstacle& o : obstacles) {
      const Vec3 d = centre - o.center;
      if (std::sqrt(d.dot(o.P.cwiseProduct(d))) + std::sqrt(o.P.maxCoeff()) * reach < std::sqrt(o.squaredRadius)) return true;
    }
    return false;
  }

  double contractionExcess(const Eigen::VectorXd& plan) const {
    if (!contractionActive) return 0.0;
    const Vec6 end = model->contractionFree(remaining) * nominal + model->contractionMap(remaining) * plan + contractionOffset;
    return 0.5 * end.squaredNorm() - bound;
  }

  double checkValue(int o, int step) const {
    const ControllerObstacle& ob = obstacles[o];
    const Vec3 d = endPositions.segment<3>(3 * step) - ob.center;
    return ob.squaredRadius - d.dot(ob.P.cwiseProduct(d));
  }

  // Largest obstacle violation of `plan` over every check point; collects those not in the problem.
  double maxObstacleViolation(const Eigen::VectorXd& plan, std::vector<CheckPoint>* missing) {
    endPositionsFromPlan(plan);
    double worst = 0.0;
    for (int o = 0; o < static_cast<int>(obstacles.size()); ++o) {
      for (int i = 0; i < model->steps(); ++i) {
        const double h = checkValue(o, i);
        if (h <= kConstraintTolerance) continue;
        worst = std::max(worst, h);
        if (missing && std::none_of(checks.begin(), checks.end(),
                                    [&](const CheckPoint& c) { return c.obstacle == o && c.step == i; }))
          missing->push_back({o, i});
      }
    }
    return worst;
  }

  // Input bounds that `plan` violates and that are not in the problem.
  void missingBounds(const Eigen::VectorXd& plan, std::vector<BoundRow>* missing) const {
    for (int i = 0; i < plan.size(); ++i) {
      const bool high = plan(i) > upper(i) + 1e-6, low = plan(i) < lower(i) - 1e-6;
      if (!high && !low) continue;
      const BoundRow row{i, high};
      if (std::none_of(boundRows.begin(), boundRows.end(),
                       [&](const BoundRow& b) { return b.index == row.index && b.upper == row.upper; }))
        missing->push_back(row);
    }
  }

  // Gap (m, in the P-metric) of check point (o, i) for the end positions last computed.
  double gap(int o, int i) const {
    const ControllerObstacle& ob = obstacles[o];
    const Vec3 d = endPositions.segment<3>(3 * i) - ob.center;
    return std::sqrt(d.dot(ob.P.cwiseProduct(d))) - std::sqrt(ob.squaredRadius);
  }
};

namespace {

double objectiveThunk(unsigned n, const double* x, double* grad, void* data) {
  const SolverCallbackScope scope;
  auto* pb = static_cast<PositionMpc::Problem*>(data);
  ++pb->solverCalls;
  if (!grad || !pb->finiteDifferences) return pb->objective(x, grad);
  const double value = pb->objective(x, nullptr);
  pb->fdPoint.assign(x, x + n);
  centralDifferenceGradient([pb](const double* y) { return pb->objective(y, nullptr); }, pb->fdPoint.data(), n, grad);
  return value;
}

void constraintsThunk(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const SolverCallbackScope scope;
  auto* pb = static_cast<PositionMpc::Problem*>(data);
  if (!grad || !pb->finiteDifferences) return pb->constraints(m, result, x, grad);
  pb->constraints(m, result, x, nullptr);
  pb->fdPoint.assign(x, x + n);
  centralDifferenceJacobian([pb, m](const double* y, double* r) { pb->constraints(m, r, y, nullptr); },
                            pb->fdPoint.data(), n, m, grad, pb->fdUp, pb->fdDown);
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The exact minimiser of 1/2 |w|^2 + b'w subject to 1/2 |e + C w|^2 <= beta alone (C: 6 x n).
// By the KKT conditions w = -b - mu C' r with residual r(mu) = (I + mu C C')^{-1} (e - C b), whose
// norm falls monotonically in mu >= 0, so mu is a one-dimensional root (found on the
// eigenvalues of C C'). Returns false when no mu reaches the bound: the contraction cannot hold
// whatever the controls. The problem is convex, so this is its global optimum.
bool solveContractionOnly(const Eigen::VectorXd& b, const Vec6& e, const Eigen::MatrixXd& C, double beta,
                          Eigen::VectorXd* w) {
  const Mat6 G = C * C.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(G);
  const Vec6 lambda = eig.eigenvalues().cwiseMax(0.0);
  const Vec6 p = eig.eigenvectors().transpose() * (e - C * b);  // r in the eigenbasis, times (1 + mu lambda)
  auto halfSquaredResidual = [&](double mu) {
    return 0.5 * (p.array() / (1.0 + mu * lambda.array())).square().sum();
  };
  if (halfSquaredResidual(0.0) <= beta) {
    *w = -b;
    return true;
  }
  // Components the controls cannot reach (lambda = 0) stay whatever mu is.
  double unreachable = 0.0;
  for (int k = 0; k < 6; ++k)
    if (lambda(k) <= 1e-12 * lambda.maxCoeff()) unreachable += 0.5 * p(k) * p(k);
  if (unreachable >= beta) return false;
  double lo = 0.0, hi = 1.0;
  while (halfSquaredResidual(hi) > beta) {
    lo = hi;
    hi *= 4.0;
    if (hi > 1e15) return false;
  }
  // Bisection in log space then on the bracket: the residual is smooth and monotone.
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
    (halfSquaredResidual(mid) > beta ? lo : hi) = mid;
  }
  const double mu = hi;  // the feasible side
  const Vec6 r = eig.eigenvectors() * (p.array() / (1.0 + mu * lambda.array())).matrix();
  *w = -b - mu * C.transpose() * r;
  return true;
}

// The reduced problem in y (w = -b + Z y): the same functions, gradients mapped by Z.
// w = -b + Z y into the problem's scratch; returns the full size n.
unsigned fullFromReduced(PositionMpc::Problem* pb, const double* y, unsigned k) {
  pb->wFull.noalias() = pb->Z * Eigen::Map<const Eigen::VectorXd>(y, k);
  pb->wFull -= pb->linearTerm;
  return static_cast<unsigned>(pb->wFull.size());
}

double reducedObjectiveThunk(unsigned k, const double* y, double* grad, void* data) {
  const SolverCallbackScope scope;
  auto* pb = static_cast<PositionMpc::Problem*>(data);
  if (!pb->finiteDifferences) {
    ++pb->solverCalls;
    return pb->reducedObjective(y, grad);
  }
  // Finite differences stay in w (2 n evaluations per gradient), as the benchmark compares them.
  const unsigned n = fullFromReduced(pb, y, k);
  pb->gFull.resize(n);
  const double value = objectiveThunk(n, pb->wFull.data(), grad ? pb->gFull.data() : nullptr, data);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, k).noalias() = pb->Z.transpose() * pb->gFull;
  return value;
}

void reducedConstraintsThunk(unsigned m, double* result, unsigned k, const double* y, double* grad, void* data) {
  const SolverCallbackScope scope;
  auto* pb = static_cast<PositionMpc::Problem*>(data);
  if (!pb->finiteDifferences) return pb->reducedConstraints(m, result, y, grad);
  const unsigned n = fullFromReduced(pb, y, k);
  pb->jacobianFull.resize(static_cast<size_t>(m) * n);
  constraintsThunk(m, result, n, pb->wFull.data(), grad ? pb->jacobianFull.data() : nullptr, data);
  if (grad) {
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Map<RowMajor>(grad, m, k).noalias() = Eigen::Map<const RowMajor>(pb->jacobianFull.data(), m, n) * pb->Z;
  }
}

// Bounds within this distance of being active in a candidate plan enter the problem.
constexpr double kBoundBand = 1.0;

}  // namespace

PositionMpc::PositionMpc(const VehicleParams& vehicle, const PositionMpcParams& params, double sampleTime)
    : vehicle_(vehicle),
      params_(params),
      sampleTime_(sampleTime),
      model_(vehicle.mass, params, sampleTime),
      problem_(std::make_unique<Problem>()) {
  reset();
}

PositionMpc::~PositionMpc() = default;

int PositionMpc::lastConstraintCount() const { return problem_->constraintCount(); }

double PositionMpc::lastObjective(const Eigen::VectorXd& w, Eigen::VectorXd* gradient) {
  if (gradient) gradient->resize(w.size());
  return problem_->objective(w.data(), gradient ? gradient->data() : nullptr);
}

Eigen::VectorXd PositionMpc::lastConstraints(const Eigen::VectorXd& w, Eigen::MatrixXd* jacobian) {
  const int m = problem_->constraintCount();
  Eigen::VectorXd values(m);
  // NLopt's Jacobian is row-major (m x n); Eigen's default is column-major, hence n x m here.
  Eigen::MatrixXd gradients(w.size(), m);
  problem_->constraints(static_cast<unsigned>(m), values.data(), w.data(), jacobian ? gradients.data() : nullptr);
  if (jacobian) *jacobian = gradients.transpose();
  return values;
}

void PositionMpc::setParams(const PositionMpcParams& params) {
  params_ = params;
  model_ = PositionMpcModel(vehicle_.mass, params_, sampleTime_);
  if (plan_.size() != model_.size()) reset();
}

void PositionMpc::reset() {
  plan_ = Eigen::VectorXd::Zero(model_.size());
  havePlan_ = false;
  periodStep_ = 0;
  contractionReleased_ = false;
  predicted_.assign(model_.steps(), Vec3::Zero());
}

PositionMpcResult PositionMpc::solve(const Vec6& X, double t, const PolylineReference& reference,
                                     const std::vector<Obstacle>& obstacles, AvoidanceMode mode) {
  const int n = model_.size();
  const int Pp = model_.steps();
  const double Ts = sampleTime_;
  Problem& pb = *problem_;
  pb.model = &model_;
  pb.mode = mode;
  pb.epsilon = params_.epsilon;
  pb.X0 = X;
  pb.evaluations = 0;
  pb.solverCalls = 0;
  pb.finiteDifferences = options_.finiteDifferenceGradients;
  // Scratch sized here, so that the solver's callbacks never allocate.
  pb.endPositions.resize(3 * Pp);
  pb.nodePositions.resize(9 * Pp);
  pb.wFull.resize(n);
  pb.gFull.resize(n);
  pb.fdPoint.reserve(n);

  // Where the reference velocity changes within the horizon (a corner, the stop at the end), the
  // error state jumps by [0; -(m/k1) dvd]: a known exogenous input of the model (the v-dot-d of
  // eq. 7), so the plan anticipates it. Jumps are placed at the sample that follows them.
  std::vector<Vec6> offsets(Pp + 1, Vec6::Zero());
  Vec6 firstJump = Vec6::Zero();
  bool anyJump = false;
  {
    Vec3 previous = reference.at(t).velocity;
    for (int i = 1; i <= Pp; ++i) {
      const Vec3 vd = reference.at(t + i * Ts).velocity;
      Vec6 jump = Vec6::Zero();
      jump.tail<3>() = -(vehicle_.mass / params_.k1) * (vd - previous);
      anyJump = anyJump || !jump.isZero(0.0);
      if (i == 1) firstJump = jump;
      offsets[i] = model_.Ad() * offsets[i - 1] + jump;
      previous = vd;
    }
  }
  Eigen::VectorXd linear = Eigen::VectorXd::Zero(n);
  pb.endOffsets = Eigen::VectorXd::Zero(3 * Pp);
  pb.nodeOffsets = Eigen::VectorXd::Zero(9 * Pp);
  if (anyJump) {
    for (int i = 0; i < Pp; ++i) {
      linear.noalias() += model_.periodLinear(i) * offsets[i];
      pb.endOffsets.segment<3>(3 * i) = offsets[i + 1].head<3>();
      for (int q = 0; q < 3; ++q) {
        const double s = model_.nodeTimes()[3 * i + q] - i * Ts;
        pb.nodeOffsets.segment<3>(3 * (3 * i + q)) = ((Mat6::Identity() + model_.A() * s) * offsets[i]).head<3>();
      }
    }
  }
  pb.linearTerm.noalias() = model_.whiteLinear() * X;
  if (anyJump) pb.linearTerm.noalias() += model_.whitening().transpose() * linear;

  // Contraction bookkeeping, eq. (12): at a period start the nominal state is the measurement;
  // afterwards it is propagated with the controls actually applied (or, on request, it is the
  // measurement at every sample).
  if (params_.contractionState == ContractionState::Measured) nominalError_ = X;
  if (periodStep_ == 0) {
    periodStartError_ = X;
    nominalError_ = X;
    contractionReleased_ = false;
  }
  PositionMpcResult result;
  result.L1 = 0.5 * X.squaredNorm();
  result.L1Bound = std::max(params_.alpha * 0.5 * periodStartError_.squaredNorm(), kL1Floor);
  pb.nominal = nominalError_;
  pb.remaining = Pp - periodStep_;
  pb.bound = result.L1Bound;
  pb.contractionActive = !contractionReleased_;
  pb.contractionOffset = offsets[pb.remaining];

  // Reference at the end points and at the quadrature nodes of the horizon.
  pb.referenceEnd.resize(3 * Pp);
  for (int i = 0; i < Pp; ++i) pb.referenceEnd.segment<3>(3 * i) = reference.at(t + (i + 1) * Ts).position;
  pb.obstacles.clear();
  const Vec3 vehiclePosition = X.head<3>() + reference.at(t).position;
  bool insideObstacle = false;
  if (mode != AvoidanceMode::None) {
    const Vec3 vd = reference.at(t).velocity;
    for (const Obstacle& o : obstacles) {
      ControllerObstacle c;
      // Preferred side of evasion: over a sphere (-e3 is up), to the left of the reference
      // around a cylinder. The copy moves away from that side, so a symmetric start leans to it.
      Vec3 preferred = -Vec3::UnitZ();
      if (o.shape == ObstacleShape::Cylinder) {
        const Eigen::Vector2d h = vd.head<2>();
        preferred = h.norm() > 1e-9 ? Vec3(-h.y(), h.x(), 0.0).normalized() : Vec3::UnitX();
      }
      c.center = o.center - kTieBreakShift * preferred;
      double radius = o.radius + (mode == AvoidanceMode::Constraints ? params_.safetyMargin : 0.0) + kTieBreakShift;
      // A vehicle already inside the (inflated) obstacle cannot meet the constraint at the first
      // check points; dropping it would let the reference pull the vehicle deeper in. Instead the
      // obstacle is enforced at the vehicle's current P-distance: no closer than now, always
      // feasible, and growing back to the full radius as the vehicle leaves.
      const Vec3 d = vehiclePosition - c.center;
      const double current = std::sqrt(d.dot(o.constraintP.cwiseProduct(d)));
      if (mode == AvoidanceMode::Constraints && current < radius) {
        if (current < radius - kInsideTolerance) insideObstacle = true;
        radius = current;
      }
      c.squaredRadius = radius * radius;
      c.P = o.constraintP;
      c.Q = o.penaltyQ;
      c.K = o.penaltyK;
      pb.obstacles.push_back(c);
    }
  }
  const bool penalty = mode == AvoidanceMode::Penalty && !pb.obstacles.empty();
  const bool constrained = mode == AvoidanceMode::Constraints && !pb.obstacles.empty();
  if (constrained && pb.contractionActive && pb.contractionEndsInsideAnObstacle()) {
    // Released at once rather than after a long failed solve (the infeasibility policy).
    contractionReleased_ = true;
    pb.contractionActive = false;
  }
  if (penalty) {
    const auto& times = model_.nodeTimes();
    pb.referenceNodes.resize(3 * static_cast<int>(times.size()));
    for (size_t q = 0; q < times.size(); ++q) pb.referenceNodes.segment<3>(3 * q) = reference.at(t + times[q]).position;
  }
  pb.lower = stackedBound(params_.uMin, Pp);
  pb.upper = stackedBound(params_.uMax, Pp);
  auto clampToBounds = [&](const Eigen::VectorXd& plan) -> Eigen::VectorXd { return plan.cwiseMax(pb.lower).cwiseMin(pb.upper); };

  // Warm start: the previous plan shifted by one sample.
  Eigen::VectorXd warm = shiftedPlan(plan_, havePlan_);
  warm = clampToBounds(warm);

  auto contractionHolds = [&](const Eigen::VectorXd& plan) { return pb.contractionExcess(plan) <= kConstraintTolerance; };
  auto obstaclesHold = [&](const Eigen::VectorXd& plan) { return !constrained || pb.maxObstacleViolation(plan, nullptr) == 0.0; };

  // The unconstrained minimiser of the tracking cost is the exact optimum whenever it is feasible.
  Eigen::VectorXd closedForm = model_.unconstrainedGain() * X;
  if (anyJump) closedForm -= model_.solveHessian(linear);
  Eigen::VectorXd U = closedForm;
  bool solved = false;
  // The solution of a relaxation is the exact optimum whenever it is feasible: the unconstrained
  // minimiser, or, when it misses the contraction, the minimiser under the contraction alone
  // (whatever the obstacles and bounds did to the unconstrained one).
  Eigen::VectorXd relaxed = closedForm;
  if (options_.exactShortcuts && !penalty) {
    if (!contractionHolds(closedForm)) {
      Eigen::VectorXd w;
      const Vec6 e = model_.contractionFree(pb.remaining) * pb.nominal + pb.contractionOffset;
      if (solveContractionOnly(pb.linearTerm, e, model_.contractionMapWhite(pb.remaining), pb.bound, &w)) {
        relaxed = model_.whitening() * w;
      } else {
        // No control sequence meets the contraction: release it now rather than after a failed solve.
        contractionReleased_ = true;
        pb.contractionActive = false;
      }
    }
    if (relaxed == clampToBounds(relaxed) && contractionHolds(relaxed) && obstaclesHold(relaxed)) {
      U = relaxed;
      result.status = SolveStatus::ClosedForm;
      solved = true;
    }
  }

  if (!solved) {
    // Check points and bounds near the warm start or the relaxation's plan enter the problem; the
    // solution is verified against all of them and the problem grown when one is missed.
    pb.checks.clear();
    pb.boundRows.clear();
    // Of a run of check points deep inside an obstacle only the deepest enters: pushing the path
    // out there moves its neighbours out with it, and those still inside are added by the
    // verification. Check points near the surface all enter.
    std::vector<char> chosen(pb.obstacles.size() * Pp, 0);
    std::vector<double> gaps(Pp);
    const Eigen::VectorXd* candidates[] = {&warm, &relaxed};
    for (const Eigen::VectorXd* candidate : candidates) {
      if (!constrained) break;
      pb.endPositionsFromPlan(*candidate);
      for (int o = 0; o < static_cast<int>(pb.obstacles.size()); ++o) {
        for (int i = 0; i < Pp; ++i) gaps[i] = pb.gap(o, i);
        for (int i = 0; i < Pp; ++i) {
          const bool deepest = (i == 0 || gaps[i] <= gaps[i - 1]) && (i + 1 == Pp || gaps[i] <= gaps[i + 1]);
          if (gaps[i] < kConstraintBand && (gaps[i] > -kConstraintBand || deepest)) chosen[o * Pp + i] = 1;
        }
      }
    }
    for (int o = 0; constrained && o < static_cast<int>(pb.obstacles.size()); ++o)
      for (int i = 0; i < Pp; ++i)
        if (chosen[o * Pp + i]) pb.checks.push_back({o, i});
    for (int i = 0; i < n; ++i) {
      const double high = std::max(warm(i), relaxed(i)), low = std::min(warm(i), relaxed(i));
      if (high > pb.upper(i) - kBoundBand) pb.boundRows.push_back({i, true});
      if (low < pb.lower(i) + kBoundBand) pb.boundRows.push_back({i, false});
    }

    const int maxEvaluations = options_.maxEvaluations > 0 ? options_.maxEvaluations : kMaxEvaluations;
    const int runCap = options_.algorithm == NloptAlgorithm::Slsqp ? kMaxEvaluationsPerRun : maxEvaluations;
    const auto solveStart = std::chrono::steady_clock::now();
    const bool reduce = options_.subspaceReduction && !penalty;
    std::vector<double> tolerances;
    nlopt_result code = NLOPT_SUCCESS;

    // One NLopt run from plan x (in U), over all of w or over the subspace of the constraints.
    auto runOnce = [&](Eigen::VectorXd& x) {
      Eigen::VectorXd w = model_.choleskyFactorTransposed() * x;
      const int m = pb.constraintCount();
      tolerances.assign(m, kConstraintTolerance);
      pb.jacobianFull.resize(static_cast<size_t>(m) * n);
      pb.fdUp.reserve(m);
      pb.fdDown.reserve(m);
      if (reduce) pb.buildSubspace();
      const bool useSubspace = reduce && pb.Z.cols() > 0 && pb.Z.cols() < n;
      Eigen::VectorXd variables = useSubspace ? Eigen::VectorXd(pb.Z.transpose() * (w + pb.linearTerm)) : w;
      const auto size = static_cast<unsigned>(variables.size());
      nlopt_opt opt = createOptimizer(options_, size);
      nlopt_set_min_objective(opt, useSubspace ? reducedObjectiveThunk : objectiveThunk, &pb);
      // Stopping tests: w is in sqrt(cost) units (Z is orthonormal, so y has the same scale). Looser
      // tests (1e-4) stop SLSQP a few 1e-3 short of the optimum in u, about 10 mN, and the closed
      // loop then depends on where it stopped; these leave well under a millinewton. The penalty
      // terms' steep, nonconvex landscape would take many more iterations for the same.
      nlopt_set_xtol_abs1(opt, penalty ? 1e-5 : 1e-6);
      nlopt_set_ftol_rel(opt, penalty ? 1e-8 : 1e-10);
      nlopt_set_maxeval(opt, std::max(1, std::min(runCap, maxEvaluations - pb.solverCalls)));
      nlopt_set_maxtime(opt, std::max(kMaxSolveSeconds - secondsSince(solveStart), 1e-4));
      if (m > 0)
        nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(m), useSubspace ? reducedConstraintsThunk : constraintsThunk,
                                         &pb, tolerances.data());
      double f = 0.0;
      code = nlopt_optimize(opt, variables.data(), &f);
      nlopt_destroy(opt);
      if (useSubspace) w = pb.Z * variables - pb.linearTerm;
      else w = variables;
      x = model_.whitening() * w;
    };

    // Solves from plan `x` (in U), growing the problem by whatever the solution violates that was
    // left out, at most kMaxRounds times.
    auto solveFrom = [&](Eigen::VectorXd& x) {
      for (int round = 0; round < kMaxRounds && pb.solverCalls < maxEvaluations; ++round) {
        runOnce(x);
        if (!x.allFinite()) return;
        std::vector<CheckPoint> missedChecks;
        std::vector<BoundRow> missedBounds;
        if (constrained) pb.maxObstacleViolation(x, &missedChecks);
        pb.missingBounds(x, &missedBounds);
        if (missedChecks.empty() && missedBounds.empty()) return;
        pb.checks.insert(pb.checks.end(), missedChecks.begin(), missedChecks.end());
        pb.boundRows.insert(pb.boundRows.end(), missedBounds.begin(), missedBounds.end());
      }
    };

    U = warm;
    solveFrom(U);
    // Infeasibility policy (README): if the contraction cannot hold together with the obstacle
    // constraints and the bounds, it is released for the rest of this period; obstacles stay hard.
    if (pb.contractionActive && (!U.allFinite() || !contractionHolds(clampToBounds(U)) || !obstaclesHold(clampToBounds(U)))) {
      contractionReleased_ = true;
      pb.contractionActive = false;
      if (!U.allFinite()) U = warm;
      solveFrom(U);
    }

    if (!U.allFinite() || code == NLOPT_INVALID_ARGS || code == NLOPT_OUT_OF_MEMORY) {
      U = warm;
      result.status = SolveStatus::Fallback;
    } else {
      U = clampToBounds(U);  // SLSQP may end a rounding error outside a bound row
      result.maxObstacleViolation = constrained ? pb.maxObstacleViolation(U, nullptr) : 0.0;
      if (result.maxObstacleViolation > 0.0)
        result.status = SolveStatus::Infeasible;
      else
        result.status = code == NLOPT_MAXEVAL_REACHED || code == NLOPT_MAXTIME_REACHED ? SolveStatus::IterationCap
                                                                                       : SolveStatus::Converged;
    }
  }
  // Inside an obstacle the plan only keeps the vehicle from going deeper: best effort, reported.
  if (insideObstacle && result.status != SolveStatus::Fallback) result.status = SolveStatus::Infeasible;
  result.contractionOk = !contractionReleased_ && contractionHolds(U);
  result.evaluations = pb.evaluations;
  result.u = U.head<3>();

  plan_ = U;
  havePlan_ = true;
  pb.endPositionsFromPlan(U);
  predicted_.resize(Pp);
  for (int i = 0; i < Pp; ++i) predicted_[i] = pb.endPositions.segment<3>(3 * i);

  nominalError_ = model_.Ad() * nominalError_ + model_.Bd() * result.u + firstJump;
  periodStep_ = (periodStep_ + 1) % Pp;
  return result;
}

}  // namespace mpc

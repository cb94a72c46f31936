#include "core/control/position_mpc_problem.hpp"

#include <Eigen/Eigenvalues>

#include "core/control/nlopt_support.hpp"

namespace mpc {
namespace position_detail {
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
namespace {

// w = -b + Z y into the problem's scratch; returns the full size n.
unsigned fullFromReduced(PositionMpc::Problem* pb, const double* y, unsigned k) {
  pb->wFull.noalias() = pb->Z * Eigen::Map<const Eigen::VectorXd>(y, k);
  pb->wFull -= pb->linearTerm;
  return static_cast<unsigned>(pb->wFull.size());
}

}  // namespace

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


}  // namespace position_detail
}  // namespace mpc

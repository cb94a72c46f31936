#pragma once
// The position MPC's fast path: SQP with the exact Hessian of the Lagrangian on the reduced problem.
//
// In constraint and no-avoidance modes the position MPC's NLopt problem, over the subspace y of the
// constraints' gradients (w = -b + Z y), is min 1/2 |y|^2 subject to constraints that are each a
// simple function of an affine image of y (position_mpc_problem.hpp, Problem::buildReducedMaps):
// the contraction 1/2 |e|^2 <= beta (convex quadratic), a check point r^2 - d'Pd <= 0 (concave
// quadratic), a bound row (linear). Their Hessians are therefore known exactly and constant, and
// each SQP step is a small dense quadratic programme: the Hessian of the Lagrangian (I plus low-rank
// terms) is factorised once per step and the programme's active set is found on its Schur
// complement, a matrix of the size of the constraint count (a few to a few tens).
//
// A point is accepted only when it meets every constraint of the problem (same tolerance as SLSQP),
// its remaining step is below tolerance and the KKT residual, with nonnegative multipliers, is
// below tolerance. Anything else (an indefinite Hessian that convexification cannot fix, a
// programme whose active set does not settle or whose Schur complement is singular, no descent,
// too many iterations) returns false and the caller runs SLSQP from the same start.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "core/control/position_mpc.hpp"

namespace mpc {

struct PositionSqpOutcome {
  bool solved = false;  // y is a verified KKT point of the reduced problem
  // No plan meets the constraints (their linearisation had no solution): y is instead the
  // stationary point of the elastic problem min 1/2 |y|^2 + sum mu_j/2 max(0, c_j)^2, still violating
  // them by a miss that does not shrink when mu grows (see position_sqp.cpp). The caller's best
  // effort, without SLSQP.
  bool infeasible = false;
  // Neither: y is a start for SLSQP nearer the solution than the one given (the elastic answer of
  // a problem that is only degenerate).
  bool betterStart = false;
  int iterations = 0;   // quadratic programmes solved
  int evaluations = 0;  // constraint evaluations (values and gradients)
  double kktResidual = 0.0;
};

class PositionSqp {
 public:
  // Minimises 1/2 |y|^2 over the problem's reduced constraints from y (in: the start; out: the
  // verified solution when solved, unspecified otherwise).
  PositionSqpOutcome solve(PositionMpc::Problem& problem, Eigen::VectorXd& y);
  // Each programme's Schur complement formed a column at a time, for the constraints that join its
  // active set only (m |W| k instead of m^2 k): the filtered lag model's long problems, whose
  // hundred-odd slew and bound rows are mostly inactive. Off, the whole product (bit for bit the
  // solves before it).
  void setColumnwiseSchur(bool on) { columnwise_ = on; }
  // The elastic run stops when its step is this small (y units): its answer is a best effort, and
  // centimetres of plan are worth nothing once the violation no longer moves.
  static constexpr double kElasticStepTolerance = 1e-6;
  void setElasticStepTolerance(double tolerance) { elasticStepTolerance_ = tolerance; }

 private:
  // One SQP on the problem as it is (elasticWeight 0), or on its elastic form with that weight on
  // the obstacles and the contraction (see PositionSqpOutcome::infeasible); from the elastic form,
  // `infeasible` only says that the run settled.
  PositionSqpOutcome run(PositionMpc::Problem& problem, Eigen::VectorXd& y, double elasticWeight);
  // The merit of y with constraint values c: the l1 merit (exact, weight rho) or the elastic one.
  double merit(const Eigen::VectorXd& y, const Eigen::VectorXd& c, double rho) const;
  // Values and gradients (rows of A_) of the problem's m constraints at y.
  void evaluate(PositionMpc::Problem& problem, const Eigen::VectorXd& y);
  // H = I + sum of the constraints' Hessians weighted by the multipliers; false if not positive
  // definite even without the (concave) obstacle terms.
  bool factorise(const PositionMpc::Problem& problem);
  // min 1/2 d'Hd + y'd s.t. c + A d <= 0, by a dual active set on the Schur complement A H^-1 A'.
  // Elastic: each constraint j may be missed by s_j at the cost mu_j/2 s_j^2, which adds 1/mu_j to
  // the Schur complement's diagonal (s = l/mu): the programme always has a solution, and bounded
  // multipliers.
  bool solveQp(const Eigen::VectorXd& y);
  // Before `add` joins the active set: false if its gradient depends on the active ones' and no
  // active constraint can give way (the linearised constraints have no solution); else the
  // constraint it depends on most is dropped (see position_sqp.cpp).
  bool exchangeDependent(int add);
  // V_W l = H^-1 A_W' l for the active set's multipliers l.
  const Eigen::VectorXd& activeStep(const Eigen::VectorXd& lambda);
  // Column j of G = A H^-1 A' (formed on first use when columnwise_).
  void needColumn(int j);

  int m_ = 0, k_ = 0;
  bool elastic_ = false;
  bool columnwise_ = false;
  double elasticStepTolerance_ = kElasticStepTolerance;
  std::vector<char> haveColumn_;
  Eigen::VectorXd column_;
  Eigen::VectorXd c_, multipliers_, trialValues_, elasticWeights_, constraintSlopes_;  // A d
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A_;
  std::vector<double> jacobian_;
  Eigen::MatrixXd H_, E_, G_, Gw_;  // E = L^-1 A' with H = L L'; G = E'E
  Eigen::MatrixXd stackedRows_, convexHessian_, exactHessian_, normalisedRows_, augmentation_;  // see factorise()
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::LDLT<Eigen::MatrixXd> schur_;
  Eigen::VectorXd p_, q_, d_, lambdaW_, rhsW_, slack_, trial_, step_, dependence_;
  std::vector<int> active_;
  std::vector<char> inActive_;
};

}  // namespace mpc

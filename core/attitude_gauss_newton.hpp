#pragma once
// The attitude MPC's fast path: sequential quadratic programming with a Gauss-Newton Hessian.
//
// With gamma piecewise constant the attitude problem is a small nonlinear least-squares problem
// (the stage cost is a sum of squares in the tangent coordinates of R~ and in W~), with bounds and
// one contraction constraint. Around the current prediction the error dynamics (18) are linearised
// in the tangent coordinates (dtheta, dW) of R~ = R~bar exp([dtheta]x), W~ = W~bar + dW, discretised
// per sample and condensed into the dense Hessian of the horizon; the gradient of the cost and of
// the contraction are the model's exact adjoint gradients. Each step is the quadratic programme
// with the bounds and the linearised contraction, solved by a primal-dual active set method.
//
// A point is accepted only when it is verified on the nonlinear RK4 prediction: the contraction
// holds there, the bounds hold, and the KKT residual (the step the exact gradient and the model
// Hessian still ask for) is below tolerance. Anything else (no descent, too many iterations, a
// Hessian that is not positive definite, an active set that does not settle) returns false and the
// caller runs SLSQP instead.
#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <vector>

namespace mpc {

class AttitudeMpcModel;

struct GaussNewtonOutcome {
  bool solved = false;   // x is a verified KKT point
  int evaluations = 0;   // model evaluations (cost, contraction and their gradients)
  int iterations = 0;    // quadratic programmes solved
  double kktResidual = 0.0;
};

class AttitudeGaussNewton {
 public:
  // Workspace for a model of `variables` = 3 * steps unknowns; solve() then allocates nothing.
  explicit AttitudeGaussNewton(int variables);

  // Minimises the model's cost from x (in: warm start inside the bounds; out: the verified solution
  // when solved, else the last accepted iterate, inside the bounds) subject to lower <= x <= upper and, when `enforceContraction`,
  // L2 at sample `remaining` <= bound + tolerance.
  GaussNewtonOutcome solve(AttitudeMpcModel& model, Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, bool enforceContraction, int remaining, double bound,
                           double tolerance);

  // Whether the contraction L2(remaining) <= bound is out of reach from x within the bounds. L2
  // alone is minimised from x (Gauss-Newton steps with a proximal weight, each accepted on the
  // nonlinear prediction); true as soon as, at one of its points, L2's linearisation minimised
  // over the whole box stays above bound + tolerance (its convex Gauss-Newton model cannot go
  // lower). False when a point meets the bound, or when no such certificate comes within 20
  // steps: the caller then asks the general solver. Adds its model evaluations to *evaluations.
  bool contractionOutOfReach(AttitudeMpcModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, int remaining, double bound, double tolerance,
                             int* evaluations);

 private:
  struct Point {
    double f = 0.0, c = 0.0;  // cost; contraction value L2 - bound
  };
  Point evaluate(AttitudeMpcModel& model, const Eigen::VectorXd& x, bool contraction, int remaining,
                 double bound);
  bool linearise(const AttitudeMpcModel& model, int remaining);
  // costWeight 1: the Hessian of the cost plus multiplier times that of L2; 0: of L2 alone.
  void assembleHessian(int steps, double sampleTime, const Eigen::Vector3d& S, double multiplier,
                       double costWeight = 1.0);
  // At a point reached by a full step: whether the last programme's active set, multiplier and
  // factorised Hessian verify it (KKT residual and the step still asked for within tolerance).
  bool verifiedWithoutAnotherStep(double constraintValue, GaussNewtonOutcome* out);
  bool solveQp(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, bool useConstraint, double constraintRhs);

  int n_;
  Eigen::VectorXd g_, a_;           // exact gradients of cost and contraction at the current point
  Eigen::MatrixXd H_;               // Gauss-Newton Hessian of the Lagrangian
  // Per sample: transition, stage cost Hessian at its end, input matrix, input' P (see .cpp).
  std::vector<Eigen::Matrix<double, 6, 6>> phi_, stageHessian_;
  std::vector<Eigen::Matrix<double, 6, 3>> input_;
  std::vector<Eigen::Matrix<double, 3, 6>> projected_;
  Eigen::Matrix<double, 6, 6> contractionHessian_ = Eigen::Matrix<double, 6, 6>::Zero();
  int contractionSample_ = 0;
  // Quadratic programme workspace.
  Eigen::MatrixXd K_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd d_, rhs_, v_, masked_, boundMultipliers_, lo_, hi_, trial_, fixedStep_;
  Eigen::VectorXi state_;  // per variable: 0 free, -1 at its lower bound, +1 at its upper bound
  double multiplier_ = 0.0;
};

}  // namespace mpc

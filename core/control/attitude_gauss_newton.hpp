#pragma once
// The attitude MPC's fast path: sequential quadratic programming with a Gauss-Newton Hessian.
//
// With gamma piecewise constant the attitude problem is a small nonlinear least-squares problem
// (the stage cost is a sum of squares in the tangent coordinates of R~ and in W~), with bounds and
// one contraction constraint. Around the current prediction the error dynamics (18) are linearised
// in the tangent coordinates (dtheta, dW) of R~ = R~bar exp([dtheta]x), W~ = W~bar + dW, discretised
// per sample; the Hessian of the horizon is kept in that stage-wise form and factorised by a
// Riccati recursion. The gradient of the cost and of the contraction are the model's exact adjoint
// gradients. Each step is the quadratic programme with the bounds and the linearised contraction,
// solved by a primal-dual active set method.
//
// A point is accepted only when it is verified on the nonlinear RK4 prediction: the contraction
// holds there, the bounds hold, and the KKT residual (the step the exact gradient and the model
// Hessian still ask for) is below tolerance. Anything else (no descent, too many iterations, a
// Hessian that is not positive definite, an active set that does not settle) returns false and the
// caller runs SLSQP instead.
#include <Eigen/Core>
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
  // The Hessian of the Lagrangian the programmes use, kept in its stage-wise form (see .cpp):
  // costWeight 1: the Hessian of the cost plus multiplier times that of L2; 0: of L2 alone.
  void setHessian(double sampleTime, const Eigen::Vector3d& S, double multiplier, double costWeight = 1.0);
  // At a point reached by a full step: whether the last programme's active set, multiplier and
  // factorised Hessian verify it (KKT residual and the step still asked for within tolerance).
  bool verifiedWithoutAnotherStep(double constraintValue, GaussNewtonOutcome* out);
  bool solveQp(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, bool useConstraint, double constraintRhs);
  // The Riccati factorisation of the Hessian reduced to the free variables of state_ (false unless
  // positive definite); then out = the step with out_fixed = fixed (the fixed variables' entries
  // of `fixed`) and out_free = H_FF^-1 (b - H_F,fixed fixed)_free.
  bool factorise();
  void solveFactorised(const Eigen::VectorXd& b, const Eigen::VectorXd& fixed, Eigen::VectorXd& out);
  // out = H d, and the largest diagonal entry of H, both from the stage-wise form.
  void applyHessian(const Eigen::VectorXd& d, Eigen::VectorXd& out);
  double largestHessianDiagonal() const;
  Eigen::Matrix<double, 6, 6> stageWeight(int k) const;

  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Mat63 = Eigen::Matrix<double, 6, 3>;
  using Mat36 = Eigen::Matrix<double, 3, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  int n_;
  Eigen::VectorXd g_, a_;           // exact gradients of cost and contraction at the current point
  // Per sample: transition, stage cost Hessian at its end, input matrix (see .cpp).
  std::vector<Mat6> phi_, stageHessian_;
  std::vector<Mat63> input_;
  Mat6 contractionHessian_ = Mat6::Zero();
  int contractionSample_ = 0;
  // The Hessian's weights: on the stage Hessians, on L2's, on the inputs (2 Ts S), and a proximal
  // weight on every control.
  double costWeight_ = 1.0, contractionWeight_ = 0.0, proximal_ = 0.0;
  Eigen::Vector3d inputWeight_ = Eigen::Vector3d::Zero();
  // Riccati factors per sample k (P the cost-to-go Hessian at boundary k + 1, with the free inputs
  // of the later samples eliminated): P gamma, the inputs' Hessian R + gamma' P gamma, its Cholesky
  // factor on the free inputs (the identity on the fixed ones), gamma' P phi on the free inputs and
  // the feedback gain; the solve's feed-forward terms and the states of a product's trajectory.
  std::vector<Mat63> costToGoInput_;
  std::vector<Eigen::Matrix3d> inputHessian_;
  std::vector<Eigen::Matrix3d> inputFactor_;  // lower triangular
  std::vector<Mat36> coupling_, gain_;
  std::vector<Eigen::Vector3d> feedForward_;
  std::vector<Vec6> states_;
  // Quadratic programme workspace.
  Eigen::VectorXd d_, v_, masked_, lo_, hi_, trial_, fixedStep_, product_;
  Eigen::VectorXi state_;  // per variable: 0 free, -1 at its lower bound, +1 at its upper bound
  double multiplier_ = 0.0;
};

}  // namespace mpc

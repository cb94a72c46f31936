#pragma once
// How the MPCs call NLopt. The defaults are the product's; the alternatives exist so that the
// benchmark can compare them on identical problems.

namespace mpc {

enum class NloptAlgorithm {
  Slsqp,   // sequential quadratic programming (NLOPT_LD_SLSQP), the default
  Mma,     // method of moving asymptotes (NLOPT_LD_MMA)
  Ccsaq,   // conservative convex separable approximation, quadratic (NLOPT_LD_CCSAQ)
  AugLag,  // augmented Lagrangian (NLOPT_AUGLAG) around L-BFGS for the subproblems
};
const char* toString(NloptAlgorithm algorithm);

struct SolverOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::Slsqp;
  // Central differences instead of the analytic gradients (the common approach of NLopt-based
  // MPC codes): 2 n extra evaluations per gradient.
  bool finiteDifferenceGradients = false;
  // Position loop: use the closed-form and contraction-only exact solutions when they are feasible.
  bool exactShortcuts = true;
  // Position loop, constraint and no-avoidance modes: optimise over w = -b + Z y, Z spanning the
  // gradients of the constraints in the problem, where every KKT point lies (docs/controllers.md).
  bool subspaceReduction = true;
  // Attitude loop: try the Gauss-Newton SQP step (core/control/attitude_gauss_newton.hpp) first; NLopt
  // runs only when it does not end at a verified KKT point. On by default since the position loop
  // takes its contraction from the measured state (the nominal state's limit cycle it exposed is
  // gone); false is SLSQP alone, the previous solver, kept for comparison (docs/controllers.md).
  bool gaussNewton = true;
  // Position loop, constraint and no-avoidance modes: solve the reduced problem (subspaceReduction)
  // by the exact-Hessian SQP step (core/control/position_sqp.hpp) first; NLopt runs only when it does not
  // end at a verified KKT point. false is SLSQP alone there, the previous round's solver.
  bool positionSqp = true;
  int maxEvaluations = 0;  // 0: the controller's own cap
};

}  // namespace mpc

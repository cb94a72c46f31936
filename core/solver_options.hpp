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
  // gradients of the constraints in the problem, where every KKT point lies (docs/design.md).
  bool subspaceReduction = true;
  // Attitude loop: try the Gauss-Newton SQP step (core/attitude_gauss_newton.hpp) first; NLopt
  // runs only when it does not end at a verified KKT point. Off by default: it keeps the
  // contraction on samples where SLSQP released it, and with the nominal contraction state of the
  // position loop that flight ends in a 0.25 m limit cycle when started inside a sphere
  // (HardSituations.StartInsideASphereLeavesItAndSaysSo); see docs/design.md.
  bool gaussNewton = false;
  int maxEvaluations = 0;  // 0: the controller's own cap
};

}  // namespace mpc

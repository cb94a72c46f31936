#include "core/control/nlopt_support.hpp"

namespace mpc {

const char* toString(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::Slsqp: return "SLSQP";
    case NloptAlgorithm::Mma: return "MMA";
    case NloptAlgorithm::Ccsaq: return "CCSAQ";
    case NloptAlgorithm::AugLag: return "AUGLAG+LBFGS";
  }
  return "SLSQP";
}

nlopt_opt createOptimizer(const SolverOptions& options, unsigned n) {
  switch (options.algorithm) {
    case NloptAlgorithm::Slsqp: return nlopt_create(NLOPT_LD_SLSQP, n);
    case NloptAlgorithm::Mma:
    case NloptAlgorithm::Ccsaq: {
      nlopt_opt opt = nlopt_create(options.algorithm == NloptAlgorithm::Mma ? NLOPT_LD_MMA : NLOPT_LD_CCSAQ, n);
      // The inner dual problem's defaults (1e-14, 100000 evaluations) spend most of the time far
      // below the outer tolerances.
      nlopt_set_param(opt, "dual_ftol_rel", 1e-10);
      nlopt_set_param(opt, "dual_maxeval", 1000);
      return opt;
    }
    case NloptAlgorithm::AugLag: {
      nlopt_opt opt = nlopt_create(NLOPT_AUGLAG, n);
      nlopt_opt local = nlopt_create(NLOPT_LD_LBFGS, n);
      nlopt_set_ftol_rel(local, 1e-8);
      nlopt_set_xtol_abs1(local, 1e-6);
      nlopt_set_local_optimizer(opt, local);  // NLopt keeps its own copy
      nlopt_destroy(local);
      return opt;
    }
  }
  return nlopt_create(NLOPT_LD_SLSQP, n);
}

}  // namespace mpc

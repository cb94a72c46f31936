#pragma once
// How one controller solve ended; recorded per sample in the run.

namespace mpc {

enum class SolveStatus {
  ClosedForm,   // the unconstrained optimum was feasible, so it is the exact optimum; no NLopt call
  Converged,    // NLopt stopped on its tolerances with every constraint satisfied
  IterationCap, // evaluation or time cap reached; the best feasible iterate was used
  Infeasible,   // the solver ended with a hard constraint still violated; best effort applied
  Fallback,     // NLopt failed or produced non-finite values: shifted previous plan applied
};

const char* toString(SolveStatus status);
bool solveStatusFromString(const char* text, SolveStatus* status);

}  // namespace mpc

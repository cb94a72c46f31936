#include "core/control/controller_params.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/control/solver_status.hpp"

namespace mpc {

const char* toString(ContractionRelease reason) {
  switch (reason) {
    case ContractionRelease::Held: return "";
    case ContractionRelease::NoControl: return "no_control";
    case ContractionRelease::Obstacle: return "obstacle";
    case ContractionRelease::Solver: return "solver";
    case ContractionRelease::Attitude: return "attitude";
  }
  return "";
}

bool contractionReleaseFromString(const char* text, ContractionRelease* reason) {
  for (int i = 0; i < kContractionReleaseCount; ++i) {
    const auto r = static_cast<ContractionRelease>(i);
    if (std::strcmp(text, toString(r)) == 0) {
      *reason = r;
      return true;
    }
  }
  return false;
}

int horizonSteps(double horizon, double sampleTime) {
  return std::max(1, static_cast<int>(std::lround(horizon / sampleTime)));
}

const char* toString(SolveStatus status) {
  switch (status) {
    case SolveStatus::ClosedForm: return "closed_form";
    case SolveStatus::Converged: return "converged";
    case SolveStatus::IterationCap: return "iteration_cap";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::Fallback: return "fallback";
  }
  return "fallback";
}

bool solveStatusFromString(const char* text, SolveStatus* status) {
  for (SolveStatus s : {SolveStatus::ClosedForm, SolveStatus::Converged, SolveStatus::IterationCap,
                        SolveStatus::Infeasible, SolveStatus::Fallback}) {
    if (std::strcmp(text, toString(s)) == 0) {
      *status = s;
      return true;
    }
  }
  return false;
}

}  // namespace mpc

#include "controller_params.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "solver_status.hpp"

namespace mpc {

const char* toString(AvoidanceMode mode) {
  switch (mode) {
    case AvoidanceMode::None: return "none";
    case AvoidanceMode::Penalty: return "penalty";
    case AvoidanceMode::Constraints: return "constraints";
  }
  return "none";
}

bool avoidanceModeFromString(const char* text, AvoidanceMode* mode) {
  for (AvoidanceMode m : {AvoidanceMode::None, AvoidanceMode::Penalty, AvoidanceMode::Constraints}) {
    if (std::strcmp(text, toString(m)) == 0) {
      *mode = m;
      return true;
    }
  }
  return false;
}

const char* toString(ContractionState state) { return state == ContractionState::Nominal ? "nominal" : "measured"; }
const char* toString(ObstacleMotion motion) { return motion == ObstacleMotion::Static ? "static" : "predicted"; }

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

// The position MPC's working data of one solve (private to core/control/position_mpc*.cpp).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <nlopt.h>

#include "core/control/position_mpc.hpp"

namespace mpc {

// One solve's working data, passed from step to step.
struct PositionMpc::Sample {
  int n = 0, Pp = 0;
  PositionMpcResult result;
  // Exogenous offsets of the predicted error state at each sample of the horizon (the reference's
  // velocity jumps), the lag as an input sequence D added to U, and their share of the cost's
  // linear term (unwhitened).
  std::vector<Vec6> offsets;
  Vec3 lag = Vec3::Zero();  // the measured lag d, when haveLag
  bool haveLag = false;
  FilteredStart filtered;  // Filtered: the feed-forward's lag and what the filter misses
  Vec3 disturbance = Vec3::Zero();  // the estimated disturbance over k1, when haveDisturbance
  bool haveDisturbance = false;
  bool anyOffset = false;
  Eigen::VectorXd linear;
  Vec6 firstOffset = Vec6::Zero();  // what the nominal state gains besides Bd u over the first period
  bool penalty = false, constrained = false, insideObstacle = false;
  bool recovering = false;  // inside an inflated obstacle: the first control's swing is limited
  Eigen::VectorXd warm, closedForm, relaxed, U;
  bool solved = false;
  nlopt_result code = NLOPT_SUCCESS;
  int nloptRuns = 0;  // runs the SQP fast path left to NLopt
  bool sqpInfeasible = false;  // the last run's SQP showed that no plan meets the constraints
  bool lastResort = false;     // no remedy left for an infeasible problem (the slew widened or none)
};

}  // namespace mpc

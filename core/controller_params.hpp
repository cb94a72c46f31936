#pragma once
// Tuning of the two contractive MPCs. Defaults are the paper's Table 1 plus the project's choices
// where the paper gives none (sample time, input bounds, epsilon) and a safety margin found by
// measurement (docs/design.md, deviations from the paper).
#include <Eigen/Core>

#include "so3.hpp"

namespace mpc {

using Vec6 = Eigen::Matrix<double, 6, 1>;

enum class AvoidanceMode { None, Penalty, Constraints };
const char* toString(AvoidanceMode mode);
// Returns false when `text` names no mode.
bool avoidanceModeFromString(const char* text, AvoidanceMode* mode);

// Which state the position loop's contraction constraint starts from at samples after a
// period's first: the paper's nominal state of eq. (12), propagated with the applied controls, or
// the measurement (which sees the attitude-lag disturbance the nominal state ignores).
enum class ContractionState { Nominal, Measured };
const char* toString(ContractionState state);

// How the position MPC predicts a known obstacle over its horizon: where it is now (the paper's
// static assumption) or moving on with its current velocity.
enum class ObstacleMotion { Static, Predicted };
const char* toString(ObstacleMotion motion);

struct PositionMpcParams {
  double k1 = 3.2;
  double horizon = 3.0;  // Pp * Ts, seconds
  Vec6 Q = (Vec6() << 2, 2, 2, 5, 5, 5).finished();  // diagonal of Q1 over [eps1; delta1]
  Vec3 S = Vec3(1, 1, 1);                              // diagonal of S1
  double alpha = 0.5;                                  // contraction factor alpha1
  Vec3 uMin = Vec3(-6, -6, -6);
  Vec3 uMax = Vec3(6, 6, 6);
  double epsilon = 0.01;       // penalty singularity guard of eq. (22)
  double safetyMargin = 0.03;  // m added to every obstacle radius in constraint mode
  ContractionState contractionState = ContractionState::Nominal;
  ObstacleMotion obstacleMotion = ObstacleMotion::Predicted;
};

struct AttitudeMpcParams {
  double lambda = 1.0;
  double horizon = 1.0;  // Pr * Ts, seconds
  Vec3 Q = Vec3(1, 1, 1);  // diagonal of Q2
  Vec3 S = Vec3(1, 1, 1);  // diagonal of S2
  double alpha = 0.1;      // contraction factor alpha2
  Vec3 gammaMin = Vec3(-2, -2, -2);
  Vec3 gammaMax = Vec3(2, 2, 2);
};

// Horizon length in samples (at least 1).
int horizonSteps(double horizon, double sampleTime);

}  // namespace mpc

#pragma once
// Tuning of the two contractive MPCs. Defaults are the paper's Table 1 plus the project's choices
// where the paper gives none (sample time, input bounds, epsilon) and a safety margin found by
// measurement (docs/controllers.md, deviations from the paper).
#include <Eigen/Core>

#include "core/plant/choice_names.hpp"
#include "core/plant/so3.hpp"

namespace mpc {

using Vec6 = Eigen::Matrix<double, 6, 1>;

enum class AvoidanceMode { None, Penalty, Constraints };
inline constexpr ChoiceNames<AvoidanceMode, 3> kAvoidanceModeNames{"avoidance mode", {{{AvoidanceMode::None, "none"}, {AvoidanceMode::Penalty, "penalty"}, {AvoidanceMode::Constraints, "constraints"}}}};
inline const char* toString(AvoidanceMode value) { return kAvoidanceModeNames.name(value); }
// Returns false when `text` names no mode.
inline bool avoidanceModeFromString(const char* text, AvoidanceMode* mode) { return kAvoidanceModeNames.parse(text, mode); }

// Which state the position loop's contraction constraint starts from at samples after a
// period's first: the paper's nominal state of eq. (12), propagated with the applied controls, or
// the measurement (which sees the attitude-lag disturbance the nominal state ignores).
enum class ContractionState { Nominal, Measured };
inline constexpr ChoiceNames<ContractionState, 2> kContractionStateNames{"contraction state", {{{ContractionState::Nominal, "nominal"}, {ContractionState::Measured, "measured"}}}};
inline const char* toString(ContractionState value) { return kContractionStateNames.name(value); }

// How the position loop's predictions (11) and nominal state (12) treat the attitude lag
// d = -(T/k1)(R - Rd) e3 of eq. (7), which enters the error model exactly as an input, X' = A X +
// B (u + d), and is measured at every sample: left out (the paper), held at the measured value
// over the horizon, or decaying from it at the attitude loop's rate lambda.
// Filtered: the commands themselves reach the model through a first-order lag, the attitude
// loop's mean delay identified from its settings (attitude_lag.hpp), and the known sequence is
// the realised input's start fading at that rate (docs/continuous-path.md).
enum class LagModel { None, Held, Decaying, Filtered };
inline constexpr ChoiceNames<LagModel, 4> kLagModelNames{
    "lag model",
    {{{LagModel::None, "none"}, {LagModel::Held, "held"}, {LagModel::Decaying, "decaying"}, {LagModel::Filtered, "filtered"}}}};
inline const char* toString(LagModel value) { return kLagModelNames.name(value); }

// Why a sample's contraction was not held (the run CSV's contraction_release column).
//  NoControl: no control sequence can meet the position contraction (its exact relaxation is empty).
//  Obstacle:  every end point the contraction allows lies inside an obstacle (penalty mode under the
//             filtered lag: or the plan that meets it enters one).
//  Solver:    the position solver ended without meeting it (the cascade's lag included).
//  Attitude:  the position contraction held, the attitude loop's did not.
// A release lasts to the end of its contraction period, and so does its reason.
enum class ContractionRelease { Held, NoControl, Obstacle, Solver, Attitude };
constexpr int kContractionReleaseCount = 5;
const char* toString(ContractionRelease reason);  // "" for Held
bool contractionReleaseFromString(const char* text, ContractionRelease* reason);

// How the position MPC predicts a known obstacle over its horizon: where it is now (the paper's
// static assumption) or moving on with its current velocity.
enum class ObstacleMotion { Static, Predicted };
inline constexpr ChoiceNames<ObstacleMotion, 2> kObstacleMotionNames{"obstacle motion", {{{ObstacleMotion::Predicted, "predicted"}, {ObstacleMotion::Static, "static"}}}};
inline const char* toString(ObstacleMotion value) { return kObstacleMotionNames.name(value); }

// What constraint mode guarantees between consecutive predicted positions: nothing (the paper's
// check at the nodes alone) or that the chord joining them stays outside the obstacle
// (docs/continuous-path.md).
enum class BetweenNodes { None, Chord };
inline constexpr ChoiceNames<BetweenNodes, 2> kBetweenNodesNames{"between-nodes guarantee", {{{BetweenNodes::Chord, "chord"}, {BetweenNodes::None, "none"}}}};
inline const char* toString(BetweenNodes value) { return kBetweenNodesNames.name(value); }

// How fast the plan's horizontal commands may change: "attitude", by at most what the attitude
// loop can turn the thrust by in one period (attitudeTurnPerPeriod), or "none" (the paper's).
enum class CommandSlew { None, Attitude };
inline constexpr ChoiceNames<CommandSlew, 2> kCommandSlewNames{"command slew", {{{CommandSlew::Attitude, "attitude"}, {CommandSlew::None, "none"}}}};
inline const char* toString(CommandSlew value) { return kCommandSlewNames.name(value); }

struct PositionMpcParams {
  double k1 = 3.2;
  double horizon = 3.0;  // Pp * Ts, seconds
  // Diagonal of Q1 over [eps1; delta1]. The position weights are 4, not Table 1's 2: with 2 the
  // vehicle returns from an evasion with a 2 s time constant and is not within 1 cm 3 s after the
  // reference stops (docs/controllers.md, "Flight quality"); withPaperSettings() restores Table 1.
  Vec6 Q = (Vec6() << 4, 4, 4, 5, 5, 5).finished();
  Vec3 S = Vec3(1, 1, 1);                              // diagonal of S1
  double alpha = 0.5;                                  // contraction factor alpha1
  Vec3 uMin = Vec3(-6, -6, -6);
  Vec3 uMax = Vec3(6, 6, 6);
  double epsilon = 0.01;       // penalty singularity guard of eq. (22)
  double safetyMargin = 0.035;  // m added to every obstacle radius in constraint mode
  ContractionState contractionState = ContractionState::Measured;
  LagModel lagModel = LagModel::Filtered;
  ObstacleMotion obstacleMotion = ObstacleMotion::Predicted;
  // Probability per flight that the obstacle margins drawn from the state estimate's covariance
  // allow (docs/estimation.md); +infinity (null in the file): off, only safetyMargin.
  double collisionRisk = 0.001;
  BetweenNodes betweenNodes = BetweenNodes::Chord;
  CommandSlew commandSlew = CommandSlew::Attitude;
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

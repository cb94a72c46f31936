#pragma once
// A scenario: everything needed to run the closed loop. Plain data; file I/O is in scenario_io.hpp.
#include <limits>
#include <optional>
#include <vector>

#include "core/control/controller_params.hpp"
#include "core/plant/environment.hpp"
#include "core/plant/estimator.hpp"
#include "core/io/geodesy.hpp"
#include "core/plant/obstacle.hpp"
#include "core/plant/shapes.hpp"
#include "core/control/reference.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {

// `Scenario::duration` spelled "auto" in a file: the run lasts the reference's arrival time plus
// kSettlingTime, long enough for the position horizon (3 s) to see nothing but the rest at the
// last waypoint and for the error to settle (docs/design.md, "Duration").
constexpr double kAutoDuration = 0.0;
constexpr double kSettlingTime = 5.0;  // s
// A run has arrived when its vehicle ends within this of the last waypoint.
constexpr double kArrivalTolerance = 0.10;  // m
// In constraint mode the reference is held this far inside an inclusion fence beyond the safety
// margin (a waypoint beyond its fence is flown to the fence, not pressed against it).
constexpr double kFenceHoldAllowance = 0.10;  // m

// An inclusion geofence (from a mission or drawn): a closed polygon in the horizontal plane (local
// x, y) the vehicle stays inside, enforced in constraint mode (docs/world-shapes.md).
struct Boundary {
  std::vector<Eigen::Vector2d> vertices;
  bool operator==(const Boundary& o) const { return vertices == o.vertices; }
};

struct Scenario {
  VehicleParams vehicle;
  ReferenceSpec reference;
  std::vector<Obstacle> obstacles;
  AvoidanceMode avoidance = AvoidanceMode::Constraints;
  double sampleTime = 0.1;  // Ts, s
  double duration = kAutoDuration;  // s, or kAutoDuration
  // Obstacles farther than this (signed distance, m) are not yet known to the controller.
  double detectionRange = std::numeric_limits<double>::infinity();
  PositionMpcParams positionMpc;
  AttitudeMpcParams attitudeMpc;
  // The uncertain world (environment.hpp); the defaults are the ideal one.
  EnvironmentParams environment;
  SensorParams sensors;
  ModelErrorParams modelError;
  EstimatorParams estimator;
  // Where the local frame (north-east-down) sits on the globe; absent for a local-only scenario.
  std::optional<GeoPoint> geoOrigin;
  std::vector<Boundary> boundaries;
};

// Whether two scenarios agree on what the settings table (settings.hpp) does not describe: an
// imported mission's holds, segment speeds, geo origin and inclusion fences. With changedSettings
// it covers every member of the scenario file (tests/core/sim/test_apply_scenario.cpp checks it).
bool sameMissionData(const Scenario& a, const Scenario& b);

// The paper's scenario (section 4 and Table 1): sphere at [2,2,2] and cylinder through [6,6,2],
// with this program's defaults for what the paper leaves open.
Scenario paperScenario();

// Time at which the reference reaches its last waypoint, s.
double arrivalTime(const Scenario& scenario);
// The run's length: the explicit duration, or arrivalTime + kSettlingTime for kAutoDuration.
double runDuration(const Scenario& scenario);

// The paper's literal reading, one call away from the defaults: the constant-speed reference
// (steps at the corners, started on the reference at its velocity), the nominal state of eq. (12),
// predictions without the attitude lag, Table 1's position weights Q1 and the obstacle constraints
// at the prediction's nodes alone (between_nodes "none"), commands free to change at once
// (command_slew "none"). Everything else is kept.
// Paper Figure 2 / 3 fly this.
Scenario withPaperSettings(Scenario scenario);

// The other way: the same flight settings (those withPaperSettings changes) at their defaults.
Scenario withDefaultFlightSettings(Scenario scenario);

// The ground, ceiling and inclusion boundaries as the position MPC enforces them.
WorldLimits worldLimits(const Scenario& scenario);

}  // namespace mpc

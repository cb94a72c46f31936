#pragma once
// A scenario: everything needed to run the closed loop. Plain data; file I/O is in scenario_io.hpp.
#include <limits>
#include <optional>
#include <vector>

#include "controller_params.hpp"
#include "geodesy.hpp"
#include "obstacle.hpp"
#include "reference.hpp"
#include "vehicle.hpp"

namespace mpc {

// An inclusion geofence of an imported mission: a closed polygon in the horizontal plane (local
// x, y), drawn and checked after a run, not enforced by the controllers (see README).
struct Boundary {
  std::vector<Eigen::Vector2d> vertices;
};

struct Scenario {
  VehicleParams vehicle;
  ReferenceSpec reference;
  std::vector<Obstacle> obstacles;
  AvoidanceMode avoidance = AvoidanceMode::Constraints;
  double sampleTime = 0.1;  // Ts, s
  double duration = 28.0;   // s
  // Obstacles farther than this (signed distance, m) are not yet known to the controller.
  double detectionRange = std::numeric_limits<double>::infinity();
  PositionMpcParams positionMpc;
  AttitudeMpcParams attitudeMpc;
  // Where the local frame (north-east-down) sits on the globe; absent for a local-only scenario.
  std::optional<GeoPoint> geoOrigin;
  std::vector<Boundary> boundaries;
};

// The paper's scenario (section 4 and Table 1): sphere at [2,2,2] and cylinder through [6,6,2].
Scenario paperScenario();

}  // namespace mpc

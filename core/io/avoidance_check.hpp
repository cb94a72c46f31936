#pragma once
// Before a run flies: the obstacles that the reference runs into faster than the controller can
// swerve round them, named, so that the operator hears it when setting it rather than after the
// collision (docs/continuous-path.md, "Too fast to avoid").
#include <string>
#include <vector>

#include "core/io/scenario.hpp"

namespace mpc {

// The vehicle's sideways acceleration relative to the reference that the input bounds allow:
// k1 |u|/m with the smaller of |u_min| and |u_max| over the axes (eq. 7: m a = k1 u + m a_d).
double swerveAcceleration(const Scenario& scenario);

// One line per obstacle that a reference segment passes within its inflated radius (the radius
// plus the margin in constraint mode) where swerving clear, at the swerve acceleration from the
// moment the obstacle is known, takes more than the distance it is known at (detection_range, less
// one sample's travel) or more than the position horizon. Empty when avoidance is none, or every
// obstacle can be avoided in time by this measure (a necessary condition, not a sufficient one).
// Also, in constraint mode, each waypoint beyond its own inclusion fence (or within its margin),
// which the vehicle will not reach, and each leg between two others that runs out of one.
std::vector<std::string> avoidanceWarnings(const Scenario& scenario);

// In constraint mode, the waypoints beyond an inclusion fence less the safety margin: the reference
// is held inside the fence there, and the vehicle cannot reach them. `outside` is the waypoint's
// signed distance to the fence (m, positive outside).
struct WaypointBeyondFence {
  std::size_t waypoint = 0, boundary = 0;
  double outside = 0.0;
};
std::vector<WaypointBeyondFence> waypointsBeyondFences(const Scenario& scenario);

}  // namespace mpc

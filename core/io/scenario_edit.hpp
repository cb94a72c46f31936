#pragma once
// Changing one numeric setting of a scenario by its path in the scenario file, e.g.
// "position_mpc.k1", "attitude_mpc.Q[2]" or "obstacles[0].penalty.K" (what `mpc-sim --sweep`
// takes). The paths are the settings description's (settings.hpp); the change goes through the
// file format's own checks, so a value the loader would refuse is refused here with its message.
#include <string>

#include "core/io/scenario.hpp"

namespace mpc {

// False, with `error` naming the path, for a path that names no number of this scenario (a
// choice such as "avoidance" is not a number) and for a value the loader would refuse; the
// scenario is then unchanged.
bool setScenarioNumber(Scenario* scenario, const std::string& path, double value, std::string* error);

}  // namespace mpc

#pragma once
// Changing one numeric setting of a scenario by its path in the scenario file, e.g.
// "position_mpc.k1", "attitude_mpc.Q[2]" or "obstacles[0].penalty.K". The change goes through the
// file format's own checks, so a value the loader would refuse is refused here with its message.
#include <string>

#include "scenario.hpp"

namespace mpc {

bool setScenarioNumber(Scenario* scenario, const std::string& path, double value, std::string* error);

}  // namespace mpc

#pragma once
// Scenario files: JSON ("format": "mpc-planner-scenario", "version": 1), every key optional with
// the paper's value as default. Errors name the field, e.g. "obstacles[1].radius: must be > 0".
#include <string>
#include <vector>

#include "core/io/scenario.hpp"

namespace mpc {

struct ScenarioLoadResult {
  bool ok = false;
  Scenario scenario;
  std::string error;                  // one line naming the field and the problem, when !ok
  std::vector<std::string> warnings;  // e.g. unknown keys
};

ScenarioLoadResult parseScenarioJson(const std::string& jsonText);
ScenarioLoadResult loadScenarioFile(const std::string& path);

// Checks ranges and consistency of an in-memory scenario (the same rules as the loader).
// Returns an empty string when valid.
std::string validateScenario(const Scenario& scenario);

std::string scenarioToJson(const Scenario& scenario);
// Atomic: writes a temporary file and renames it, so a failure leaves any old file intact.
bool saveScenarioFile(const Scenario& scenario, const std::string& path, std::string* error);

}  // namespace mpc

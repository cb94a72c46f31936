#pragma once
// The property the mission fuzz target checks, shared with the regression test that replays its
// findings (tests/core/io/test_fuzz_regressions.cpp, files mission-*). "" when it holds.
#include <algorithm>
#include <string>

#include "core/io/mission.hpp"
#include "core/io/scenario_io.hpp"

namespace mpcfuzz {

// Both readers (Plan JSON and QGC WPL) on the same bytes: a refusal has a one-line error; an
// imported mission is a valid scenario whose JSON loads back, and its reference exported as a
// Plan and as a waypoint file imports again.
inline std::string checkMission(const std::string& text) {
  for (const bool plan : {true, false}) {
    const mpc::MissionParseResult parsed = plan ? mpc::parsePlanJson(text) : mpc::parseWaypointsText(text);
    const char* format = plan ? "plan: " : "waypoints: ";
    if (!parsed.ok) {
      if (parsed.error.empty()) return std::string(format) + "refused without an error";
      if (parsed.error.find('\n') != std::string::npos) return std::string(format) + "error is not one line: " + parsed.error;
      continue;
    }
    const mpc::MissionImport m = mpc::missionToScenario(parsed.mission);
    if (!m.ok) {
      if (m.error.empty() || m.error.find('\n') != std::string::npos) return std::string(format) + "bad refusal: " + m.error;
      continue;
    }
    for (const std::string& w : m.warnings) {
      if (w.find('\n') != std::string::npos) return std::string(format) + "warning is not one line: " + w;
    }
    if (const std::string invalid = mpc::validateScenario(m.scenario); !invalid.empty()) {
      return std::string(format) + "imported an invalid scenario: " + invalid;
    }
    const mpc::ScenarioLoadResult back = mpc::parseScenarioJson(mpc::scenarioToJson(m.scenario));
    if (!back.ok) return std::string(format) + "imported scenario does not load back: " + back.error;
    const std::vector<mpc::Vec3>& path = m.scenario.reference.waypoints;
    for (const bool asPlan : {true, false}) {
      const mpc::MissionExport e = asPlan ? mpc::exportPlan(m.scenario, path, *m.scenario.geoOrigin, 0.05)
                                          : mpc::exportWaypoints(m.scenario, path, *m.scenario.geoOrigin, 0.05);
      if (!e.ok) {
        // Refused rightly when the path never leaves its start by more than the tolerance.
        double reach = 0.0;
        for (const mpc::Vec3& p : path) reach = std::max(reach, (p - path.front()).norm());
        if (reach <= 0.05 && !e.error.empty()) continue;
        return std::string(format) + "export refused: " + e.error;
      }
      const mpc::MissionImport again = mpc::importMissionText(e.text);
      if (!again.ok) {
        // The export starts with a takeoff climb to the first waypoint's altitude (as QGroundControl
        // plans do), a detour of up to sqrt(2) on the first leg: a mission within a factor 2 of the
        // run-length limit may come back over it, and is then refused for its duration, by name.
        const double samples = m.scenario.duration / m.scenario.sampleTime;
        if (samples > 0.5e6 && again.error.find("duration: must be at most") != std::string::npos) continue;
        return std::string(format) + "exported mission does not import: " + again.error;
      }
    }
  }
  return {};
}

}  // namespace mpcfuzz

#pragma once
// Comparison files: the runs an operator kept, each as its label, whether it is shown, and the
// scenario it flew (every setting), as plain JSON ("format": "mpc-planner-comparison",
// "version": 1). The records are not stored: the closed loop is deterministic (a scenario's
// random streams come from its seed), so opening a comparison flies its runs again. Errors name
// the field, e.g. "runs[1].scenario.obstacles[0].radius: must be > 0".
#include <string>
#include <vector>

#include "core/io/scenario.hpp"

namespace mpc {

struct ComparisonRun {
  std::string label;
  bool visible = true;
  Scenario scenario;
};

struct ComparisonLoadResult {
  bool ok = false;
  std::vector<ComparisonRun> runs;
  std::string error;  // one line naming the field and the problem, when !ok
};

// At most this many runs in a file: more than the planner keeps (12), less than a file made to
// exhaust memory or time by flying thousands of runs.
constexpr std::size_t kMaxComparisonRuns = 64;

std::string comparisonToJson(const std::vector<ComparisonRun>& runs);
ComparisonLoadResult parseComparisonJson(const std::string& jsonText);
ComparisonLoadResult loadComparisonFile(const std::string& path);
// Atomic, as the scenario files are.
bool saveComparisonFile(const std::vector<ComparisonRun>& runs, const std::string& path, std::string* error);

}  // namespace mpc

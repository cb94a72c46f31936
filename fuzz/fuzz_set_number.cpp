// libFuzzer target: mpc::setScenarioNumber, the command that applies one setting to a scenario.
// Input: "<path> <value>\n" then optionally a scenario JSON; contract: see mpcfuzz::checkSetNumber.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "scenario_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = mpcfuzz::checkSetNumber(std::string(reinterpret_cast<const char*>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_set_number: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}

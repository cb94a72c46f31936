// libFuzzer target: mpc::parseScenarioJson on arbitrary bytes. Beyond "no crash, no leak, no UB"
// (ASan + UBSan), the loader's contract: see mpcfuzz::checkParse.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "scenario_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = mpcfuzz::checkParse(std::string(reinterpret_cast<const char*>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_parse_scenario: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}

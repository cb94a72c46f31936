// libFuzzer target: the QGroundControl Plan and QGC WPL readers, the import and the export on
// arbitrary bytes. Beyond "no crash, no leak, no UB" (ASan + UBSan): mpcfuzz::checkMission.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "mission_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = mpcfuzz::checkMission(std::string(reinterpret_cast<const char*>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_parse_mission: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}

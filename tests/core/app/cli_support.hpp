#pragma once
// Running mpc-sim as a user does, for the CLI tests: exit code and everything it printed.
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace mpctest {

struct Result {
  int exitCode;
  std::string output;
};

inline Result run(const std::string& arguments) {
  const std::string command = std::string(MPC_SIM_EXE) + " " + arguments + " 2>&1";
  Result r{-1, {}};
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string scenario(const char* name) { return std::string(MPC_SOURCE_DIR) + "/resources/scenarios/" + name; }


}  // namespace mpctest

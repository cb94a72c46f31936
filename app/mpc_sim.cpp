// mpc-sim: runs a scenario headless, writes the run as CSV and prints a summary.
#include <cstdio>
#include <cstring>
#include <string>

#include "core/run_csv.hpp"
#include "core/run_summary.hpp"
#include "core/scenario_io.hpp"
#include "core/simulation.hpp"

namespace {

void printUsage(FILE* to) {
  std::fprintf(to,
               "usage: mpc-sim SCENARIO.json [--out RUN.csv] [--avoidance none|penalty|constraints]\n"
               "               [--duration SECONDS] [--quiet]\n"
               "Runs the closed loop of SCENARIO.json to its end, writes one CSV row per control\n"
               "sample to RUN.csv and prints a summary. Exit 0 on a finished run, 2 on bad input,\n"
               "1 when the output cannot be written.\n");
}

int fail(const std::string& message) {
  std::fprintf(stderr, "mpc-sim: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenarioPath, outPath, avoidance;
  double duration = -1.0;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)name;
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      printUsage(stdout);
      return 0;
    } else if (arg == "--out") {
      const char* v = value("--out");
      if (!v) return fail("--out needs a file name");
      outPath = v;
    } else if (arg == "--avoidance") {
      const char* v = value("--avoidance");
      if (!v) return fail("--avoidance needs one of none, penalty, constraints");
      avoidance = v;
    } else if (arg == "--duration") {
      const char* v = value("--duration");
      char* end = nullptr;
      duration = v ? std::strtod(v, &end) : -1.0;
      if (!v || *end != '\0' || !(duration > 0.0) || duration > 1e6)
        return fail("--duration needs a positive number of seconds");
    } else if (arg == "--quiet") {
      quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      printUsage(stderr);
      return fail("unknown option " + arg);
    } else if (scenarioPath.empty()) {
      scenarioPath = arg;
    } else {
      return fail("more than one scenario given (" + scenarioPath + ", " + arg + ")");
    }
  }
  if (scenarioPath.empty()) {
    printUsage(stderr);
    return 2;
  }

  mpc::ScenarioLoadResult loaded = mpc::loadScenarioFile(scenarioPath);
  if (!loaded.ok) return fail(scenarioPath + ": " + loaded.error);
  for (const std::string& w : loaded.warnings) std::fprintf(stderr, "mpc-sim: warning: %s: %s\n", scenarioPath.c_str(), w.c_str());
  mpc::Scenario scenario = loaded.scenario;
  if (!avoidance.empty() && !mpc::avoidanceModeFromString(avoidance.c_str(), &scenario.avoidance))
    return fail("--avoidance: unknown mode \"" + avoidance + "\" (expected none, penalty or constraints)");
  if (duration > 0.0) scenario.duration = duration;

  mpc::Simulation simulation(scenario);
  simulation.runToEnd();

  if (!outPath.empty()) {
    std::string error;
    if (!mpc::writeRunCsv(simulation.records(), outPath, &error)) {
      std::fprintf(stderr, "mpc-sim: %s\n", error.c_str());
      return 1;
    }
  }
  if (!quiet) {
    const mpc::RunSummary summary = mpc::summarizeRun(scenario, simulation.records(), simulation.wallSeconds());
    std::fputs(mpc::formatSummary(scenario, summary).c_str(), stdout);
    if (!outPath.empty()) std::printf("run written to %s\n", outPath.c_str());
  }
  return 0;
}

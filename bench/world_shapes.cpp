// The mission world's cost (docs/world-shapes.md): the whole closed loop among ten L-shaped
// prisms (bench/scenarios/ten-prisms.json, the "10 prisms >= 500x real time"), with the
// clearances it keeps. Registered from bench_main.cpp.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/io/scenario_io.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

namespace mpc_bench {

void registerWorldShapes() {
  benchmark::RegisterBenchmark("world/ten_prisms", [](benchmark::State& state) {
    const std::string path = std::string(MPC_BENCH_SCENARIOS) + "/ten-prisms.json";
    const mpc::ScenarioLoadResult loaded = mpc::loadScenarioFile(path);
    if (!loaded.ok) {
      state.SkipWithError((path + ": " + loaded.error).c_str());
      return;
    }
    const mpc::Scenario& s = loaded.scenario;
    std::vector<double> factors;
    mpc::RunSummary summary;
    for (auto _ : state) {
      mpc::Simulation sim(s);
      sim.runToEnd();
      state.SetIterationTime(sim.wallSeconds());
      summary = mpc::summarizeRun(s, sim.records(), sim.wallSeconds());
      factors.push_back(sim.records().back().t / sim.wallSeconds());
    }
    std::sort(factors.begin(), factors.end());
    auto& c = state.counters;
    c["real_time_factor"] = factors[factors.size() / 2];
    c["min_clearance_m"] = *std::min_element(summary.minClearancePerObstacle.begin(), summary.minClearancePerObstacle.end());
    c["margin_m"] = s.positionMpc.safetyMargin;
    c["ground_clearance_m"] = summary.minGroundClearance;
    c["collision"] = summary.collision;
    c["arrived"] = summary.arrived;
  })
      ->Iterations(5)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
}

}  // namespace mpc_bench

// The estimator's cost (docs/estimation.md, issue 21's speed targets): the whole paper-scenario
// run flying on the Kalman estimate (ideal and RTK sensors), a 200-run RTK Monte Carlo on all
// cores, and the longest position solve of a GNSS run (collision_risk 0.01, the recovery at work).
// Wall and CPU time both: on a shared machine the wall time is the load's, the CPU time the
// program's. Registered from bench_main.cpp.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <string>
#include <vector>

#include "core/io/scenario.hpp"
#include "core/sim/monte_carlo.hpp"
#include "core/sim/run_batch.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

namespace mpc_bench {
namespace {

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

mpc::Scenario withSensors(mpc::SensorPreset preset) {
  mpc::Scenario s = mpc::paperScenario();
  mpc::applySensorPreset(s.sensors, preset);
  return s;
}

// One whole run per iteration: the real-time factor by wall and by CPU time, and the flight.
void registerPaperRun(const char* name, mpc::SensorPreset preset) {
  benchmark::RegisterBenchmark(name, [preset](benchmark::State& state) {
    const mpc::Scenario s = withSensors(preset);
    std::vector<double> wall, cpu;
    mpc::RunSummary summary;
    double flown = 0.0;
    for (auto _ : state) {
      const double c0 = cpuSeconds();
      mpc::Simulation sim(s);
      sim.runToEnd();
      cpu.push_back(cpuSeconds() - c0);
      wall.push_back(sim.wallSeconds());
      state.SetIterationTime(sim.wallSeconds());
      flown = sim.records().back().t;
      summary = mpc::summarizeRun(s, sim.records(), sim.wallSeconds());
    }
    std::sort(wall.begin(), wall.end());
    std::sort(cpu.begin(), cpu.end());
    auto& c = state.counters;
    c["real_time_factor"] = flown / wall[wall.size() / 2];
    c["cpu_real_time_factor"] = flown / cpu[cpu.size() / 2];
    c["collision"] = summary.collision;
    c["final_error_m"] = summary.finalTrackingError;
    c["position_solve_max_ms"] = summary.positionSolveMaxMs;
  })
      ->Iterations(5)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
}

// 200 seeded RTK realisations on every core, as `mpc-sim --monte-carlo 200` flies them.
void registerRtkMonteCarlo() {
  benchmark::RegisterBenchmark("estimation/rtk_monte_carlo_200", [](benchmark::State& state) {
    const std::vector<mpc::StudyRun> runs = mpc::monteCarloRuns({{{}, withSensors(mpc::SensorPreset::Rtk)}}, 200, 1);
    std::vector<mpc::RunRequest> requests;
    for (const mpc::StudyRun& r : runs) requests.push_back(r.request);
    mpc::MonteCarloStats stats;
    double cpu = 0.0;
    for (auto _ : state) {
      const double c0 = cpuSeconds();
      const std::vector<mpc::FinishedRun> finished = mpc::runBatch(requests, 0, nullptr, false);
      cpu = cpuSeconds() - c0;
      std::vector<mpc::RunSummary> summaries;
      for (const mpc::FinishedRun& f : finished) summaries.push_back(f.summary);
      stats = mpc::monteCarloStats(summaries);
    }
    auto& c = state.counters;
    c["cpu_s"] = cpu;
    c["collisions"] = stats.collision.successes;
    c["final_error_p95_m"] = stats.finalErrorP95;
  })
      ->Iterations(1)
      ->Unit(benchmark::kSecond);
}

// PX4's GNSS figures with collision_risk 0.01, seeds 1-5: the longest position solve of each run
// (the issue asks none over 10 ms), its median over the runs, and the largest.
void registerGnssSolveTime() {
  benchmark::RegisterBenchmark("estimation/gnss_position_solve_max", [](benchmark::State& state) {
    mpc::Scenario s = withSensors(mpc::SensorPreset::Gnss);
    s.positionMpc.collisionRisk = 0.01;
    std::vector<double> longest, p99;
    for (auto _ : state) {
      for (int seed = 1; seed <= 5; ++seed) {
        s.environment.seed = static_cast<std::uint64_t>(seed);
        mpc::Simulation sim(s);
        sim.runToEnd();
        const mpc::RunSummary r = mpc::summarizeRun(s, sim.records(), sim.wallSeconds());
        longest.push_back(r.positionSolveMaxMs);
        p99.push_back(r.positionSolveP99Ms);
      }
    }
    std::sort(longest.begin(), longest.end());
    std::sort(p99.begin(), p99.end());
    auto& c = state.counters;
    c["position_solve_max_ms_median"] = longest[longest.size() / 2];
    c["position_solve_max_ms"] = longest.back();
    c["position_solve_p99_ms_median"] = p99[p99.size() / 2];
  })
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace

void registerEstimation() {
  registerPaperRun("estimation/paper_run/ideal", mpc::SensorPreset::Ideal);
  registerPaperRun("estimation/paper_run/rtk", mpc::SensorPreset::Rtk);
  registerRtkMonteCarlo();
  registerGnssSolveTime();
}

}  // namespace mpc_bench

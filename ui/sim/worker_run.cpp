#include "worker_run.hpp"

#include <algorithm>
#include <exception>
#include <limits>

namespace mpcui {

bool handleCommands(SimulationWorker::Commands cmd, WorkerRun* run) {
  bool reanchor = false;
  try {
    if (cmd.replace) {
      run->sim = std::make_unique<mpc::Simulation>(*cmd.replace);
      run->error.clear();
      run->running = false;
      run->stepsToDo = 0;
      ++run->runId;
    }
    if (run->sim) {
      bool restarted = false;
      if (cmd.scenario) {
        const mpc::ApplyResult applied = run->sim->applyScenario(*cmd.scenario);
        if (applied.outcome == mpc::ApplyResult::Outcome::Refused)
          run->error = "applying an edit: " + applied.error;  // the document validates: a bug if seen
        restarted = applied.outcome == mpc::ApplyResult::Outcome::Restarted;
        if (restarted) ++run->runId;
      }
      reanchor = restarted;
      if (cmd.reset) {
        run->sim->reset();
        run->error.clear();
        ++run->runId;
      }
      if (cmd.toggle) cmd.run = !run->running;
      if (cmd.run) {
        run->running = *cmd.run;
        if (run->running && run->sim->finished()) {
          run->sim->reset();
          ++run->runId;
        }
      }
      run->stepsToDo = std::min(run->stepsToDo + cmd.steps, SimulationWorker::kMaxQueuedSteps);
      if (cmd.run && !*cmd.run && cmd.steps == 0) run->stepsToDo = 0;
      if (cmd.reset || restarted || cmd.replace) run->stepsToDo = 0;
    }
    if (cmd.speed) run->speed = *cmd.speed;
    if (cmd.run || cmd.speed || cmd.reset || cmd.replace) reanchor = true;
  } catch (const std::exception& e) {
    run->error = std::string("applying an edit: ") + e.what();
    run->running = false;
  }
  return reanchor;
}

bool takeStep(WorkerRun* run, Pacer* pacer, Pacer::Clock::time_point now) {
  if (run->stepsToDo > 0) {
    --run->stepsToDo;
    return true;
  }
  return run->running && pacer->stepDue(run->sim->time(), speedFactor(run->speed), now);
}

void publishRun(const WorkerRun& run, double realTimeFactor, bool appended, PublishedRun* out) {
  SimSnapshot& s = out->snapshot;
  if (s.runId != run.runId) {
    out->records.clear();
    out->plans.clear();
    s.collision = false;
    s.minClearance = std::numeric_limits<double>::infinity();
    s.haveRecord = false;
    s.runId = run.runId;
  }
  if (const mpc::Simulation* sim = run.sim.get()) {
    s.time = sim->time();
    s.state = sim->state();
    s.predictedPath = sim->predictedPath();
    s.detected = sim->detected();
    s.finished = sim->finished();
    s.scenario = sim->scenario();
    if (appended && !sim->records().empty()) {
      out->records.push_back(sim->records().back());
      out->plans.push_back(sim->predictedPath());
      s.last = out->records.back();
      s.haveRecord = true;
      s.minClearance = std::min(s.minClearance, s.last.minClearance);
      if (s.last.minClearance < 0.0) s.collision = true;
    }
  }
  s.recordCount = static_cast<int>(out->records.size());
  s.running = run.running;
  s.realTimeFactor = realTimeFactor;
  s.error = run.error;
  ++s.version;
}

}  // namespace mpcui

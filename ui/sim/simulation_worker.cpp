#include "simulation_worker.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>

#include "core/sim/simulation.hpp"
#include "ui/sim/pacer.hpp"
#include "ui/sim/worker_run.hpp"

namespace mpcui {

using Clock = Pacer::Clock;

double speedFactor(SimSpeed speed) {
  switch (speed) {
    case SimSpeed::RealTime: return 1.0;
    case SimSpeed::Double: return 2.0;
    case SimSpeed::Five: return 5.0;
    case SimSpeed::AsFastAsPossible: return 0.0;
  }
  return 1.0;
}

bool SimulationWorker::Commands::any() const {
  return replace || scenario || reset || run || toggle || steps > 0 || speed;
}

SimulationWorker::SimulationWorker(const mpc::Scenario& scenario) : initial_(scenario) {
  published_.snapshot.scenario = scenario;
  thread_ = std::thread([this] { threadMain(); });
}

SimulationWorker::~SimulationWorker() {
  {
    std::lock_guard<std::mutex> lock(commandMutex_);
    quit_ = true;
  }
  commandCv_.notify_all();
  // A step in progress finishes first (the core has no cancellation); that is one period.
  if (thread_.joinable()) thread_.join();
}

template <typename F>
void SimulationWorker::post(F&& edit) {
  {
    std::lock_guard<std::mutex> lock(commandMutex_);
    edit(pending_);
    ++postedSerial_;
  }
  commandCv_.notify_all();
}

void SimulationWorker::start() {
  post([](Commands& c) {
    c.run = true;
    c.toggle = false;
  });
}
void SimulationWorker::toggleRun() {
  post([](Commands& c) {
    if (c.run)
      c.run = !*c.run;
    else
      c.toggle = !c.toggle;
  });
}
void SimulationWorker::pause() {
  post([](Commands& c) {
    c.run = false;
    c.toggle = false;
    c.steps = 0;
  });
}
void SimulationWorker::stepOnce() {
  post([](Commands& c) {
    c.run = false;  // stepping is what you do while paused
    c.toggle = false;
    c.steps = std::min(c.steps + 1, kMaxQueuedSteps);
  });
}
void SimulationWorker::reset() {
  post([](Commands& c) {
    c.reset = true;
    c.steps = 0;
  });
}
void SimulationWorker::setSpeed(SimSpeed speed) { post([speed](Commands& c) { c.speed = speed; }); }
void SimulationWorker::applyScenario(const mpc::Scenario& scenario, const ChangeSet& changes) {
  if (changes.empty()) return;
  post([&scenario, &changes](Commands& c) {
    if (changes.replaced) {
      c = Commands{};  // a new scenario supersedes every edit still waiting for the old one
      c.replace = scenario;
    } else {
      c.scenario = scenario;
    }
  });
}

bool SimulationWorker::snapshotIfNewer(std::uint64_t* version, SimSnapshot* out) const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  if (published_.snapshot.version == *version) return false;
  *out = published_.snapshot;
  *version = published_.snapshot.version;
  return true;
}

SimSnapshot SimulationWorker::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  return published_.snapshot;
}

std::vector<mpc::SampleRecord> SimulationWorker::recordsSince(std::uint64_t runId, size_t from) const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  const std::vector<mpc::SampleRecord>& records = published_.records;
  if (runId != published_.snapshot.runId || from >= records.size()) return {};
  return std::vector<mpc::SampleRecord>(records.begin() + static_cast<std::ptrdiff_t>(from), records.end());
}

std::vector<mpc::Vec3> SimulationWorker::planAt(std::uint64_t runId, size_t index) const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  if (runId != published_.snapshot.runId || index >= published_.plans.size()) return {};
  return published_.plans[index];
}

std::vector<mpc::SampleRecord> SimulationWorker::allRecords() const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  return published_.records;
}

bool SimulationWorker::waitUntilIdle(int timeoutMs) const {
  std::uint64_t target = 0;
  {
    std::lock_guard<std::mutex> lock(commandMutex_);
    target = postedSerial_;
  }
  std::unique_lock<std::mutex> lock(snapshotMutex_);
  return appliedCv_.wait_for(lock, std::chrono::milliseconds(timeoutMs), [&] { return appliedSerial_ >= target; });
}

void SimulationWorker::publish(const WorkerRun& run, double realTimeFactor, bool appended, std::uint64_t appliedSerial) {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  publishRun(run, realTimeFactor, appended, &published_);
  if (appliedSerial > appliedSerial_) appliedSerial_ = appliedSerial;
  appliedCv_.notify_all();
}

bool SimulationWorker::waitForWork(const WorkerRun& run, const Pacer& pacer, Commands* commands, std::uint64_t* serial) {
  std::unique_lock<std::mutex> lock(commandMutex_);
  for (;;) {
    if (quit_) return false;
    if (pending_.any()) break;
    if (run.canStep() && run.stepsToDo > 0) break;
    if (run.canStep() && run.running) {
      const Clock::time_point due = pacer.due(run.sim->time(), speedFactor(run.speed));
      if (Clock::now() >= due) break;
      commandCv_.wait_until(lock, due);
      continue;
    }
    commandCv_.wait(lock);
  }
  *commands = std::move(pending_);
  pending_ = Commands{};
  *serial = postedSerial_;
  return true;
}

void SimulationWorker::threadMain() {
  WorkerRun run;
  try {
    run.sim = std::make_unique<mpc::Simulation>(initial_);
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  Pacer pacer;
  pacer.reanchor(0.0, Clock::now());
  publish(run, pacer.realTimeFactor(), false, 0);

  for (;;) {
    Commands cmd;
    std::uint64_t serial = 0;
    if (!waitForWork(run, pacer, &cmd, &serial)) return;
    if (cmd.any()) {
      if (handleCommands(std::move(cmd), &run)) pacer.reanchor(run.sim ? run.sim->time() : 0.0, Clock::now());
      publish(run, pacer.realTimeFactor(), false, serial);
    }
    if (!run.canStep()) {
      if (run.running) {
        run.running = false;
        publish(run, pacer.realTimeFactor(), false, serial);
      }
      run.stepsToDo = 0;
      continue;
    }
    if (!takeStep(&run, &pacer, Clock::now())) continue;
    try {
      run.sim->step();
    } catch (const std::exception& e) {
      run.error = std::string("simulation step failed: ") + e.what();
      run.running = false;
    }
    pacer.stepped(run.sim->time(), Clock::now());
    if (run.sim->finished()) run.running = false;
    publish(run, pacer.realTimeFactor(), run.error.empty(), serial);
  }
}

}  // namespace mpcui

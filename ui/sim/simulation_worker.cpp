#include "simulation_worker.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <memory>

#include "core/sim/simulation.hpp"

namespace mpcui {

using Clock = std::chrono::steady_clock;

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
  snapshot_.scenario = scenario;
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
  if (snapshot_.version == *version) return false;
  *out = snapshot_;
  *version = snapshot_.version;
  return true;
}

SimSnapshot SimulationWorker::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  return snapshot_;
}

std::vector<mpc::SampleRecord> SimulationWorker::recordsSince(std::uint64_t runId, size_t from) const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  if (runId != snapshot_.runId || from >= records_.size()) return {};
  return std::vector<mpc::SampleRecord>(records_.begin() + static_cast<std::ptrdiff_t>(from), records_.end());
}

std::vector<mpc::Vec3> SimulationWorker::planAt(std::uint64_t runId, size_t index) const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  if (runId != snapshot_.runId || index >= plans_.size()) return {};
  return plans_[index];
}

std::vector<mpc::SampleRecord> SimulationWorker::allRecords() const {
  std::lock_guard<std::mutex> lock(snapshotMutex_);
  return records_;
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

void SimulationWorker::threadMain() {
  std::unique_ptr<mpc::Simulation> sim;
  std::string error;
  try {
    sim = std::make_unique<mpc::Simulation>(initial_);
  } catch (const std::exception& e) {
    error = e.what();
  }

  bool running = false;
  int stepsToDo = 0;
  SimSpeed speed = SimSpeed::RealTime;
  std::uint64_t runId = 1;
  // Pacing: simulated time `anchorSim` was reached at wall time `anchorWall`.
  Clock::time_point anchorWall = Clock::now();
  double anchorSim = 0.0;
  // Real-time factor over a sliding window of about a second.
  Clock::time_point rateWall = Clock::now();
  double rateSim = 0.0, realTimeFactor = 0.0;

  const auto reanchor = [&] {
    anchorWall = Clock::now();
    anchorSim = sim ? sim->time() : 0.0;
    rateWall = anchorWall;
    rateSim = anchorSim;
  };

  // Everything that describes the run; `appended` says whether sim's newest record is new.
  const auto publish = [&](bool appended, std::uint64_t appliedSerial) {
    std::lock_guard<std::mutex> lock(snapshotMutex_);
    SimSnapshot& s = snapshot_;
    if (s.runId != runId) {
      records_.clear();
      plans_.clear();
      s.collision = false;
      s.minClearance = std::numeric_limits<double>::infinity();
      s.haveRecord = false;
      s.runId = runId;
    }
    if (sim) {
      s.time = sim->time();
      s.state = sim->state();
      s.predictedPath = sim->predictedPath();
      s.detected = sim->detected();
      s.finished = sim->finished();
      s.scenario = sim->scenario();
      if (appended && !sim->records().empty()) {
        records_.push_back(sim->records().back());
        plans_.push_back(sim->predictedPath());
        s.last = records_.back();
        s.haveRecord = true;
        s.minClearance = std::min(s.minClearance, s.last.minClearance);
        if (s.last.minClearance < 0.0) s.collision = true;
      }
    }
    s.recordCount = static_cast<int>(records_.size());
    s.running = running;
    s.realTimeFactor = realTimeFactor;
    s.error = error;
    ++s.version;
    if (appliedSerial > appliedSerial_) appliedSerial_ = appliedSerial;
    appliedCv_.notify_all();
  };

  publish(false, 0);

  for (;;) {
    Commands cmd;
    std::uint64_t serial = 0;
    {
      std::unique_lock<std::mutex> lock(commandMutex_);
      for (;;) {
        if (quit_) return;
        if (pending_.any()) break;
        const bool canStep = sim && !sim->finished() && error.empty();
        if (canStep && stepsToDo > 0) break;
        if (canStep && running) {
          const double factor = speedFactor(speed);
          if (factor <= 0.0) break;
          const auto due = anchorWall + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>((sim->time() - anchorSim) / factor));
          if (Clock::now() >= due) break;
          commandCv_.wait_until(lock, due);
          continue;
        }
        commandCv_.wait(lock);
      }
      cmd = std::move(pending_);
      pending_ = Commands{};
      serial = postedSerial_;
    }

    if (cmd.any()) {
      try {
        if (cmd.replace) {
          sim = std::make_unique<mpc::Simulation>(*cmd.replace);
          error.clear();
          running = false;
          stepsToDo = 0;
          ++runId;
        }
        if (sim) {
          bool restarted = false;
          if (cmd.scenario) {
            const mpc::ApplyResult applied = sim->applyScenario(*cmd.scenario);
            if (applied.outcome == mpc::ApplyResult::Outcome::Refused)
              error = "applying an edit: " + applied.error;  // the document validates: a bug if seen
            restarted = applied.outcome == mpc::ApplyResult::Outcome::Restarted;
            if (restarted) ++runId;
          }
          if (cmd.reset) {
            sim->reset();
            error.clear();
            ++runId;
          }
          if (cmd.toggle) cmd.run = !running;
          if (cmd.run) {
            running = *cmd.run;
            if (running && sim->finished()) {
              sim->reset();
              ++runId;
            }
          }
          stepsToDo = std::min(stepsToDo + cmd.steps, kMaxQueuedSteps);
          if (cmd.run && !*cmd.run && cmd.steps == 0) stepsToDo = 0;
          if (cmd.reset || restarted || cmd.replace) stepsToDo = 0;
          if (restarted) reanchor();
        }
        if (cmd.speed) speed = *cmd.speed;
        if (cmd.run || cmd.speed || cmd.reset || cmd.replace) reanchor();
      } catch (const std::exception& e) {
        error = std::string("applying an edit: ") + e.what();
        running = false;
      }
      publish(false, serial);
    }

    if (!sim || !error.empty() || sim->finished()) {
      if (running) {
        running = false;
        publish(false, serial);
      }
      stepsToDo = 0;
      continue;
    }

    bool doStep = false;
    if (stepsToDo > 0) {
      doStep = true;
      --stepsToDo;
    } else if (running) {
      const double factor = speedFactor(speed);
      if (factor <= 0.0) {
        doStep = true;
      } else {
        const auto due = anchorWall + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>((sim->time() - anchorSim) / factor));
        const auto now = Clock::now();
        doStep = now >= due;
        // A solver slower than the chosen speed must not cause a burst to catch up later.
        if (now - due > std::chrono::milliseconds(250)) reanchor();
      }
    }
    if (!doStep) continue;

    try {
      sim->step();
    } catch (const std::exception& e) {
      error = std::string("simulation step failed: ") + e.what();
      running = false;
    }
    const auto now = Clock::now();
    const double wall = std::chrono::duration<double>(now - rateWall).count();
    if (wall >= 1.0) {
      realTimeFactor = (sim->time() - rateSim) / wall;
      rateWall = now;
      rateSim = sim->time();
    }
    if (sim->finished()) running = false;
    publish(error.empty(), serial);
  }
}

}  // namespace mpcui

#pragma once
// The worker thread's two jobs besides waiting, as plain functions of its state: the command
// handler (what a batch of the GUI's commands does to the run) and the publisher (what the GUI
// sees of it). Neither locks nor waits; the worker holds its mutexes around them, and the tests
// call them on their own (tests/ui/test_worker_parts.cpp).
#include <cstdint>
#include <memory>
#include <string>

#include "core/sim/simulation.hpp"
#include "ui/sim/pacer.hpp"
#include "ui/sim/simulation_worker.hpp"

namespace mpcui {

// The run as the worker thread owns it.
struct WorkerRun {
  std::unique_ptr<mpc::Simulation> sim;
  std::string error;  // the core threw, or refused an edit: the run stays paused until a reset
  bool running = false;
  int stepsToDo = 0;
  SimSpeed speed = SimSpeed::RealTime;
  std::uint64_t runId = 1;  // bumps whenever the run starts over
  bool canStep() const { return sim && !sim->finished() && error.empty(); }
};

// Applies one batch of commands (replacement, edit, reset, run state, steps, speed, in that order)
// to `run`. Returns whether the pace must count again from now (a start, a pause, a new speed or a
// run that started over).
bool handleCommands(SimulationWorker::Commands commands, WorkerRun* run);

// Whether the next period is to be flown at `now`: a queued single step, or a running run whose
// period is due at its speed.
bool takeStep(WorkerRun* run, Pacer* pacer, Pacer::Clock::time_point now);

// Brings `out` up to date with `run`; `appended`: the simulation's newest record is new. A new
// run id starts the records, plans and collision flag over.
void publishRun(const WorkerRun& run, double realTimeFactor, bool appended, PublishedRun* out);

}  // namespace mpcui

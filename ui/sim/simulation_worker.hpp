#pragma once
// The closed loop in its own thread. The worker owns the mpc::Simulation; nothing else touches
// it. The GUI talks to it in two bounded ways:
//   - commands: one latest-value slot for the scenario (a newer edit overwrites an older one that
//     has not been applied yet) plus run flags and a capped step counter, all drained between two
//     control periods, so a slider dragged at 1 kHz costs one copy per period;
//   - a published snapshot of plain Eigen data that the GUI copies at the display rate, and the
//     run's records so far (bounded by duration / Ts; cleared on every reset).
// Neither grows with how long the window stays open or how fast the operator edits.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/sim/sample_record.hpp"
#include "core/io/scenario.hpp"
#include "ui/model/change_set.hpp"

namespace mpcui {

enum class SimSpeed { RealTime, Double, Five, AsFastAsPossible };
double speedFactor(SimSpeed speed);  // simulated seconds per wall second; 0 = unpaced

struct SimSnapshot {
  std::uint64_t version = 0;  // bumps on every publish
  std::uint64_t runId = 0;    // bumps on every reset/restart/new scenario: the trail starts over
  double time = 0.0;
  mpc::VehicleState state;
  std::vector<mpc::Vec3> predictedPath;  // position MPC's plan from the last step
  std::vector<bool> detected;            // per obstacle of `scenario`
  bool haveRecord = false;
  mpc::SampleRecord last;                // the newest record, when haveRecord
  int recordCount = 0;
  bool running = false;                  // stepping on its own (not paused)
  bool finished = false;
  bool collision = false;                // some sample of this run had minClearance < 0
  double minClearance = 0.0;             // smallest minClearance of this run (m)
  double realTimeFactor = 0.0;           // measured over the last second of running
  mpc::Scenario scenario;                // the settings the simulation is using right now
  std::string error;                     // the core threw; the run is paused
};

// What the worker thread publishes for the GUI: the snapshot, and the run's records with the plan
// made at each (bounded by duration / Ts; cleared on every new run).
struct PublishedRun {
  SimSnapshot snapshot;
  std::vector<mpc::SampleRecord> records;
  std::vector<std::vector<mpc::Vec3>> plans;
};

class Pacer;
struct WorkerRun;

class SimulationWorker {
 public:
  explicit SimulationWorker(const mpc::Scenario& scenario);
  ~SimulationWorker();
  SimulationWorker(const SimulationWorker&) = delete;
  SimulationWorker& operator=(const SimulationWorker&) = delete;

  // Run control. start() on a finished run resets it first.
  void start();
  void pause();
  // Start if paused, pause if running, decided by the worker's own state (so two quick presses
  // are a start and a pause even before the GUI has seen the first one take effect).
  void toggleRun();
  void stepOnce();
  void reset();
  void setSpeed(SimSpeed speed);

  // The document's scenario after a change (`changes` says what changed), applied between control
  // periods; the latest scenario wins. A replacement (New, Open) starts a fresh Simulation, paused
  // at t = 0, and supersedes every edit still waiting; any other change goes to
  // Simulation::applyScenario, which decides what applies live and what restarts the run.
  void applyScenario(const mpc::Scenario& scenario, const ChangeSet& changes);

  // Copies the snapshot if it is newer than `*version`; returns whether it did.
  bool snapshotIfNewer(std::uint64_t* version, SimSnapshot* out) const;
  SimSnapshot snapshot() const;
  // Records [from, end) of run `runId`; empty if that run is gone.
  std::vector<mpc::SampleRecord> recordsSince(std::uint64_t runId, size_t from) const;
  std::vector<mpc::SampleRecord> allRecords() const;
  // The position MPC's plan made at record `index` of run `runId` (replay); empty if gone.
  std::vector<mpc::Vec3> planAt(std::uint64_t runId, size_t index) const;
  // Blocks (up to timeoutMs) until every command issued before the call has been applied and
  // published. For tests and for exports that must include the latest edit.
  bool waitUntilIdle(int timeoutMs) const;

  // The commands posted since the worker last drained them (worker_run.hpp applies them).
  struct Commands {
    std::optional<mpc::Scenario> replace;
    std::optional<mpc::Scenario> scenario;
    bool reset = false;
    std::optional<bool> run;
    bool toggle = false;  // flip the run state once (two flips cancel)
    int steps = 0;  // capped at kMaxQueuedSteps
    std::optional<SimSpeed> speed;
    bool any() const;
  };
  static constexpr int kMaxQueuedSteps = 100;

 private:
  void threadMain();
  template <typename F>
  void post(F&& edit);
  // Blocks until a command is pending or the run's next period is due; false when quitting.
  bool waitForWork(const WorkerRun& run, const Pacer& pacer, Commands* commands, std::uint64_t* serial);
  void publish(const WorkerRun& run, double realTimeFactor, bool appended, std::uint64_t appliedSerial);

  mutable std::mutex commandMutex_;
  std::condition_variable commandCv_;
  Commands pending_;
  std::uint64_t postedSerial_ = 0;  // commands posted so far
  bool quit_ = false;

  mutable std::mutex snapshotMutex_;
  mutable std::condition_variable appliedCv_;
  PublishedRun published_;
  std::uint64_t appliedSerial_ = 0;  // guarded by snapshotMutex_

  mpc::Scenario initial_;
  std::thread thread_;
};

}  // namespace mpcui

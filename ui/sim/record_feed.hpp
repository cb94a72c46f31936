#pragma once
// The GUI side of the worker's output: the one place that copies snapshots and
// records out of the SimulationWorker. Everything that shows the run (the
// window's view and status, the plots, the replay, the comparison) reads it
// from here, so that they all see the same records of the same run, and the
// worker's lock is taken once per display tick, not once per reader.
#include <QObject>
#include <cstdint>
#include <vector>

#include "core/sim/sample_record.hpp"
#include "ui/sim/simulation_worker.hpp"

class QTimer;

namespace mpcui {

class RecordFeed : public QObject {
  Q_OBJECT

 public:
  explicit RecordFeed(SimulationWorker* worker, QObject* parent = nullptr);

  // Polls every `intervalMs` (the display tick) from now on.
  void start(int intervalMs = 16);
  void stop();
  // Copies the newest snapshot if there is one and the records published up to
  // it (never those after it, so that a trail never runs ahead of its vehicle).
  // Emits restarted() first on a new run, then updated(); ticked() in any case.
  // Returns whether there was a new snapshot.
  bool poll();
  // The next poll emits updated() even when nothing new was published (e.g. to redraw the live state after a replay).
  void republish() { version_ = 0; }

  SimulationWorker* worker() const { return worker_; }
  const SimSnapshot& snapshot() const { return snapshot_; }
  // The current run's records as far as polled.
  const std::vector<mpc::SampleRecord>& records() const { return records_; }
  std::uint64_t runId() const { return snapshot_.runId; }

 signals:
  // A new run (reset, restart, new scenario): records() is empty again.
  void restarted();
  // A new snapshot; `fresh` are the records it appended to records() (possibly none).
  void updated(const SimSnapshot& snapshot, const std::vector<mpc::SampleRecord>& fresh);
  // After every poll, new snapshot or not.
  void ticked();

 private:
  SimulationWorker* worker_;
  QTimer* timer_ = nullptr;
  std::uint64_t version_ = 0;
  bool haveRun_ = false;
  SimSnapshot snapshot_;
  std::vector<mpc::SampleRecord> records_;
};

}  // namespace mpcui

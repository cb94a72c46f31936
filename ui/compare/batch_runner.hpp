#pragma once
// Flies batches of comparison runs (the paper's figures, every avoidance mode) off the GUI
// thread, with the core's runBatch, and hands each finished batch back on the GUI thread.
// Batches asked for while one flies wait their turn; destroying the runner cancels and joins.
#include <atomic>
#include <deque>
#include <thread>
#include <vector>

#include <QObject>

#include "core/sim/run_batch.hpp"

namespace mpcui {

class BatchRunner : public QObject {
  Q_OBJECT

 public:
  explicit BatchRunner(QObject* parent = nullptr);
  ~BatchRunner() override;

  void start(std::vector<mpc::RunRequest> requests);
  bool busy() const { return busy_; }
  // Runs not yet handed back (flying or waiting).
  int pendingRuns() const;

 signals:
  void batchStarted(int runs);
  void batchFinished(const std::vector<mpc::FinishedRun>& runs);

 private:
  void launchNext();
  void join();

  std::deque<std::vector<mpc::RunRequest>> queue_;
  std::vector<mpc::RunRequest> flying_;
  std::thread thread_;
  std::atomic<bool> cancel_{false};
  bool busy_ = false;
};

}  // namespace mpcui

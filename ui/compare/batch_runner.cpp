#include "batch_runner.hpp"

#include <algorithm>

#include <QMetaObject>

namespace mpcui {

BatchRunner::BatchRunner(QObject* parent) : QObject(parent) {}

BatchRunner::~BatchRunner() {
  cancel_ = true;
  join();
}

void BatchRunner::join() {
  if (thread_.joinable()) thread_.join();
}

int BatchRunner::pendingRuns() const {
  size_t n = busy_ ? flying_.size() : 0;
  for (const auto& batch : queue_) n += batch.size();
  return static_cast<int>(n);
}

void BatchRunner::start(std::vector<mpc::RunRequest> requests) {
  if (requests.empty()) return;
  queue_.push_back(std::move(requests));
  if (!busy_) launchNext();
}

void BatchRunner::launchNext() {
  join();
  if (queue_.empty()) {
    busy_ = false;
    return;
  }
  busy_ = true;
  flying_ = std::move(queue_.front());
  queue_.pop_front();
  emit batchStarted(static_cast<int>(flying_.size()));
  // One thread fewer than the cores: the live simulation and the GUI keep theirs.
  const unsigned cores = std::thread::hardware_concurrency();
  const unsigned threads = cores > 1 ? cores - 1 : 1;
  thread_ = std::thread([this, threads] {
    std::vector<mpc::FinishedRun> runs = mpc::runBatch(flying_, threads, &cancel_);
    if (cancel_) return;  // the runner is going away: nobody to hand the runs to
    QMetaObject::invokeMethod(
        this,
        [this, runs = std::move(runs)] {
          join();
          busy_ = false;
          flying_.clear();
          emit batchFinished(runs);
          // A slot may have started the next batch already.
          if (!busy_) launchNext();
        },
        Qt::QueuedConnection);
  });
}

}  // namespace mpcui

#include "record_feed.hpp"

#include <QTimer>
#include <algorithm>

namespace mpcui {

RecordFeed::RecordFeed(SimulationWorker* worker, QObject* parent) : QObject(parent), worker_(worker) {
  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  connect(timer_, &QTimer::timeout, this, &RecordFeed::poll);
}

void RecordFeed::start(int intervalMs) {
  timer_->setInterval(intervalMs);
  timer_->start();
}

void RecordFeed::stop() { timer_->stop(); }

bool RecordFeed::poll() {
  SimSnapshot s;
  if (!worker_->snapshotIfNewer(&version_, &s)) {
    emit ticked();
    return false;
  }
  const bool newRun = !haveRun_ || s.runId != snapshot_.runId;
  haveRun_ = true;
  snapshot_ = std::move(s);
  if (newRun) {
    records_.clear();
    emit restarted();
  }
  std::vector<mpc::SampleRecord> fresh = worker_->recordsSince(snapshot_.runId, records_.size());
  const auto published = static_cast<size_t>(std::max(snapshot_.recordCount, 0));
  const size_t wanted = published > records_.size() ? published - records_.size() : 0;
  if (fresh.size() > wanted) fresh.resize(wanted);
  records_.insert(records_.end(), fresh.begin(), fresh.end());
  emit updated(snapshot_, fresh);
  emit ticked();
  return true;
}

}  // namespace mpcui

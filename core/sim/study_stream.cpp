#include "core/sim/study_stream.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "core/io/output_file.hpp"
#include "core/sim/simulation.hpp"

namespace mpc {

namespace {

// The runs between the oldest not yet taken and the newest started: each worker takes the next
// index only when it is within `window` of the oldest, so finished runs wait in `ready` for at
// most that many and memory does not grow with the study.
struct Stream {
  std::mutex mutex;
  std::condition_variable room;
  std::size_t next = 0, taken = 0, end = 0, window = 0;
  std::map<std::size_t, RunSummary> ready;
  bool taking = false, stopped = false;
  std::string error;

  void stop(const std::string& why) {
    if (!stopped) error = why;
    stopped = true;
    room.notify_all();
  }
};

}  // namespace

bool streamRuns(std::size_t begin, std::size_t end, unsigned threads, const MakeRun& make, const TakeRun& take,
                std::string* error) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(end - begin, 1)));
  Stream s;
  s.next = s.taken = begin;
  s.end = end;
  s.window = 4 * static_cast<std::size_t>(threads);
  auto work = [&] {
    for (;;) {
      std::size_t index;
      {
        std::unique_lock<std::mutex> lock(s.mutex);
        s.room.wait(lock, [&] { return s.stopped || s.next >= s.end || s.next < s.taken + s.window; });
        if (s.stopped || s.next >= s.end) return;
        index = s.next++;
      }
      RunRequest request;
      std::string why;
      if (!make(index, &request, &why)) {
        const std::lock_guard<std::mutex> lock(s.mutex);
        s.stop(why);
        return;
      }
      Simulation simulation(request.scenario);
      simulation.runToEnd();
      RunSummary summary = summarizeRun(request.scenario, simulation.records(), simulation.wallSeconds());
      std::unique_lock<std::mutex> lock(s.mutex);
      s.ready.emplace(index, std::move(summary));
      // One thread at a time hands the finished runs over, in order; the others go on flying.
      if (s.taking) continue;
      s.taking = true;
      while (!s.stopped && !s.ready.empty() && s.ready.begin()->first == s.taken) {
        const RunSummary done = std::move(s.ready.begin()->second);
        s.ready.erase(s.ready.begin());
        lock.unlock();
        const bool ok = take(s.taken, done, &why);
        lock.lock();
        if (!ok) s.stop(why);
        ++s.taken;
        s.room.notify_all();
      }
      s.taking = false;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (s.stopped && error) *error = s.error;
  return !s.stopped;
}

StudyRun monteCarloRun(const StudyPoint& point, std::size_t pointIndex, int realisations, std::uint64_t baseSeed,
                       std::size_t index) {
  StudyRun run;
  run.index = index;
  run.point = pointIndex;
  run.seed = baseSeed + static_cast<std::uint64_t>(index % static_cast<std::size_t>(std::max(realisations, 1)));
  run.request.scenario = point.scenario;
  run.request.scenario.environment.seed = static_cast<double>(run.seed);
  std::string label;
  for (const std::string& v : point.values) label += v + ",";
  run.request.label = label + "seed " + std::to_string(run.seed);
  return run;
}

struct StudyCsvStream::Impl {
  AtomicFile file;
  std::vector<std::string> columns;
  std::size_t studySize, obstacles;
  Impl(const std::string& path, std::vector<std::string> c, std::size_t size, std::size_t o)
      : file(path, FileSync::Durable), columns(std::move(c)), studySize(size), obstacles(o) {}
};

StudyCsvStream::StudyCsvStream(const std::string& path, std::vector<std::string> sweepColumns, std::size_t studySize,
                               std::size_t obstacles)
    : impl_(std::make_unique<Impl>(path, std::move(sweepColumns), studySize, obstacles)) {}

StudyCsvStream::~StudyCsvStream() = default;

bool StudyCsvStream::open(std::string* error) {
  return impl_->file.open(error) && (impl_->file.write(studyCsvHeader(impl_->columns, impl_->obstacles)) || commit(error));
}

bool StudyCsvStream::add(const StudyRow& row, std::string* error) {
  // A failed write is kept by the file and reported here at once: a full disk stops the study.
  return impl_->file.write(studyCsvRow(row, impl_->studySize, impl_->obstacles)) || commit(error);
}

bool StudyCsvStream::commit(std::string* error) { return impl_->file.commit(error); }

}  // namespace mpc

#include "core/sim/run_batch.hpp"

#include <algorithm>
#include <mutex>
#include <thread>

#include "core/sim/simulation.hpp"

namespace mpc {

std::vector<FinishedRun> runBatch(const std::vector<RunRequest>& requests, unsigned threads,
                                  const std::atomic<bool>* cancel, bool keepRecords,
                                  const std::function<void(std::size_t)>& finished,
                                  const RunRecordsCallback& eachRun) {
  std::vector<FinishedRun> runs(requests.size());
  const auto cancelled = [cancel] { return cancel && cancel->load(std::memory_order_relaxed); };
  std::atomic<size_t> next{0};
  std::mutex progressMutex;
  size_t done = 0;
  auto work = [&] {
    for (size_t i = next++; i < requests.size() && !cancelled(); i = next++) {
      Simulation simulation(requests[i].scenario);
      while (!simulation.finished() && !cancelled()) simulation.step();
      if (cancelled()) break;
      runs[i] = FinishedRun{requests[i].label, requests[i].scenario, {},
                            summarizeRun(requests[i].scenario, simulation.records(), simulation.wallSeconds())};
      if (eachRun) eachRun(i, simulation.records());
      if (keepRecords) runs[i].records = simulation.records();
      if (finished) {
        const std::lock_guard<std::mutex> lock(progressMutex);
        finished(++done);
      }
    }
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max<size_t>(requests.size(), 1)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();  // the calling thread is one of the workers
  for (std::thread& t : pool) t.join();
  if (cancelled()) return {};
  return runs;
}

std::vector<RunRequest> paperFigureRuns(int figure, const Scenario& base) {
  if ((figure != 2 && figure != 3) || base.obstacles.size() < 2) return {};
  const AvoidanceMode mode = figure == 2 ? AvoidanceMode::Penalty : AvoidanceMode::Constraints;
  const std::string prefix = "fig. " + std::to_string(figure) + ", " + toString(mode) + ": ";
  std::vector<RunRequest> runs;
  for (size_t count : {size_t{1}, size_t{2}}) {
    RunRequest r{prefix + (count == 1 ? "obstacle 1 only" : "both obstacles"), withPaperSettings(base)};
    r.scenario.avoidance = mode;
    r.scenario.obstacles.resize(count);
    runs.push_back(std::move(r));
  }
  return runs;
}

}  // namespace mpc

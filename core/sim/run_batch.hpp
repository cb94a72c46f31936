#pragma once
// Several independent closed loops of one study (modes, settings, the paper's figures), run to
// the end side by side: what `mpc-sim --compare/--sweep` prints and what the planner overlays.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/sim/run_summary.hpp"
#include "core/sim/sample_record.hpp"
#include "core/io/scenario.hpp"

namespace mpc {

struct RunRequest {
  std::string label;
  Scenario scenario;
};

struct FinishedRun {
  std::string label;
  Scenario scenario;
  std::vector<SampleRecord> records;
  RunSummary summary;
};

// Runs every request to its end on up to `threads` threads (0: one per core), results in the
// order of the requests. When `cancel` turns true the runs stop between two control periods and
// the result is empty: a half-flown run would compare as if it were whole.
// Without `keepRecords` each result keeps its summary only (a Monte Carlo of thousands of runs
// would otherwise hold every sample of every run). `finished`, when set, is called (from the
// worker threads, serialised) with the count of runs finished so far.
// `eachRun`, when set, is handed every finished run's records (with the run's index in
// `requests`) before they are dropped, so a caller can keep a reduced copy (the planner's Monte
// Carlo envelope keeps a decimated path) without holding every sample of every run. It is called
// on the worker thread that flew the run, after the run and outside any solver callback, and
// calls for different runs may overlap: it must be safe to call concurrently for distinct indices.
using RunRecordsCallback = std::function<void(std::size_t index, const std::vector<SampleRecord>& records)>;
std::vector<FinishedRun> runBatch(const std::vector<RunRequest>& requests, unsigned threads = 0,
                                  const std::atomic<bool>* cancel = nullptr, bool keepRecords = true,
                                  const std::function<void(std::size_t)>& finished = {},
                                  const RunRecordsCallback& eachRun = {});

// The runs behind the paper's figure 2 (penalty terms, eq. 22) or figure 3 (state constraints,
// eq. 23): the first obstacle only, then both, on `base` (the paper's scenario: obstacle 0 the
// sphere, obstacle 1 the cylinder) under the paper's literal settings (withPaperSettings). Other figure numbers or a base with fewer than two obstacles
// give no runs.
std::vector<RunRequest> paperFigureRuns(int figure, const Scenario& base);

}  // namespace mpc

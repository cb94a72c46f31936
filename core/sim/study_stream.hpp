#pragma once
// Studies that stream: the runs of a Monte Carlo study or a sweep are built one at a time, flown
// on the cores, and handed over in order as they finish, so that a study's memory is bounded by
// the cores in use (and its statistics by its shard), not by its size. What mpc-sim --monte-carlo
// and --sweep fly; see docs/files-and-faults.md.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/sim/monte_carlo.hpp"
#include "core/sim/sweep.hpp"

namespace mpc {

// Builds run `index` of a study into *request; false with the cause in *error stops the study.
using MakeRun = std::function<bool(std::size_t index, RunRequest* request, std::string* error)>;
// Takes run `index`'s summary, in index order, one call at a time; false (with *error) stops.
using TakeRun = std::function<bool(std::size_t index, const RunSummary& summary, std::string* error)>;

// Flies runs [begin, end) on up to `threads` threads (0: one per core), at most a few per thread
// ahead of the oldest unfinished one, handing each to `take` in order. Returns false with the
// first cause (of make or take) in *error; the runs not yet flown are then not flown.
bool streamRuns(std::size_t begin, std::size_t end, unsigned threads, const MakeRun& make, const TakeRun& take,
                std::string* error);

// Run `index` of a Monte Carlo study of `realisations` per point, as monteCarloRuns builds it.
StudyRun monteCarloRun(const StudyPoint& point, std::size_t pointIndex, int realisations, std::uint64_t baseSeed,
                       std::size_t index);

// The per-run study CSV of writeStudyCsv, written row by row through an AtomicFile: the file
// appears (whole) at commit(), and a study stopped or failed leaves the old file.
class StudyCsvStream {
 public:
  StudyCsvStream(const std::string& path, std::vector<std::string> sweepColumns, std::size_t studySize,
                 std::size_t obstacles);
  ~StudyCsvStream();
  bool open(std::string* error);
  bool add(const StudyRow& row, std::string* error);
  bool commit(std::string* error);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpc

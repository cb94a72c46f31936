#pragma once
// mpc-sim's studies: --monte-carlo (with --sweep and --shard) and a plain --sweep, flown as they
// stream (core/sim/study_stream.hpp): each run's row is written when it finishes, in order, and
// memory is bounded by the shard and the cores, not by the study's size; progress goes to stderr.
#include <cstdint>
#include <string>
#include <vector>

#include "core/sim/monte_carlo.hpp"
#include "core/sim/sweep.hpp"

struct StudyOptions {
  int realisations = 0;               // --monte-carlo N
  bool haveSeed = false;              // --seed S, else the scenario's environment.seed
  std::uint64_t seed = 0;
  int shard = 1, shards = 1;          // --shard K/N
  std::vector<std::string> sweepColumns;
  std::string outPath;
  bool quiet = false;
};

// Exit codes of the studies (and of mpc-sim): 0 all flown, 1 an output not written, 2 bad input,
// 3 a run failed (its state turned non-finite; named on stderr).
constexpr int kExitRunFailed = 3;

// Flies the study (its shard) on all cores, prints its statistics per point and writes the
// per-run CSV with --out. Returns the exit code.
int runMonteCarloStudy(const mpc::Scenario& scenario, const std::vector<mpc::SweepAxis>& axes, const StudyOptions& options);
// The same over already built points (kept for callers that hold them).
int runMonteCarloStudy(const std::vector<mpc::StudyPoint>& points, std::size_t obstacles, const StudyOptions& options);
// A plain --sweep: one summary row per grid point, printed and (with --out) written as they finish.
int runSweepStudy(const mpc::Scenario& scenario, const std::vector<mpc::SweepAxis>& axes, const std::string& outPath,
                  bool quiet);

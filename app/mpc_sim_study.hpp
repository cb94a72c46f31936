#pragma once
// mpc-sim's Monte Carlo studies (--monte-carlo, with --sweep and --shard) and --merge.
#include <cstdint>
#include <string>
#include <vector>

#include "core/sim/monte_carlo.hpp"

struct StudyOptions {
  int realisations = 0;               // --monte-carlo N
  bool haveSeed = false;              // --seed S, else the scenario's environment.seed
  std::uint64_t seed = 0;
  int shard = 1, shards = 1;          // --shard K/N
  std::vector<std::string> sweepColumns;
  std::string outPath;
  bool quiet = false;
};

// Flies the study (its shard) on all cores, prints its statistics per point and writes the
// per-run CSV with --out. Returns the exit code.
int runMonteCarloStudy(const std::vector<mpc::StudyPoint>& points, std::size_t obstacles, const StudyOptions& options);

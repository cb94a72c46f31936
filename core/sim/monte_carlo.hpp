#pragma once
// Monte Carlo studies: N seeded realisations of a scenario's uncertain world (environment.hpp),
// optionally at each point of a sweep, flown by the batch runner; their statistics; and their
// per-run CSV, which can be flown in shards (on several machines) and merged back.
#include <cstdint>
#include <string>
#include <vector>

#include "core/sim/run_batch.hpp"

namespace mpc {

// One point of a study: the scenario (with its sweep values applied) and those values' labels.
struct StudyPoint {
  std::vector<std::string> values;  // one per swept setting, empty without a sweep
  Scenario scenario;
};

// The runs of a study, point by point, `realisations` each: realisation i of every point flies
// with seed baseSeed + i, so the points are compared on the same winds and noise.
struct StudyRun {
  std::size_t index = 0;   // in the whole study, 0-based
  std::size_t point = 0;
  std::uint64_t seed = 0;
  RunRequest request;
};
std::vector<StudyRun> monteCarloRuns(const std::vector<StudyPoint>& points, int realisations, std::uint64_t baseSeed);

// The K-th (1-based) of N contiguous, disjoint slices of `count` runs, as [begin, end). The
// slices cover every run once, whatever N against count.
struct Slice {
  std::size_t begin = 0, end = 0;
};
Slice shardSlice(std::size_t count, int k, int n);
// Parses "K/N" with 1 <= K <= N; on failure names the problem in *error.
bool parseShard(const std::string& text, int* k, int* n, std::string* error);

// 95 % Wilson score interval of a binomial proportion.
struct Proportion {
  int successes = 0, trials = 0;
  double estimate = 0.0, low = 0.0, high = 0.0;
};
Proportion wilsonInterval(int successes, int trials, double z = 1.959963984540054);

struct MonteCarloStats {
  Proportion collision;
  double clearanceP1 = 0.0, clearanceP5 = 0.0, clearanceP50 = 0.0;  // minimum clearance of a run, m
  double finalErrorP50 = 0.0, finalErrorP95 = 0.0;                  // m
  int runsSaturated = 0;              // runs with at least one saturated sample
  long saturatedSamples = 0;
  int runsContractionNotHeld = 0;     // runs in which the contraction was released (not held) at least once
  long contractionNotHeldSamples = 0;
  double maxErrorP99 = 0.0;  // of the runs' largest tracking errors, m
  // The runs' median and 99th-percentile estimation errors: their median and their p99 (m); the
  // runs' median chance margins: their median, and the largest margin (m); the longest position solve.
  double estimationErrorP50 = 0.0, estimationErrorP99 = 0.0;
  double marginP50 = 0.0, marginMax = 0.0;
  double positionSolveMaxMs = 0.0;
};
MonteCarloStats monteCarloStats(const std::vector<RunSummary>& runs);
// A study's statistics gathered run by run (the figures monteCarloStats takes, 48 bytes a run).
class MonteCarloTally {
 public:
  void add(const RunSummary& run);
  MonteCarloStats stats() const;
  std::size_t runs() const { return clearances_.size(); }

 private:
  std::vector<double> clearances_, finalErrors_, maxErrors_, estimation50_, estimation99_, margins_;
  int collisions_ = 0;
  MonteCarloStats counts_;
};

// Nearest-rank percentile (fraction in (0, 1]); 0 for no values.
double nearestRankPercentile(std::vector<double> values, double fraction);
std::string formatMonteCarlo(const MonteCarloStats& stats);

// The per-run CSV: run, runs (the study's size), the swept settings' columns, seed, collision,
// min_clearance, one clearance per obstacle (obs1_clearance, ...), max_error, final_error,
// contraction_violations, pos_failures, att_failures, saturated_samples, est_error_p50,
// est_error_p99, margin (the run's median chance margin). No timings, so a
// seed's row is the same on every machine of a build. Atomic; on failure false with *error.
struct StudyRow {
  std::size_t run = 0;
  std::vector<std::string> values;
  std::uint64_t seed = 0;
  RunSummary summary;
};
bool writeStudyCsv(const std::vector<std::string>& sweepColumns, std::size_t studySize, std::size_t obstacles,
                   const std::vector<StudyRow>& rows, const std::string& path, std::string* error);
// Its header line and one row, each with its line end.
std::string studyCsvHeader(const std::vector<std::string>& sweepColumns, std::size_t obstacles);
std::string studyCsvRow(const StudyRow& row, std::size_t studySize, std::size_t obstacles);

// Joins the CSVs of a study's shards into the file one machine would have written: same header
// in every file, rows ordered by run, each of the study's runs exactly once. Every row is
// checked (its field count against the header, every cell a number, the run index an integer of
// the study, a line end after the last row) and a bad one named by file and line. Files whose
// runs do not interleave (shards do not) are copied through without holding their rows.
bool mergeStudyCsv(const std::vector<std::string>& inputs, const std::string& output, std::string* error);

}  // namespace mpc

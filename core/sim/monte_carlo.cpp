#include "core/sim/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>


#include "core/io/output_file.hpp"

namespace mpc {

std::vector<StudyRun> monteCarloRuns(const std::vector<StudyPoint>& points, int realisations, std::uint64_t baseSeed) {
  std::vector<StudyRun> runs;
  runs.reserve(points.size() * static_cast<std::size_t>(std::max(realisations, 0)));
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (int i = 0; i < realisations; ++i) {
      StudyRun run;
      run.index = runs.size();
      run.point = p;
      run.seed = baseSeed + static_cast<std::uint64_t>(i);
      run.request.scenario = points[p].scenario;
      run.request.scenario.environment.seed = static_cast<double>(run.seed);
      std::string label;
      for (const std::string& v : points[p].values) label += v + ",";
      run.request.label = label + "seed " + std::to_string(run.seed);
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

Slice shardSlice(std::size_t count, int k, int n) {
  const auto at = [&](int j) { return count * static_cast<std::size_t>(j) / static_cast<std::size_t>(n); };
  return Slice{at(k - 1), at(k)};
}

bool parseShard(const std::string& text, int* k, int* n, std::string* error) {
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", k, n, &tail) != 2 || *n < 1 || *k < 1 || *k > *n) {
    *error = "--shard " + text + ": expected K/N with 1 <= K <= N (e.g. 2/4)";
    return false;
  }
  return true;
}

Proportion wilsonInterval(int successes, int trials, double z) {
  Proportion p;
  p.successes = successes;
  p.trials = trials;
  if (trials <= 0) return p;
  const double n = trials, phat = successes / n, z2 = z * z;
  const double centre = (phat + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(phat * (1 - phat) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  p.estimate = phat;
  p.low = std::max(0.0, centre - half);
  p.high = std::min(1.0, centre + half);
  return p;
}

double nearestRankPercentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(fraction * static_cast<double>(values.size()));
  const std::size_t k = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
  return values[k];
}

void MonteCarloTally::add(const RunSummary& r) {
  collisions_ += r.collision ? 1 : 0;
  clearances_.push_back(r.minClearance());
  finalErrors_.push_back(r.finalTrackingError);
  maxErrors_.push_back(r.maxTrackingError);
  estimation50_.push_back(r.estimationErrorP50);
  estimation99_.push_back(r.estimationErrorP99);
  margins_.push_back(r.marginMedian);
  counts_.marginMax = std::max(counts_.marginMax, r.maxMargin);
  counts_.positionSolveMaxMs = std::max(counts_.positionSolveMaxMs, r.positionSolveMaxMs);
  counts_.runsSaturated += r.saturatedSamples > 0 ? 1 : 0;
  counts_.saturatedSamples += r.saturatedSamples;
  counts_.runsContractionNotHeld += r.contractionViolations > 0 ? 1 : 0;
  counts_.contractionNotHeldSamples += r.contractionViolations;
}

MonteCarloStats MonteCarloTally::stats() const {
  MonteCarloStats s = counts_;
  s.collision = wilsonInterval(collisions_, static_cast<int>(clearances_.size()));
  s.clearanceP1 = nearestRankPercentile(clearances_, 0.01);
  s.clearanceP5 = nearestRankPercentile(clearances_, 0.05);
  s.clearanceP50 = nearestRankPercentile(clearances_, 0.50);
  s.finalErrorP50 = nearestRankPercentile(finalErrors_, 0.50);
  s.finalErrorP95 = nearestRankPercentile(finalErrors_, 0.95);
  s.maxErrorP99 = nearestRankPercentile(maxErrors_, 0.99);
  s.estimationErrorP50 = nearestRankPercentile(estimation50_, 0.50);
  s.estimationErrorP99 = nearestRankPercentile(estimation99_, 0.99);
  s.marginP50 = nearestRankPercentile(margins_, 0.50);
  return s;
}

MonteCarloStats monteCarloStats(const std::vector<RunSummary>& runs) {
  MonteCarloTally tally;
  for (const RunSummary& r : runs) tally.add(r);
  return tally.stats();
}

std::string formatMonteCarlo(const MonteCarloStats& s) {
  char text[768];
  std::snprintf(text, sizeof text,
                "runs: %d\n"
                "collision probability: %.1f %% (%d of %d), 95 %% Wilson interval [%.1f %%, %.1f %%]\n"
                "min clearance: p1 %+.4f m, p5 %+.4f m, p50 %+.4f m\n"
                "final error: median %.4f m, p95 %.4f m\n"
                "actuator saturation: %d runs (%ld samples)\n"
                "contraction released (not held): %d runs (%ld samples)\n",
                s.collision.trials, 100 * s.collision.estimate, s.collision.successes, s.collision.trials,
                100 * s.collision.low, 100 * s.collision.high, s.clearanceP1, s.clearanceP5, s.clearanceP50,
                s.finalErrorP50, s.finalErrorP95, s.runsSaturated, s.saturatedSamples, s.runsContractionNotHeld,
                s.contractionNotHeldSamples);
  std::string out = text;
  std::snprintf(text, sizeof text, "max error: p99 %.4f m; longest position solve %.3f ms\n", s.maxErrorP99,
                s.positionSolveMaxMs);
  out += text;
  if (s.estimationErrorP99 > 0.0 || s.marginMax > 0.0) {
    std::snprintf(text, sizeof text,
                  "estimation error: median of the runs' p50 %.4f m, p99 of their p99 %.4f m; chance margin: "
                  "median of the runs' medians %.4f m, max %.4f m\n",
                  s.estimationErrorP50, s.estimationErrorP99, s.marginP50, s.marginMax);
    out += text;
  }
  return out;
}

namespace {

// A study's hours are not lost to a power cut: forced to the disk before it replaces the old file.
bool writeAtomically(const std::string& path, const std::string& text, std::string* error) {
  return writeFileAtomically(path, text, FileSync::Durable, error);
}

std::string number(double value) {
  char cell[32];
  std::snprintf(cell, sizeof cell, "%.6g", value);
  return cell;
}

}  // namespace

std::string studyCsvHeader(const std::vector<std::string>& sweepColumns, std::size_t obstacles) {
  std::string csv = "run,runs";
  for (const std::string& c : sweepColumns) csv += "," + c;
  csv += ",seed,collision,min_clearance";
  for (std::size_t i = 1; i <= obstacles; ++i) csv += ",obs" + std::to_string(i) + "_clearance";
  csv += ",max_error,final_error,contraction_violations,pos_failures,att_failures,saturated_samples,est_error_p50,"
         "est_error_p99,margin\n";
  return csv;
}

std::string studyCsvRow(const StudyRow& row, std::size_t studySize, std::size_t obstacles) {
  const RunSummary& s = row.summary;
  std::string csv = std::to_string(row.run) + "," + std::to_string(studySize);
  for (const std::string& v : row.values) csv += "," + v;
  csv += "," + std::to_string(row.seed) + "," + (s.collision ? "1" : "0") + "," + number(s.minClearance());
  for (std::size_t i = 0; i < obstacles; ++i)
    csv += "," + number(i < s.minClearancePerObstacle.size() ? s.minClearancePerObstacle[i] : NAN);
  csv += "," + number(s.maxTrackingError) + "," + number(s.finalTrackingError) + "," +
         std::to_string(s.contractionViolations) + "," + std::to_string(s.positionFailures) + "," +
         std::to_string(s.attitudeFailures) + "," + std::to_string(s.saturatedSamples) + "," +
         number(s.estimationErrorP50) + "," + number(s.estimationErrorP99) + "," + number(s.marginMedian) + "\n";
  return csv;
}

bool writeStudyCsv(const std::vector<std::string>& sweepColumns, std::size_t studySize, std::size_t obstacles,
                   const std::vector<StudyRow>& rows, const std::string& path, std::string* error) {
  std::string csv = studyCsvHeader(sweepColumns, obstacles);
  for (const StudyRow& row : rows) csv += studyCsvRow(row, studySize, obstacles);
  return writeAtomically(path, csv, error);
}

}  // namespace mpc

#include "core/sim/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <QFile>
#include <QSaveFile>
#include <QString>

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

MonteCarloStats monteCarloStats(const std::vector<RunSummary>& runs) {
  MonteCarloStats s;
  std::vector<double> clearances, finalErrors, maxErrors, estimation50, estimation99, margins;
  int collisions = 0;
  for (const RunSummary& r : runs) {
    maxErrors.push_back(r.maxTrackingError);
    estimation50.push_back(r.estimationErrorP50);
    estimation99.push_back(r.estimationErrorP99);
    margins.push_back(r.marginMedian);
    s.marginMax = std::max(s.marginMax, r.maxMargin);
    s.positionSolveMaxMs = std::max(s.positionSolveMaxMs, r.positionSolveMaxMs);
    collisions += r.collision ? 1 : 0;
    clearances.push_back(r.minClearance());
    finalErrors.push_back(r.finalTrackingError);
    s.runsSaturated += r.saturatedSamples > 0 ? 1 : 0;
    s.saturatedSamples += r.saturatedSamples;
    s.runsContractionNotHeld += r.contractionViolations > 0 ? 1 : 0;
    s.contractionNotHeldSamples += r.contractionViolations;
  }
  s.collision = wilsonInterval(collisions, static_cast<int>(runs.size()));
  s.clearanceP1 = nearestRankPercentile(clearances, 0.01);
  s.clearanceP5 = nearestRankPercentile(clearances, 0.05);
  s.clearanceP50 = nearestRankPercentile(clearances, 0.50);
  s.finalErrorP50 = nearestRankPercentile(finalErrors, 0.50);
  s.finalErrorP95 = nearestRankPercentile(finalErrors, 0.95);
  s.maxErrorP99 = nearestRankPercentile(maxErrors, 0.99);
  s.estimationErrorP50 = nearestRankPercentile(estimation50, 0.50);
  s.estimationErrorP99 = nearestRankPercentile(estimation99, 0.99);
  s.marginP50 = nearestRankPercentile(margins, 0.50);
  return s;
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

bool writeAtomically(const std::string& path, const std::string& text, std::string* error) {
  QSaveFile file(QString::fromStdString(path));
  if (!file.open(QIODevice::WriteOnly) ||
      file.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()) || !file.commit()) {
    if (error) *error = "cannot write \"" + path + "\": " + file.errorString().toStdString();
    return false;
  }
  return true;
}

std::string number(double value) {
  char cell[32];
  std::snprintf(cell, sizeof cell, "%.6g", value);
  return cell;
}

}  // namespace

bool writeStudyCsv(const std::vector<std::string>& sweepColumns, std::size_t studySize, std::size_t obstacles,
                   const std::vector<StudyRow>& rows, const std::string& path, std::string* error) {
  std::string csv = "run,runs";
  for (const std::string& c : sweepColumns) csv += "," + c;
  csv += ",seed,collision,min_clearance";
  for (std::size_t i = 1; i <= obstacles; ++i) csv += ",obs" + std::to_string(i) + "_clearance";
  csv += ",max_error,final_error,contraction_violations,pos_failures,att_failures,saturated_samples,est_error_p50,"
         "est_error_p99,margin\n";
  for (const StudyRow& row : rows) {
    const RunSummary& s = row.summary;
    csv += std::to_string(row.run) + "," + std::to_string(studySize);
    for (const std::string& v : row.values) csv += "," + v;
    csv += "," + std::to_string(row.seed) + "," + (s.collision ? "1" : "0") + "," + number(s.minClearance());
    for (std::size_t i = 0; i < obstacles; ++i)
      csv += "," + number(i < s.minClearancePerObstacle.size() ? s.minClearancePerObstacle[i] : NAN);
    csv += "," + number(s.maxTrackingError) + "," + number(s.finalTrackingError) + "," +
           std::to_string(s.contractionViolations) + "," + std::to_string(s.positionFailures) + "," +
           std::to_string(s.attitudeFailures) + "," + std::to_string(s.saturatedSamples) + "," +
           number(s.estimationErrorP50) + "," + number(s.estimationErrorP99) + "," + number(s.marginMedian) + "\n";
  }
  return writeAtomically(path, csv, error);
}

bool mergeStudyCsv(const std::vector<std::string>& inputs, const std::string& output, std::string* error) {
  const auto fail = [&](const std::string& problem) {
    if (error) *error = problem;
    return false;
  };
  if (inputs.empty()) return fail("--merge needs at least one file");
  std::string header;
  std::map<unsigned long long, std::string> rows;
  unsigned long long studySize = 0;
  for (const std::string& path : inputs) {
    QFile file(QString::fromStdString(path));
    if (!file.open(QIODevice::ReadOnly)) return fail("cannot read \"" + path + "\": " + file.errorString().toStdString());
    int lineNumber = 0;
    while (!file.atEnd()) {
      std::string line = file.readLine().toStdString();
      ++lineNumber;
      while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
      const std::string where = path + ", line " + std::to_string(lineNumber);
      if (lineNumber == 1) {
        if (line.rfind("run,runs,", 0) != 0) return fail(where + ": not a Monte Carlo study file (expected run,runs,...)");
        if (!header.empty() && line != header) return fail(where + ": header differs from \"" + inputs.front() + "\"");
        header = line;
        continue;
      }
      if (line.empty()) continue;
      unsigned long long run = 0, size = 0;
      char comma = 0;
      if (std::sscanf(line.c_str(), "%llu,%llu%c", &run, &size, &comma) != 3 || comma != ',')
        return fail(where + ": expected the run and runs numbers first");
      if (studySize != 0 && size != studySize)
        return fail(where + ": belongs to a study of " + std::to_string(size) + " runs, not " + std::to_string(studySize));
      studySize = size;
      if (run >= size) return fail(where + ": run " + std::to_string(run) + " is beyond the study's " + std::to_string(size));
      if (!rows.emplace(run, line).second) return fail(where + ": run " + std::to_string(run) + " appears twice");
    }
    if (lineNumber == 0) return fail("\"" + path + "\" is empty (expected the header row)");
  }
  if (rows.size() != studySize) {
    unsigned long long missing = 0;
    while (rows.count(missing)) ++missing;
    return fail("the shards hold " + std::to_string(rows.size()) + " of the study's " + std::to_string(studySize) +
                " runs (run " + std::to_string(missing) + " is missing)");
  }
  std::string csv = header + "\n";
  for (const auto& [run, line] : rows) csv += line + "\n";
  return writeAtomically(output, csv, error);
}

}  // namespace mpc

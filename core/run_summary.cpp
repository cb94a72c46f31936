#include "run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <QSaveFile>
#include <QString>

#include "output_file.hpp"

namespace mpc {
namespace {

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(std::ceil(fraction * values.size())) - (fraction > 0 ? 1 : 0));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

bool isFailure(SolveStatus s) { return s == SolveStatus::Infeasible || s == SolveStatus::Fallback; }

}  // namespace

double RunSummary::minClearance() const {
  double c = std::numeric_limits<double>::infinity();
  for (double v : minClearancePerObstacle) c = std::min(c, v);
  return c;
}

RunSummary summarizeRun(const Scenario& scenario, const std::vector<SampleRecord>& records, double wallSeconds) {
  RunSummary s;
  s.samples = static_cast<int>(records.size());
  s.minClearancePerObstacle.assign(scenario.obstacles.size(), std::numeric_limits<double>::infinity());
  std::vector<double> positionTimes, attitudeTimes;
  positionTimes.reserve(records.size());
  attitudeTimes.reserve(records.size());
  for (const SampleRecord& r : records) {
    for (size_t i = 0; i < scenario.obstacles.size(); ++i)
      s.minClearancePerObstacle[i] = std::min(s.minClearancePerObstacle[i], scenario.obstacles[i].signedDistance(r.state.position));
    const double error = (r.state.position - r.referencePosition).norm();
    s.maxTrackingError = std::max(s.maxTrackingError, error);
    s.finalTrackingError = error;
    if (!r.contractionOk()) ++s.contractionViolations;
    if (isFailure(r.positionStatus)) ++s.positionFailures;
    if (isFailure(r.attitudeStatus)) ++s.attitudeFailures;
    positionTimes.push_back(r.positionSolveMs);
    attitudeTimes.push_back(r.attitudeSolveMs);
  }
  for (double c : s.minClearancePerObstacle) s.collision = s.collision || c < 0.0;
  s.positionSolveMedianMs = percentile(positionTimes, 0.5);
  s.positionSolveP99Ms = percentile(positionTimes, 0.99);
  s.attitudeSolveMedianMs = percentile(attitudeTimes, 0.5);
  s.attitudeSolveP99Ms = percentile(attitudeTimes, 0.99);
  const double simulated = records.size() * scenario.sampleTime;
  s.realTimeFactor = wallSeconds > 0.0 ? simulated / wallSeconds : 0.0;
  return s;
}

std::string formatSummary(const Scenario& scenario, const RunSummary& s) {
  std::string out;
  char line[256];
  auto add = [&](const char* text) { out += text; };
  std::snprintf(line, sizeof line, "samples: %d (%.2f s simulated, avoidance %s)\n", s.samples,
                s.samples * scenario.sampleTime, toString(scenario.avoidance));
  add(line);
  std::snprintf(line, sizeof line, "collision: %s\n", s.collision ? "YES" : "no");
  add(line);
  for (size_t i = 0; i < s.minClearancePerObstacle.size(); ++i) {
    std::snprintf(line, sizeof line, "  obstacle %zu (%s): min clearance %+.4f m%s\n", i + 1,
                  toString(scenario.obstacles[i].shape), s.minClearancePerObstacle[i],
                  s.minClearancePerObstacle[i] < 0.0 ? "  (entered)" : "");
    add(line);
  }
  std::snprintf(line, sizeof line, "tracking error: final %.4f m, max %.4f m\n", s.finalTrackingError, s.maxTrackingError);
  add(line);
  std::snprintf(line, sizeof line, "contraction not held: %d of %d samples\n", s.contractionViolations, s.samples);
  add(line);
  std::snprintf(line, sizeof line, "solver failures: position %d, attitude %d\n", s.positionFailures, s.attitudeFailures);
  add(line);
  std::snprintf(line, sizeof line, "solve time: position median %.3f ms, p99 %.3f ms; attitude median %.3f ms, p99 %.3f ms\n",
                s.positionSolveMedianMs, s.positionSolveP99Ms, s.attitudeSolveMedianMs, s.attitudeSolveP99Ms);
  add(line);
  std::snprintf(line, sizeof line, "real-time factor: %.1fx\n", s.realTimeFactor);
  add(line);
  return out;
}

namespace {
std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}
}  // namespace

bool writeSummaryCsv(const std::vector<std::string>& labelColumns, const std::vector<SummaryRow>& rows,
                     const std::string& path, std::string* error) {
  std::string csv;
  for (const std::string& column : labelColumns) csv += csvCell(column) + ",";
  csv += "collision,min_clearance,max_error,final_error,contraction_violations,pos_failures,att_failures,"
         "pos_median_ms,pos_p99_ms,att_median_ms,att_p99_ms,real_time_factor\n";
  for (const SummaryRow& row : rows) {
    for (const std::string& label : row.labels) csv += csvCell(label) + ",";
    const RunSummary& s = row.summary;
    char cells[512];
    std::snprintf(cells, sizeof cells, "%d,%.6g,%.6g,%.6g,%d,%d,%d,%.4g,%.4g,%.4g,%.4g,%.4g\n", s.collision ? 1 : 0,
                  s.minClearance(), s.maxTrackingError, s.finalTrackingError, s.contractionViolations, s.positionFailures,
                  s.attitudeFailures, s.positionSolveMedianMs, s.positionSolveP99Ms, s.attitudeSolveMedianMs,
                  s.attitudeSolveP99Ms, s.realTimeFactor);
    csv += cells;
  }
  QSaveFile file(QString::fromStdString(path));
  file.setDirectWriteFallback(true);  // see writeRunCsv
  if (!file.open(QIODevice::WriteOnly) || file.write(csv.data(), static_cast<qint64>(csv.size())) != static_cast<qint64>(csv.size()) ||
      !file.commit()) {
    if (error) *error = writeFailure(path, file.errorString().toStdString());
    return false;
  }
  return true;
}

}  // namespace mpc

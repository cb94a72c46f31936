#include "core/sim/run_summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>


#include "core/io/avoidance_check.hpp"
#include "core/io/output_file.hpp"

namespace mpc {
namespace {

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(std::ceil(fraction * values.size())) - (fraction > 0 ? 1 : 0));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

bool isFailure(SolveStatus s) { return s == SolveStatus::Infeasible || s == SolveStatus::Fallback; }

// Sample k's period as flown: its record's sub-step path, or for a run read back from a CSV the
// chord to the next sample (the instant alone for the last).
FlownPath periodPath(const std::vector<SampleRecord>& records, size_t k, double Ts, std::array<Vec3, 2>& chord) {
  const SampleRecord& r = records[k];
  if (r.path.size() >= 2) return {r.path.data(), static_cast<int>(r.path.size()), r.t, Ts / static_cast<double>(r.path.size() - 1)};
  chord = {r.state.position, k + 1 < records.size() ? records[k + 1].state.position : r.state.position};
  return {chord.data(), k + 1 < records.size() ? 2 : 1, r.t, Ts};
}

// Each obstacle's least clearance over the period, lowered into `least`, the broad phase skipping
// the obstacles that cannot beat their own best so far.
void lowerClearances(const std::vector<Obstacle>& obstacles, const FlownPath& path, std::vector<double>& least) {
  const double reach = path.reach(), t1 = path.endTime();
  for (size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].lowerBoundNear(path.points[0], reach, path.t0, t1) < least[i])
      least[i] = std::min(least[i], signedDistanceAlong(obstacles[i], path));
}

}  // namespace

double progressAlong(const std::vector<Vec3>& waypoints, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity(), progress = 0.0, start = 0.0;
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const Vec3 a = waypoints[i - 1], d = waypoints[i] - a;
    const double length = d.norm();
    const double along = length > 0.0 ? std::clamp((p - a).dot(d) / length, 0.0, length) : 0.0;
    const Vec3 direction = length > 0.0 ? Vec3(d / length) : Vec3::Zero();
    const double distance = (a + direction * along - p).norm();
    if (distance < best) {
      best = distance;
      progress = start + along;
    }
    start += length;
  }
  return progress;
}

double RunSummary::minClearance() const {
  double c = std::numeric_limits<double>::infinity();
  for (double v : minClearancePerObstacle) c = std::min(c, v);
  return c;
}

std::string nonFiniteProblem(const SampleRecord& r) {
  const char* what = !r.state.position.allFinite()          ? "position"
                     : !r.state.velocity.allFinite()        ? "velocity"
                     : !r.state.attitude.allFinite()        ? "attitude"
                     : !r.state.angularVelocity.allFinite() ? "angular velocity"
                     : !std::isfinite(r.thrust)             ? "thrust"
                     : !r.torque.allFinite()                ? "torque"
                                                            : nullptr;
  if (!what) return {};
  char text[128];
  std::snprintf(text, sizeof text, "the vehicle's %s became non-finite (NaN or infinite) at t = %.6g s", what, r.t);
  return text;
}

RunSummary summarizeRun(const Scenario& scenario, const std::vector<SampleRecord>& records, double wallSeconds) {
  RunSummary s;
  s.samples = static_cast<int>(records.size());
  s.minClearancePerObstacle.assign(scenario.obstacles.size(), std::numeric_limits<double>::infinity());
  s.minClearanceTimes.assign(scenario.obstacles.size(), 0.0);
  std::vector<double> positionTimes, attitudeTimes, estimationErrors, margins;
  estimationErrors.reserve(records.size());
  positionTimes.reserve(records.size());
  attitudeTimes.reserve(records.size());
  const std::vector<Vec3>& waypoints = scenario.reference.waypoints;
  double mostProgress = -std::numeric_limits<double>::infinity();
  std::array<Vec3, 2> chord;
  std::vector<double> before;
  for (size_t k = 0; k < records.size(); ++k) {
    const SampleRecord& r = records[k];
    if (s.failure.empty()) s.failure = nonFiniteProblem(r);
    const double progress = progressAlong(waypoints, r.state.position);
    mostProgress = std::max(mostProgress, progress);
    s.maxBackwardMotion = std::max(s.maxBackwardMotion, mostProgress - progress);
    ++s.releases[static_cast<size_t>(r.contractionRelease)];
    before = s.minClearancePerObstacle;
    lowerClearances(scenario.obstacles, periodPath(records, k, scenario.sampleTime, chord), s.minClearancePerObstacle);
    for (size_t i = 0; i < before.size(); ++i)
      if (s.minClearancePerObstacle[i] < before[i]) s.minClearanceTimes[i] = r.t;
    // The ground and the ceiling on the flown path too (each plant sub-step's end point: a plane
    // is crossed at the sub-step ends when a chord crosses it).
    for (const Vec3& p : r.path.empty() ? std::vector<Vec3>{r.state.position} : r.path) {
      const double altitude = -p.z();
      if (std::isfinite(scenario.environment.ground))
        s.minGroundClearance = std::min(s.minGroundClearance, altitude - scenario.environment.ground);
      if (std::isfinite(scenario.environment.ceiling))
        s.minCeilingClearance = std::min(s.minCeilingClearance, scenario.environment.ceiling - altitude);
    }
    const double error = (r.state.position - r.referencePosition).norm();
    s.maxTrackingError = std::max(s.maxTrackingError, error);
    s.finalTrackingError = error;
    if (!r.contractionOk()) ++s.contractionViolations;
    if (isFailure(r.positionStatus)) ++s.positionFailures;
    if (isFailure(r.attitudeStatus)) ++s.attitudeFailures;
    if (r.thrustSaturated || r.torqueSaturated) ++s.saturatedSamples;
    estimationErrors.push_back((r.estimated.position - r.state.position).norm());
    s.maxMargin = std::max(s.maxMargin, r.margin);
    if (r.margin > 0.0) margins.push_back(r.margin);
    s.positionSolveMaxMs = std::max(s.positionSolveMaxMs, r.positionSolveMs);
    positionTimes.push_back(r.positionSolveMs);
    attitudeTimes.push_back(r.attitudeSolveMs);
  }
  s.releases[0] = 0;
  for (double c : s.minClearancePerObstacle) s.collision = s.collision || c < 0.0;
  s.collision = s.collision || s.minGroundClearance < 0.0;
  if (!records.empty() && !waypoints.empty()) s.finalDistanceToGoal = (records.back().state.position - waypoints.back()).norm();
  s.arrived = s.finalDistanceToGoal <= kArrivalTolerance;
  s.positionSolveMedianMs = percentile(positionTimes, 0.5);
  s.positionSolveP99Ms = percentile(positionTimes, 0.99);
  s.attitudeSolveMedianMs = percentile(attitudeTimes, 0.5);
  s.attitudeSolveP99Ms = percentile(attitudeTimes, 0.99);
  s.estimationErrorP50 = percentile(estimationErrors, 0.5);
  s.estimationErrorP99 = percentile(estimationErrors, 0.99);
  s.marginMedian = percentile(margins, 0.5);
  const double simulated = records.size() * scenario.sampleTime;
  s.realTimeFactor = wallSeconds > 0.0 ? simulated / wallSeconds : 0.0;
  s.warnings = avoidanceWarnings(scenario);
  for (const WaypointBeyondFence& beyond : waypointsBeyondFences(scenario)) {
    double closest = std::numeric_limits<double>::infinity();
    for (const SampleRecord& r : records) closest = std::min(closest, (r.state.position - waypoints[beyond.waypoint]).norm());
    if (closest <= kArrivalTolerance) continue;
    char line[300];
    std::snprintf(line, sizeof line,
                  "reference.waypoints[%zu] (%.3g m %s boundaries[%zu]): the vehicle came no closer than %.2f m, "
                  "held inside the fence",
                  beyond.waypoint, std::abs(beyond.outside), beyond.outside > 0.0 ? "outside" : "inside the margin of",
                  beyond.boundary, closest);
    s.unreached.emplace_back(line);
  }
  if (s.failure.empty()) s.breaches = continuousPathBreaches(scenario, s);
  return s;
}

std::vector<std::string> continuousPathBreaches(const Scenario& scenario, const RunSummary& summary) {
  std::vector<std::string> out;
  // Without constraint mode nothing was promised: the per-obstacle lines say "(entered)".
  const bool constraints = scenario.avoidance == AvoidanceMode::Constraints;
  if (!constraints) return out;
  const double margin = scenario.positionMpc.safetyMargin;
  char text[256];
  for (size_t i = 0; i < summary.minClearancePerObstacle.size() && i < scenario.obstacles.size(); ++i) {
    const double c = summary.minClearancePerObstacle[i];
    const double t = i < summary.minClearanceTimes.size() ? summary.minClearanceTimes[i] : 0.0;
    const char* shape = toString(scenario.obstacles[i].shape);
    if (c < 0.0) {
      std::snprintf(text, sizeof text, "obstacles[%zu] (%s): the flown path entered it by %.1f cm at t = %.1f s, which constraint mode is to keep it out of",
                    i, shape, -100.0 * c, t);
    } else if (c < 0.5 * margin) {
      std::snprintf(text, sizeof text,
                    "obstacles[%zu] (%s): the flown path kept only %.1f cm of the %.1f cm safety margin at t = %.1f s", i,
                    shape, 100.0 * c, 100.0 * margin, t);
    } else {
      continue;
    }
    out.push_back(text);
  }
  return out;
}

std::string formatSummary(const Scenario& scenario, const RunSummary& s) {
  std::string out;
  char line[256];
  auto add = [&](const char* text) { out += text; };
  std::snprintf(line, sizeof line, "samples: %d (%.2f s simulated, avoidance %s)\n", s.samples,
                s.samples * scenario.sampleTime, toString(scenario.avoidance));
  add(line);
  for (const std::string& warning : s.warnings) out += "warning: " + warning + "\n";
  if (!s.failure.empty()) {  // no verdict: "collision: no" after a NaN would be a false safety claim
    out += "FAILED: " + s.failure + "; the run was stopped there and has no collision verdict\n";
    return out;
  }
  std::snprintf(line, sizeof line, "collision: %s\n", s.collision ? "YES" : "no");
  add(line);
  for (const std::string& breach : s.breaches) out += "warning: " + breach + "\n";
  for (size_t i = 0; i < s.minClearancePerObstacle.size(); ++i) {
    std::snprintf(line, sizeof line, "  obstacle %zu (%s): min clearance %+.4f m%s\n", i + 1,
                  toString(scenario.obstacles[i].shape), s.minClearancePerObstacle[i],
                  s.minClearancePerObstacle[i] < 0.0 ? "  (entered)" : "");
    add(line);
  }
  if (std::isfinite(s.minGroundClearance)) {
    std::snprintf(line, sizeof line, "  ground (altitude %.2f m): min clearance %+.4f m%s\n", scenario.environment.ground,
                  s.minGroundClearance, s.minGroundClearance < 0.0 ? "  (below it)" : "");
    add(line);
  }
  if (std::isfinite(s.minCeilingClearance)) {
    std::snprintf(line, sizeof line, "  ceiling (altitude %.2f m): min clearance %+.4f m%s\n", scenario.environment.ceiling,
                  s.minCeilingClearance, s.minCeilingClearance < 0.0 ? "  (above it)" : "");
    add(line);
  }
  std::snprintf(line, sizeof line, "tracking error: final %.4f m, max %.4f m\n", s.finalTrackingError, s.maxTrackingError);
  add(line);
  if (s.estimationErrorP99 > 0.0 || s.maxMargin > 0.0) {  // the ideal world's summary stays as it was
    std::snprintf(line, sizeof line, "estimation error: p50 %.4f m, p99 %.4f m; chance margin: median %.4f m, max %.4f m\n",
                  s.estimationErrorP50, s.estimationErrorP99, s.marginMedian, s.maxMargin);
    add(line);
  }
  std::snprintf(line, sizeof line, "backward motion: max %.4f m\n", s.maxBackwardMotion);
  add(line);
  if (s.arrived) {
    std::snprintf(line, sizeof line, "arrived: yes (%.4f m from the last waypoint)\n", s.finalDistanceToGoal);
  } else {
    std::snprintf(line, sizeof line, "arrived: NO, %.4f m from the last waypoint at the end (more than %.2f m)\n",
                  s.finalDistanceToGoal, kArrivalTolerance);
  }
  add(line);
  for (const std::string& u : s.unreached) out += "not reached: " + u + "\n";
  std::snprintf(line, sizeof line, "contraction not held: %d of %d samples", s.contractionViolations, s.samples);
  add(line);
  if (s.contractionViolations > 0) {
    out += " (";
    for (int i = 1; i < kContractionReleaseCount; ++i) {
      std::snprintf(line, sizeof line, "%s%s %d", i > 1 ? ", " : "", toString(static_cast<ContractionRelease>(i)),
                    s.releases[static_cast<size_t>(i)]);
      add(line);
    }
    out += ")";
  }
  out += "\n";
  std::snprintf(line, sizeof line, "solver failures: position %d, attitude %d\n", s.positionFailures, s.attitudeFailures);
  add(line);
  if (s.saturatedSamples > 0) {
    std::snprintf(line, sizeof line, "actuator saturation: %d of %d samples\n", s.saturatedSamples, s.samples);
    add(line);
  }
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

std::string summaryCsvHeader(const std::vector<std::string>& labelColumns) {
  std::string csv;
  for (const std::string& column : labelColumns) csv += csvCell(column) + ",";
  csv += "collision,min_clearance,max_error,final_error,contraction_violations,pos_failures,att_failures,"
         "pos_median_ms,pos_p99_ms,att_median_ms,att_p99_ms,real_time_factor,arrived,final_distance_to_goal,"
         "max_backward_motion,releases_no_control,releases_obstacle,releases_solver,releases_attitude\n";
  return csv;
}

std::string summaryCsvRow(const SummaryRow& row) {
  std::string csv;
  for (const std::string& label : row.labels) csv += csvCell(label) + ",";
  const RunSummary& s = row.summary;
  char cells[512];
  std::snprintf(cells, sizeof cells, "%d,%.6g,%.6g,%.6g,%d,%d,%d,%.4g,%.4g,%.4g,%.4g,%.4g,%d,%.6g,%.6g,%d,%d,%d,%d\n",
                s.collision ? 1 : 0, s.minClearance(), s.maxTrackingError, s.finalTrackingError, s.contractionViolations,
                s.positionFailures, s.attitudeFailures, s.positionSolveMedianMs, s.positionSolveP99Ms,
                s.attitudeSolveMedianMs, s.attitudeSolveP99Ms, s.realTimeFactor, s.arrived ? 1 : 0,
                s.finalDistanceToGoal, s.maxBackwardMotion, s.releases[1], s.releases[2], s.releases[3], s.releases[4]);
  return csv + cells;
}

bool writeSummaryCsv(const std::vector<std::string>& labelColumns, const std::vector<SummaryRow>& rows,
                     const std::string& path, std::string* error) {
  std::string csv = summaryCsvHeader(labelColumns);
  for (const SummaryRow& row : rows) csv += summaryCsvRow(row);
  return writeFileAtomically(path, csv, FileSync::Durable, error);
}

}  // namespace mpc

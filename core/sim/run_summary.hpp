#pragma once
// The figures an operator reads after a run: collisions, tracking, contraction, solver health, speed.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "core/sim/sample_record.hpp"
#include "core/io/scenario.hpp"

namespace mpc {

struct RunSummary {
  int samples = 0;
  bool collision = false;
  std::vector<double> minClearancePerObstacle;  // m, per scenario obstacle, negative = entered
  double finalTrackingError = 0.0;              // ||xi - xi_d|| at the last sample, m
  double maxTrackingError = 0.0;
  int contractionViolations = 0;                // samples whose contraction did not hold
  // Those samples by reason, indexed by ContractionRelease (index 0, Held, stays 0).
  std::array<int, kContractionReleaseCount> releases{};
  // The largest fall of the vehicle's progress along the polyline (arc length of its nearest
  // point) below the most it had made before: how far it ever moved backwards, m.
  double maxBackwardMotion = 0.0;
  double finalDistanceToGoal = 0.0;             // from the last waypoint at the last sample, m
  bool arrived = true;                          // finalDistanceToGoal <= kArrivalTolerance
  int positionFailures = 0;                     // samples with status Infeasible or Fallback
  int attitudeFailures = 0;
  int saturatedSamples = 0;                     // samples whose thrust or a torque hit its limit
  double positionSolveMedianMs = 0.0, positionSolveP99Ms = 0.0;
  double attitudeSolveMedianMs = 0.0, attitudeSolveP99Ms = 0.0;
  double realTimeFactor = 0.0;                  // simulated seconds per wall-clock second
  double positionSolveMaxMs = 0.0;
  // How far the estimate the controllers flew on was from the truth (position, m, over the
  // samples), and the largest chance margin added to the obstacles (docs/estimation.md).
  double estimationErrorP50 = 0.0, estimationErrorP99 = 0.0;
  double maxMargin = 0.0;
  double marginMedian = 0.0;  // over the samples with a margin (the first ones carry the prior's)
  // What the scenario was warned of before it flew (core/io/avoidance_check.hpp), by name.
  std::vector<std::string> warnings;
  // What constraint mode promised and the flown path did not keep, by name, after it flew
  // (continuousPathBreaches): each obstacle it entered, and each whose margin it used more than half of.
  std::vector<std::string> breaches;
  std::vector<double> minClearanceTimes;  // s, when each obstacle's least clearance was reached
  // The waypoints an inclusion fence kept the vehicle from (constraint mode holds the reference
  // inside the fence), by name, with how far out each is and how near the vehicle came, e.g.
  // "reference.waypoints[3] (18.9 m outside boundaries[0]): the vehicle came no closer than 19.01 m,
  // held inside the fence".
  std::vector<std::string> unreached;
  // Why the run failed, "" when it did not: the state or the controls turned non-finite (NaN or
  // infinite), e.g. "the vehicle's velocity became NaN at t = 3.2 s". A failed run has no
  // collision verdict: its figures after that sample mean nothing.
  std::string failure;
  // Lowest altitude above environment.ground and below environment.ceiling (m); +inf when none.
  double minGroundClearance = std::numeric_limits<double>::infinity();
  double minCeilingClearance = std::numeric_limits<double>::infinity();

  // Over every obstacle; +inf without obstacles.
  double minClearance() const;
};

// What of `record` is not finite ("the vehicle's position became NaN at t = 3.2 s"), "" if all is.
std::string nonFiniteProblem(const SampleRecord& record);

// Arc length along `waypoints` of the point of the polyline nearest to `p`.
double progressAlong(const std::vector<Vec3>& waypoints, const Vec3& p);

RunSummary summarizeRun(const Scenario& scenario, const std::vector<SampleRecord>& records,
                        double wallSeconds);

// In constraint mode, the breaches of a summary's clearances (RunSummary::breaches), e.g.
// "obstacles[1] (cylinder): the flown path entered it by 4.1 cm at t = 12.3 s, which constraint mode
// is to keep it out of"; none in the other modes, which promise nothing.
// Constraint mode's margin covers the attitude lag and the path's bow between the prediction's
// chords (docs/continuous-path.md); a path that used more than half of it is out of what the design
// accounts for, and is named too.
std::vector<std::string> continuousPathBreaches(const Scenario& scenario, const RunSummary& summary);
std::string formatSummary(const Scenario& scenario, const RunSummary& summary);

// A study's summaries as CSV, one row per run: the label columns (a run's name, or the values of
// the swept settings), then collision, min_clearance, max_error, final_error,
// contraction_violations, pos_failures, att_failures, pos_median_ms, pos_p99_ms, att_median_ms,
// att_p99_ms, real_time_factor, arrived, final_distance_to_goal, max_backward_motion,
// releases_no_control, releases_obstacle, releases_solver, releases_attitude. Labels are quoted when they hold a comma, a quote or a line break.
// Atomic (temporary file + rename); on failure false, with the path and the reason in *error.
struct SummaryRow {
  std::vector<std::string> labels;
  RunSummary summary;
};
bool writeSummaryCsv(const std::vector<std::string>& labelColumns, const std::vector<SummaryRow>& rows,
                     const std::string& path, std::string* error);
// Its header line and one row, each with its line end (for a study written as it streams).
std::string summaryCsvHeader(const std::vector<std::string>& labelColumns);
std::string summaryCsvRow(const SummaryRow& row);

}  // namespace mpc

// The scenario file's layout: its objects, lists and the rules that tie settings together, in file
// order; the settings in each object are the table's (settingsOf). The mission additions and the
// uncertain world are in scenario_layout_world.cpp.
#include <string>

#include "core/io/scenario_format.hpp"

namespace mpc {
namespace scenario_format {
namespace {

// A rule after both bounds: each component of the lower at most the upper's.
void bounds(Visitor& v, const char* minKey, const Vec3& lower, const char* maxKey, const Vec3& upper) {
  for (int i = 0; i < 3; ++i) {
    v.require(lower[i] <= upper[i], minKey,
              std::string("must not exceed ") + maxKey + " (component " + std::to_string(i) + ": " +
                  formatNumber(lower[i]) + " > " + formatNumber(upper[i]) + ")");
  }
}

void horizon(Visitor& v, double value, double sampleTime) {
  v.require(value >= sampleTime, "horizon",
            "must be >= sample_time (" + formatNumber(sampleTime) + ") (got " + formatNumber(value) + ")");
  v.require(value / sampleTime <= kMaxHorizonSamples, "horizon",
            "must be at most " + formatNumber(kMaxHorizonSamples) + " samples (got " + formatNumber(value) +
                " s at sample_time " + formatNumber(sampleTime) + ")");
}

void describeObstacle(Visitor& v, Scenario& s, std::size_t i) {
  Obstacle& o = s.obstacles[i];
  // The shape is read first (its record resets the weights to the shape's), then its extent.
  settingsOf(v, s, i, "obstacles[i]", {{"yaw", [&] { describePrismVertices(v, o); }}, {"top", [&] { describeEnds(v, o); }}});
  v.object("penalty", [&] { settingsOf(v, s, i, "obstacles[i].penalty"); });
  v.object("constraint", [&] {
    settingsOf(v, s, i, "obstacles[i].constraint");
    v.require(o.constraintP.maxCoeff() > 0, "P", "needs an entry > 0 (with P = 0 the constraint can never hold)");
  });
}

}  // namespace

void describeScenario(Visitor& v, Scenario& s) {
  v.header();
  describeGeoOrigin(v, s.geoOrigin);
  v.object("vehicle", [&] { settingsOf(v, s, 0, "vehicle"); });
  v.object("reference", [&] {
    std::vector<Vec3>& waypoints = s.reference.waypoints;
    list(v, "waypoints", waypoints, [&](Key key, std::size_t i, Vec3& point) {
      numbers(v, key, point);
      if (i > 0) {
        v.require(point != waypoints[i - 1], key,
                  "repeats waypoints[" + std::to_string(i - 1) + "] (zero-length segment)");
      }
    });
    v.require(waypoints.size() >= 2, "waypoints",
              "need at least 2 waypoints (got " + std::to_string(waypoints.size()) + ")");
    settingsOf(v, s, 0, "reference");
    describeMissionTiming(v, s.reference);
  });
  list(v, "obstacles", s.obstacles,
       [&](Key key, std::size_t i, Obstacle&) { v.object(key, [&] { describeObstacle(v, s, i); }); });
  describeBoundaries(v, s.boundaries);
  settingsOf(v, s, 0, "", {{"duration", [&] {
                              const double duration = runDuration(s);
                              v.require(duration / s.sampleTime <= kMaxRunSamples, "duration",
                                        "must be at most " + formatNumber(kMaxRunSamples) + " samples (got " +
                                            formatNumber(duration) + " s" +
                                            (s.duration == kAutoDuration ? " from \"auto\"" : "") +
                                            " at sample_time " + formatNumber(s.sampleTime) + ")");
                            }}});
  v.object("position_mpc", [&] {
    const PositionMpcParams& p = s.positionMpc;
    settingsOf(v, s, 0, "position_mpc",
               {{"horizon", [&] { horizon(v, p.horizon, s.sampleTime); }},
                {"u_max", [&] { bounds(v, "u_min", p.uMin, "u_max", p.uMax); }}});
  });
  v.object("attitude_mpc", [&] {
    const AttitudeMpcParams& p = s.attitudeMpc;
    settingsOf(v, s, 0, "attitude_mpc",
               {{"horizon", [&] { horizon(v, p.horizon, s.sampleTime); }},
                {"gamma_max", [&] { bounds(v, "gamma_min", p.gammaMin, "gamma_max", p.gammaMax); }}});
  });
  describeUncertainty(v, s);
}

}  // namespace scenario_format
}  // namespace mpc

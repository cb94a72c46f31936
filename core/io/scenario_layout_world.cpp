// The scenario file's layout, continued: the mission additions of a reference (holds, segment
// speeds), the geo origin and boundaries of an imported mission, and the uncertain world
// (environment, sensors, model error).
#include <cmath>
#include <string>

#include "core/io/geodesy.hpp"
#include "core/io/scenario_format.hpp"
#include "core/plant/shapes.hpp"

namespace mpc {
namespace scenario_format {
namespace {

void describeWind(Visitor& v, Scenario& s) {
  settingsOf(v, s, 0, "environment.wind");
  list(v, "gusts", s.environment.wind.gusts, [&](Key key, std::size_t i, Gust&) {
    v.object(key, [&] { settingsOf(v, s, i, "environment.wind.gusts[i]"); });
  });
}

}  // namespace

// The mission additions of a reference: optional; shorter lists mean "no hold" / `speed`.
void describeMissionTiming(Visitor& v, ReferenceSpec& r) {
  const LegalRange holdRange{0, true, kMaxRunSamples, true};
  const LegalRange speedRange{0, false, kMaxReferenceSpeed, true};
  if (v.present("hold_times", !r.holdTimes.empty())) {
    list(v, "hold_times", r.holdTimes, [&](Key key, std::size_t, double& hold) { v.dataNumber(key, hold, holdRange); });
  }
  v.require(r.holdTimes.size() <= r.waypoints.size(), "hold_times",
            "has more entries (" + std::to_string(r.holdTimes.size()) + ") than waypoints (" +
                std::to_string(r.waypoints.size()) + ")");
  if (v.present("segment_speeds", !r.segmentSpeeds.empty())) {
    list(v, "segment_speeds", r.segmentSpeeds,
         [&](Key key, std::size_t, double& speed) { v.dataNumber(key, speed, speedRange); });
  }
  const std::size_t segments = r.waypoints.empty() ? 0 : r.waypoints.size() - 1;
  v.require(r.segmentSpeeds.size() <= segments, "segment_speeds",
            "has more entries (" + std::to_string(r.segmentSpeeds.size()) + ") than segments (" +
                std::to_string(segments) + ")");
}

void describeGeoOrigin(Visitor& v, std::optional<GeoPoint>& origin) {
  if (!v.present("geo_origin", origin.has_value())) return;
  if (!origin) origin = GeoPoint{};
  double values[3] = {origin->latitude, origin->longitude, origin->altitude};
  v.dataNumbers("geo_origin", values, 3, LegalRange{});
  *origin = GeoPoint{values[0], values[1], values[2]};
  const std::string problem = geoPointProblem(*origin);
  v.require(problem.empty(), "geo_origin", problem + " ([latitude deg, longitude deg, altitude m AMSL])");
}

void describeBoundaries(Visitor& v, std::vector<Boundary>& boundaries) {
  if (!v.present("boundaries", !boundaries.empty())) return;
  const LegalRange coordinate{-kMaxCoordinate, true, kMaxCoordinate, true};
  list(v, "boundaries", boundaries, [&](Key key, std::size_t, Boundary& b) {
    v.object(key, [&] {
      list(v, "vertices", b.vertices,
           [&](Key vertex, std::size_t, Eigen::Vector2d& p) { v.dataNumbers(vertex, p.data(), 2, coordinate); });
      v.require(b.vertices.size() >= 3, "vertices",
                "need at least 3 vertices (got " + std::to_string(b.vertices.size()) + ")");
      // A crossing fence has no inside to keep the vehicle in (the planner's corner drag meets this).
      if (b.vertices.size() >= 3) {
        const std::string problem = polygonProblem(b.vertices);
        v.require(problem.empty(), "vertices", problem);
      }
    });
  });
}

void describePrismVertices(Visitor& v, Obstacle& o) {
  if (o.shape != ObstacleShape::Prism) return;
  const LegalRange coordinate{-kMaxCoordinate, true, kMaxCoordinate, true};
  list(v, "vertices", o.vertices,
       [&](Key vertex, std::size_t, Eigen::Vector2d& p) { v.dataNumbers(vertex, p.data(), 2, coordinate); });
  const std::string problem = polygonProblem(o.vertices);
  v.require(problem.empty(), "vertices", problem);
}

void describeEnds(Visitor& v, const Obstacle& o) {
  if (o.shape != ObstacleShape::Cylinder && o.shape != ObstacleShape::Prism) return;
  v.require(o.bottom < o.top, "top", "must be above bottom (" + formatNumber(o.bottom) + " >= " + formatNumber(o.top) + ")");
}

void describeUncertainty(Visitor& v, Scenario& s) {
  v.object("environment", [&] {
    settingsOf(v, s, 0, "environment",
               {{"seed",
                 [&] {
                   v.require(s.environment.seed == std::floor(s.environment.seed), "seed",
                             "must be an integer (got " + formatNumber(s.environment.seed) + ")");
                   v.object("wind", [&] { describeWind(v, s); });
                 }},
                {"ceiling", [&] {
                   v.require(!std::isfinite(s.environment.ceiling) || !std::isfinite(s.environment.ground) ||
                                 s.environment.ground < s.environment.ceiling,
                             "ceiling", "must be above ground (" + formatNumber(s.environment.ground) + " >= " +
                                            formatNumber(s.environment.ceiling) + ")");
                 }}});
  });
  // The preset comes first in the table: a file's figures after it override the preset's own.
  v.object("sensors", [&] {
    settingsOf(v, s, 0, "sensors", {{"fix_delay", [&] {
                 // The estimator buffers a sample per control period of the delay.
                 v.require(s.sensors.fixDelay / s.sampleTime <= kMaxFixDelaySamples, "fix_delay",
                           "must be at most " + formatNumber(kMaxFixDelaySamples) + " samples (got " +
                               formatNumber(s.sensors.fixDelay) + " s at sample_time " + formatNumber(s.sampleTime) + ")");
               }}});
  });
  v.object("model_error", [&] { settingsOf(v, s, 0, "model_error"); });
  // Absent in files saved before the estimator existed: those get the defaults (the Kalman filter).
  v.object("estimator", [&] { settingsOf(v, s, 0, "estimator"); });
}

}  // namespace scenario_format
}  // namespace mpc

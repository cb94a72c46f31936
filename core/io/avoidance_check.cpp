#include "core/io/avoidance_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/plant/shapes.hpp"

namespace mpc {
namespace {

std::string formatMetres(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g m", m);
  return text;
}

// Closest approach of the segment [a, b] to the obstacle's centre (horizontal for a cylinder).
double segmentToCentre(const Obstacle& o, Vec3 a, Vec3 b) {
  if (o.shape == ObstacleShape::Cylinder) a.z() = b.z() = o.center.z();
  const Vec3 d = b - a;
  const double length2 = d.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((o.center - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (a + s * d - o.center).norm();
}

// The highest speed on segment i: its cruise speed, or what the smooth profile reaches from rest
// to rest at its acceleration limit over the segment's length.
double peakSpeed(const ReferenceSpec& r, std::size_t i) {
  const double v = r.segmentSpeed(i);
  if (r.profile == ReferenceProfile::Constant) return v;
  return std::min(v, std::sqrt(r.acceleration * (r.waypoints[i + 1] - r.waypoints[i]).norm()));
}

// A waypoint beyond its own inclusion fence (or within its margin) cannot be reached in constraint
// mode: the reference is held inside the fence (kFenceHoldAllowance) and the vehicle stops there.
// Named before the flight, each waypoint with how far out it is, and each leg between two kept
// waypoints that runs out (a leg across a fence's notch) with how far it reaches.
void fenceWarnings(const Scenario& s, double margin, std::vector<std::string>& warnings) {
  const std::vector<Vec3>& w = s.reference.waypoints;
  const double inset = margin + kFenceHoldAllowance;
  for (const WaypointBeyondFence& beyond : waypointsBeyondFences(s)) {
    char line[400];
    std::snprintf(line, sizeof line,
                  "reference.waypoints[%zu]: %.3g m %s boundaries[%zu]%s: the reference is held %.3g m inside the "
                  "fence and the vehicle will not reach the waypoint",
                  beyond.waypoint, std::abs(beyond.outside), beyond.outside > 0.0 ? "outside" : "inside", beyond.boundary,
                  beyond.outside > 0.0 ? "" : (", within its " + formatMetres(margin) + " margin").c_str(), inset);
    warnings.emplace_back(line);
  }
  for (std::size_t b = 0; b < s.boundaries.size(); ++b) {
    const auto outside = [&](const Vec3& p) { return polygonSignedDistance(s.boundaries[b].vertices, p.head<2>()); };
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
      if (outside(w[i]) > -margin || outside(w[i + 1]) > -margin) continue;  // named above
      const int steps = static_cast<int>(std::ceil((w[i + 1] - w[i]).norm() / 0.5));
      double most = -INFINITY;
      for (int k = 1; k < steps; ++k) most = std::max(most, outside(w[i] + (w[i + 1] - w[i]) * (static_cast<double>(k) / steps)));
      if (most <= -margin) continue;
      char line[400];
      std::snprintf(line, sizeof line,
                    "reference.waypoints[%zu] to [%zu]: runs %.3g m %s boundaries[%zu]: the reference is held %.3g m "
                    "inside the fence there",
                    i, i + 1, std::abs(most), most > 0.0 ? "outside" : "into the margin of", b, inset);
      warnings.emplace_back(line);
    }
  }
}

}  // namespace

double swerveAcceleration(const Scenario& s) {
  const double u = std::min(s.positionMpc.uMax.minCoeff(), (-s.positionMpc.uMin).minCoeff());
  return std::max(0.0, s.positionMpc.k1 * u / s.vehicle.mass);
}

std::vector<std::string> avoidanceWarnings(const Scenario& s) {
  std::vector<std::string> warnings;
  if (s.avoidance == AvoidanceMode::None) return warnings;
  const double margin = s.avoidance == AvoidanceMode::Constraints ? s.positionMpc.safetyMargin : 0.0;
  const double a = swerveAcceleration(s);
  const ReferenceSpec& r = s.reference;
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    const Obstacle& o = s.obstacles[k];
    if (o.moves()) continue;  // where a moving obstacle meets the path depends on the flight
    double worstNeed = 0.0, worstSpeed = 0.0, worstSwerve = 0.0, worstTime = 0.0;
    for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
      const double swerve = o.radius + margin - segmentToCentre(o, r.waypoints[i], r.waypoints[i + 1]);
      if (swerve <= 0.0) continue;
      const double v = peakSpeed(r, i);
      const double time = a > 0.0 ? std::sqrt(2.0 * swerve / a) : INFINITY;
      const double need = v * (time + s.sampleTime);
      if (need > worstNeed) worstNeed = need, worstSpeed = v, worstSwerve = swerve, worstTime = time;
    }
    if (worstNeed <= 0.0) continue;
    const bool range = std::isfinite(s.detectionRange) && worstNeed > s.detectionRange;
    const bool horizon = worstTime + s.sampleTime > s.positionMpc.horizon;
    if (!range && !horizon) continue;
    char limit[64];
    if (range) std::snprintf(limit, sizeof limit, "detection_range %.3g m", s.detectionRange);
    else std::snprintf(limit, sizeof limit, "position_mpc.horizon %.3g s", s.positionMpc.horizon);
    char line[400];
    std::snprintf(line, sizeof line,
                  "obstacles[%zu]: too fast to avoid: at %.3g m/s the reference runs %.3g m into it; swerving that far "
                  "with k1|u|/m <= %.3g m/s^2 takes %.3g s and %.3g m, more than %s",
                  k, worstSpeed, worstSwerve, a, worstTime + s.sampleTime, worstNeed, limit);
    warnings.emplace_back(line);
  }
  if (s.avoidance == AvoidanceMode::Constraints) fenceWarnings(s, margin, warnings);
  return warnings;
}

std::vector<WaypointBeyondFence> waypointsBeyondFences(const Scenario& s) {
  std::vector<WaypointBeyondFence> out;
  if (s.avoidance != AvoidanceMode::Constraints) return out;
  const std::vector<Vec3>& w = s.reference.waypoints;
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t b = 0; b < s.boundaries.size(); ++b)
      if (const double d = polygonSignedDistance(s.boundaries[b].vertices, w[i].head<2>()); d > -s.positionMpc.safetyMargin)
        out.push_back({i, b, d});
  return out;
}

}  // namespace mpc

#pragma once
// The reference trajectory: a polyline of waypoints flown at constant speed, then held at the end.
// An imported mission may also hold at a waypoint (loiter, waypoint hold time) and change the
// speed from one segment on (DO_CHANGE_SPEED).
#include <vector>

#include "so3.hpp"

namespace mpc {

struct ReferenceSample {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();  // zero on each segment; corners are velocity jumps
  double yaw = 0.0;
};

struct ReferenceSpec {
  std::vector<Vec3> waypoints{Vec3(0, 0, 2), Vec3(8, 8, 2)};
  double speed = 0.5;  // m/s
  double yaw = 0.0;    // rad, psi_d
  // Seconds spent at rest at waypoint i before leaving it; missing entries are 0 (so a waypoint
  // appended in the planner has no hold). A hold at the last waypoint changes nothing.
  std::vector<double> holdTimes;
  // Speed (m/s) of segment i, from waypoint i to i + 1; missing entries are `speed`.
  std::vector<double> segmentSpeeds;

  double holdTime(size_t i) const { return i < holdTimes.size() ? holdTimes[i] : 0.0; }
  double segmentSpeed(size_t i) const { return i < segmentSpeeds.size() ? segmentSpeeds[i] : speed; }
};

// Waypoint edits that keep each hold with its waypoint and each segment's speed with its segment
// (a split segment keeps its speed on both halves; merged segments keep the first one's).
void insertWaypoint(ReferenceSpec& spec, std::size_t index, const Vec3& point);
void removeWaypoint(ReferenceSpec& spec, std::size_t index);

class PolylineReference {
 public:
  PolylineReference() : PolylineReference(ReferenceSpec{}) {}
  explicit PolylineReference(const ReferenceSpec& spec);

  ReferenceSample at(double t) const;
  // Time at which the last waypoint is reached.
  double travelTime() const { return cumulativeTime_.empty() ? 0.0 : cumulativeTime_.back(); }
  const ReferenceSpec& spec() const { return spec_; }

 private:
  ReferenceSpec spec_;
  std::vector<double> cumulativeTime_;  // arrival time at each waypoint
  std::vector<double> departureTime_;   // arrival plus its hold
};

}  // namespace mpc

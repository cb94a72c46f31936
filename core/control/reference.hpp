#pragma once
// The reference trajectory: a polyline of waypoints, flown under one of two speed profiles, then
// held at the last waypoint. An imported mission may also hold at a waypoint (loiter, waypoint
// hold time) and change the speed from one segment on (DO_CHANGE_SPEED).
#include <vector>

#include "core/plant/choice_names.hpp"
#include "core/plant/so3.hpp"

namespace mpc {

struct ReferenceSample {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();  // exact; zero everywhere for the constant profile
  double yaw = 0.0;
};

// How the reference moves along its polyline.
//  Smooth:   every segment is flown rest to rest: the speed rises from 0 to the cruise speed and
//            falls back to 0 at the segment's end along a cycloidal ramp, whose acceleration
//            rises and falls continuously (from 0 to `acceleration` and back) so that the
//            acceleration never exceeds the limit and the jerk stays below pi a^2 / (2 v). A
//            segment too short to reach `speed` is flown at the speed it can reach.
//  Constant: the paper's reading: `speed` from t = 0, velocity steps at every corner and at the end.
enum class ReferenceProfile { Smooth, Constant };
inline constexpr ChoiceNames<ReferenceProfile, 2> kReferenceProfileNames{"reference profile", {{{ReferenceProfile::Smooth, "smooth"}, {ReferenceProfile::Constant, "constant"}}}};
inline const char* toString(ReferenceProfile value) { return kReferenceProfileNames.name(value); }

// Where the vehicle starts: hovering at rest at the first waypoint, or on the reference moving at
// its initial velocity. Auto: at rest for the smooth profile (whose velocity starts at 0), moving
// for the constant one (the paper's figures start on the reference line).
enum class StartState { Auto, Rest, Moving };
inline constexpr ChoiceNames<StartState, 3> kStartStateNames{"start state", {{{StartState::Auto, "auto"}, {StartState::Rest, "rest"}, {StartState::Moving, "moving"}}}};
inline const char* toString(StartState value) { return kStartStateNames.name(value); }

// The fastest a reference may ask for (m/s): the speed, every segment's and every imported one, so
// that a mission that imports also saves, loads and exports again.
constexpr double kMaxReferenceSpeed = 100.0;

struct ReferenceSpec {
  std::vector<Vec3> waypoints{Vec3(0, 0, 2), Vec3(8, 8, 2)};
  double speed = 0.5;  // m/s, the cruise speed
  double yaw = 0.0;    // rad, psi_d
  ReferenceProfile profile = ReferenceProfile::Smooth;
  double acceleration = 0.5;  // m/s^2, the smooth profile's limit
  StartState start = StartState::Auto;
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
  // The reference as its waypoints give it, without the fence hold below (where the vehicle starts).
  ReferenceSample unfenced(double t) const;
  // Keeps the reference `inset` metres inside each fence (polygons, x, y): a sample beyond is moved
  // to the nearest point that far inside, its velocity and acceleration along the fence (their
  // components across it dropped). In constraint mode a waypoint beyond its own fence would
  // otherwise press the vehicle against the fence for as long as it lasts (docs/world-shapes.md).
  void holdInside(std::vector<std::vector<Eigen::Vector2d>> fences, double inset);
  // Whether the sample at time t was held inside a fence (it lies beyond one less the inset).
  bool held(double t) const;
  // Time at which the last waypoint is reached (the arrival time): from then on the reference rests.
  double travelTime() const { return startTime_.empty() ? 0.0 : startTime_.back(); }
  // Length of the polyline, m.
  double length() const { return length_; }
  // Whether the vehicle starts moving at at(0).velocity (else at rest).
  bool startsMoving() const;
  const ReferenceSpec& spec() const { return spec_; }

 private:
  ReferenceSpec spec_;
  std::vector<double> startTime_;      // time at which each waypoint is reached
  std::vector<double> departureTime_;  // that plus its hold
  std::vector<double> cruise_;         // per segment: its cruise speed
  double length_ = 0.0;
  std::vector<std::vector<Eigen::Vector2d>> fences_;
  double inset_ = 0.0;
};

}  // namespace mpc

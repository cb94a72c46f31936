#pragma once
// The reference trajectory: a polyline of waypoints flown at constant speed, then held at the end.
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
};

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
};

}  // namespace mpc

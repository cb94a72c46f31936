#include "reference.hpp"

#include <algorithm>

namespace mpc {

PolylineReference::PolylineReference(const ReferenceSpec& spec) : spec_(spec) {
  cumulativeTime_.reserve(spec_.waypoints.size());
  departureTime_.reserve(spec_.waypoints.size());
  double t = 0.0;
  for (size_t i = 0; i < spec_.waypoints.size(); ++i) {
    if (i > 0) t = departureTime_.back() + (spec_.waypoints[i] - spec_.waypoints[i - 1]).norm() / spec_.segmentSpeed(i - 1);
    cumulativeTime_.push_back(t);
    departureTime_.push_back(t + spec_.holdTime(i));
  }
}

void insertWaypoint(ReferenceSpec& spec, std::size_t index, const Vec3& point) {
  index = std::min(index, spec.waypoints.size());
  spec.waypoints.insert(spec.waypoints.begin() + static_cast<std::ptrdiff_t>(index), point);
  if (index < spec.holdTimes.size()) spec.holdTimes.insert(spec.holdTimes.begin() + static_cast<std::ptrdiff_t>(index), 0.0);
  auto& speeds = spec.segmentSpeeds;
  const std::size_t split = index > 0 ? index - 1 : 0;  // the segment the new point cuts (or the new first one)
  if (split < speeds.size()) speeds.insert(speeds.begin() + static_cast<std::ptrdiff_t>(split), speeds[split]);
}

void removeWaypoint(ReferenceSpec& spec, std::size_t index) {
  if (index >= spec.waypoints.size()) return;
  spec.waypoints.erase(spec.waypoints.begin() + static_cast<std::ptrdiff_t>(index));
  if (index < spec.holdTimes.size()) spec.holdTimes.erase(spec.holdTimes.begin() + static_cast<std::ptrdiff_t>(index));
  auto& speeds = spec.segmentSpeeds;
  const std::size_t gone = std::min(index, spec.waypoints.empty() ? 0 : spec.waypoints.size() - 1);
  if (gone < speeds.size()) speeds.erase(speeds.begin() + static_cast<std::ptrdiff_t>(gone));
}

ReferenceSample PolylineReference::at(double t) const {
  ReferenceSample r;
  r.yaw = spec_.yaw;
  const auto& w = spec_.waypoints;
  if (w.empty()) return r;
  if (w.size() == 1 || t <= 0.0) {
    r.position = w.front();
    if (w.size() > 1 && t == 0.0 && spec_.holdTime(0) <= 0.0) r.velocity = (w[1] - w[0]).normalized() * spec_.segmentSpeed(0);
    return r;
  }
  if (t >= cumulativeTime_.back()) {
    r.position = w.back();  // hold the last waypoint, at rest
    return r;
  }
  // Waypoint i is reached at cumulativeTime_[i], held until departureTime_[i], and segment i
  // spans [departureTime_[i], cumulativeTime_[i+1]).
  const size_t i = static_cast<size_t>(
      std::upper_bound(cumulativeTime_.begin(), cumulativeTime_.end(), t) - cumulativeTime_.begin() - 1);
  if (t < departureTime_[i]) {
    r.position = w[i];
    return r;
  }
  const Vec3 direction = (w[i + 1] - w[i]).normalized();
  r.velocity = direction * spec_.segmentSpeed(i);
  r.position = w[i] + r.velocity * (t - departureTime_[i]);
  return r;
}

}  // namespace mpc

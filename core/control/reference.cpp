#include "core/control/reference.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/plant/shapes.hpp"

namespace mpc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Along-segment motion of the smooth profile: distance, speed and acceleration at local time tau
// on a segment of length L flown rest to rest at cruise speed V, whose ramps last Ta = 2 V / a.
// On the ramp v = V (tau/Ta - sin(2 pi tau/Ta) / (2 pi)), so a = (V/Ta)(1 - cos(2 pi tau/Ta)),
// between 0 and 2 V / Ta = a; the ramp covers V Ta / 2. The braking ramp mirrors it.
struct AlongTrack {
  double s, v, a;
};

AlongTrack ramp(double tau, double V, double Ta) {
  const double phase = 2.0 * kPi * tau / Ta;
  return {V * (tau * tau / (2.0 * Ta) + Ta / (4.0 * kPi * kPi) * (std::cos(phase) - 1.0)),
          V * (tau / Ta - std::sin(phase) / (2.0 * kPi)), V / Ta * (1.0 - std::cos(phase))};
}

AlongTrack smoothSegment(double tau, double L, double V, double Ta, double total) {
  if (tau < Ta) return ramp(tau, V, Ta);
  if (tau > total - Ta) {
    const AlongTrack r = ramp(total - tau, V, Ta);
    return {L - r.s, r.v, -r.a};
  }
  return {0.5 * V * Ta + V * (tau - Ta), V, 0.0};
}

}  // namespace

PolylineReference::PolylineReference(const ReferenceSpec& spec) : spec_(spec) {
  const auto& w = spec_.waypoints;
  startTime_.reserve(w.size());
  departureTime_.reserve(w.size());
  const bool smooth = spec_.profile == ReferenceProfile::Smooth && spec_.acceleration > 0.0;
  double t = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    if (i > 0) {
      const double L = (w[i] - w[i - 1]).norm();
      const double speed = spec_.segmentSpeed(i - 1);
      length_ += L;
      t = departureTime_.back();
      if (smooth) {
        // Rest to rest: ramps of V Ta / 2 each; a segment shorter than V Ta gets V = sqrt(L a / 2).
        const double V = std::min(speed, std::sqrt(0.5 * L * spec_.acceleration));
        cruise_.push_back(V);
        t += V > 0.0 ? L / V + 2.0 * V / spec_.acceleration : 0.0;
      } else {
        cruise_.push_back(speed);
        t += L / speed;
      }
    }
    startTime_.push_back(t);
    departureTime_.push_back(t + spec_.holdTime(i));
  }
}

bool PolylineReference::startsMoving() const {
  if (spec_.start == StartState::Auto) return spec_.profile == ReferenceProfile::Constant && spec_.holdTime(0) <= 0.0;
  return spec_.start == StartState::Moving && spec_.holdTime(0) <= 0.0;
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

ReferenceSample PolylineReference::unfenced(double t) const {
  ReferenceSample r;
  r.yaw = spec_.yaw;
  const auto& w = spec_.waypoints;
  if (w.empty()) return r;
  const bool smooth = spec_.profile == ReferenceProfile::Smooth && spec_.acceleration > 0.0;
  if (w.size() == 1 || t <= 0.0) {
    r.position = w.front();
    if (!smooth && w.size() > 1 && t == 0.0 && spec_.holdTime(0) <= 0.0)
      r.velocity = (w[1] - w[0]).normalized() * spec_.segmentSpeed(0);
    return r;
  }
  if (t >= startTime_.back()) {
    r.position = w.back();  // hold the last waypoint, at rest
    return r;
  }
  // Waypoint i is reached at startTime_[i], held until departureTime_[i], and segment i spans
  // [departureTime_[i], startTime_[i+1]); a zero-length one spans no time.
  const size_t i = static_cast<size_t>(std::upper_bound(startTime_.begin(), startTime_.end(), t) - startTime_.begin() - 1);
  if (t < departureTime_[i]) {
    r.position = w[i];
    return r;
  }
  const Vec3 delta = w[i + 1] - w[i];
  const double L = delta.norm();
  const Vec3 direction = delta / L;
  const double tau = t - departureTime_[i];
  if (!smooth) {
    r.velocity = direction * cruise_[i];
    r.position = w[i] + r.velocity * tau;
    return r;
  }
  const double V = cruise_[i];
  const AlongTrack m = smoothSegment(tau, L, V, 2.0 * V / spec_.acceleration, startTime_[i + 1] - departureTime_[i]);
  r.position = w[i] + direction * m.s;
  r.velocity = direction * m.v;
  r.acceleration = direction * m.a;
  return r;
}

void PolylineReference::holdInside(std::vector<std::vector<Eigen::Vector2d>> fences, double inset) {
  fences_ = std::move(fences);
  inset_ = std::max(0.0, inset);
}

bool PolylineReference::held(double t) const {
  const Eigen::Vector2d p = unfenced(t).position.head<2>();
  for (const auto& fence : fences_)
    if (polygonSignedDistance(fence, p) > -inset_ + 1e-9) return true;
  return false;
}

ReferenceSample PolylineReference::at(double t) const {
  ReferenceSample r = unfenced(t);
  for (const auto& fence : fences_) {
    Eigen::Vector2d p = r.position.head<2>(), n;
    double d = polygonSignedDistance(fence, p, &n);
    if (d <= -inset_) continue;
    // Down the signed distance's gradient: one step is exact beside an edge, a few reach the
    // inset's corner near a corner of the fence.
    for (int k = 0; k < 8 && d > -inset_ + 1e-9; ++k) {
      p -= (d + inset_) * n;
      d = polygonSignedDistance(fence, p, &n);
    }
    r.position.head<2>() = p;
    r.velocity.head<2>() -= r.velocity.head<2>().dot(n) * n;
    r.acceleration.head<2>() -= r.acceleration.head<2>().dot(n) * n;
  }
  return r;
}

}  // namespace mpc

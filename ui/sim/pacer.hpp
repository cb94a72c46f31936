#pragma once
// The worker's pace: when the next control period is due at a chosen speed, and the real-time
// factor actually reached. The clock is an argument, so that it is tested without threads or
// sleeping (tests/ui/test_worker_parts.cpp).
#include <chrono>

namespace mpcui {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  // A step due this much late re-anchors instead: a solver slower than the chosen speed must not
  // cause a burst to catch up later.
  static constexpr std::chrono::milliseconds kMaxLag{250};

  // From now on the pace counts from simulated time `simTime` reached at `now`; the real-time
  // factor's window starts there too.
  void reanchor(double simTime, Clock::time_point now);
  // When the period that starts at `simTime` is due at `factor` simulated seconds per wall second;
  // factor <= 0 (as fast as possible): at once.
  Clock::time_point due(double simTime, double factor) const;
  // Whether that period is due at `now`; re-anchors when it is more than kMaxLag late.
  bool stepDue(double simTime, double factor, Clock::time_point now);
  // After each step: the real-time factor over windows of about a second.
  void stepped(double simTime, Clock::time_point now);
  double realTimeFactor() const { return realTimeFactor_; }

 private:
  Clock::time_point anchorWall_ = Clock::now();
  double anchorSim_ = 0.0;
  Clock::time_point rateWall_ = anchorWall_;
  double rateSim_ = 0.0;
  double realTimeFactor_ = 0.0;
};

}  // namespace mpcui

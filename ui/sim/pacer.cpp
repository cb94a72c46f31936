#include "pacer.hpp"

namespace mpcui {

void Pacer::reanchor(double simTime, Clock::time_point now) {
  anchorWall_ = now;
  anchorSim_ = simTime;
  rateWall_ = now;
  rateSim_ = simTime;
}

Pacer::Clock::time_point Pacer::due(double simTime, double factor) const {
  if (factor <= 0.0) return Clock::time_point::min();
  return anchorWall_ +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((simTime - anchorSim_) / factor));
}

bool Pacer::stepDue(double simTime, double factor, Clock::time_point now) {
  if (factor <= 0.0) return true;
  const Clock::time_point at = due(simTime, factor);
  if (now - at > kMaxLag) reanchor(simTime, now);
  return now >= at;
}

void Pacer::stepped(double simTime, Clock::time_point now) {
  const double wall = std::chrono::duration<double>(now - rateWall_).count();
  if (wall < 1.0) return;
  realTimeFactor_ = (simTime - rateSim_) / wall;
  rateWall_ = now;
  rateSim_ = simTime;
}

}  // namespace mpcui

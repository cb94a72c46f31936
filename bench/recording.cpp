#include "recording.hpp"

#include <algorithm>
#include <cmath>

#include "core/sim/simulation.hpp"

namespace mpc_bench {
using mpc::Vec3;

Recording recordClosedLoop(const mpc::Scenario& scenario) {
  Recording rec;
  rec.scenario = scenario;
  rec.reference = mpc::PolylineReference(scenario.reference);
  mpc::Simulation simulation(scenario);
  simulation.setInputObserver([&rec](const mpc::ControllerInputs& in) {
    rec.position.push_back(PositionInput{in.X, in.t, in.known, in.lag});
    rec.attitude.push_back(AttitudeInput{in.R, in.omega, in.Rd, in.omegaD, in.omegaDotD});
  });
  simulation.runToEnd();
  return rec;
}

std::vector<mpc::Obstacle> scatteredObstacles(const mpc::Scenario& scenario, int extra) {
  std::vector<mpc::Obstacle> obstacles = scenario.obstacles;
  const Vec3 start = scenario.reference.waypoints.front();
  const Vec3 end = scenario.reference.waypoints.back();
  const Vec3 along = (end - start).normalized();
  Vec3 side = along.cross(Vec3::UnitZ());
  if (side.norm() < 1e-9) side = Vec3::UnitX();
  side.normalize();
  const double length = (end - start).norm();
  // Stations of the scenario's own obstacles along the path: the extras keep 1.5 m away from
  // them, so that they never stand where the vehicle evades.
  std::vector<double> stations;
  for (const mpc::Obstacle& o : scenario.obstacles) stations.push_back((o.center - start).dot(along));
  int placed = 0;
  for (int j = 0; placed < extra && j < 100 * (extra + 1); ++j) {
    // Low-discrepancy stations along the path, alternating sides, centre 0.7-2.7 m off the path.
    const double s = 0.5 + std::fmod(0.6180339887498949 * (j + 1), 1.0) * (length - 1.0);
    if (std::any_of(stations.begin(), stations.end(), [s](double c) { return std::abs(s - c) < 1.5; })) continue;
    const double lateral = (placed % 2 == 0 ? 1.0 : -1.0) * (0.7 + 2.0 * std::fmod(0.7548776662466927 * (placed + 1), 1.0));
    const Vec3 centre = start + s * along + lateral * side;
    const double radius = 0.25 + 0.1 * (placed % 3);
    obstacles.push_back(placed % 2 == 0 ? mpc::Obstacle::sphere(centre, radius) : mpc::Obstacle::cylinder(centre, radius));
    ++placed;
  }
  return obstacles;
}

}  // namespace mpc_bench

#include "recording.hpp"

#include <algorithm>
#include <cmath>

#include "core/attitude_mpc.hpp"
#include "core/simulation.hpp"
#include "core/vehicle.hpp"

namespace mpc_bench {
namespace {

using mpc::Mat3;
using mpc::Vec3;

// As in core/simulation.cpp (a file-local constant there).
constexpr int kPlantSubsteps = 10;

}  // namespace

Recording recordClosedLoop(const mpc::Scenario& scenario) {
  Recording rec;
  rec.scenario = scenario;
  rec.reference = mpc::PolylineReference(scenario.reference);
  const mpc::VehicleParams& vehicle = scenario.vehicle;
  const double Ts = scenario.sampleTime;
  const double m = vehicle.mass;
  const double k1 = scenario.positionMpc.k1;
  mpc::PositionMpc positionMpc(vehicle, scenario.positionMpc, Ts);
  mpc::AttitudeMpc attitudeMpc(vehicle, scenario.attitudeMpc, Ts);

  // A copy of mpc::Simulation::step() that records what the controllers are asked.
  mpc::VehicleState state;
  state.position = rec.reference.at(0.0).position;
  std::vector<bool> detected(scenario.obstacles.size(), false);
  Mat3 previousRd = Mat3::Identity();
  Vec3 previousOmegaD = Vec3::Zero();
  bool haveRdHistory = false;
  const int samples = static_cast<int>(std::lround(mpc::runDuration(scenario) / Ts));
  std::vector<Vec3> positions;
  for (int k = 0; k < samples; ++k) {
    const double t = k * Ts;
    positions.push_back(state.position);
    const mpc::ReferenceSample ref = rec.reference.at(t);
    PositionInput in;
    in.t = t;
    for (size_t i = 0; i < scenario.obstacles.size(); ++i) {
      if (!detected[i] && scenario.obstacles[i].signedDistance(state.position) <= scenario.detectionRange)
        detected[i] = true;
      if (detected[i]) in.known.push_back(scenario.obstacles[i]);
    }
    const Vec3 eps1 = state.position - ref.position;
    const Vec3 eps2 = state.velocity - ref.velocity;
    in.X << eps1, (m / k1) * eps2 + eps1;
    const mpc::PositionMpcResult pos = positionMpc.solve(in.X, t, rec.reference, in.known, scenario.avoidance);
    rec.position.push_back(in);

    const mpc::ThrustCommand command = mpc::thrustCommand(vehicle, k1, pos.u, ref.acceleration, ref.yaw);
    const double thrust = command.thrust;
    AttitudeInput a;
    a.R = state.attitude;
    a.omega = state.angularVelocity;
    a.Rd = command.desiredAttitude;
    if (haveRdHistory) {
      a.omegaD = mpc::logSO3(previousRd.transpose() * a.Rd) / Ts;
      a.omegaDotD = (a.omegaD - previousOmegaD) / Ts;
    }
    previousRd = a.Rd;
    previousOmegaD = a.omegaD;
    haveRdHistory = true;
    const mpc::AttitudeMpcResult att = attitudeMpc.solve(a.R, a.omega, a.Rd, a.omegaD, a.omegaDotD);
    rec.attitude.push_back(a);
    const Vec3 inertiaOmegaD = vehicle.inertia.cwiseProduct(a.omegaD);
    Vec3 torque = att.gamma + a.omegaD.cross(inertiaOmegaD) + vehicle.inertia.cwiseProduct(a.omegaDotD);
    if (!torque.allFinite()) torque.setZero();
    state = mpc::integratePlant(vehicle, state, thrust, torque, Ts, kPlantSubsteps);
  }

  // The product's loop on the same scenario must fly the same path.
  mpc::Simulation simulation(scenario);
  simulation.runToEnd();
  const auto& records = simulation.records();
  rec.maxDeviationFromSimulation = records.size() == positions.size() ? 0.0 : INFINITY;
  for (size_t k = 0; k < std::min(records.size(), positions.size()); ++k)
    rec.maxDeviationFromSimulation =
        std::max(rec.maxDeviationFromSimulation, (records[k].state.position - positions[k]).norm());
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

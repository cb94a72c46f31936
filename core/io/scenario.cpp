#include "core/io/scenario.hpp"

#include <cmath>

namespace mpc {

Scenario paperScenario() {
  Scenario s;
  s.obstacles = {Obstacle::sphere(Vec3(2, 2, 2), 0.5), Obstacle::cylinder(Vec3(6, 6, 2), 0.5)};
  return s;
}

bool sameMissionData(const Scenario& a, const Scenario& b) {
  return a.reference.holdTimes == b.reference.holdTimes && a.reference.segmentSpeeds == b.reference.segmentSpeeds &&
         a.geoOrigin == b.geoOrigin && a.boundaries == b.boundaries;
}

double arrivalTime(const Scenario& scenario) { return PolylineReference(scenario.reference).travelTime(); }

double runDuration(const Scenario& scenario) {
  return scenario.duration == kAutoDuration ? arrivalTime(scenario) + kSettlingTime : scenario.duration;
}

Scenario withPaperSettings(Scenario scenario) {
  scenario.reference.profile = ReferenceProfile::Constant;
  scenario.reference.start = StartState::Auto;
  scenario.positionMpc.contractionState = ContractionState::Nominal;
  scenario.positionMpc.lagModel = LagModel::None;
  scenario.positionMpc.Q.head<3>() = Vec3(2, 2, 2);
  scenario.estimator.kind = EstimatorKind::None;
  scenario.positionMpc.collisionRisk = std::numeric_limits<double>::infinity();
  scenario.positionMpc.betweenNodes = BetweenNodes::None;
  scenario.positionMpc.commandSlew = CommandSlew::None;
  return scenario;
}

Scenario withDefaultFlightSettings(Scenario scenario) {
  const Scenario defaults;
  scenario.reference.profile = defaults.reference.profile;
  scenario.reference.start = defaults.reference.start;
  scenario.positionMpc.contractionState = defaults.positionMpc.contractionState;
  scenario.positionMpc.lagModel = defaults.positionMpc.lagModel;
  scenario.positionMpc.Q.head<3>() = defaults.positionMpc.Q.head<3>();
  scenario.estimator.kind = defaults.estimator.kind;
  scenario.positionMpc.collisionRisk = defaults.positionMpc.collisionRisk;
  scenario.positionMpc.betweenNodes = defaults.positionMpc.betweenNodes;
  scenario.positionMpc.commandSlew = defaults.positionMpc.commandSlew;
  return scenario;
}

WorldLimits worldLimits(const Scenario& scenario) {
  WorldLimits w;
  if (std::isfinite(scenario.environment.ground)) w.ground = scenario.environment.ground;
  w.ceiling = scenario.environment.ceiling;
  for (const Boundary& b : scenario.boundaries) w.fences.push_back(b.vertices);
  return w;
}

}  // namespace mpc

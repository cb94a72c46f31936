#include "core/io/scenario.hpp"

namespace mpc {

Scenario paperScenario() {
  Scenario s;
  s.obstacles = {Obstacle::sphere(Vec3(2, 2, 2), 0.5), Obstacle::cylinder(Vec3(6, 6, 2), 0.5)};
  return s;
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
  return scenario;
}

}  // namespace mpc

#include "scenario.hpp"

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
  return scenario;
}

}  // namespace mpc

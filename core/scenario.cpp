#include "scenario.hpp"

namespace mpc {

Scenario paperScenario() {
  Scenario s;
  s.obstacles = {Obstacle::sphere(Vec3(2, 2, 2), 0.5), Obstacle::cylinder(Vec3(6, 6, 2), 0.5)};
  return s;
}

}  // namespace mpc

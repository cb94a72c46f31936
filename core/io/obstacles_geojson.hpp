#pragma once
// Obstacles from a map: a GeoJSON file (RFC 7946) of building footprints and masts, placed in the
// scenario's local frame through its geo_origin (docs/world-shapes.md, "Obstacles from a map").
//
// - Polygon and MultiPolygon features become prisms from the ground up: bottom = the scenario's
//   environment.ground (0, the origin's altitude, when it has none), top = bottom + the feature's
//   `height` property (m), kDefaultMapHeight without one. Holes are ignored (a courtyard is taken
//   as built over), with a warning.
// - Point features with a `radius` property (m) become cylinders of that height.
// - Other geometry (LineString, ...) and features without geometry are skipped with a warning.
// Bad input is refused with the feature and field: "features[3].geometry.coordinates[0]: ring
// needs at least 4 positions (got 3)".
#include <string>
#include <vector>

#include "core/io/scenario.hpp"

namespace mpc {

// The height given to a feature without a `height` property: a three-storey building.
constexpr double kDefaultMapHeight = 10.0;
constexpr double kMaxMapHeight = 10000.0;

struct MapObstacles {
  bool ok = false;
  std::vector<Obstacle> obstacles;
  std::string error;                  // one line naming the feature and field, when !ok
  std::vector<std::string> warnings;  // features skipped, holes ignored, heights assumed
};

// `scenario` gives the geo_origin (required) and the ground.
MapObstacles parseMapObstacles(const std::string& text, const Scenario& scenario);
MapObstacles loadMapObstaclesFile(const std::string& path, const Scenario& scenario);

}  // namespace mpc

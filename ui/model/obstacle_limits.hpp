#pragma once
// The legal size and position of an obstacle as the planner's tools and fields enforce them:
// the file format's own ranges, from the core's description of every setting.
#include "core/io/settings.hpp"

namespace mpcui::limits {

constexpr double kObstacleRadiusMin = mpc::kMinObstacleRadius;  // m
constexpr double kObstacleRadiusMax = mpc::kMaxObstacleRadius;  // m: a 47 km sphere, 5 km geofences
constexpr double kCoordinateMax = mpc::kMaxCoordinate;          // m, |x|, |y|, |z| of a centre or the edit plane

}  // namespace mpcui::limits

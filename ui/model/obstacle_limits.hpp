#pragma once
// The legal size and position of an obstacle as the planner's tools and fields enforce them, in
// one place. The largest radius admits a 47 km sphere and the 5 km exclusion cylinders of
// airfield geofences; the coordinates reach far past any mission a scenario holds. When the
// core's description of every setting carries these ranges, this header forwards to it.
namespace mpcui::limits {

constexpr double kObstacleRadiusMin = 0.05;     // m
constexpr double kObstacleRadiusMax = 50000.0;  // m
constexpr double kCoordinateMax = 1.0e6;        // m, |x|, |y|, |z| of a centre or the edit plane

}  // namespace mpcui::limits

#pragma once
// What the mission table says of an obstacle's extent and of an inclusion fence: what it is,
// where, how big, in one short line (the columns beside it hold the editable numbers).
#include <QString>

#include <vector>

#include <Eigen/Core>

#include "core/plant/obstacle.hpp"

namespace mpcui {

// "radius 0.50 m" (sphere), "radius 1.00 m, altitude 0 to 6.00 m" (a cylinder with ends; without
// them "infinite"), "4.00 × 6.00 × 10.00 m, yaw 30°" (box), "5 corners, 12.00 × 8.00 m around
// 50.00, 40.00, altitude none to 20.00 m" (prism: its footprint's bounding box and centre).
QString obstacleExtent(const mpc::Obstacle& o);
// A polygon's corner count, bounding-box centre and size: "4 corners, 20.00 × 10.00 m around 5.00, 0".
QString footprintText(const std::vector<Eigen::Vector2d>& vertices, const Eigen::Vector2d& offset);

}  // namespace mpcui

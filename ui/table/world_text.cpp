#include "world_text.hpp"

#include <cmath>

#include "ui/status/number_format.hpp"

namespace mpcui {

namespace {

QString length(double m) { return fmt::fixed(m, fmt::kLengthDecimals); }

// "altitude 0 to 6.00 m", "altitude none to 6.00 m"; empty when both ends are open.
QString ends(double bottom, double top) {
  if (!std::isfinite(bottom) && !std::isfinite(top)) return QString();
  const auto end = [](double a) { return std::isfinite(a) ? length(a) : QStringLiteral("none"); };
  return QStringLiteral("altitude %1 to %2 m").arg(end(bottom), end(top));
}

}  // namespace

QString footprintText(const std::vector<Eigen::Vector2d>& vertices, const Eigen::Vector2d& offset) {
  if (vertices.empty()) return QStringLiteral("no corners");
  Eigen::Vector2d lo = vertices.front(), hi = vertices.front();
  for (const Eigen::Vector2d& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector2d centre = offset + 0.5 * (lo + hi);
  return QStringLiteral("%1 corners, %2 \u00D7 %3 m around %4, %5")
      .arg(vertices.size())
      .arg(length(hi.x() - lo.x()), length(hi.y() - lo.y()), length(centre.x()), length(centre.y()));
}

QString obstacleExtent(const mpc::Obstacle& o) {
  switch (o.shape) {
    case mpc::ObstacleShape::Sphere: return QStringLiteral("radius %1 m").arg(length(o.radius));
    case mpc::ObstacleShape::Cylinder: {
      const QString e = ends(o.bottom, o.top);
      return QStringLiteral("radius %1 m, %2").arg(length(o.radius), e.isEmpty() ? QStringLiteral("infinite") : e);
    }
    case mpc::ObstacleShape::Box:
      return QStringLiteral("%1 \u00D7 %2 \u00D7 %3 m, yaw %4\u00B0")
          .arg(length(o.size.x()), length(o.size.y()), length(o.size.z()), fmt::fixed(o.yaw * 180.0 / M_PI, 1));
    case mpc::ObstacleShape::Prism: {
      const QString e = ends(o.bottom, o.top);
      return footprintText(o.vertices, o.center.head<2>()) + QStringLiteral(", ") +
             (e.isEmpty() ? QStringLiteral("infinite") : e);
    }
  }
  return QString();
}

}  // namespace mpcui

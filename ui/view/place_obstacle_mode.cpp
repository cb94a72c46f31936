#include "place_obstacle_mode.hpp"

#include <algorithm>

#include "ui/display_frame.hpp"
#include "ui/model/obstacle_limits.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

namespace {
constexpr double kDragThresholdPx = 5.0;
}  // namespace

QString PlaceObstacleMode::name() const {
  return shape_ == mpc::ObstacleShape::Sphere ? QStringLiteral("Place sphere") : QStringLiteral("Place cylinder");
}

QString PlaceObstacleMode::hint() const {
  return QStringLiteral("%1: click the grid to drop one (radius from the toolbar), or press and drag outwards to "
                        "set its radius; Delete removes the selected obstacle; Alt+drag orbits.")
      .arg(name());
}

bool PlaceObstacleMode::mousePress(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  auto hit = view_.pickOnHorizontalPlane(pos, view_.editPlaneZ());
  if (!hit) return false;  // sky: let the camera have it
  center_ = *hit;
  pressPos_ = pos;
  const double r = view_.placementRadius();
  const mpc::Obstacle o = shape_ == mpc::ObstacleShape::Sphere ? mpc::Obstacle::sphere(center_, r)
                                                                : mpc::Obstacle::cylinder(center_, r);
  // Placing and sizing by the drag that follows is one undo step.
  document_.beginGesture();
  placing_ = document_.addObstacle(o);
  if (placing_ < 0) {
    document_.endGesture();  // refused (the document said why): no drag to size it
    return true;
  }
  document_.selectObstacle(placing_);
  return true;
}

void PlaceObstacleMode::mouseDrag(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  if (placing_ < 0) return;
  const QPointF d = pos - pressPos_;
  if (std::hypot(d.x(), d.y()) < kDragThresholdPx) return;
  auto hit = view_.pickOnHorizontalPlane(pos, center_.z());
  if (!hit) return;
  const auto& obstacles = document_.scenario().obstacles;
  if (placing_ >= static_cast<int>(obstacles.size())) return;
  mpc::Obstacle o = obstacles[static_cast<size_t>(placing_)];
  // The drag sizes within the file format's range; past its ends the radius stays there.
  const double dragged = (hit->head<2>() - center_.head<2>()).norm();
  o.radius = std::clamp(dragged, limits::kObstacleRadiusMin, limits::kObstacleRadiusMax);
  document_.setObstacle(placing_, o);
  view_.showMessage(dragged > limits::kObstacleRadiusMax
                        ? QStringLiteral("Radius %1 m (the largest allowed)").arg(o.radius, 0, 'f', 2)
                        : QStringLiteral("Radius %1 m").arg(o.radius, 0, 'f', 2));
}

void PlaceObstacleMode::mouseRelease(const QPointF& pos, Qt::KeyboardModifiers modifiers) {
  if (placing_ < 0) return;
  mouseDrag(pos, modifiers);
  const auto& obstacles = document_.scenario().obstacles;
  if (placing_ < static_cast<int>(obstacles.size())) {
    const mpc::Obstacle& o = obstacles[static_cast<size_t>(placing_)];
    view_.showMessage(QStringLiteral("%1 #%2 at x = %3, y = %4, altitude %5 m, radius %6 m.")
                          .arg(shape_ == mpc::ObstacleShape::Sphere ? "Sphere" : "Cylinder")
                          .arg(placing_ + 1)
                          .arg(o.center.x(), 0, 'f', 2)
                          .arg(o.center.y(), 0, 'f', 2)
                          .arg(altitudeFromZ(o.center.z()), 0, 'f', 2)
                          .arg(o.radius, 0, 'f', 2));
  }
  placing_ = -1;
  document_.endGesture();
}

void PlaceObstacleMode::click(const QPointF& /*pos*/, Qt::KeyboardModifiers /*modifiers*/) {
  // Presses on the plane are always taken (placement happens on press); only a click in the
  // sky gets here, and there is nothing to place.
  view_.showMessage(QStringLiteral("That click does not meet the edit plane: aim at the grid."));
}

void PlaceObstacleMode::deactivate() {
  if (placing_ >= 0) document_.endGesture();
  placing_ = -1;
  EditMode::deactivate();
}

}  // namespace mpcui

#include "place_obstacle_mode.hpp"

#include <algorithm>

#include "ui/display_frame.hpp"
#include "ui/model/obstacle_limits.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

namespace {
constexpr double kDragThresholdPx = 5.0;

// What a drag sizes: a sphere's or cylinder's radius, a box's half width (its larger horizontal
// edge's half, the other edge scaled with it: a resize keeps its proportions and its height).
double extentOf(const mpc::Obstacle& o) {
  return o.shape == mpc::ObstacleShape::Box ? 0.5 * std::max(o.size.x(), o.size.y()) : o.radius;
}

mpc::Obstacle withExtent(mpc::Obstacle o, double extent) {
  extent = std::clamp(extent, limits::kObstacleRadiusMin, limits::kObstacleRadiusMax);
  if (o.shape != mpc::ObstacleShape::Box) {
    o.radius = extent;
    return o;
  }
  const double scale = extent / extentOf(o);
  o.size.x() *= scale;
  o.size.y() *= scale;
  return o;
}

bool sizable(mpc::ObstacleShape shape) {
  return shape == mpc::ObstacleShape::Sphere || shape == mpc::ObstacleShape::Cylinder || shape == mpc::ObstacleShape::Box;
}

}  // namespace

QString PlaceObstacleMode::name() const {
  return QStringLiteral("Place %1").arg(QLatin1String(mpc::toString(shape_)));
}

QString PlaceObstacleMode::hint() const {
  if (shape_ == mpc::ObstacleShape::Box)
    return QStringLiteral("Place box: click the grid to drop a cube (twice the toolbar's radius wide), or press and "
                          "drag outwards to set its half width; drag on an existing box, sphere or cylinder to resize "
                          "it; its size and yaw are in the panel; Alt+drag orbits.");
  return QStringLiteral("%1: click the grid to drop one (radius from the toolbar), or press and drag outwards to "
                        "set its radius; drag on an existing sphere, cylinder or box to resize it; Delete removes the "
                        "selected obstacle; Alt+drag orbits.")
      .arg(name());
}

std::optional<double> PlaceObstacleMode::distanceFromCentre(const QPointF& pos) const {
  const auto& obstacles = document_.scenario().obstacles;
  const bool sphere = placing_ >= 0 && placing_ < static_cast<int>(obstacles.size()) &&
                      obstacles[static_cast<size_t>(placing_)].shape == mpc::ObstacleShape::Sphere;
  // The horizontal plane through the centre, unless the view looks along it (Side): then the
  // vertical plane facing the camera.
  auto hit = view_.pickOnHorizontalPlane(pos, center_.z());
  if (!hit || (*hit - center_).norm() > 1e4) hit = view_.pickOnVerticalPlane(pos, center_);
  if (!hit) return std::nullopt;
  const mpc::Vec3 d = *hit - center_;
  return sphere ? d.norm() : d.head<2>().norm();
}

void PlaceObstacleMode::resizeTo(const QPointF& pos) {
  const auto& obstacles = document_.scenario().obstacles;
  const std::optional<double> distance = distanceFromCentre(pos);
  if (!distance || placing_ >= static_cast<int>(obstacles.size())) return;
  mpc::Obstacle o = obstacles[static_cast<size_t>(placing_)];
  const double wanted = pressRadius_ + (*distance - pressDistance_);
  o = withExtent(o, wanted);
  if (extentOf(o) == extentOf(obstacles[static_cast<size_t>(placing_)])) return;
  document_.setObstacle(placing_, o);
  view_.showMessage(QStringLiteral("Resize %1 #%2: %3 %4 m%5")
                        .arg(QLatin1String(mpc::toString(o.shape)))
                        .arg(placing_ + 1)
                        .arg(o.shape == mpc::ObstacleShape::Box ? QStringLiteral("half width") : QStringLiteral("radius"))
                        .arg(extentOf(o), 0, 'f', 2)
                        .arg(wanted > limits::kObstacleRadiusMax   ? QStringLiteral(" (the largest allowed)")
                             : wanted < limits::kObstacleRadiusMin ? QStringLiteral(" (the smallest allowed)")
                                                                   : QString()));
}

bool PlaceObstacleMode::mousePress(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  const PickTarget target = view_.pickObject(pos, /*waypointsOnly=*/false);
  const auto& obstacles = document_.scenario().obstacles;
  if (target.kind == PickTarget::Kind::Obstacle && target.index < static_cast<int>(obstacles.size())) {
    const mpc::Obstacle& o = obstacles[static_cast<size_t>(target.index)];
    if (sizable(o.shape)) {
      placing_ = target.index;
      resizing_ = true;
      center_ = o.center;
      pressPos_ = pos;
      pressRadius_ = extentOf(o);
      pressDistance_ = distanceFromCentre(pos).value_or(pressRadius_);
      document_.selectObstacle(placing_);
      document_.beginGesture();  // the resize is one undo step
      return true;
    }
  }
  resizing_ = false;
  auto hit = view_.pickOnHorizontalPlane(pos, view_.editPlaneZ());
  if (!hit) return false;  // sky: let the camera have it
  center_ = *hit;
  pressPos_ = pos;
  const double r = view_.placementRadius();
  const mpc::Obstacle o = shape_ == mpc::ObstacleShape::Sphere ? mpc::Obstacle::sphere(center_, r)
                          : shape_ == mpc::ObstacleShape::Box  ? mpc::Obstacle::box(center_, mpc::Vec3::Constant(2.0 * r), 0.0)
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
  if (resizing_) return resizeTo(pos);
  auto hit = view_.pickOnHorizontalPlane(pos, center_.z());
  if (!hit) return;
  const auto& obstacles = document_.scenario().obstacles;
  if (placing_ >= static_cast<int>(obstacles.size())) return;
  mpc::Obstacle o = obstacles[static_cast<size_t>(placing_)];
  // The drag sizes within the file format's range; past its ends the radius stays there.
  const double dragged = (hit->head<2>() - center_.head<2>()).norm();
  o = withExtent(o, dragged);
  document_.setObstacle(placing_, o);
  const QString what = o.shape == mpc::ObstacleShape::Box ? QStringLiteral("Half width") : QStringLiteral("Radius");
  view_.showMessage(dragged > limits::kObstacleRadiusMax
                        ? QStringLiteral("%1 %2 m (the largest allowed)").arg(what).arg(extentOf(o), 0, 'f', 2)
                        : QStringLiteral("%1 %2 m").arg(what).arg(extentOf(o), 0, 'f', 2));
}

void PlaceObstacleMode::mouseRelease(const QPointF& pos, Qt::KeyboardModifiers modifiers) {
  if (placing_ < 0) return;
  mouseDrag(pos, modifiers);
  const auto& obstacles = document_.scenario().obstacles;
  if (!resizing_ && placing_ < static_cast<int>(obstacles.size())) {
    const mpc::Obstacle& o = obstacles[static_cast<size_t>(placing_)];
    const QString extent = o.shape == mpc::ObstacleShape::Box
                               ? QStringLiteral("size %1 \u00D7 %2 \u00D7 %3 m (size and yaw in the panel)")
                                     .arg(o.size.x(), 0, 'f', 2)
                                     .arg(o.size.y(), 0, 'f', 2)
                                     .arg(o.size.z(), 0, 'f', 2)
                               : QStringLiteral("radius %1 m").arg(o.radius, 0, 'f', 2);
    QString shape = QLatin1String(mpc::toString(shape_));
    shape[0] = shape[0].toUpper();
    view_.showMessage(QStringLiteral("%1 #%2 at x = %3, y = %4, altitude %5 m, %6.")
                          .arg(shape)
                          .arg(placing_ + 1)
                          .arg(o.center.x(), 0, 'f', 2)
                          .arg(o.center.y(), 0, 'f', 2)
                          .arg(altitudeFromZ(o.center.z()), 0, 'f', 2)
                          .arg(extent));
  }
  placing_ = -1;
  resizing_ = false;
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
  resizing_ = false;
  EditMode::deactivate();
}

}  // namespace mpcui

#include "edit_mode.hpp"

#include <QKeyEvent>

#include "ui/model/scenario_document.hpp"
#include "ui/view/motion_layer.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/sketch_layer.hpp"

namespace mpcui {

mpc::Vec3 EditMode::targetPosition(const PickTarget& target) const {
  const mpc::Scenario& s = document_.scenario();
  const auto i = static_cast<size_t>(target.index);
  if (target.kind == PickTarget::Kind::Waypoint && i < s.reference.waypoints.size()) return s.reference.waypoints[i];
  if (target.kind == PickTarget::Kind::Obstacle && i < s.obstacles.size()) return s.obstacles[i].center;
  if (target.kind == PickTarget::Kind::Velocity && i < s.obstacles.size())
    return MotionLayer::handle(s.obstacles[i], view_.content().drawnTop());
  if (target.isCorner()) return SketchLayer::cornerPosition(s, target, view_.editPlaneZ()).value_or(mpc::Vec3::Zero());
  return mpc::Vec3::Zero();
}

void EditMode::beginDrag(const PickTarget& target, const QPointF& pos) {
  endDrag();
  // However many mouse moves it takes, a drag is one undo step.
  document_.beginGesture();
  drag_ = Drag{};
  drag_.target = target;
  drag_.start = targetPosition(target);
  drag_.pressPos = pos;
  if (auto hit = view_.pickOnHorizontalPlane(pos, drag_.start.z())) {
    drag_.grabOffset = drag_.start - *hit;
    drag_.grabOffset.z() = 0.0;
  }
}

void EditMode::endDrag() {
  if (dragging()) document_.endGesture();
  drag_ = Drag{};
}

void EditMode::mouseDrag(const QPointF& pos, Qt::KeyboardModifiers modifiers) {
  if (!dragging()) return;
  const mpc::Vec3 current = targetPosition(drag_.target);
  mpc::Vec3 next = current;
  if (drag_.target.isCorner()) return dragCorner(pos, current);
  if (modifiers & Qt::ShiftModifier) {
    // Altitude only: intersect with the vertical plane through the object facing the camera.
    auto hit = view_.pickOnVerticalPlane(pos, current);
    if (!hit) {
      // The Top view looks straight down: there is no vertical plane to drag on. Said once a drag.
      if (!drag_.toldNoAltitude)
        view_.showMessage(QStringLiteral("Shift+drag sets the altitude in the Side or Iso view (Top looks straight "
                                         "down); or type it in the panel's Altitude field."));
      drag_.toldNoAltitude = true;
      return;
    }
    next.z() = hit->z();
  } else {
    auto hit = view_.pickOnHorizontalPlane(pos, current.z());
    if (!hit) return;
    next.x() = hit->x() + drag_.grabOffset.x();
    next.y() = hit->y() + drag_.grabOffset.y();
  }
  if (drag_.target.kind == PickTarget::Kind::Waypoint) {
    document_.moveWaypoint(drag_.target.index, next);
  } else if (drag_.target.kind == PickTarget::Kind::Velocity) {
    // The handle is where the obstacle will be in MotionLayer::kArrowSeconds.
    const auto i = static_cast<size_t>(drag_.target.index);
    if (i >= document_.scenario().obstacles.size()) return;
    mpc::Obstacle o = document_.scenario().obstacles[i];
    const mpc::Vec3 velocity = MotionLayer::velocityForHandle(o, view_.content().drawnTop(), next);
    if (velocity == o.velocity) return;
    o.velocity = velocity;
    document_.setObstacle(drag_.target.index, o, QStringLiteral("velocity"));
  } else {
    document_.moveObstacle(drag_.target.index, next);
  }
}

// A prism's corner or a fence's: the same drag, each through its own edit of the document.
void EditMode::dragCorner(const QPointF& pos, const mpc::Vec3& current) {
  auto hit = view_.pickOnHorizontalPlane(pos, current.z());
  const mpc::Scenario& s = document_.scenario();
  const bool fence = drag_.target.kind == PickTarget::Kind::FenceCorner;
  const auto i = static_cast<size_t>(drag_.target.index);
  if (!hit || i >= (fence ? s.boundaries.size() : s.obstacles.size())) return;
  mpc::Obstacle o = fence ? mpc::Obstacle{} : s.obstacles[i];
  mpc::Boundary b = fence ? s.boundaries[i] : mpc::Boundary{};
  std::vector<Eigen::Vector2d>& vertices = fence ? b.vertices : o.vertices;
  const auto k = static_cast<size_t>(drag_.target.corner);
  if (k >= vertices.size()) return;
  const Eigen::Vector2d corner = hit->head<2>() + drag_.grabOffset.head<2>() - (fence ? Eigen::Vector2d::Zero() : o.center.head<2>().eval());
  if (corner == vertices[k]) return;
  vertices[k] = corner;
  // A footprint or fence that would cross itself is refused by the document (the status bar says
  // which edges); the corner stays where it last was legal and follows again once the pointer is.
  const QString what = QStringLiteral("corner %1").arg(k + 1);
  if (fence)
    document_.setBoundary(drag_.target.index, b, what);
  else
    document_.setObstacle(drag_.target.index, o, what);
}

void EditMode::mouseRelease(const QPointF& pos, Qt::KeyboardModifiers modifiers) {
  if (dragging()) mouseDrag(pos, modifiers);
  endDrag();
}

bool EditMode::deleteSelection() {
  if (document_.selectedWaypoint() >= 0) {
    if (!document_.removeWaypoint(document_.selectedWaypoint())) {
      view_.showMessage(ScenarioDocument::tooFewWaypointsMessage());
      return true;
    }
    view_.showMessage(QStringLiteral("Waypoint deleted."));
    return true;
  }
  if (document_.selectedObstacle() >= 0) {
    document_.removeObstacle(document_.selectedObstacle());
    view_.showMessage(QStringLiteral("Obstacle deleted."));
    return true;
  }
  if (document_.selectedBoundary() >= 0) {
    document_.removeBoundary(document_.selectedBoundary());
    view_.showMessage(QStringLiteral("Fence deleted."));
    return true;
  }
  view_.showMessage(QStringLiteral("Nothing selected to delete."));
  return false;
}

bool EditMode::keyPress(QKeyEvent* event) {
  if (event->key() == Qt::Key_Delete || event->key() == Qt::Key_Backspace) return deleteSelection();
  if (event->key() == Qt::Key_Escape) {
    endDrag();
    document_.clearSelection();
    return true;
  }
  return false;
}

}  // namespace mpcui

#include "select_move_mode.hpp"

#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

QString SelectMoveMode::hint() const {
  return QStringLiteral(
      "Select / move: click an obstacle or a waypoint to select it, drag to move it (Shift+drag: altitude), "
      "drag an obstacle's yellow knob to set its velocity, a selected prism's white corner to reshape it, "
      "Delete removes it; drag empty space to orbit, wheel to zoom, middle-drag to pan.");
}

bool SelectMoveMode::mousePress(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  const PickTarget target = view_.pickObject(pos, /*waypointsOnly=*/false);
  switch (target.kind) {
    case PickTarget::Kind::Waypoint: document_.selectWaypoint(target.index); break;
    case PickTarget::Kind::Obstacle:
    case PickTarget::Kind::Corner:
    case PickTarget::Kind::Velocity: document_.selectObstacle(target.index); break;
    case PickTarget::Kind::None: return false;
  }
  beginDrag(target, pos);
  return true;
}

void SelectMoveMode::click(const QPointF& /*pos*/, Qt::KeyboardModifiers /*modifiers*/) { document_.clearSelection(); }

}  // namespace mpcui

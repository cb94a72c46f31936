#include "select_move_mode.hpp"

#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

QString SelectMoveMode::hint() const {
  return QStringLiteral(
      "Select / move: click an obstacle or a waypoint to select it, drag to move it (Shift+drag: altitude), "
      "drag an obstacle's yellow knob to set its velocity; click a fence's wall or outline to select it; drag a "
      "selected prism's or fence's white corner to reshape it; Delete removes it; drag empty space to orbit, "
      "wheel to zoom, middle-drag to pan.");
}

bool SelectMoveMode::mousePress(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  const PickTarget target = view_.pickObject(pos, /*waypointsOnly=*/false);
  switch (target.kind) {
    case PickTarget::Kind::Waypoint: document_.selectWaypoint(target.index); break;
    case PickTarget::Kind::Obstacle:
    case PickTarget::Kind::Corner:
    case PickTarget::Kind::Velocity: document_.selectObstacle(target.index); break;
    case PickTarget::Kind::FenceCorner: document_.selectBoundary(target.index); break;
    case PickTarget::Kind::Fence:
      // Selected, not moved: a fence is reshaped by its corners. The press is kept (no orbit).
      document_.selectBoundary(target.index);
      return true;
    case PickTarget::Kind::None: return false;
  }
  beginDrag(target, pos);
  return true;
}

void SelectMoveMode::click(const QPointF& /*pos*/, Qt::KeyboardModifiers /*modifiers*/) { document_.clearSelection(); }

}  // namespace mpcui

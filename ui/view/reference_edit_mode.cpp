#include "reference_edit_mode.hpp"

#include <algorithm>
#include <limits>

#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

QString ReferenceEditMode::hint() const {
  return QStringLiteral(
      "Edit path: click the grid to append a waypoint (Ctrl+click inserts it into the nearest segment); "
      "drag a handle to move it, Shift+drag for altitude; Delete removes the selected one.");
}

bool ReferenceEditMode::mousePress(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  const PickTarget target = view_.pickObject(pos, /*waypointsOnly=*/true);
  if (target.kind != PickTarget::Kind::Waypoint) return false;
  document_.selectWaypoint(target.index);
  beginDrag(target, pos);
  return true;
}

void ReferenceEditMode::click(const QPointF& pos, Qt::KeyboardModifiers modifiers) {
  auto hit = view_.pickOnHorizontalPlane(pos, view_.editPlaneZ());
  if (!hit) {
    view_.showMessage(QStringLiteral("That click does not meet the edit plane: aim at the grid."));
    return;
  }
  const auto& w = document_.scenario().reference.waypoints;
  if ((modifiers & Qt::ControlModifier) && w.size() >= 2) {
    // Insert after the start of the segment closest (horizontally) to the click.
    size_t best = 0;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < w.size(); ++i) {
      const Eigen::Vector2d a = w[i].head<2>(), b = w[i + 1].head<2>(), p = hit->head<2>();
      const double len2 = (b - a).squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      const double d = (a + t * (b - a) - p).norm();
      if (d < bestDistance) {
        bestDistance = d;
        best = i;
      }
    }
    if (!document_.insertWaypoint(static_cast<int>(best) + 1, *hit)) {
      view_.showMessage(QStringLiteral("A waypoint there would make a zero-length segment."));
      return;
    }
    document_.selectWaypoint(static_cast<int>(best) + 1);
  } else {
    const int index = document_.addWaypoint(*hit);
    if (index < 0) {
      view_.showMessage(QStringLiteral("That is where the path already ends: click elsewhere to extend it."));
      return;
    }
    document_.selectWaypoint(index);
  }
  view_.showMessage(QStringLiteral("Waypoint at x = %1, y = %2, altitude %3 m.")
                        .arg(hit->x(), 0, 'f', 2)
                        .arg(hit->y(), 0, 'f', 2)
                        .arg(altitudeFromZ(hit->z()), 0, 'f', 2));
}

}  // namespace mpcui

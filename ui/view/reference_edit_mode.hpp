#pragma once
#include "ui/view/edit_mode.hpp"

namespace mpcui {

// Draws the reference path: clicks on the edit plane append waypoints (Ctrl inserts into the
// nearest segment), handles are dragged, Delete removes the selected waypoint.
class ReferenceEditMode final : public EditMode {
 public:
  using EditMode::EditMode;
  QString name() const override { return QStringLiteral("Edit path"); }
  QString hint() const override;
  bool mousePress(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void click(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
};

}  // namespace mpcui

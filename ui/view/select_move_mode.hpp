#pragma once
#include "ui/view/edit_mode.hpp"

namespace mpcui {

// Selects obstacles and waypoints, moves them by dragging (Shift: altitude), deletes them.
// A drag on empty space orbits the camera, a click there clears the selection.
class SelectMoveMode final : public EditMode {
 public:
  using EditMode::EditMode;
  QString name() const override { return QStringLiteral("Select / move"); }
  QString hint() const override;
  bool mousePress(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void click(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
};

}  // namespace mpcui

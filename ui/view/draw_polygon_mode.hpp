#pragma once
#include <optional>
#include <vector>

#include "core/plant/obstacle.hpp"
#include "ui/view/edit_mode.hpp"

namespace mpcui {

// Draws a footprint by clicking its corners on the edit plane: a prism (a building, a no-fly zone
// between two altitudes) or an inclusion fence (a polygon the vehicle stays inside). Enter, or a
// click on the first corner, closes it; Backspace takes the last corner back; Esc drops the
// drawing. A footprint that crosses itself (or has fewer than three corners, or no area) is
// refused with the problem named, and the drawing stays to be fixed. A closed prism's bottom is
// the ground (none without one) and its top 5 m above the edit plane, both set in the panel; the
// new prism or fence is one undo step. Dragging on empty space orbits; while nothing is being
// drawn, a press on a corner of the selected prism or fence drags that corner (one undo step per
// drag); a closed fence is selected, its corners ready.
class DrawPolygonMode final : public EditMode {
 public:
  enum class Target { Prism, Fence };
  static constexpr double kTopAbovePlane = 5.0;  // m: a new prism's top above the edit plane

  DrawPolygonMode(SceneView& view, ScenarioDocument& document, Target target)
      : EditMode(view, document), target_(target) {}
  QString name() const override;
  QString hint() const override;
  void deactivate() override;
  bool mousePress(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void click(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void hover(const QPointF& pos) override;
  bool keyPress(QKeyEvent* event) override;

  // The corners clicked so far (x, y), for tests and the view.
  const std::vector<Eigen::Vector2d>& corners() const { return corners_; }
  // Closes the footprint into a prism or a fence; false (and why in the status bar) when refused.
  bool close();
  void cancel();

 private:
  // Whether the pointer at `pos` is on the first corner (a click there closes).
  bool onFirstCorner(const QPointF& pos) const;
  void redraw(const std::optional<mpc::Vec3>& pointer, bool closing);

  Target target_;
  std::vector<Eigen::Vector2d> corners_;
};

}  // namespace mpcui

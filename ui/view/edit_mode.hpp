#pragma once
// Mouse tools of the 3D view. One SceneView hosts them; exactly one is active. The view gives a
// tool the first look at a left-button press: if the tool takes it (returns true) it receives the
// drag and the release; if not, the press goes to the camera manipulator (orbit), and a release
// close to the press is delivered to the tool as a click. Middle/right buttons and the wheel
// always move the camera, and Alt+left always orbits, so every tool keeps full camera control.
//
// Tools edit only through ScenarioDocument; the scene redraws from the document's signals.
#include <QPointF>
#include <QString>
#include <Qt>

#include "core/plant/so3.hpp"
#include "ui/view/scene_content.hpp"

class QKeyEvent;

namespace mpcui {

class SceneView;
class ScenarioDocument;

class EditMode {
 public:
  EditMode(SceneView& view, ScenarioDocument& document) : view_(view), document_(document) {}
  virtual ~EditMode() = default;
  EditMode(const EditMode&) = delete;
  EditMode& operator=(const EditMode&) = delete;

  virtual QString name() const = 0;
  // One line for the status bar: what a click and a drag do in this tool.
  virtual QString hint() const = 0;
  virtual void activate() {}
  virtual void deactivate() { endDrag(); }

  // Positions are in logical widget pixels (QMouseEvent::position()).
  virtual bool mousePress(const QPointF& pos, Qt::KeyboardModifiers modifiers) = 0;
  virtual void mouseDrag(const QPointF& pos, Qt::KeyboardModifiers modifiers);
  virtual void mouseRelease(const QPointF& pos, Qt::KeyboardModifiers modifiers);
  virtual void click(const QPointF& pos, Qt::KeyboardModifiers modifiers) = 0;
  // The pointer moved with no button held (a tool that draws a rubber band follows it).
  virtual void hover(const QPointF& /*pos*/) {}
  // Delete/Backspace and friends; returns whether the key was used.
  virtual bool keyPress(QKeyEvent* event);
  // Deletes the selected waypoint, obstacle or fence (Delete key, Edit > Delete Selected), reporting a
  // refusal in the status bar; false when nothing was selected.
  bool deleteSelection();

  bool dragging() const { return drag_.target.kind != PickTarget::Kind::None; }

 protected:
  // Dragging an existing waypoint or obstacle: horizontally in the plane of its current
  // altitude, or vertically (its altitude only) while Shift is held; a prism's or a fence's
  // corner horizontally only (its footprint). The grab offset keeps the object from jumping to the cursor.
  void beginDrag(const PickTarget& target, const QPointF& pos);
  void endDrag();

  SceneView& view_;
  ScenarioDocument& document_;

 private:
  struct Drag {
    PickTarget target;
    mpc::Vec3 start = mpc::Vec3::Zero();       // object position at the press
    mpc::Vec3 grabOffset = mpc::Vec3::Zero();  // object - picked point, in the horizontal plane
    QPointF pressPos;
    bool toldNoAltitude = false;  // a Shift+drag in the Top view said why nothing moves
  };
  mpc::Vec3 targetPosition(const PickTarget& target) const;
  void dragCorner(const QPointF& pos, const mpc::Vec3& current);
  Drag drag_;
};

}  // namespace mpcui

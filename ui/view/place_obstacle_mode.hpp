#pragma once
#include <optional>

#include "core/plant/obstacle.hpp"
#include "ui/view/edit_mode.hpp"

namespace mpcui {

// Places a sphere, a vertical cylinder or a box: a click puts one at the clicked point of the edit
// plane with the default radius (a box: a cube of twice that edge); pressing and dragging sets its
// radius (a box's half width) to the drag distance. A press on an existing sphere, cylinder or box
// resizes that one instead (no second obstacle over it): the radius grows by the drag's distance
// outwards from the centre (a box keeps its proportions and height), refused edits as any other,
// one undo step.
class PlaceObstacleMode final : public EditMode {
 public:
  PlaceObstacleMode(SceneView& view, ScenarioDocument& document, mpc::ObstacleShape shape)
      : EditMode(view, document), shape_(shape) {}
  QString name() const override;
  QString hint() const override;
  bool mousePress(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void mouseDrag(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void mouseRelease(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void click(const QPointF& pos, Qt::KeyboardModifiers modifiers) override;
  void deactivate() override;

 private:
  // The pointer's distance from centre_ (horizontal for a cylinder), on the plane the view shows best.
  std::optional<double> distanceFromCentre(const QPointF& pos) const;
  void resizeTo(const QPointF& pos);

  mpc::ObstacleShape shape_;
  bool resizing_ = false;     // the press was on an existing obstacle
  double pressRadius_ = 0.0;  // its radius at the press
  double pressDistance_ = 0.0;
  int placing_ = -1;  // index of the obstacle being sized, -1 when not
  mpc::Vec3 center_ = mpc::Vec3::Zero();
  QPointF pressPos_;
};

}  // namespace mpcui

#pragma once
#include "core/plant/obstacle.hpp"
#include "ui/view/edit_mode.hpp"

namespace mpcui {

// Places a sphere or a vertical cylinder: a click puts one at the clicked point of the edit
// plane with the default radius; pressing and dragging sets its radius to the drag distance.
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
  mpc::ObstacleShape shape_;
  int placing_ = -1;  // index of the obstacle being sized, -1 when not
  mpc::Vec3 center_ = mpc::Vec3::Zero();
  QPointF pressPos_;
};

}  // namespace mpcui

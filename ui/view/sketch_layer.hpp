#pragma once
// What the polygon tools draw over the scene: the footprint being drawn (its corners, its edges
// and the rubber band from the last corner to the pointer, or back to the first corner when a
// click there would close it) and the corner handles of the selected prism or fence, which a drag moves.
// Drawn on top of everything (no depth test): a corner behind a building stays where the click is.
#include <optional>
#include <vector>

#include <osg/Group>
#include <osg/ref_ptr>

#include "core/io/scenario.hpp"
#include "core/plant/obstacle.hpp"
#include "ui/view/scene_content.hpp"

namespace mpcui {

class SketchLayer {
 public:
  SketchLayer();
  osg::Group* root() const { return root_.get(); }

  // The footprint being drawn (paper frame); `pointer` where the next corner would go (none off
  // the plane); `closing`: the pointer is on the first corner. Empty corners clear it.
  void setSketch(const std::vector<mpc::Vec3>& corners, const std::optional<mpc::Vec3>& pointer, bool closing,
                 float dpr);
  // The selected prism's or fence's corner handles (empty: none selected).
  void setCorners(const std::vector<mpc::Vec3>& corners, float dpr);
  // The corner handles of obstacle `selectedObstacle` if it is a prism, or of inclusion fence
  // `selectedFence`, else none.
  void showCornersOf(const mpc::Scenario& scenario, int selectedObstacle, int selectedFence, double planeZ, float dpr);
  // What handle k of those shown is: a Corner of a prism, a FenceCorner of a fence (None: none shown).
  PickTarget cornerTarget(size_t k) const { return PickTarget{cornersKind_, cornersOf_, static_cast<int>(k)}; }
  const std::vector<mpc::Vec3>& corners() const { return corners_; }

  // Where corner k of prism `o` is drawn and grabbed: at its top when it has one, else at the
  // edit plane (paper z `planeZ`), so that a footprint drawn on the grid keeps its corners there.
  // A fence's corners are at the edit plane, on its dashed outline, where it was drawn.
  static mpc::Vec3 cornerPosition(const mpc::Obstacle& o, size_t k, double planeZ);
  // Where the corner `target` (a Corner or a FenceCorner) of `scenario` is; nullopt when gone.
  static std::optional<mpc::Vec3> cornerPosition(const mpc::Scenario& scenario, const PickTarget& target, double planeZ);

 private:
  osg::ref_ptr<osg::Group> root_, sketch_, handles_;
  std::vector<mpc::Vec3> corners_;
  PickTarget::Kind cornersKind_ = PickTarget::Kind::None;
  int cornersOf_ = -1;
};

}  // namespace mpcui

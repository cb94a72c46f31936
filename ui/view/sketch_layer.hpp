#pragma once
// What the polygon tools draw over the scene: the footprint being drawn (its corners, its edges
// and the rubber band from the last corner to the pointer, or back to the first corner when a
// click there would close it) and the corner handles of the selected prism, which a drag moves.
// Drawn on top of everything (no depth test): a corner behind a building stays where the click is.
#include <optional>
#include <vector>

#include <osg/Group>
#include <osg/ref_ptr>

#include "core/plant/obstacle.hpp"

namespace mpcui {

class SketchLayer {
 public:
  SketchLayer();
  osg::Group* root() const { return root_.get(); }

  // The footprint being drawn (paper frame); `pointer` where the next corner would go (none off
  // the plane); `closing`: the pointer is on the first corner. Empty corners clear it.
  void setSketch(const std::vector<mpc::Vec3>& corners, const std::optional<mpc::Vec3>& pointer, bool closing,
                 float dpr);
  // The selected prism's corner handles (empty: none selected).
  void setCorners(const std::vector<mpc::Vec3>& corners, float dpr);
  // The corner handles of obstacle `selected` if it is a prism, else none.
  void showCornersOf(const std::vector<mpc::Obstacle>& obstacles, int selected, double planeZ, float dpr);
  int cornersOf() const { return cornersOf_; }  // the obstacle whose corners are shown, -1: none
  const std::vector<mpc::Vec3>& corners() const { return corners_; }

  // Where corner k of prism `o` is drawn and grabbed: at its top when it has one, else at the
  // edit plane (paper z `planeZ`), so that a footprint drawn on the grid keeps its corners there.
  static mpc::Vec3 cornerPosition(const mpc::Obstacle& o, size_t k, double planeZ);

 private:
  osg::ref_ptr<osg::Group> root_, sketch_, handles_;
  std::vector<mpc::Vec3> corners_;
  int cornersOf_ = -1;
};

}  // namespace mpcui

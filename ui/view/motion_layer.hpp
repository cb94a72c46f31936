#pragma once
// Velocity arrows of the planner view: one on each moving obstacle, with a handle at its tip that
// the select tool drags (edit_mode.cpp), a handle on the selected obstacle even when it stands
// still (drag it away to set it moving), and the mean wind's arrow when the scenario has wind.
// Arrows are drawn over everything (no depth test), a few lines each: their cost does not depend
// on the zoom, and only moving or selected obstacles have one, so a large scene of still
// obstacles adds nothing.
#include <string>
#include <vector>

#include <osg/Group>
#include <osg/ref_ptr>

#include "core/environment.hpp"
#include "core/obstacle.hpp"

namespace mpcui {

class MotionLayer {
 public:
  MotionLayer();
  osg::Group* root() const { return root_.get(); }

  // An arrow shows where the obstacle goes in this many seconds: 1 m per 0.5 m/s.
  static constexpr double kArrowSeconds = 2.0;

  // Where obstacle i's arrow starts (paper frame): just over a sphere; for a cylinder, over the
  // top of its drawn span (`zTop`, paper z, smaller is higher). The body stays free to grab.
  static mpc::Vec3 anchor(const mpc::Obstacle& obstacle, double zTop);
  static mpc::Vec3 handle(const mpc::Obstacle& obstacle, double zTop) {
    return anchor(obstacle, zTop) + kArrowSeconds * obstacle.velocity;
  }
  // The velocity whose handle is at `tip`; under 0.02 m/s horizontally and vertically it is zero,
  // so dragging the handle back onto its anchor stops the obstacle.
  static mpc::Vec3 velocityForHandle(const mpc::Obstacle& obstacle, double zTop, const mpc::Vec3& tip);

  struct Handle {
    int obstacle;
    mpc::Vec3 position;  // paper frame
  };
  // Rebuilds the arrows; `windAnchor` is where the wind arrow starts (paper frame).
  void set(const std::vector<mpc::Obstacle>& obstacles, int selected, double zTop, const mpc::WindParams& wind,
           const mpc::Vec3& windAnchor, double devicePixelRatio);
  const std::vector<Handle>& handles() const { return handles_; }
  // The text of the wind arrow's label, empty when there is no wind (for tests and the legend).
  const std::string& windText() const { return windText_; }

 private:
  osg::ref_ptr<osg::Group> root_;
  std::vector<Handle> handles_;
  std::string windText_;
};

}  // namespace mpcui

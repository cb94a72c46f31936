#pragma once
// Velocity arrows of the planner view: one on each moving obstacle, with a handle at its tip that
// the select tool drags (edit_mode.cpp), a handle on the selected obstacle even when it stands
// still (drag it away to set it moving), and the mean wind's arrow when the scenario has wind.
// Arrows are drawn over everything (no depth test), a few lines each: their cost does not depend
// on the zoom, and only moving or selected obstacles have one, so a large scene of still
// obstacles adds nothing. A moving obstacle's arrow sits under a transform of its own that
// setTime moves with the obstacle (ObstacleLayer::setTime draws the body): no geometry is rebuilt.
#include <string>
#include <vector>

#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>

#include "core/plant/environment.hpp"
#include "core/plant/obstacle.hpp"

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
    mpc::Vec3 position;  // paper frame, where it is drawn (at the displayed time)
  };
  // Rebuilds the arrows; `windAnchor` is where the wind arrow starts (paper frame).
  void set(const std::vector<mpc::Obstacle>& obstacles, int selected, double zTop, const mpc::WindParams& wind,
           const mpc::Vec3& windAnchor, double devicePixelRatio);
  const std::vector<Handle>& handles() const { return handles_; }
  // Draws each moving obstacle's arrow and handle on the obstacle at mpc::Obstacle::at(t), from
  // now on and after later set() calls; t = 0 puts them back on the scenario's centres.
  //
  // A drag while t > 0 edits the scenario's t = 0 values (EditMode works on the document): it
  // grabs the handle where it is drawn, and the grab offset carries the shift v * t, so the new
  // velocity is the old one plus half the mouse's displacement (kArrowSeconds per metre), as at
  // t = 0; the drawn tip, at anchor + (t + kArrowSeconds) v, then runs ahead of the mouse by
  // t / kArrowSeconds of that displacement. Obstacle edits apply live (the run keeps its time).
  void setTime(double t);
  // The text of the wind arrow's label, empty when there is no wind (for tests and the legend).
  const std::string& windText() const { return windText_; }

 private:
  osg::ref_ptr<osg::Group> root_;
  void placeMoving();

  // A moving obstacle's t = 0 data, its arrow's transform and its entry in handles_.
  struct Moving {
    mpc::Obstacle obstacle;
    osg::ref_ptr<osg::MatrixTransform> node;
    size_t handle;
  };
  std::vector<Handle> handles_;
  std::vector<Moving> moving_;
  double zTop_ = 0.0;
  double time_ = 0.0;
  std::string windText_;
};

}  // namespace mpcui

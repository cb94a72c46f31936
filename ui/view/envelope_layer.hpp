#pragma once
// The Monte Carlo envelope of the planner view: every realisation's flown path of the last study
// (Compare > Monte Carlo...), thin and translucent so that where many runs went reads darker than
// where one strayed; runs that entered an obstacle are red. All runs share one osg::Geometry (one
// line strip primitive set per run, per-vertex colours), so a study of thousands of runs is one
// node and one draw call, and the view's cost does not grow with N beyond the vertices.
// GUI thread only; the paths come decimated from the study (MonteCarloDialog), in the paper frame.
#include <cstddef>
#include <vector>

#include <osg/Geometry>
#include <osg/Group>
#include <osg/ref_ptr>

#include "core/plant/vehicle.hpp"

namespace mpcui {

struct EnvelopePath {
  std::vector<mpc::Vec3> points;  // paper frame, decimated
  bool collided = false;
};

class EnvelopeLayer {
 public:
  EnvelopeLayer();
  osg::Group* root() const { return root_.get(); }

  // Replaces the envelope; paths with fewer than two points are left out.
  void set(const std::vector<EnvelopePath>& paths);
  void clear() { set({}); }
  // Line strips drawn (one per run), and of them the collided ones' count: for tests and legends.
  std::size_t lines() const { return lines_; }
  std::size_t collidedLines() const { return collided_; }
  std::size_t vertices() const;
  osg::Geometry* geometry() const { return geometry_.get(); }

  // Opaque hues; the drawn alpha is alpha(N) for a run that stayed clear, twice that for a run that
  // entered an obstacle.
  static osg::Vec4 colour();
  static osg::Vec4 collidedColour();
  static float alpha(std::size_t runs);

 private:
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Geometry> geometry_;
  std::size_t lines_ = 0, collided_ = 0;
};

}  // namespace mpcui

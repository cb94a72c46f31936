#pragma once
// The obstacles of the planner view. What a frame costs does not depend on how big the
// obstacles are and grows only linearly (and cheaply) with how many there are:
// - up to kBatchAbove obstacles, each is a transform over shared unit meshes (one per shape,
//   colour and level of detail); more are merged, kChunk neighbours to a mesh, each chunk drawn
//   as marks (a point per sphere, a line per cylinder, as wide as the obstacle on screen) while
//   its obstacles are a few pixels across (one point and one line when the whole chunk is) and
//   as meshes built the first time they are larger;
//   the few obstacles much larger than the others are drawn one by one there too;
// - the level of detail is chosen per frame by the obstacle's size on screen (coarse when a few
//   pixels wide, fine when it fills the view), never by its radius in metres;
// - labels are a few pixels high whatever the scale and are culled while their obstacle is
//   smaller on screen than the label, and created only when first drawn (the selected
//   obstacle's label is always drawn; in batched mode it is the only one);
// - picking is a ray test against the obstacles' true shapes, not against the meshes;
// - an update rebuilds only the obstacles whose drawing changed, so dragging one obstacle of
//   thousands touches one node;
// - moving obstacles are drawn where they are at the displayed time (setTime): each is a
//   transform of its own (in batched mode too, outside the merged chunks), and a new time only
//   moves those transforms, so a scene of still obstacles pays nothing per frame.
#include <map>
#include <tuple>
#include <vector>

#include <osg/Geode>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>

#include "core/plant/obstacle.hpp"

namespace mpcui {

class ObstacleLayer {
 public:
  ObstacleLayer();

  osg::Group* root() const { return root_.get(); }
  // Draws `obstacles`; infinite cylinders span paper z from `zTop` to `zBottom` (zTop < zBottom).
  void set(const std::vector<mpc::Obstacle>& obstacles, int selected, const std::vector<bool>& detected, double zTop,
           double zBottom, float labelPx);
  // The node drawing obstacle i when obstacles are drawn one by one (at most kBatchAbove of
  // them), else nullptr.
  osg::Node* node(int i) const;
  // Draws each moving obstacle at mpc::Obstacle::at(t) (the core's motion, the one the plant,
  // detection and controller use) from now on, including after later set() calls; t = 0 is the
  // scenario's own centres (editing, reset). Only transforms change: no geometry is rebuilt.
  void setTime(double t);
  double time() const { return time_; }
  // The obstacle a ray (paper frame, from `from` at t = 0 to `to` at t = 1) meets first as drawn
  // (cylinders cut at the drawn altitudes, moving ones where setTime drew them), or -1. From inside an obstacle, its far wall counts.
  int pick(const mpc::Vec3& from, const mpc::Vec3& to) const;

  static constexpr int kLevels = 3;
  // More obstacles than this are drawn as merged meshes of kChunk spatially close obstacles
  // each: a few dozen draw calls instead of thousands (what llvmpipe spends its time on).
  static constexpr size_t kBatchAbove = 200;
  static constexpr size_t kChunk = 128;
  // In batched mode, obstacles more than kOwnAboveTypical times the median radius (the
  // kOwnLargest largest of them) are drawn one by one, as in the one-by-one mode.
  static constexpr double kOwnAboveTypical = 8.0;
  static constexpr size_t kOwnLargest = 32;

  // Everything an obstacle's drawing depends on; equal keys draw the same thing.
  struct Key {
    mpc::ObstacleShape shape;
    double x, y, z, radius, zTop, zBottom;
    int index, alphaState;  // 0 undetected, 1 normal, 2 selected
    float labelPx;
    bool moving;  // moved by setTime
    bool own;     // drawn by its own node even in batched mode: moving, large (kOwnAboveTypical), a box or prism
    // A box's edges and heading, a prism's footprint (offset by x, y): the shapes that are not
    // a scaled unit mesh.
    double sizeX = 0, sizeY = 0, sizeZ = 0, yaw = 0;
    std::vector<Eigen::Vector2d> footprint;
    bool operator==(const Key& o) const;
  };

 private:
  osg::ref_ptr<osg::MatrixTransform> build(const Key& key, bool body) const;
  osg::Geode* mesh(mpc::ObstacleShape shape, int level, int colourIndex, int alphaState) const;
  osg::Geode* cage(mpc::ObstacleShape shape) const;
  void setSingles(const std::vector<Key>& keys);
  void setBatched(const std::vector<Key>& keys, int selected);
  osg::ref_ptr<osg::Node> buildChunk(const std::vector<int>& members) const;
  void placeMoving();

  // A moving obstacle: its t = 0 data (for Obstacle::at) and the transform that draws it.
  struct Moving {
    mpc::Obstacle obstacle;
    size_t index;
    osg::ref_ptr<osg::MatrixTransform> node;
  };

  osg::ref_ptr<osg::Group> root_, singles_, chunks_;
  std::vector<Key> keys_;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> nodes_;  // one-by-one mode
  bool batched_ = false;
  std::vector<std::vector<int>> chunkMembers_;  // batched mode: obstacle indices per chunk
  std::vector<int> chunkOf_;
  mutable std::map<std::tuple<int, int, int, int>, osg::ref_ptr<osg::Geode>> meshes_;
  mutable std::map<int, osg::ref_ptr<osg::Geode>> cages_;
  std::vector<Moving> moving_;
  std::vector<mpc::Vec3> shift_;  // per obstacle: where it is drawn minus its t = 0 centre
  // Boxes and prisms by index (others left as spheres): picked by their signed distance.
  std::vector<mpc::Obstacle> shaped_;
  double time_ = 0.0;
};

}  // namespace mpcui

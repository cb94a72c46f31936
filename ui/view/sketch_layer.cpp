#include "sketch_layer.hpp"

#include <cmath>

#include <osg/Depth>
#include <osg/Geode>
#include <osg/Point>

#include "ui/display_frame.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

namespace {

const osg::Vec4 kSketch(1.0f, 0.85f, 0.2f, 1.0f);     // the footprint being drawn
const osg::Vec4 kClosing(0.35f, 1.0f, 0.45f, 1.0f);   // the band to the first corner: a click closes
const osg::Vec4 kCorner(1.0f, 1.0f, 1.0f, 1.0f);      // a selected prism's or fence's corner handles

std::vector<osg::Vec3d> display(const std::vector<mpc::Vec3>& points) {
  std::vector<osg::Vec3d> out;
  out.reserve(points.size());
  for (const mpc::Vec3& p : points) out.push_back(toDisplay(p));
  return out;
}

void onTop(osg::Node* node) {
  osg::StateSet* ss = node->getOrCreateStateSet();
  ss->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
  ss->setRenderBinDetails(20, "RenderBin");
}

osg::ref_ptr<osg::Geometry> points(const std::vector<mpc::Vec3>& at, const osg::Vec4& colour, float sizePx) {
  osg::ref_ptr<osg::Geometry> g = lines(display(at), colour, GL_POINTS, 1.0f);
  g->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(sizePx));
  return g;
}

}  // namespace

SketchLayer::SketchLayer() : root_(new osg::Group), sketch_(new osg::Group), handles_(new osg::Group) {
  root_->setNodeMask(kMaskDraw);
  root_->addChild(sketch_);
  root_->addChild(handles_);
  onTop(root_.get());
}

mpc::Vec3 SketchLayer::cornerPosition(const mpc::Obstacle& o, size_t k, double planeZ) {
  const Eigen::Vector2d& v = o.vertices[k];
  return mpc::Vec3(o.center.x() + v.x(), o.center.y() + v.y(), std::isfinite(o.top) ? zFromAltitude(o.top) : planeZ);
}

void SketchLayer::setSketch(const std::vector<mpc::Vec3>& corners, const std::optional<mpc::Vec3>& pointer,
                            bool closing, float dpr) {
  sketch_->removeChildren(0, sketch_->getNumChildren());
  if (corners.empty()) return;
  auto* geode = new osg::Geode;
  if (corners.size() >= 2) geode->addDrawable(lines(display(corners), kSketch, GL_LINE_STRIP, 2.0f * dpr));
  if (closing) {
    geode->addDrawable(lines(display({corners.back(), corners.front()}), kClosing, GL_LINES, 3.0f * dpr));
    geode->addDrawable(points({corners.front()}, kClosing, 14.0f * dpr));
  } else if (pointer) {
    osg::ref_ptr<osg::Geometry> band = lines(display({corners.back(), *pointer}), kSketch, GL_LINES, 1.0f * dpr);
    geode->addDrawable(band);
  }
  geode->addDrawable(points(corners, kSketch, 9.0f * dpr));
  sketch_->addChild(geode);
}

std::optional<mpc::Vec3> SketchLayer::cornerPosition(const mpc::Scenario& scenario, const PickTarget& target,
                                                     double planeZ) {
  const auto i = static_cast<size_t>(target.index), k = static_cast<size_t>(target.corner);
  if (target.index < 0 || target.corner < 0) return std::nullopt;
  if (target.kind == PickTarget::Kind::Corner && i < scenario.obstacles.size() && k < scenario.obstacles[i].vertices.size())
    return cornerPosition(scenario.obstacles[i], k, planeZ);
  if (target.kind == PickTarget::Kind::FenceCorner && i < scenario.boundaries.size() &&
      k < scenario.boundaries[i].vertices.size()) {
    const Eigen::Vector2d& v = scenario.boundaries[i].vertices[k];
    return mpc::Vec3(v.x(), v.y(), planeZ);
  }
  return std::nullopt;
}

void SketchLayer::showCornersOf(const mpc::Scenario& scenario, int selectedObstacle, int selectedFence, double planeZ,
                                float dpr) {
  const auto o = static_cast<size_t>(selectedObstacle), f = static_cast<size_t>(selectedFence);
  size_t count = 0;
  cornersKind_ = PickTarget::Kind::None;
  cornersOf_ = -1;
  if (selectedObstacle >= 0 && o < scenario.obstacles.size() && scenario.obstacles[o].shape == mpc::ObstacleShape::Prism) {
    cornersKind_ = PickTarget::Kind::Corner;
    cornersOf_ = selectedObstacle;
    count = scenario.obstacles[o].vertices.size();
  } else if (selectedFence >= 0 && f < scenario.boundaries.size()) {
    cornersKind_ = PickTarget::Kind::FenceCorner;
    cornersOf_ = selectedFence;
    count = scenario.boundaries[f].vertices.size();
  }
  std::vector<mpc::Vec3> corners;
  for (size_t k = 0; k < count; ++k) corners.push_back(*cornerPosition(scenario, cornerTarget(k), planeZ));
  setCorners(corners, dpr);
}

void SketchLayer::setCorners(const std::vector<mpc::Vec3>& corners, float dpr) {
  corners_ = corners;
  handles_->removeChildren(0, handles_->getNumChildren());
  if (corners.empty()) return;
  auto* geode = new osg::Geode;
  geode->addDrawable(points(corners, osg::Vec4(0.1f, 0.1f, 0.12f, 1.0f), 11.0f * dpr));
  geode->addDrawable(points(corners, kCorner, 7.0f * dpr));
  handles_->addChild(geode);
}

}  // namespace mpcui

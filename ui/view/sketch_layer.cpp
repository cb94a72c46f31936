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
const osg::Vec4 kCorner(1.0f, 1.0f, 1.0f, 1.0f);      // a selected prism's corner handles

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

void SketchLayer::showCornersOf(const std::vector<mpc::Obstacle>& obstacles, int selected, double planeZ, float dpr) {
  std::vector<mpc::Vec3> corners;
  const bool prism = selected >= 0 && static_cast<size_t>(selected) < obstacles.size() &&
                     obstacles[static_cast<size_t>(selected)].shape == mpc::ObstacleShape::Prism;
  if (prism) {
    const mpc::Obstacle& o = obstacles[static_cast<size_t>(selected)];
    for (size_t k = 0; k < o.vertices.size(); ++k) corners.push_back(cornerPosition(o, k, planeZ));
  }
  cornersOf_ = prism ? selected : -1;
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

#include "motion_layer.hpp"

#include <cmath>
#include <cstdio>

#include <osg/Depth>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LineWidth>
#include <osg/Point>

#include "ui/display_frame.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/label_placer.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

namespace {

constexpr double kAbove = 0.45;       // m between a sphere's top and its arrow: over its label
constexpr double kBeside = 0.15;      // m between the rim and the knob, horizontally
constexpr double kStopBelow = 0.02;   // m/s per component: a handle dropped on its anchor stops
const osg::Vec4 kVelocityColour(1.0f, 0.95f, 0.25f, 1.0f);  // yellow: not a path, trail or plan hue
const osg::Vec4 kWindColour(0.45f, 0.75f, 1.0f, 1.0f);

// Shaft and a two-stroke head, display frame, appended to `v` as GL_LINES pairs.
void arrow(osg::Vec3Array* v, const mpc::Vec3& from, const mpc::Vec3& to) {
  const mpc::Vec3 d = to - from;
  const double length = d.norm();
  v->push_back(osg::Vec3(toDisplay(from)));
  v->push_back(osg::Vec3(toDisplay(to)));
  if (length < 1e-6) return;
  const mpc::Vec3 u = d / length;
  // The head opens in the plane of the arrow and the vertical (horizontal for a vertical arrow).
  mpc::Vec3 side = u.cross(mpc::Vec3::UnitZ());
  if (side.norm() < 1e-6) side = u.cross(mpc::Vec3::UnitX());
  side.normalize();
  const double head = std::min(0.25, 0.4 * length);
  for (double s : {1.0, -1.0}) {
    v->push_back(osg::Vec3(toDisplay(to)));
    v->push_back(osg::Vec3(toDisplay(to - head * u + 0.5 * head * s * side)));
  }
}

osg::ref_ptr<osg::Geometry> lines(osg::Vec3Array* v, const osg::Vec4& colour, float width) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  g->setVertexArray(v);
  auto* c = new osg::Vec4Array;
  c->push_back(colour);
  g->setColorArray(c, osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, static_cast<GLsizei>(v->size())));
  g->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(width));
  return g;
}

osg::ref_ptr<osg::Geometry> points(osg::Vec3Array* v, const osg::Vec4& colour, float size) {
  osg::ref_ptr<osg::Geometry> g = lines(v, colour, 1.0f);
  g->setPrimitiveSet(0, new osg::DrawArrays(GL_POINTS, 0, static_cast<GLsizei>(v->size())));
  g->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(size));
  return g;
}

}  // namespace

MotionLayer::MotionLayer() {
  root_ = new osg::Group;
  root_->setNodeMask(kMaskDraw);  // handles are picked in screen space (SceneView::pickObject)
  osg::StateSet* ss = root_->getOrCreateStateSet();
  unlit(ss);
  ss->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
  ss->setRenderBinDetails(18, "RenderBin");  // over the obstacles, under the labels
}

mpc::Vec3 MotionLayer::anchor(const mpc::Obstacle& o, double zTop) {
  // Beside the body as well as above it: from the Top view a knob over the centre hid under the
  // obstacle, and grabbing it moved the obstacle (issue 25). North-east of the rim, so that it is
  // off the body in the Top, Side and Iso views alike.
  const double beside = (o.radius + kBeside) / std::sqrt(2.0);
  const mpc::Vec3 offset(beside, beside, 0.0);
  if (o.shape == mpc::ObstacleShape::Sphere) return o.center - (o.radius + kAbove) * mpc::Vec3::UnitZ() + offset;
  return mpc::Vec3(o.center.x(), o.center.y(), zTop - kAbove) + offset;
}

mpc::Vec3 MotionLayer::velocityForHandle(const mpc::Obstacle& o, double zTop, const mpc::Vec3& tip) {
  mpc::Vec3 v = (tip - anchor(o, zTop)) / kArrowSeconds;
  if (v.head<2>().norm() < kStopBelow) v.head<2>().setZero();
  if (std::abs(v.z()) < kStopBelow) v.z() = 0.0;
  return v;
}

void MotionLayer::set(const std::vector<mpc::Obstacle>& obstacles, int selected, double zTop,
                      const mpc::WindParams& wind, const mpc::Vec3& windAnchor, double dpr) {
  root_->removeChildren(0, root_->getNumChildren());
  handles_.clear();
  moving_.clear();
  windText_.clear();
  zTop_ = zTop;
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;  // what does not move: still obstacles' knobs, the wind
  osg::ref_ptr<osg::Vec3Array> tips = new osg::Vec3Array;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const mpc::Obstacle& o = obstacles[i];
    const bool isSelected = static_cast<int>(i) == selected;
    if (!o.moves() && !isSelected) continue;
    const mpc::Vec3 from = anchor(o, zTop), to = handle(o, zTop);
    handles_.push_back({static_cast<int>(i), to});
    if (!o.moves()) {
      tips->push_back(osg::Vec3(toDisplay(to)));
      continue;
    }
    // Built at t = 0 in the display frame; the transform adds the obstacle's shift at the time.
    auto* own = new osg::Geode;
    auto* shaft = new osg::Vec3Array;
    arrow(shaft, from, to);
    own->addDrawable(lines(shaft, kVelocityColour, static_cast<float>(2.5 * dpr)));
    auto* tip = new osg::Vec3Array;
    tip->push_back(osg::Vec3(toDisplay(to)));
    own->addDrawable(points(tip, kVelocityColour, static_cast<float>(10.0 * dpr)));
    if (isSelected) {
      char text[64];
      std::snprintf(text, sizeof text, "%.2f m/s", o.velocity.norm());
      own->addDrawable(prioritised(label3d(text, toDisplay(to) + osg::Vec3d(0, 0, 0.08), kVelocityColour,
                                           static_cast<float>(12.0 * dpr), osgText::Text::LEFT_BOTTOM),
                                   LabelPriority::Velocity));
    }
    osg::ref_ptr<osg::MatrixTransform> node = new osg::MatrixTransform;
    node->addChild(own);
    root_->addChild(node.get());
    moving_.push_back({o, node, handles_.size() - 1});
  }
  placeMoving();
  if (!tips->empty()) geode->addDrawable(points(tips.get(), kVelocityColour, static_cast<float>(10.0 * dpr)));

  const bool windy = wind.mean != mpc::Vec3::Zero() || wind.turbulence != mpc::TurbulenceLevel::None ||
                     !wind.gusts.empty();
  if (windy) {
    char text[96];
    std::snprintf(text, sizeof text, "wind %.1f m/s%s%s%s", wind.mean.norm(),
                  wind.turbulence != mpc::TurbulenceLevel::None ? ", turbulence " : "",
                  wind.turbulence != mpc::TurbulenceLevel::None ? mpc::toString(wind.turbulence) : "",
                  wind.gusts.empty() ? "" : ", gusts");
    windText_ = text;
    // 1 m of arrow per m/s: a wind is usually a few m/s, a fraction of the scene.
    const mpc::Vec3 to = windAnchor + wind.mean;
    auto* w = new osg::Vec3Array;
    arrow(w, windAnchor, to);
    geode->addDrawable(lines(w, kWindColour, static_cast<float>(3.0 * dpr)));
    geode->addDrawable(prioritised(label3d(windText_, toDisplay(windAnchor) + osg::Vec3d(0, 0, 0.1), kWindColour,
                                           static_cast<float>(12.0 * dpr), osgText::Text::LEFT_BOTTOM),
                                   LabelPriority::Wind));
  }
  if (geode->getNumDrawables() > 0) root_->addChild(geode.get());
}

void MotionLayer::setTime(double t) {
  if (t == time_) return;
  time_ = t;
  placeMoving();
}

void MotionLayer::placeMoving() {
  for (Moving& m : moving_) {
    const mpc::Obstacle now = m.obstacle.at(time_);
    // A cylinder's arrow stays over the drawn span: only the axis's horizontal shift moves it.
    const mpc::Vec3 shift = anchor(now, zTop_) - anchor(m.obstacle, zTop_);
    m.node->setMatrix(osg::Matrix::translate(toDisplay(shift)));
    handles_[m.handle].position = handle(now, zTop_);
  }
}

}  // namespace mpcui

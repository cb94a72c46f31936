#include "envelope_layer.hpp"

#include <algorithm>
#include <cmath>

#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/Geode>
#include <osg/LineWidth>

#include "ui/display_frame.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

// Pale grey-white, not the live trail's cyan: the cloud of realisations reads apart from the run shown.
osg::Vec4 EnvelopeLayer::colour() { return osg::Vec4(0.88f, 0.88f, 0.95f, 1.0f); }
osg::Vec4 EnvelopeLayer::collidedColour() { return osg::Vec4(1.0f, 0.3f, 0.25f, 1.0f); }

float EnvelopeLayer::alpha(std::size_t runs) {
  // About 2.5 / sqrt(N): a handful of runs each stay readable, and thousands only add up to the
  // plain colour where most of them went (the envelope's core), a lone stray staying faint.
  const float a = 2.5f / std::sqrt(static_cast<float>(std::max<std::size_t>(runs, 1)));
  return std::clamp(a, 0.06f, 0.7f);
}

EnvelopeLayer::EnvelopeLayer() {
  root_ = new osg::Group;
  root_->setNodeMask(kMaskDraw);  // never picked: the envelope is not editable
  geometry_ = new osg::Geometry;
  geometry_->setUseDisplayList(false);
  geometry_->setUseVertexBufferObjects(true);
  geometry_->setVertexArray(new osg::Vec3Array);
  geometry_->setColorArray(new osg::Vec4Array, osg::Array::BIND_PER_VERTEX);
  auto* geode = new osg::Geode;
  geode->addDrawable(geometry_);
  root_->addChild(geode);
  osg::StateSet* ss = root_->getOrCreateStateSet();
  unlit(ss);
  ss->setMode(GL_BLEND, osg::StateAttribute::ON);
  ss->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
  // Depth-tested (hidden behind obstacles like the trail) but writing none: overlapping runs
  // blend instead of the first one drawn hiding the others.
  ss->setAttributeAndModes(new osg::Depth(osg::Depth::LEQUAL, 0.0, 1.0, false));
  ss->setAttributeAndModes(new osg::LineWidth(1.5f));
  ss->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
}

void EnvelopeLayer::set(const std::vector<EnvelopePath>& paths) {
  auto* v = new osg::Vec3Array;
  auto* c = new osg::Vec4Array;
  geometry_->removePrimitiveSet(0, geometry_->getNumPrimitiveSets());
  lines_ = collided_ = 0;
  std::size_t total = 0;
  for (const EnvelopePath& p : paths) total += p.points.size() >= 2 ? p.points.size() : 0;
  v->reserve(total);
  c->reserve(total);
  const float a = alpha(paths.size());
  for (const EnvelopePath& p : paths) {
    if (p.points.size() < 2) continue;
    const auto first = static_cast<GLint>(v->size());
    osg::Vec4 rgba = p.collided ? collidedColour() : colour();
    // Collided runs stand out over the clear ones: twice as opaque.
    rgba.a() = p.collided ? std::min(1.0f, 2.0f * a) : a;
    for (const mpc::Vec3& point : p.points) {
      v->push_back(osg::Vec3(toDisplay(point)));
      c->push_back(rgba);
    }
    geometry_->addPrimitiveSet(new osg::DrawArrays(GL_LINE_STRIP, first, static_cast<GLsizei>(p.points.size())));
    ++lines_;
    collided_ += p.collided ? 1 : 0;
  }
  geometry_->setVertexArray(v);
  geometry_->setColorArray(c, osg::Array::BIND_PER_VERTEX);
  geometry_->dirtyBound();
}

std::size_t EnvelopeLayer::vertices() const { return geometry_->getVertexArray()->getNumElements(); }

}  // namespace mpcui

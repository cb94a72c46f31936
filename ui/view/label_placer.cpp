#include "label_placer.hpp"

#include <algorithm>

#include <osg/Camera>
#include <osgUtil/CullVisitor>

namespace mpcui {

namespace {

// osgText keeps the glyphs' box protected; a member pointer taken in a derived class reads it.
struct TextBoxAccess : osgText::Text {
  static const osg::BoundingBox& of(const osgText::TextBase& t) {
    constexpr osg::BoundingBox osgText::TextBase::*box = &TextBoxAccess::_textBB;
    return t.*box;
  }
};

// The box of a label around its anchor from its glyphs' box (SCREEN_COORDS: one unit is one
// device pixel) and its alignment.
QRectF boxAround(const osgText::Text& text, const osg::Vec2d& anchor) {
  const osg::BoundingBox& bb = TextBoxAccess::of(text);
  const double w = bb.valid() ? bb.xMax() - bb.xMin() : 0.0;
  const double h = text.getCharacterHeight();
  double left = 0.0, bottom = 0.0;  // of the box, relative to the anchor (y up)
  switch (text.getAlignment()) {
    case osgText::Text::CENTER_TOP: case osgText::Text::CENTER_CENTER: case osgText::Text::CENTER_BOTTOM:
    case osgText::Text::CENTER_BASE_LINE: case osgText::Text::CENTER_BOTTOM_BASE_LINE: left = -w / 2; break;
    case osgText::Text::RIGHT_TOP: case osgText::Text::RIGHT_CENTER: case osgText::Text::RIGHT_BOTTOM:
    case osgText::Text::RIGHT_BASE_LINE: case osgText::Text::RIGHT_BOTTOM_BASE_LINE: left = -w; break;
    default: left = 0.0;
  }
  switch (text.getAlignment()) {
    case osgText::Text::LEFT_TOP: case osgText::Text::CENTER_TOP: case osgText::Text::RIGHT_TOP: bottom = -h; break;
    case osgText::Text::LEFT_CENTER: case osgText::Text::CENTER_CENTER: case osgText::Text::RIGHT_CENTER: bottom = -h / 2; break;
    default: bottom = 0.0;
  }
  const double x = anchor.x() + left + (bb.valid() ? bb.xMin() : 0.0);
  return QRectF(x, anchor.y() - (bottom + h), w, h);  // y down
}

class LabelCull : public osg::DrawableCullCallback {
 public:
  explicit LabelCull(int priority) : priority_(priority) {}
  using osg::DrawableCullCallback::cull;
  bool cull(osg::NodeVisitor* nv, osg::Drawable* drawable, osg::RenderInfo* /*info*/) const override {
    auto* cv = dynamic_cast<osgUtil::CullVisitor*>(nv);
    auto* text = dynamic_cast<osgText::Text*>(drawable);
    if (!cv || !text || !cv->getCurrentCamera()) return false;
    auto* placer = dynamic_cast<LabelPlacer*>(cv->getCurrentCamera()->getUserData());
    const osg::Viewport* vp = cv->getViewport();
    if (!placer || !vp) return false;
    const osg::Matrixd mvpw = *cv->getModelViewMatrix() * *cv->getProjectionMatrix() * vp->computeWindowMatrix();
    const osg::Vec4d clip = osg::Vec4d(text->getPosition(), 1.0) * (*cv->getModelViewMatrix() * *cv->getProjectionMatrix());
    if (clip.w() <= 0.0) return true;  // behind the eye
    const osg::Vec3d w = osg::Vec3d(text->getPosition()) * mvpw;
    const osg::Vec2d anchor(w.x(), vp->height() - w.y());
    return placer->record(text, boxAround(*text, anchor), priority_);
  }

 private:
  int priority_;
};

}  // namespace

void setLabelPriority(osgText::Text* text, LabelPriority priority) {
  text->setCullCallback(new LabelCull(static_cast<int>(priority)));
}

osg::ref_ptr<osgText::Text> prioritised(osg::ref_ptr<osgText::Text> text, LabelPriority priority) {
  setLabelPriority(text.get(), priority);
  return text;
}

void LabelPlacer::attach(osg::Camera* camera, LabelPlacer* placer) { camera->setUserData(placer); }

bool LabelPlacer::record(const osgText::Text* text, const QRectF& rect, int priority) {
  const bool hide = hidden_.count(text) > 0;
  frame_.push_back({text, rect, priority, !hide});
  return hide;
}

bool LabelPlacer::resolve() {
  std::vector<Label> order = frame_;
  std::stable_sort(order.begin(), order.end(), [](const Label& a, const Label& b) { return a.priority > b.priority; });
  std::set<const osgText::Text*> hide;
  std::vector<QRectF> kept;
  for (const Label& l : order) {
    // A label without glyphs ("") takes no room.
    if (l.rect.isEmpty()) continue;
    const bool meets = std::any_of(kept.begin(), kept.end(), [&](const QRectF& k) { return k.intersects(l.rect); });
    if (meets)
      hide.insert(l.text);
    else
      kept.push_back(l.rect);
  }
  last_ = std::move(frame_);
  frame_.clear();
  const bool changed = hide != hidden_;
  hidden_ = std::move(hide);
  return changed;
}

}  // namespace mpcui

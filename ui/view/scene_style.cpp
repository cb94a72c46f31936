#include "scene_style.hpp"

#include "ui/view/label_placer.hpp"

#include <QFile>
#include <cmath>
#include <cstdio>
#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/LightModel>
#include <osg/LineWidth>
#include <osg/ShapeDrawable>
#include <osgText/Font>
#include <osgUtil/CullVisitor>

namespace mpcui {

osgText::Font* sceneFont() {
  static osg::ref_ptr<osgText::Font> f = [] {
    for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                             "/usr/share/fonts/TTF/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
      if (QFile::exists(QString::fromLatin1(path))) {
        osg::ref_ptr<osgText::Font> loaded = osgText::readRefFontFile(path);
        if (loaded) return loaded;
      }
    }
    return osgText::Font::getDefaultFont();  // built-in, ugly but always there
  }();
  return f.get();
}

void unlit(osg::StateSet* ss) { ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE); }

void translucent(osg::StateSet* ss) {
  ss->setMode(GL_BLEND, osg::StateAttribute::ON);
  ss->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
  ss->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
  ss->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  ss->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
  auto* lm = new osg::LightModel;
  lm->setTwoSided(true);
  ss->setAttributeAndModes(lm);
}

osg::ref_ptr<osgText::Text> label3d(const std::string& text, const osg::Vec3d& at, const osg::Vec4& colour,
                                    float sizePx, osgText::Text::AlignmentType align) {
  osg::ref_ptr<osgText::Text> t = new osgText::Text;
  t->setFont(sceneFont());
  t->setCharacterSizeMode(osgText::Text::SCREEN_COORDS);
  t->setCharacterSize(sizePx);
  t->setAxisAlignment(osgText::Text::SCREEN);
  t->setAlignment(align);
  t->setColor(colour);
  t->setPosition(osg::Vec3(at));
  t->setText(text, osgText::String::ENCODING_UTF8);
  t->setDataVariance(osg::Object::STATIC);
  // Labels go last and ignore depth: always readable, and never blended under a translucent
  // obstacle, which tinted them.
  osg::StateSet* ss = t->getOrCreateStateSet();  // osgText 3.6 shares it through the font
  ss->setRenderBinDetails(20, "RenderBin");
  ss->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
  setLabelPriority(t.get(), LabelPriority::Grid);  // the builders raise their own (label_placer.hpp)
  return t;
}

osg::ref_ptr<osg::Geode> shapeGeode(osg::Shape* shape, const osg::Vec4& colour, float detail) {
  osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
  hints->setDetailRatio(detail);
  auto* d = new osg::ShapeDrawable(shape, hints.get());
  d->setColor(colour);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(d);
  return geode;
}

void ShownWhenFacing::operator()(osg::Node* node, osg::NodeVisitor* nv) {
  if (auto* cv = nv->asCullVisitor()) {
    osg::Vec3 look = cv->getLookVectorLocal();
    look.normalize();
    for (const Condition& c : conditions_) {
      const float d = std::abs(look * c.axis);
      if (d < c.minAbs || d > c.maxAbs) return;
    }
  }
  traverse(node, nv);
}

osg::ref_ptr<osg::Geometry> lines(const std::vector<osg::Vec3d>& vertices, const osg::Vec4& colour, GLenum mode,
                                  float width) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  auto* v = new osg::Vec3Array;
  for (const auto& p : vertices) v->push_back(osg::Vec3(p));
  auto* c = new osg::Vec4Array;
  c->push_back(colour);
  g->setVertexArray(v);
  g->setColorArray(c, osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(mode, 0, static_cast<GLsizei>(v->size())));
  osg::StateSet* ss = g->getOrCreateStateSet();
  unlit(ss);
  ss->setAttributeAndModes(new osg::LineWidth(width));
  if (colour.a() < 1.0f) translucent(ss);
  return g;
}

namespace {
std::string fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

}  // namespace

// The smallest of 1, 2, 5, 10, 20, 50, ... that is at least `atLeast` (and at least 1).
double niceStep(double atLeast) {
  for (double decade = 1.0;; decade *= 10.0)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade >= atLeast || !std::isfinite(atLeast)) return m * decade;
}

std::string metres(double v) {
  std::string s = fmt("%g", std::abs(v) < 1e-9 ? 0.0 : v);
  if (!s.empty() && s[0] == '-') s = "\xE2\x88\x92" + s.substr(1);
  return s;
}

}  // namespace mpcui

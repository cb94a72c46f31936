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
#include <osgUtil/Tessellator>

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

// The footprint's outline at two display heights: side quads, and caps cut into triangles by
// OSG's tessellator (a footprint need not be convex). Vertices relative to (x, y) in the paper
// frame; display y is -y.
osg::ref_ptr<osg::Geometry> extrusion(const std::vector<osg::Vec2d>& outline, double low, double high,
                                      const osg::Vec4& colour) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  auto* v = new osg::Vec3Array;
  auto* n = new osg::Vec3Array;
  const size_t m = outline.size();
  double area2 = 0;  // twice the signed area: the outward normal's side
  for (size_t i = 0; i < m; ++i) {
    const osg::Vec2d& a = outline[i];
    const osg::Vec2d& b = outline[(i + 1) % m];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  for (size_t i = 0; i < m; ++i) {
    const osg::Vec2d& a = outline[i];
    const osg::Vec2d& b = outline[(i + 1) % m];
    osg::Vec3 normal(static_cast<float>(b.y() - a.y()), static_cast<float>(a.x() - b.x()), 0.0f);
    if (area2 < 0) normal = -normal;
    normal.normalize();
    for (const osg::Vec3d& p : {osg::Vec3d(a.x(), a.y(), low), osg::Vec3d(b.x(), b.y(), low),
                                osg::Vec3d(b.x(), b.y(), high), osg::Vec3d(a.x(), a.y(), high)}) {
      v->push_back(osg::Vec3(p));
      n->push_back(normal);
    }
  }
  g->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, static_cast<GLsizei>(v->size())));
  for (const double z : {low, high}) {
    const auto first = static_cast<GLint>(v->size());
    for (const osg::Vec2d& p : outline) {
      v->push_back(osg::Vec3(osg::Vec3d(p.x(), p.y(), z)));
      n->push_back(osg::Vec3(0.0f, 0.0f, z == high ? 1.0f : -1.0f));
    }
    g->addPrimitiveSet(new osg::DrawArrays(osg::PrimitiveSet::POLYGON, first, static_cast<GLsizei>(m)));
  }
  g->setVertexArray(v);
  g->setNormalArray(n, osg::Array::BIND_PER_VERTEX);
  auto* c = new osg::Vec4Array(1);
  (*c)[0] = colour;
  g->setColorArray(c, osg::Array::BIND_OVERALL);
  osg::ref_ptr<osgUtil::Tessellator> cut = new osgUtil::Tessellator;
  cut->setTessellationType(osgUtil::Tessellator::TESS_TYPE_POLYGONS);
  cut->setWindingType(osgUtil::Tessellator::TESS_WINDING_ODD);
  cut->retessellatePolygons(*g);
  return g;
}

}  // namespace mpcui

#include "scene_style.hpp"

#include <QFile>
#include <cmath>
#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/LightModel>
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

}  // namespace mpcui

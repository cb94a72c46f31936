#pragma once
// Drawing helpers shared by the planner view's scene-graph builders (scene content, obstacle
// layer): the label font, state sets and the screen-sized 3D label.
#include <string>

#include <osg/Geode>
#include <osg/Shape>
#include <osg/StateSet>
#include <osgText/Text>

namespace mpcui {

osgText::Font* sceneFont();
void unlit(osg::StateSet* ss);
// Blended, writing no depth, both faces lit: obstacles read as volumes the path passes through.
void translucent(osg::StateSet* ss);
// A label `sizePx` device pixels high whatever the zoom (SCREEN_COORDS), facing the screen,
// drawn last without depth test.
osg::ref_ptr<osgText::Text> label3d(const std::string& text, const osg::Vec3d& at, const osg::Vec4& colour,
                                    float sizePx, osgText::Text::AlignmentType align);
osg::ref_ptr<osg::Geode> shapeGeode(osg::Shape* shape, const osg::Vec4& colour, float detail);

}  // namespace mpcui

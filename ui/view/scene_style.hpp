#pragma once
// Drawing helpers shared by the planner view's scene-graph builders (scene content, obstacle
// layer): the label font, state sets and the screen-sized 3D label.
#include <string>
#include <vector>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/NodeCallback>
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
// Unlit lines (or points) through `vertices` in one colour, `width` device pixels wide; blended
// when the colour is translucent.
osg::ref_ptr<osg::Geometry> lines(const std::vector<osg::Vec3d>& vertices, const osg::Vec4& colour, GLenum mode,
                                  float width);
// The footprint `outline` (display x, y; either orientation, convex or not) extruded from display
// height `low` to `high`: side quads and caps cut into triangles by OSG's tessellator, with normals.
osg::ref_ptr<osg::Geometry> extrusion(const std::vector<osg::Vec2d>& outline, double low, double high,
                                      const osg::Vec4& colour);
// The smallest of 1, 2, 5, 10, 20, 50, ... that is at least `atLeast` (and at least 1).
double niceStep(double atLeast);
// A length for a label ("%g"), with a Unicode minus so that negative numbers read cleanly.
std::string metres(double v);

// A cull callback that draws its node only while the camera looks at it from the side it is
// meant to be read from: for each condition, |look . axis| (look and axis in the node's frame)
// must lie within [minAbs, maxAbs]. Labels of the ground grid are hidden while the grid is seen
// edge-on (they would print on one line over the path), the altitude ruler's while it is seen
// end-on from above (every tick on one spot), an axis name while its axis points at the viewer.
class ShownWhenFacing : public osg::NodeCallback {
 public:
  struct Condition {
    osg::Vec3 axis;  // unit
    float minAbs, maxAbs;
  };
  explicit ShownWhenFacing(std::vector<Condition> conditions) : conditions_(std::move(conditions)) {}
  void operator()(osg::Node* node, osg::NodeVisitor* nv) override;

 private:
  std::vector<Condition> conditions_;
};

// Thresholds for ShownWhenFacing: edge-on within about 15 degrees, end-on within about 25.
constexpr float kEdgeOn = 0.26f;
constexpr float kEndOn = 0.9f;

}  // namespace mpcui

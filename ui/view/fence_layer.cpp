#include "fence_layer.hpp"

#include <osg/LineStipple>

#include "ui/display_frame.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

osg::Vec4 colours::fence() { return {0.35f, 0.9f, 0.45f, 0.9f}; }
osg::Vec4 colours::fenceWall() { return {0.35f, 0.9f, 0.45f, 0.16f}; }

osg::ref_ptr<osg::Geode> fenceGeode(const std::vector<mpc::Boundary>& fences, double lowZ, double highZ, double planeZ,
                                    float dpr) {
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  const auto at = [](const Eigen::Vector2d& v, double z) { return toDisplay(mpc::Vec3(v.x(), v.y(), z)); };
  for (const mpc::Boundary& b : fences) {
    std::vector<osg::Vec3d> foot, plane, walls;
    for (size_t k = 0; k < b.vertices.size(); ++k) {
      const Eigen::Vector2d& v = b.vertices[k];
      const Eigen::Vector2d& w = b.vertices[(k + 1) % b.vertices.size()];
      foot.push_back(at(v, lowZ));
      plane.push_back(at(v, planeZ));
      for (const osg::Vec3d& q : {at(v, lowZ), at(w, lowZ), at(w, highZ), at(v, highZ)}) walls.push_back(q);
    }
    // Blended, unlit and both faces: the wall reads the same from inside and outside the fence.
    osg::ref_ptr<osg::Geometry> wall = lines(walls, colours::fenceWall(), GL_QUADS, 1.0f);
    osg::StateSet* ss = wall->getOrCreateStateSet();
    ss->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    translucent(ss);
    unlit(ss);
    geode->addDrawable(wall);
    geode->addDrawable(lines(foot, colours::fence(), GL_LINE_LOOP, 2.0f * dpr));
    if (planeZ != lowZ) {
      osg::ref_ptr<osg::Geometry> dashed = lines(plane, colours::fence(), GL_LINE_LOOP, 2.0f * dpr);
      dashed->getOrCreateStateSet()->setAttributeAndModes(new osg::LineStipple(3, 0xF0F0));
      geode->addDrawable(dashed);
    }
  }
  return geode;
}

}  // namespace mpcui

#include "fence_layer.hpp"

#include <cmath>
#include <limits>

#include <osg/LineStipple>

#include "ui/display_frame.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

osg::Vec4 colours::fence() { return {0.35f, 0.9f, 0.45f, 0.9f}; }
osg::Vec4 colours::fenceWall() { return {0.35f, 0.9f, 0.45f, 0.16f}; }

osg::ref_ptr<osg::Geode> fenceGeode(const std::vector<mpc::Boundary>& fences, double lowZ, double highZ, double planeZ,
                                    float dpr, int selected) {
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  const auto at = [](const Eigen::Vector2d& v, double z) { return toDisplay(mpc::Vec3(v.x(), v.y(), z)); };
  for (size_t f = 0; f < fences.size(); ++f) {
    const mpc::Boundary& b = fences[f];
    const bool chosen = static_cast<int>(f) == selected;
    const osg::Vec4 outline = chosen ? colours::selection() : colours::fence();
    const float width = (chosen ? 3.0f : 2.0f) * dpr;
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
    geode->addDrawable(lines(foot, outline, GL_LINE_LOOP, width));
    if (planeZ != lowZ) {
      osg::ref_ptr<osg::Geometry> dashed = lines(plane, outline, GL_LINE_LOOP, width);
      dashed->getOrCreateStateSet()->setAttributeAndModes(new osg::LineStipple(3, 0xF0F0));
      geode->addDrawable(dashed);
    }
  }
  return geode;
}

int fenceAlongRay(const std::vector<mpc::Boundary>& fences, double lowZ, double highZ, const mpc::Vec3& from,
                  const mpc::Vec3& to) {
  const mpc::Vec3 dir = to - from;
  const Eigen::Vector2d o = from.head<2>(), d = dir.head<2>();
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  double nearest = std::numeric_limits<double>::infinity();
  int hit = -1;
  for (size_t f = 0; f < fences.size(); ++f) {
    const std::vector<Eigen::Vector2d>& v = fences[f].vertices;
    for (size_t k = 0; k < v.size(); ++k) {
      // The ray's ground track against edge a-b: o + t d = a + s e, 0 <= s <= 1, t >= 0.
      const Eigen::Vector2d a = v[k], e = v[(k + 1) % v.size()] - a;
      const double denom = cross(d, e);
      if (std::abs(denom) < 1e-12) continue;  // parallel, or looking straight down (the outline's pixel test)
      const double t = cross(a - o, e) / denom, s = cross(a - o, d) / denom;
      const double z = from.z() + t * dir.z();
      if (t < 0.0 || s < 0.0 || s > 1.0 || z > lowZ || z < highZ || t >= nearest) continue;
      nearest = t;
      hit = static_cast<int>(f);
    }
  }
  return hit;
}

}  // namespace mpcui

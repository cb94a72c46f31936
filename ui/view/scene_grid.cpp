// The ground grid at the edit plane's altitude, its metric labels, the altitude ruler and the
// Side view's distance scale, each group of labels shown only where it can be read.
#include <algorithm>
#include <cmath>

#include "ui/display_frame.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/label_placer.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

void SceneContent::setGrid(double planeZ, const mpc::Vec3& lo, const mpc::Vec3& hi) {
  gridPlaneZ_ = planeZ;
  contentLo_ = lo;
  contentHi_ = hi;
  grid_->removeChildren(0, grid_->getNumChildren());

  // At most ~100 lines a side whatever the extent (a 5 km geofence, a 47 km sphere): 1 m up to
  // 40 m, then 5, 10, 20, 50, 100, ... m.
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double step = extent > 40 ? std::max(5.0, niceStep(extent / 100.0)) : 1.0;
  const double x0 = std::floor(lo.x() / step) * step - 2 * step, x1 = std::ceil(hi.x() / step) * step + 2 * step;
  const double y0 = std::floor(lo.y() / step) * step - 2 * step, y1 = std::ceil(hi.y() / step) * step + 2 * step;
  std::vector<osg::Vec3d> minor, major;
  auto at = [planeZ](double x, double y) { return toDisplay(mpc::Vec3(x, y, planeZ)); };
  for (double x = x0; x <= x1 + 1e-9; x += step) {
    auto& dst = std::fmod(std::abs(x), 5 * step) < 1e-9 ? major : minor;
    dst.push_back(at(x, y0));
    dst.push_back(at(x, y1));
  }
  for (double y = y0; y <= y1 + 1e-9; y += step) {
    auto& dst = std::fmod(std::abs(y), 5 * step) < 1e-9 ? major : minor;
    dst.push_back(at(x0, y));
    dst.push_back(at(x1, y));
  }
  auto* geode = new osg::Geode;
  geode->addDrawable(lines(minor, {0.32f, 0.34f, 0.38f, 1.0f}, GL_LINES, px(1.0)));
  geode->addDrawable(lines(major, {0.48f, 0.5f, 0.56f, 1.0f}, GL_LINES, px(1.5)));
  grid_->addChild(geode);
  // Each group of labels is drawn only where it can be read (ShownWhenFacing): the plane's labels
  // not while the plane is seen edge-on (the Side view put them on one line with the path), the
  // ruler's not from straight above (the Top view stacked its ticks on one spot), and the side
  // scale (x and y along the ruler's foot) only while the plane is edge-on.
  const osg::Vec3 up(0, 0, 1);
  const auto labelGroup = [&](std::vector<ShownWhenFacing::Condition> when) {
    auto* g = new osg::Geode;
    g->setCullCallback(new ShownWhenFacing(std::move(when)));
    grid_->addChild(g);
    return g;
  };
  osg::Geode* planeLabels = labelGroup({{up, kEdgeOn, 1.0f}});
  // Metric labels: x along the far-y edge (the bottom of the Top view), y along the low-x edge.
  const float labelPx = px(13.0);
  const osg::Vec4 lc(0.7f, 0.72f, 0.78f, 1.0f);
  // About eight labels per edge: each osgText costs ~0.1 ms per frame on llvmpipe.
  const int labelEvery = std::max(1, static_cast<int>(std::ceil((x1 - x0) / step / 8.0)));
  int k = 0;
  for (double x = x0; x <= x1 + 1e-9; x += step, ++k) {
    if (k % labelEvery) continue;
    planeLabels->addDrawable(label3d(metres(x), at(x, y1 + 0.35 * step), lc, labelPx, osgText::Text::CENTER_CENTER));
  }
  k = 0;
  for (double y = y0; y <= y1 + 1e-9; y += step, ++k) {
    // Not at y0: the altitude ruler stands in that corner, and its label at the edit plane's
    // altitude would print over this one.
    if (k % labelEvery || k == 0) continue;
    planeLabels->addDrawable(label3d(metres(y), at(x0 - 0.35 * step, y), lc, labelPx, osgText::Text::CENTER_CENTER));
  }
  planeLabels->addDrawable(label3d("x [m]", at(x1 + 0.6 * step, y1 + 0.35 * step), lc, labelPx, osgText::Text::LEFT_CENTER));
  planeLabels->addDrawable(label3d("y [m]", at(x0 - 0.35 * step, y1 + 0.9 * step), lc, labelPx, osgText::Text::CENTER_CENTER));
  // Not from above either: in the Top view it ran off the view's left edge, and the toolbar
  // shows the edit plane's altitude anyway.
  labelGroup({{up, kEdgeOn, kEndOn}})
      ->addDrawable(prioritised(label3d("edit plane: altitude " + metres(altitudeFromZ(planeZ)) + " m  (z = " + metres(planeZ) + " m)",
                            at(x1, y0 - 0.5 * step), lc, labelPx, osgText::Text::RIGHT_CENTER), LabelPriority::PlaneNote));
  // Altitude ruler at the far corner: the depth cue the flat grid lacks, and the scale of the
  // Side view, where the grid is seen edge-on.
  {
    // 1 m ticks, coarser (2, 5, 10, 20 ... m) so that there are at most ~12 labels.
    const double zSpan = std::max(hi.z(), planeZ) - std::min({lo.z(), planeZ, 0.0}) + 2.0;
    const double zStep = niceStep(zSpan / 12.0);
    // paper z: smaller = higher
    const double zHigh = std::floor((std::min({lo.z(), planeZ, 0.0}) - zStep) / zStep) * zStep;
    const double zLow = std::ceil((std::max(hi.z(), planeZ) + zStep) / zStep) * zStep;
    osg::Geode* rulerGroup = labelGroup({{up, 0.0f, kEndOn}});
    std::vector<osg::Vec3d> ruler{toDisplay(mpc::Vec3(x0, y0, zHigh)), toDisplay(mpc::Vec3(x0, y0, zLow))};
    const double tick = 0.15 * step;
    for (double z = zHigh; z <= zLow + 1e-9 * zStep; z += zStep) {
      ruler.push_back(toDisplay(mpc::Vec3(x0, y0, z)));
      ruler.push_back(toDisplay(mpc::Vec3(x0 - tick, y0, z)));
      rulerGroup->addDrawable(prioritised(label3d(metres(altitudeFromZ(z)) + " ", toDisplay(mpc::Vec3(x0 - tick, y0, z)),
                                                  lc, labelPx, osgText::Text::RIGHT_CENTER),
                                          LabelPriority::Ruler));
    }
    rulerGroup->addDrawable(lines(ruler, {0.55f, 0.6f, 0.68f, 1.0f}, GL_LINES, px(1.5)));
    rulerGroup->addDrawable(prioritised(label3d("altitude [m]", toDisplay(mpc::Vec3(x0, y0, zHigh - 0.4 * zStep)), lc,
                                                labelPx, osgText::Text::CENTER_BOTTOM),
                                        LabelPriority::Axis));
    // The side scale: the horizontal distances of the Side view, under the ruler's foot, x ticks
    // while x runs across the screen and y ticks while y does.
    const osg::Vec3 east(0, -1, 0);  // display y of the paper's +y (diag(1, -1, -1))
    osg::Geode* sideX = labelGroup({{up, 0.0f, kEdgeOn}, {osg::Vec3(1, 0, 0), 0.0f, kEndOn}});
    osg::Geode* sideY = labelGroup({{up, 0.0f, kEdgeOn}, {east, 0.0f, kEndOn}});
    const double foot = zLow + 0.6 * zStep;  // below the lowest tick (paper z grows downwards)
    k = 0;
    for (double x = x0; x <= x1 + 1e-9; x += step, ++k) {
      if (k % labelEvery == 0) sideX->addDrawable(label3d(metres(x), toDisplay(mpc::Vec3(x, y0, foot)), lc, labelPx, osgText::Text::CENTER_CENTER));
    }
    sideX->addDrawable(label3d("x [m]", toDisplay(mpc::Vec3(x1 + 0.6 * step, y0, foot)), lc, labelPx, osgText::Text::LEFT_CENTER));
    k = 0;
    for (double y = y0; y <= y1 + 1e-9; y += step, ++k) {
      if (k % labelEvery == 0) sideY->addDrawable(label3d(metres(y), toDisplay(mpc::Vec3(x0, y, foot)), lc, labelPx, osgText::Text::CENTER_CENTER));
    }
    sideY->addDrawable(label3d("y [m]", toDisplay(mpc::Vec3(x0, y1 + 0.6 * step, foot)), lc, labelPx, osgText::Text::LEFT_CENTER));
  }
  rebuildObstacleGeometry();  // cylinders span the content's altitudes
}

}  // namespace mpcui

#include "scene_content.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <QFile>
#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/Geode>
#include <osg/LightModel>
#include <osg/LineStipple>
#include <osg/LineWidth>
#include <osg/Point>
#include <osg/PolygonMode>
#include <osg/ShapeDrawable>
#include <osg/ValueObject>
#include <osgText/Font>

#include "ui/display_frame.hpp"
#include "ui/view/envelope_layer.hpp"
#include "ui/view/estimate_layer.hpp"
#include "ui/view/fence_layer.hpp"
#include "ui/view/sketch_layer.hpp"
#include "ui/view/motion_layer.hpp"
#include "ui/view/obstacle_layer.hpp"
#include "ui/view/label_placer.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

namespace colours {
osg::Vec4 background() { return {0.11f, 0.12f, 0.15f, 1.0f}; }
osg::Vec4 path() { return {1.0f, 0.62f, 0.10f, 1.0f}; }
osg::Vec4 handle() { return {1.0f, 0.85f, 0.60f, 1.0f}; }
osg::Vec4 handleSelected() { return {1.0f, 1.0f, 0.2f, 1.0f}; }
osg::Vec4 obstacle(int index) {
  // Blue, green, violet, teal, lime, pink: none near orange (path), red (trail inside), magenta
  // (plan) or the selection yellow, so each stays recognisable when blended.
  static const osg::Vec4 palette[] = {
      {0.25f, 0.55f, 1.00f, 1.0f}, {0.25f, 0.85f, 0.35f, 1.0f}, {0.62f, 0.42f, 1.00f, 1.0f},
      {0.15f, 0.80f, 0.80f, 1.0f}, {0.65f, 0.90f, 0.20f, 1.0f}, {1.00f, 0.55f, 0.80f, 1.0f}};
  const int n = static_cast<int>(sizeof(palette) / sizeof(palette[0]));
  return palette[((index % n) + n) % n];
}
osg::Vec4 selection() { return {1.0f, 1.0f, 0.25f, 1.0f}; }
osg::Vec4 trail() { return {0.55f, 0.95f, 1.0f, 1.0f}; }
osg::Vec4 trailInside() { return {1.0f, 0.12f, 0.12f, 1.0f}; }
osg::Vec4 prediction() { return {1.0f, 0.25f, 0.95f, 1.0f}; }
osg::Vec4 detection() { return {0.5f, 0.75f, 1.0f, 0.35f}; }
}  // namespace colours

namespace {

osg::ref_ptr<osg::Geometry> dynamicStrip(float width, bool perVertexColour) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setDataVariance(osg::Object::DYNAMIC);
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  g->setVertexArray(new osg::Vec3Array);
  g->setColorArray(new osg::Vec4Array, perVertexColour ? osg::Array::BIND_PER_VERTEX : osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINE_STRIP, 0, 0));
  osg::StateSet* ss = g->getOrCreateStateSet();
  unlit(ss);
  ss->setAttributeAndModes(new osg::LineWidth(width));
  // Trail and plan lie on the path they follow: drawn after it with LEQUAL they win the tie.
  // They also come after the translucent obstacles (bin 10), which write no depth, so the
  // stretch flown inside an obstacle is drawn unblended, in full red.
  ss->setAttributeAndModes(new osg::Depth(osg::Depth::LEQUAL));
  ss->setRenderBinDetails(15, "RenderBin");
  return g;
}


}  // namespace

SceneContent::SceneContent() {
  root_ = new osg::Group;
  grid_ = new osg::Group;
  axes_ = new osg::Group;
  reference_ = new osg::Group;
  obstacles_ = std::make_unique<ObstacleLayer>();
  vehicle_ = new osg::MatrixTransform;
  detection_ = new osg::MatrixTransform;

  grid_->setNodeMask(kMaskDraw);
  axes_->setNodeMask(kMaskDraw);
  vehicle_->setNodeMask(kMaskDraw);
  detection_->setNodeMask(0);  // shown only when the range is finite
  reference_->setNodeMask(kMaskDraw | kMaskPick);

  // The grid is drawn first and writes no depth: it reads as the ground under everything and
  // never hides the lower half of an obstacle or a path lying on the edit plane.
  osg::StateSet* gs = grid_->getOrCreateStateSet();
  gs->setRenderBinDetails(-1, "RenderBin");
  gs->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
  unlit(gs);

  root_->addChild(grid_);
  root_->addChild(axes_);
  root_->addChild(reference_);
  root_->addChild(vehicle_);

  trail_ = dynamicStrip(3.0f, true);
  auto* trailGeode = new osg::Geode;
  trailGeode->addDrawable(trail_);
  trailGeode->setNodeMask(kMaskDraw);
  root_->addChild(trailGeode);

  prediction_ = dynamicStrip(2.0f, false);
  static_cast<osg::Vec4Array*>(prediction_->getColorArray())->push_back(colours::prediction());
  prediction_->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, 0));
  prediction_->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(5.0f));
  auto* predictionGeode = new osg::Geode;
  predictionGeode->addDrawable(prediction_);
  predictionGeode->setNodeMask(kMaskDraw);
  root_->addChild(predictionGeode);

  overlays_ = new osg::Group;
  overlays_->setNodeMask(kMaskDraw);
  root_->addChild(overlays_);
  envelope_ = std::make_unique<EnvelopeLayer>();
  root_->addChild(envelope_->root());

  // Translucent things last in the graph; the transparent bin sorts them anyway.
  root_->addChild(obstacles_->root());
  selectionDrop_ = new osg::Group;
  selectionDrop_->setNodeMask(kMaskDraw);
  root_->addChild(selectionDrop_);
  motion_ = std::make_unique<MotionLayer>();
  root_->addChild(motion_->root());
  boundaries_ = new osg::Group;
  boundaries_->setNodeMask(kMaskDraw);
  root_->addChild(boundaries_);
  root_->addChild(detection_);

  buildAxes();
  buildVehicle();
  estimate_ = std::make_unique<EstimateLayer>(vehicleSize_.get());
  root_->addChild(estimate_->root());
  sketch_ = std::make_unique<SketchLayer>();
  root_->addChild(sketch_->root());

  // Wire sphere of radius 1, scaled to the detection range: 3 great circles and 2 latitudes.
  std::vector<osg::Vec3d> v;
  const int n = 72;
  auto ring = [&](auto point) {
    for (int i = 0; i < n; ++i) {
      v.push_back(point(2 * M_PI * i / n));
      v.push_back(point(2 * M_PI * (i + 1) / n));
    }
  };
  ring([](double a) { return osg::Vec3d(std::cos(a), std::sin(a), 0); });
  ring([](double a) { return osg::Vec3d(std::cos(a), 0, std::sin(a)); });
  ring([](double a) { return osg::Vec3d(0, std::cos(a), std::sin(a)); });
  for (double lat : {-0.5, 0.5}) {
    const double r = std::sqrt(1 - lat * lat);
    ring([r, lat](double a) { return osg::Vec3d(r * std::cos(a), r * std::sin(a), lat); });
  }
  auto* dg = new osg::Geode;
  dg->addDrawable(lines(v, colours::detection(), GL_LINES, 1.0f));
  detection_->addChild(dg);
}

SceneContent::~SceneContent() = default;

void SceneContent::buildAxes() {
  // The paper's axes at its origin, 1 m long; z is drawn pointing down, because it does.
  const osg::Vec3d o = toDisplay(mpc::Vec3::Zero());
  const struct {
    mpc::Vec3 dir;
    osg::Vec4 colour;
    const char* name;
  } axes[] = {{mpc::Vec3::UnitX(), {1.0f, 0.3f, 0.3f, 1.0f}, "x"},
              {mpc::Vec3::UnitY(), {0.4f, 1.0f, 0.4f, 1.0f}, "y"},
              {mpc::Vec3::UnitZ(), {0.45f, 0.6f, 1.0f, 1.0f}, "z"}};  // its arrow points down; the legend says so
  auto* geode = new osg::Geode;
  for (const auto& a : axes) {
    const osg::Vec3d tip = toDisplay(a.dir);
    geode->addDrawable(lines({o, tip}, a.colour, GL_LINES, px(2.5)));
    // Arrow head: a small cone pointing along the axis.
    auto* cone = new osg::Cone(osg::Vec3(tip), 0.05f, 0.15f);
    osg::Quat q;
    q.makeRotate(osg::Vec3d(0, 0, 1), tip - o);
    cone->setRotation(q);
    osg::ref_ptr<osg::Geode> head = shapeGeode(cone, a.colour, 0.5f);
    unlit(head->getOrCreateStateSet());
    axes_->addChild(head);
    // Each name on its own, hidden while its axis points at the viewer: the Top view's z name
    // printed on the origin, over the start label.
    auto* name = new osg::Geode;
    name->addDrawable(prioritised(label3d(a.name, tip * 1.15, a.colour, static_cast<float>(15.0 * dpr_), osgText::Text::LEFT_CENTER),
                                  LabelPriority::Axis));
    osg::Vec3 axis(tip - o);
    axis.normalize();
    name->setCullCallback(new ShownWhenFacing({{axis, 0.0f, kEndOn}}));
    axes_->addChild(name);
  }
  axes_->addChild(geode);
}

void SceneContent::buildVehicle() {
  // Built in the paper's body axes (x forward, y right, z DOWN) and placed by
  // bodyPoseToDisplay, so the rotors, at negative body z, sit on top when the vehicle hovers.
  auto* model = new osg::Group;
  const float arm = 0.30f;  // m, centre to rotor
  const osg::Vec4 frame(0.85f, 0.87f, 0.9f, 1.0f), front(1.0f, 0.35f, 0.2f, 1.0f), back(0.3f, 0.3f, 0.35f, 1.0f);
  auto* hub = new osg::Box(osg::Vec3(0, 0, 0), 0.14f, 0.14f, 0.06f);
  model->addChild(shapeGeode(hub, frame, 0.5f));
  for (int k = 0; k < 2; ++k) {
    auto* bar = new osg::Box(osg::Vec3(0, 0, 0), 2 * arm, 0.03f, 0.02f);
    bar->setRotation(osg::Quat(M_PI / 4 + k * M_PI / 2, osg::Vec3(0, 0, 1)));
    model->addChild(shapeGeode(bar, frame, 0.5f));
  }
  for (int k = 0; k < 4; ++k) {
    const double a = M_PI / 4 + k * M_PI / 2;  // rotors on the diagonals: "X" configuration
    const osg::Vec3 c(static_cast<float>(arm * std::cos(a)), static_cast<float>(arm * std::sin(a)), -0.03f);
    auto* rotor = new osg::Cylinder(c, 0.11f, 0.012f);
    model->addChild(shapeGeode(rotor, std::cos(a) > 0 ? front : back, 0.6f));
  }
  // Heading mark: a cone ahead of the hub, pointing along body x.
  auto* nose = new osg::Cone(osg::Vec3(0.16f, 0, 0), 0.04f, 0.14f);
  nose->setRotation(osg::Quat(M_PI / 2, osg::Vec3(0, 1, 0)));
  model->addChild(shapeGeode(nose, front, 0.6f));
  // Scaled up in updateHandleScale when it would be smaller on screen than a marker.
  vehicleSize_ = new osg::MatrixTransform;
  vehicleSize_->addChild(model);
  vehicle_->addChild(vehicleSize_);
  // A screen-sized dot drawn through everything, so the (0.6 m) vehicle is found at any zoom.
  {
    osg::ref_ptr<osg::Geometry> dot = lines({osg::Vec3d()}, {1.0f, 1.0f, 1.0f, 0.55f}, GL_POINTS, 1.0f);
    osg::StateSet* ds = dot->getOrCreateStateSet();
    ds->setAttributeAndModes(new osg::Point(11.0f));
    ds->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
    ds->setRenderBinDetails(19, "RenderBin");
    vehicleMarker_ = dot;
    auto* g = new osg::Geode;
    g->addDrawable(dot);
    vehicle_->addChild(g);
  }
  vehicle_->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
  setVehicle(mpc::VehicleState{});
}

void SceneContent::setDevicePixelRatio(double devicePixelRatio) {
  if (devicePixelRatio == dpr_) return;
  dpr_ = devicePixelRatio;
  vehicleMarker_->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(px(11.0)));
  trail_->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(px(3.0)));
  prediction_->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(px(2.0)));
  prediction_->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(px(5.0)));
  axes_->removeChildren(0, axes_->getNumChildren());
  buildAxes();
  setGrid(gridPlaneZ_, contentLo_, contentHi_);  // rebuilds the grid's and obstacles' labels
  const std::vector<OverlayPath> overlays = overlayData_;
  setOverlays(overlays);
}

void SceneContent::setBoundaries(const std::vector<mpc::Boundary>& boundaries, double ground, double ceiling,
                                 int selected) {
  boundaries_->removeChildren(0, boundaries_->getNumChildren());
  fenceData_ = boundaries;
  if (boundaries.empty()) return;
  // Altitudes (-z): the walls stand on the ground (the grid without one) and reach the ceiling
  // (without one, a few metres above the highest of the content and the grid).
  const double plane = altitudeFromZ(gridPlaneZ_);
  const double low = std::isfinite(ground) ? std::min(ground, plane) : plane;
  const double high = std::isfinite(ceiling) ? ceiling : std::max(plane, altitudeFromZ(contentLo_.z())) + kFenceAbove;
  fenceLowZ_ = zFromAltitude(low);
  fenceHighZ_ = zFromAltitude(std::max(high, low + 1.0));
  boundaries_->addChild(fenceGeode(boundaries, fenceLowZ_, fenceHighZ_, gridPlaneZ_, static_cast<float>(dpr_), selected));
}

void SceneContent::setReference(const mpc::ReferenceSpec& reference, int selectedWaypoint) {
  reference_->removeChildren(0, reference_->getNumChildren());
  handles_.clear();
  handlePositions_ = reference.waypoints;

  std::vector<osg::Vec3d> polyline, drops;
  for (const auto& w : reference.waypoints) {
    polyline.push_back(toDisplay(w));
    if (std::abs(w.z() - gridPlaneZ_) > 0.01) {
      drops.push_back(toDisplay(w));
      drops.push_back(toDisplay(mpc::Vec3(w.x(), w.y(), gridPlaneZ_)));
    }
  }
  auto* geode = new osg::Geode;
  geode->setNodeMask(kMaskDraw);  // only the handles are pickable
  osg::ref_ptr<osg::Geometry> pathLine = lines(polyline, colours::path(), GL_LINE_STRIP, px(3.0));
  // The path writes no depth: the trail and the plan (bin 15) that fly along it are drawn over it
  // even where the vehicle runs a few millimetres behind it as seen from the camera. With depth
  // written, a trail tracking within 1 cm lay under the path in the top view, its red stretch
  // inside an obstacle hidden (ui_test_sim_worker, collisionTurnsRedAndTrailShowsIt).
  pathLine->getOrCreateStateSet()->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
  geode->addDrawable(pathLine);
  if (!drops.empty()) {
    osg::ref_ptr<osg::Geometry> d = lines(drops, {1.0f, 0.62f, 0.10f, 0.6f}, GL_LINES, px(1.0));
    d->getOrCreateStateSet()->setAttributeAndModes(new osg::LineStipple(2, 0x00FF));
    geode->addDrawable(d);
  }
  if (!reference.waypoints.empty()) {
    const osg::Vec4 lc(1.0f, 0.8f, 0.55f, 1.0f);
    const float labelPx = px(13.0);
    geode->addDrawable(prioritised(label3d("  start", toDisplay(reference.waypoints.front()), lc, labelPx, osgText::Text::LEFT_BOTTOM),
                                   LabelPriority::Waypoint));
    if (reference.waypoints.size() > 1)
      geode->addDrawable(prioritised(label3d("  end", toDisplay(reference.waypoints.back()), lc, labelPx, osgText::Text::LEFT_BOTTOM),
                                     LabelPriority::Waypoint));
  }
  reference_->addChild(geode);

  osg::ref_ptr<osg::Geode> unitSphere = shapeGeode(new osg::Sphere(osg::Vec3(), 1.0f), colours::handle(), 0.4f);
  osg::ref_ptr<osg::Geode> unitSphereSelected =
      shapeGeode(new osg::Sphere(osg::Vec3(), 1.0f), colours::handleSelected(), 0.4f);
  for (size_t i = 0; i < reference.waypoints.size(); ++i) {
    osg::ref_ptr<osg::MatrixTransform> h = new osg::MatrixTransform;
    h->setMatrix(osg::Matrix::translate(toDisplay(reference.waypoints[i])));
    h->addChild(static_cast<int>(i) == selectedWaypoint ? unitSphereSelected : unitSphere);
    h->setUserValue("waypoint", static_cast<int>(i));
    h->setNodeMask(kMaskDraw | kMaskPick);
    h->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
    reference_->addChild(h);
    handles_.push_back(h);
  }
}

void SceneContent::setObstacles(const std::vector<mpc::Obstacle>& obstacles, int selected,
                                const std::vector<bool>& detected) {
  obstacleData_ = obstacles;
  selectedObstacle_ = selected;
  detected_ = detected;
  rebuildObstacleGeometry();
}

// Infinite cylinders are drawn over the altitudes where anything happens, plus margins.
double SceneContent::drawnTop() const { return std::min({contentLo_.z(), gridPlaneZ_, 0.0}) - 3.0; }

void SceneContent::rebuildObstacleGeometry() {
  const double zBottom = std::max({contentHi_.z(), gridPlaneZ_}) + 2.0;
  obstacles_->set(obstacleData_, selectedObstacle_, detected_, drawnTop(), zBottom, px(13.0));
  estimate_->setObstacles(obstacleData_, drawnTop(), zBottom);
  rebuildSelectionDrop();
  rebuildMotion();
}

void SceneContent::rebuildSelectionDrop() {
  // A selected sphere off the edit plane gets a dashed line down (or up) to the plane and its
  // shadow there, so that Shift+drag (altitude) reads as a vertical move in every view.
  selectionDrop_->removeChildren(0, selectionDrop_->getNumChildren());
  const auto i = static_cast<size_t>(selectedObstacle_);
  if (selectedObstacle_ < 0 || i >= obstacleData_.size()) return;
  const mpc::Obstacle& o = obstacleData_[i];
  if (o.shape != mpc::ObstacleShape::Sphere || std::abs(o.center.z() - gridPlaneZ_) < 0.01) return;
  const mpc::Vec3 foot(o.center.x(), o.center.y(), gridPlaneZ_);
  const osg::Vec4 colour = colours::selection();
  auto* geode = new osg::Geode;
  osg::ref_ptr<osg::Geometry> drop = lines({toDisplay(o.center), toDisplay(foot)}, colour, GL_LINES, px(1.5));
  drop->getOrCreateStateSet()->setAttributeAndModes(new osg::LineStipple(2, 0x00FF));
  geode->addDrawable(drop);
  std::vector<osg::Vec3d> ring;
  constexpr int kSegments = 48;
  for (int k = 0; k <= kSegments; ++k) {
    const double a = 2.0 * M_PI * k / kSegments;
    ring.push_back(toDisplay(foot + mpc::Vec3(o.radius * std::cos(a), o.radius * std::sin(a), 0.0)));
  }
  geode->addDrawable(lines(ring, colour, GL_LINE_STRIP, px(1.5)));
  selectionDrop_->addChild(geode);
}

void SceneContent::setObstacleTime(double t) {
  obstacles_->setTime(t);
  motion_->setTime(t);
  estimate_->setTime(t);
}

void SceneContent::setWind(const mpc::WindParams& wind) {
  wind_ = wind;
  rebuildMotion();
}

void SceneContent::rebuildMotion() {
  // The wind arrow starts 1 m over the path's last waypoint (the first is often at the axes).
  const mpc::Vec3 start = handlePositions_.empty() ? mpc::Vec3::Zero() : handlePositions_.back();
  motion_->set(obstacleData_, selectedObstacle_, drawnTop(), wind_, start - mpc::Vec3::UnitZ(), dpr_);
}

void SceneContent::setVehicle(const mpc::VehicleState& state) {
  vehicle_->setMatrix(bodyPoseToDisplay(state.attitude, state.position));
}

void SceneContent::setTrail(const std::vector<TrailPoint>& points, const std::optional<mpc::Vec3>& current) {
  auto* v = static_cast<osg::Vec3Array*>(trail_->getVertexArray());
  auto* c = static_cast<osg::Vec4Array*>(trail_->getColorArray());
  v->clear();
  c->clear();
  for (const TrailPoint& p : points) {
    v->push_back(osg::Vec3(toDisplay(p.position)));
    c->push_back(p.inside ? colours::trailInside() : colours::trail());
  }
  if (current && !points.empty()) {
    v->push_back(osg::Vec3(toDisplay(*current)));
    c->push_back(c->back());
  }
  v->dirty();
  c->dirty();
  static_cast<osg::DrawArrays*>(trail_->getPrimitiveSet(0))->setCount(static_cast<GLsizei>(v->size()));
  trail_->dirtyBound();
}

void SceneContent::setPrediction(const mpc::Vec3& from, const std::vector<mpc::Vec3>& path) {
  auto* v = static_cast<osg::Vec3Array*>(prediction_->getVertexArray());
  v->clear();
  if (!path.empty()) {
    v->push_back(osg::Vec3(toDisplay(from)));
    for (const auto& p : path) v->push_back(osg::Vec3(toDisplay(p)));
  }
  v->dirty();
  const auto n = static_cast<GLsizei>(v->size());
  static_cast<osg::DrawArrays*>(prediction_->getPrimitiveSet(0))->setCount(n);
  auto* points = static_cast<osg::DrawArrays*>(prediction_->getPrimitiveSet(1));
  points->setFirst(n > 0 ? 1 : 0);
  points->setCount(n > 0 ? n - 1 : 0);
  prediction_->dirtyBound();
}

void SceneContent::setOverlays(const std::vector<OverlayPath>& overlays) {
  // Rebuilt whole: a dozen runs of a few hundred points each, changed only when the kept runs or
  // the replay cursor change.
  overlayData_ = overlays;
  overlays_->removeChildren(0, overlays_->getNumChildren());
  for (const OverlayPath& o : overlays) {
    auto* geode = new osg::Geode;
    std::vector<osg::Vec3d> strip;
    strip.reserve(o.points.size());
    for (const mpc::Vec3& p : o.points) strip.push_back(toDisplay(p));
    osg::ref_ptr<osg::Geometry> line = lines(strip, o.colour, GL_LINE_STRIP, px(2.0));
    if (o.inside.size() == o.points.size() && std::find(o.inside.begin(), o.inside.end(), true) != o.inside.end()) {
      // A kept run that collided shows where, as the live trail does: red inside the obstacle.
      auto* perVertex = new osg::Vec4Array;
      perVertex->reserve(o.inside.size());
      for (bool in : o.inside) perVertex->push_back(in ? colours::trailInside() : o.colour);
      line->setColorArray(perVertex, osg::Array::BIND_PER_VERTEX);
    }
    // Like the trail: on the path they follow they win the depth tie, after the obstacles.
    line->getOrCreateStateSet()->setAttributeAndModes(new osg::Depth(osg::Depth::LEQUAL));
    line->getOrCreateStateSet()->setRenderBinDetails(15, "RenderBin");
    geode->addDrawable(line);
    if (o.marker) {
      osg::ref_ptr<osg::Geometry> dot = lines({toDisplay(*o.marker)}, o.colour, GL_POINTS, 1.0f);
      dot->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(px(11.0)));
      dot->getOrCreateStateSet()->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
      dot->getOrCreateStateSet()->setRenderBinDetails(16, "RenderBin");
      geode->addDrawable(dot);
    }
    overlays_->addChild(geode);
  }
}

void SceneContent::setDetectionRange(double range, const mpc::Vec3& center) {
  if (!std::isfinite(range) || range <= 0.0 || range > 1e3) {
    detection_->setNodeMask(0);
    return;
  }
  detection_->setNodeMask(kMaskDraw);
  detection_->setMatrix(osg::Matrix::scale(range, range, range) * osg::Matrix::translate(toDisplay(center)));
}

void SceneContent::updateHandleScale(const osg::Camera& camera, double radiusPx) {
  const osg::Viewport* vp = camera.getViewport();
  if (!vp || vp->height() <= 0) return;
  double fovy = 30, aspect = 1, zNear = 1, zFar = 100, left = 0, right = 0, bottom = 0, top = 0;
  const bool perspective = camera.getProjectionMatrix().getPerspective(fovy, aspect, zNear, zFar);
  if (!perspective && !camera.getProjectionMatrix().getOrtho(left, right, bottom, top, zNear, zFar)) return;
  const osg::Vec3d eye = osg::Vec3d() * osg::Matrixd::inverse(camera.getViewMatrix());
  // World size of one pixel at distance 1 (perspective) or anywhere (parallel).
  const double perPixel = perspective ? 2.0 * std::tan(osg::DegreesToRadians(fovy) / 2.0) / vp->height()
                                      : (top - bottom) / vp->height();
  for (size_t i = 0; i < handles_.size(); ++i) {
    const osg::Vec3d p = toDisplay(handlePositions_[i]);
    const double s = std::max(1e-3, (perspective ? (p - eye).length() : 1.0) * perPixel * radiusPx);
    handles_[i]->setMatrix(osg::Matrix::scale(s, s, s) * osg::Matrix::translate(p));
  }
  // The vehicle is never smaller on screen than five handle radii rotor tip to rotor tip (at
  // true size it was a few pixels in flight and hidden under the start handle at t = 0); closer
  // in, it is drawn at its true size.
  constexpr double kVehicleSpan = 0.82;  // m, rotor tip to rotor tip across the diagonal
  const osg::Vec3d v = vehicle_->getMatrix().getTrans();
  const double wanted = (perspective ? (v - eye).length() : 1.0) * perPixel * 5.0 * radiusPx;
  const double vs = std::max(1.0, wanted / kVehicleSpan);
  vehicleSize_->setMatrix(osg::Matrix::scale(vs, vs, vs));
}

osg::Node* SceneContent::waypointNode(int i) const {
  return i >= 0 && i < static_cast<int>(handles_.size()) ? handles_[static_cast<size_t>(i)].get() : nullptr;
}

osg::Node* SceneContent::obstacleNode(int i) const { return obstacles_->node(i); }

int SceneContent::pickObstacle(const osg::Vec3d& from, const osg::Vec3d& to) const {
  return obstacles_->pick(fromDisplay(from), fromDisplay(to));
}

PickTarget SceneContent::targetOf(const osg::NodePath& path) {
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    int index = -1;
    if ((*it)->getUserValue("waypoint", index)) return {PickTarget::Kind::Waypoint, index};
    if ((*it)->getUserValue("obstacle", index)) return {PickTarget::Kind::Obstacle, index};
  }
  return {};
}

}  // namespace mpcui

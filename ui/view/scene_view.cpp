#include "scene_view.hpp"

#include <algorithm>
#include <cmath>

#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QTimer>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <osgGA/OrbitManipulator>
#include <osgViewer/Viewer>

#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/table/world_text.hpp"
#include "ui/view/draw_polygon_mode.hpp"
#include "ui/view/estimate_layer.hpp"
#include "ui/view/place_obstacle_mode.hpp"
#include "ui/view/reference_edit_mode.hpp"
#include "ui/view/select_move_mode.hpp"
#include "ui/view/sketch_layer.hpp"

namespace mpcui {

namespace {

int osgButton(Qt::MouseButton b) {
  switch (b) {
    case Qt::LeftButton: return 1;
    case Qt::MiddleButton: return 2;
    case Qt::RightButton: return 3;
    default: return 0;
  }
}

unsigned osgModifiers(Qt::KeyboardModifiers m) {
  unsigned k = 0;
  if (m & Qt::ShiftModifier) k |= osgGA::GUIEventAdapter::MODKEY_SHIFT;
  if (m & Qt::ControlModifier) k |= osgGA::GUIEventAdapter::MODKEY_CTRL;
  if (m & Qt::AltModifier) k |= osgGA::GUIEventAdapter::MODKEY_ALT;
  return k;
}

constexpr double kClickTolerancePx = 5.0;  // logical pixels between press and release
constexpr double kHandleRadiusPx = 7.0;    // logical pixels

}  // namespace

SceneView::SceneView(ScenarioDocument* document, QWidget* parent)
    : QOpenGLWidget(parent), document_(document), content_(std::make_unique<SceneContent>()) {
  // No alpha channel in Qt's FBO: blended obstacles and labels leave alpha < 1 behind, and Qt
  // would then compose the view semi-transparently over the window (tinted, purple labels).
  setTextureFormat(0x8051 /* GL_RGB8 */);
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);  // the pointer on the edit plane, for the status bar
  setMinimumSize(320, 240);

  setUpViewer();
  modes_.push_back(std::make_unique<SelectMoveMode>(*this, *document_));
  modes_.push_back(std::make_unique<ReferenceEditMode>(*this, *document_));
  modes_.push_back(std::make_unique<PlaceObstacleMode>(*this, *document_, mpc::ObstacleShape::Sphere));
  modes_.push_back(std::make_unique<PlaceObstacleMode>(*this, *document_, mpc::ObstacleShape::Cylinder));
  modes_.push_back(std::make_unique<PlaceObstacleMode>(*this, *document_, mpc::ObstacleShape::Box));
  modes_.push_back(std::make_unique<DrawPolygonMode>(*this, *document_, DrawPolygonMode::Target::Prism));
  modes_.push_back(std::make_unique<DrawPolygonMode>(*this, *document_, DrawPolygonMode::Target::Fence));

  if (!document_->scenario().reference.waypoints.empty())
    editPlaneZ_ = document_->scenario().reference.waypoints.front().z();

  connectDocument();
  rebuildGrid();
  rebuildReference();
  rebuildObstacles();
  if (!document_->scenario().reference.waypoints.empty()) {
    mpc::VehicleState s;
    s.position = document_->scenario().reference.waypoints.front();
    content_->setVehicle(s);
  }
  viewIso();

  buildHud();
  startFrameTimer();
}

void SceneView::setUpViewer() {
  // One viewer for this widget, rendering into Qt's context from paintGL (single GL thread).
  viewer_ = new osgViewer::Viewer;
  viewer_->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
  viewer_->setKeyEventSetsDone(0);  // Escape must not end the viewer
  viewer_->setQuitEventSetsDone(false);
  window_ = viewer_->setUpViewerAsEmbeddedInWindow(0, 0, 800, 600);
  osg::Camera* camera = viewer_->getCamera();
  camera->setClearColor(colours::background());
  camera->setViewport(0, 0, 800, 600);
  camera->setSmallFeatureCullingPixelSize(-1.0f);  // never cull thin trails or far handles
  viewer_->setLightingMode(osg::View::HEADLIGHT);
  viewer_->setSceneData(content_->root());
  labels_ = new LabelPlacer;
  LabelPlacer::attach(camera, labels_.get());

  manipulator_ = new osgGA::OrbitManipulator;
  manipulator_->setAllowThrow(false);  // a released drag must not keep the scene spinning
  manipulator_->setVerticalAxisFixed(true);
  manipulator_->setWheelZoomFactor(0.12);
  manipulator_->setMinimumDistance(0.3);
  viewer_->setCameraManipulator(manipulator_, false);
  updateProjection();

}

// The document's changes redrawn: each signal rebuilds only the parts it can have changed.
void SceneView::connectDocument() {
  connect(document_, &ScenarioDocument::referenceChanged, this, [this] {
    rebuildGrid();
    rebuildReference();
    showSelectionPosition();
  });
  connect(document_, &ScenarioDocument::obstaclesChanged, this, [this] {
    rebuildGrid();
    rebuildObstacles();
    showSelectionPosition();
  });
  connect(document_, &ScenarioDocument::boundariesChanged, this, [this] {
    rebuildGrid();
    rebuildReference();
    showSelectionPosition();
  });
  // Wind, ground and ceiling have no signal of their own: any change may be one.
  connect(document_, &ScenarioDocument::changed, this, [this](const ChangeSet& c) {
    content_->setWind(document_->scenario().environment.wind);
    content_->envelope().clear();
    if (c.has(ChangeSet::Settings)) rebuildReference();  // the ground or ceiling the fences' walls span
    requestFrame();
  });
  connect(document_, &ScenarioDocument::selectionChanged, this, [this] {
    rebuildReference();
    rebuildObstacles();
    showSelectionPosition();
  });
  connect(document_, &ScenarioDocument::scenarioReplaced, this, [this] {
    const auto& w = document_->scenario().reference.waypoints;
    if (!w.empty()) editPlaneZ_ = w.front().z();
    trail_.clear();
    detected_.clear();
    content_->setTrail({}, std::nullopt);
    content_->setPrediction(mpc::Vec3::Zero(), {});
    rebuildGrid();
    rebuildReference();
    rebuildObstacles();
    fitAll();
  });
}

void SceneView::startFrameTimer() {
  auto* tick = new QTimer(this);
  tick->setTimerType(Qt::PreciseTimer);  // a coarse 16 ms timer drifts to 50-55 Hz
  tick->setInterval(16);
  connect(tick, &QTimer::timeout, this, [this] {
    if (continuous_) update();
  });
  tick->start();
  fpsClock_.start();
}

SceneView::~SceneView() {
  // Release OSG's GL objects while Qt's context still exists and is current.
  makeCurrent();
  if (viewer_) {
    viewer_->setSceneData(nullptr);
    if (window_) window_->close(true);
  }
  viewer_ = nullptr;
  window_ = nullptr;
  doneCurrent();
}

EditMode* SceneView::activeMode() const { return modes_[static_cast<size_t>(tool_)].get(); }

void SceneView::setTool(Tool tool) {
  if (tool == tool_) {
    emit statusMessage(activeMode()->hint());
    return;
  }
  activeMode()->deactivate();
  tool_ = tool;
  leftDown_ = false;
  modeOwnsLeft_ = false;
  activeMode()->activate();
  setHudText(hudText_);
  emit toolChanged(tool_);
  emit statusMessage(activeMode()->hint());
  requestFrame();
}

void SceneView::setEditPlaneZ(double z) {
  if (!std::isfinite(z) || z == editPlaneZ_) return;
  editPlaneZ_ = z;
  rebuildGrid();
  rebuildReference();  // drop lines go to the plane
  rebuildObstacles();  // corner handles of a prism without a top are drawn at the plane
  requestFrame();
}

void SceneView::showMessage(const QString& message) { emit statusMessage(message); }

void SceneView::requestFrame() { update(); }

// ---------------------------------------------------------------------------------------------
// Scene rebuilds from the document

void SceneView::contentBounds(mpc::Vec3* lo, mpc::Vec3* hi) const {
  const mpc::Scenario& s = document_->scenario();
  mpc::Vec3 a = mpc::Vec3::Constant(std::numeric_limits<double>::infinity());
  mpc::Vec3 b = -a;
  auto grow = [&](const mpc::Vec3& p, double r) {
    a = a.cwiseMin(p - mpc::Vec3::Constant(r));
    b = b.cwiseMax(p + mpc::Vec3::Constant(r));
  };
  grow(mpc::Vec3::Zero(), 0.0);  // the origin and its axes stay in view
  for (const auto& w : s.reference.waypoints) grow(w, 0.0);
  grow(mpc::Vec3(a.x(), a.y(), editPlaneZ_), 0.0);
  // A cylinder is infinite: only its footprint counts (its radius must not stretch the altitudes).
  auto footprint = [&](double x, double y) {
    a.head<2>() = a.head<2>().cwiseMin(Eigen::Vector2d(x, y));
    b.head<2>() = b.head<2>().cwiseMax(Eigen::Vector2d(x, y));
  };
  for (const auto& o : s.obstacles) {
    if (o.shape == mpc::ObstacleShape::Sphere) {
      grow(o.center, o.radius);
    } else if (o.shape == mpc::ObstacleShape::Box) {
      const double reach = 0.5 * std::hypot(o.size.x(), o.size.y());
      footprint(o.center.x() - reach, o.center.y() - reach);
      footprint(o.center.x() + reach, o.center.y() + reach);
    } else if (o.shape == mpc::ObstacleShape::Prism) {
      for (const Eigen::Vector2d& v : o.vertices) footprint(o.center.x() + v.x(), o.center.y() + v.y());
    } else {
      a.x() = std::min(a.x(), o.center.x() - o.radius);
      a.y() = std::min(a.y(), o.center.y() - o.radius);
      b.x() = std::max(b.x(), o.center.x() + o.radius);
      b.y() = std::max(b.y(), o.center.y() + o.radius);
    }
  }
  for (const mpc::Boundary& f : s.boundaries)
    for (const Eigen::Vector2d& v : f.vertices) footprint(v.x(), v.y());
  *lo = a;
  *hi = b;
}

void SceneView::rebuildGrid() {
  mpc::Vec3 lo, hi;
  contentBounds(&lo, &hi);
  content_->setGrid(editPlaneZ_, lo, hi);
  requestFrame();
}

void SceneView::rebuildReference() {
  content_->setReference(document_->scenario().reference, document_->selectedWaypoint());
  const mpc::EnvironmentParams& e = document_->scenario().environment;
  content_->setBoundaries(document_->scenario().boundaries, e.ground, e.ceiling, document_->selectedBoundary());
  rebuildCorners();
  requestFrame();
}

void SceneView::rebuildObstacles() {
  content_->setObstacles(document_->scenario().obstacles, document_->selectedObstacle(), detected_);
  rebuildCorners();
  content_->setWind(document_->scenario().environment.wind);
  requestFrame();
}

void SceneView::rebuildCorners() {
  content_->sketch().showCornersOf(document_->scenario(), document_->selectedObstacle(), document_->selectedBoundary(),
                                   editPlaneZ_, content_->devicePixelRatio());
}

// ---------------------------------------------------------------------------------------------
// Simulation state

void SceneView::applySnapshot(const SimSnapshot& snapshot, const std::vector<mpc::SampleRecord>& newRecords) {
  if (snapshot.runId != trailRunId_) {
    trail_.clear();
    trailRunId_ = snapshot.runId;
  }
  for (const auto& r : newRecords) trail_.push_back({r.state.position, r.minClearance < 0.0});
  content_->setTrail(trail_, snapshot.state.position);
  content_->setVehicle(snapshot.state);
  content_->setObstacleTime(snapshot.time);  // 0 after a reset: the scenario's centres
  content_->setPrediction(snapshot.state.position, snapshot.predictedPath);
  content_->setDetectionRange(snapshot.scenario.detectionRange, snapshot.state.position);
  if (snapshot.haveRecord)
    showEstimate(snapshot.last, snapshot.scenario);
  else
    showEstimate(mpc::SampleRecord{}, snapshot.scenario);  // no estimate before the first step
  // Undetected obstacles are drawn faint; the list follows the simulation's obstacles, which
  // trail the document's by at most one control period.
  std::vector<bool> detected = snapshot.detected;
  if (!std::isfinite(snapshot.scenario.detectionRange)) detected.assign(detected.size(), true);
  // Before the first step (t = 0) the simulation has not looked yet; the first step detects what
  // is within range of the vehicle now, so that is what the view shows (not "not detected yet").
  if (!snapshot.haveRecord)
    for (size_t i = 0; i < detected.size() && i < snapshot.scenario.obstacles.size(); ++i)
      if (snapshot.scenario.obstacles[i].signedDistance(snapshot.state.position) <= snapshot.scenario.detectionRange)
        detected[i] = true;
  if (detected != detected_) {
    detected_ = detected;
    rebuildObstacles();
  }
  requestFrame();
}

void SceneView::showReplay(const mpc::SampleRecord& record, const std::vector<mpc::Vec3>& plan, double detectionRange) {
  content_->setVehicle(record.state);
  content_->setObstacleTime(record.t);
  content_->setPrediction(record.state.position, plan);
  content_->setDetectionRange(detectionRange, record.state.position);
  showEstimate(record, document_->scenario());
  requestFrame();
}

void SceneView::showEstimate(const mpc::SampleRecord& record, const mpc::Scenario& scenario) {
  content_->estimate().setEstimate(record.state, record.estimated, record.estimateCovariance);
  // Shells while the estimate's uncertainty widens the margin (a chance margin this sample), at
  // what the controller then keeps from each surface: the safety margin (constraint mode) plus it.
  // The fixed safety margin alone draws none: the panel shows it, and a translucent shell per
  // obstacle is fill a software renderer pays for.
  const double safety =
      scenario.avoidance == mpc::AvoidanceMode::Constraints ? scenario.positionMpc.safetyMargin : 0.0;
  content_->estimate().setMargin(record.margin > 0.0 ? safety + record.margin : 0.0, record.estimated.position);
}

void SceneView::showObstaclesAt(double t) {
  content_->setObstacleTime(t);
  requestFrame();
}

void SceneView::setOverlays(const std::vector<OverlayPath>& overlays) {
  content_->setOverlays(overlays);
  requestFrame();
}

void SceneView::setEnvelope(const std::vector<EnvelopePath>& paths) {
  content_->envelope().set(paths);
  requestFrame();
}

// ---------------------------------------------------------------------------------------------
// Camera

void SceneView::setCameraLookAt(const osg::Vec3d& eye, const osg::Vec3d& center, const osg::Vec3d& up) {
  manipulator_->setTransformation(eye, center, up);
  syncCameraMatrices();
  requestFrame();
}

void SceneView::syncCameraMatrices() const {
  viewer_->getCamera()->setViewMatrix(manipulator_->getInverseMatrix());
  updateProjection();
}

void SceneView::updateProjection() const {
  osg::Camera* camera = viewer_->getCamera();
  const osg::Viewport* vp = camera->getViewport();
  const double aspect = vp && vp->height() > 0 ? vp->width() / vp->height() : 4.0 / 3.0;
  if (ortho_) {
    // The parallel view shows what the perspective one shows at the orbit centre, so zooming
    // (which changes the orbit distance) zooms it too.
    const double half = manipulator_->getDistance() * std::tan(osg::DegreesToRadians(kFovyDeg) / 2.0);
    const double depth = 10.0 * manipulator_->getDistance() + 1000.0;
    camera->setProjectionMatrixAsOrtho(-half * aspect, half * aspect, -half, half, -depth, depth);
  } else {
    // OSG fits near and far to the scene when it draws; these bound the picking ray, which must
    // reach the far side of the scene however large it is.
    const osg::BoundingSphere bound = content_->root()->getBound();
    const double eyeToCentre = (manipulator_->getMatrix().getTrans() - bound.center()).length();
    const double zFar = std::max(5000.0, eyeToCentre + 2.0 * bound.radius());
    camera->setProjectionMatrixAsPerspective(kFovyDeg, aspect, std::max(0.05, zFar * 1e-7), zFar);
  }
}

void SceneView::setOrthographic(bool on) {
  if (on == ortho_) return;
  ortho_ = on;
  syncCameraMatrices();
  requestFrame();
  emit projectionChanged(ortho_);
}

void SceneView::fitCenterDistance(osg::Vec3d* center, double* distance) const {
  mpc::Vec3 lo, hi;
  contentBounds(&lo, &hi);
  // Frame the grid's labelled margin too, not only the content.
  lo -= mpc::Vec3(1.5, 1.5, 0.0);
  hi += mpc::Vec3(1.5, 1.5, 0.0);
  const osg::Vec3d a = toDisplay(lo), b = toDisplay(hi);
  *center = (a + b) * 0.5;
  const double radius = std::max(1.0, (a - b).length() * 0.5);
  const osg::Viewport* vp = viewer_->getCamera()->getViewport();
  const double aspect = vp && vp->height() > 0 ? vp->width() / vp->height() : 4.0 / 3.0;
  const double halfFov = osg::DegreesToRadians(std::min(kFovyDeg, kFovyDeg * aspect)) * 0.5;
  *distance = radius / std::sin(halfFov) * 1.05;
}

void SceneView::fitAll() {
  osg::Vec3d center;
  double distance = 10;
  fitCenterDistance(&center, &distance);
  // Keep the current viewing direction.
  osg::Vec3d eye, oldCenter, up;
  manipulator_->getInverseMatrix().getLookAt(eye, oldCenter, up);
  osg::Vec3d dir = eye - oldCenter;
  if (dir.length2() < 1e-12) dir = osg::Vec3d(0.35, -1, 0.75);
  dir.normalize();
  setCameraLookAt(center + dir * distance, center, up);
}

void SceneView::lookAlong(osg::Vec3d toEye, const osg::Vec3d& up, bool orthographic) {
  osg::Vec3d center;
  double distance = 10;
  fitCenterDistance(&center, &distance);
  setOrthographic(orthographic);
  toEye.normalize();
  setCameraLookAt(center + toEye * distance, center, up);
}

// Looking down as on a map: paper x (north) up the screen and paper y (east) to the right, which
// is how a z-down (north-east-down) frame looks from above.
void SceneView::viewTop() { lookAlong(osg::Vec3d(0, 0, 1), osg::Vec3d(1, 0, 0), true); }
// From the +y side of the paper's frame: x to the right, altitude up.
void SceneView::viewSide() { lookAlong(osg::Vec3d(0, -1, 0), osg::Vec3d(0, 0, 1), true); }
void SceneView::viewIso() { lookAlong(osg::Vec3d(0.35, -1.0, 0.75), osg::Vec3d(0, 0, 1), false); }

// ---------------------------------------------------------------------------------------------
// GL

void SceneView::initializeGL() {
  // Nothing GL-specific to create: OSG compiles its objects lazily inside the first frame.
  viewer_->realize();
}

void SceneView::resizeGL(int /*w*/, int /*h*/) {
  const double dpr = devicePixelRatioF();
  const int w = static_cast<int>(std::lround(width() * dpr));
  const int h = static_cast<int>(std::lround(height() * dpr));
  if (w == lastWidthPx_ && h == lastHeightPx_) return;
  lastWidthPx_ = w;
  lastHeightPx_ = h;
  window_->resized(0, 0, w, h);
  window_->getEventQueue()->windowResize(0, 0, w, h);
  viewer_->getCamera()->setViewport(0, 0, w, h);
  updateProjection();
  if (dpr != contentDpr_) {
    contentDpr_ = dpr;
    content_->setDevicePixelRatio(dpr);
    rebuildReference();
  }
}

void SceneView::paintGL() {
  resizeGL(width(), height());  // cheap no-op unless the size or the pixel ratio changed
  // QOpenGLWidget draws into its own FBO, whose id can change on resize.
  window_->setDefaultFboId(defaultFramebufferObject());
  viewer_->advance();
  viewer_->eventTraversal();
  viewer_->updateTraversal();
  updateProjection();  // after the manipulator moved: the parallel view's size follows zoom
  content_->updateHandleScale(*viewer_->getCamera(), kHandleRadiusPx * devicePixelRatioF());
  viewer_->renderingTraversals();
  // A new placement of the labels shows from the next frame: ask for it (label_placer.hpp).
  if (labels_->resolve()) update();

  ++frames_;
  const qint64 ms = fpsClock_.elapsed();
  if (ms >= 1000) {
    fps_ = (frames_ - framesAtMark_) * 1000.0 / static_cast<double>(ms);
    framesAtMark_ = frames_;
    fpsClock_.restart();
  }
}

// ---------------------------------------------------------------------------------------------
// Input

void SceneView::forwardButton(QMouseEvent* event, bool press) {
  const double dpr = devicePixelRatioF();
  const float x = static_cast<float>(event->position().x() * dpr);
  const float y = static_cast<float>(event->position().y() * dpr);
  osgGA::EventQueue* q = window_->getEventQueue();
  q->getCurrentEventState()->setModKeyMask(osgModifiers(event->modifiers()));
  if (press)
    q->mouseButtonPress(x, y, static_cast<unsigned>(osgButton(event->button())));
  else
    q->mouseButtonRelease(x, y, static_cast<unsigned>(osgButton(event->button())));
  update();
}

void SceneView::noteButtons(Qt::MouseButtons buttons) {
  const bool held = buttons != Qt::NoButton;
  if (held == interacting_) return;
  interacting_ = held;
  emit interactionChanged(held);
}

void SceneView::mousePressEvent(QMouseEvent* event) {
  noteButtons(event->buttons());
  setFocus(Qt::MouseFocusReason);
  if (event->button() == Qt::LeftButton) {
    leftDown_ = true;
    pressPos_ = event->position();
    modeOwnsLeft_ = !(event->modifiers() & Qt::AltModifier) &&
                    activeMode()->mousePress(event->position(), event->modifiers());
    if (modeOwnsLeft_) {
      update();
      return;
    }
  }
  forwardButton(event, true);
}

void SceneView::leaveEvent(QEvent* event) {
  emit pointerMoved(std::nullopt);  // no stale coordinates once the pointer is elsewhere
  QOpenGLWidget::leaveEvent(event);
}

void SceneView::mouseMoveEvent(QMouseEvent* event) {
  emit pointerMoved(pickOnHorizontalPlane(event->position(), editPlaneZ_));
  // Hover (tracking is on for the pointer's position): nothing to drag or orbit.
  if (event->buttons() == Qt::NoButton) return activeMode()->hover(event->position());
  if (leftDown_ && modeOwnsLeft_) {
    activeMode()->mouseDrag(event->position(), event->modifiers());
    update();
    return;
  }
  const double dpr = devicePixelRatioF();
  window_->getEventQueue()->mouseMotion(static_cast<float>(event->position().x() * dpr),
                                        static_cast<float>(event->position().y() * dpr));
  update();
}

void SceneView::mouseReleaseEvent(QMouseEvent* event) {
  noteButtons(event->buttons());  // without the released one
  if (event->button() == Qt::LeftButton && leftDown_) {
    leftDown_ = false;
    if (modeOwnsLeft_) {
      modeOwnsLeft_ = false;
      activeMode()->mouseRelease(event->position(), event->modifiers());
      update();
      return;
    }
    forwardButton(event, false);
    const QPointF d = event->position() - pressPos_;
    if (std::hypot(d.x(), d.y()) <= kClickTolerancePx && !(event->modifiers() & Qt::AltModifier))
      activeMode()->click(event->position(), event->modifiers());
    return;
  }
  forwardButton(event, false);
}

void SceneView::wheelEvent(QWheelEvent* event) {
  const int delta = event->angleDelta().y();
  if (delta == 0) return;
  // OSG's orbit manipulator moves away on SCROLL_UP; every map and CAD program zooms in when the
  // wheel turns away from the operator (delta > 0), so the directions are swapped here.
  window_->getEventQueue()->mouseScroll(delta > 0 ? osgGA::GUIEventAdapter::SCROLL_DOWN
                                                  : osgGA::GUIEventAdapter::SCROLL_UP);
  update();
  event->accept();
}

void SceneView::keyPressEvent(QKeyEvent* event) {
  if (activeMode()->keyPress(event)) {
    event->accept();
    update();
    return;
  }
  QOpenGLWidget::keyPressEvent(event);
}

}  // namespace mpcui

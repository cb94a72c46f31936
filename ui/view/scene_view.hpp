#pragma once
// The 3D view: OpenSceneGraph rendered inside a QOpenGLWidget (compatibility profile, one GL
// thread: OSG's fixed-function drawing needs it), hosting the edit tools and the camera.
#include <memory>
#include <optional>
#include <vector>

#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLWidget>
#include <QPointF>
#include <osg/ref_ptr>

#include "core/sim/sample_record.hpp"
#include "ui/view/envelope_layer.hpp"
#include "ui/view/label_placer.hpp"
#include "ui/view/scene_content.hpp"

class QLabel;

namespace osgViewer {
class Viewer;
class GraphicsWindowEmbedded;
}  // namespace osgViewer
namespace osgGA {
class OrbitManipulator;
}

namespace mpcui {

class ScenarioDocument;
class EditMode;
struct SimSnapshot;

class SceneView : public QOpenGLWidget {
  Q_OBJECT

 public:
  enum class Tool { SelectMove, EditPath, PlaceSphere, PlaceCylinder, PlaceBox, DrawPrism, DrawFence };

  explicit SceneView(ScenarioDocument* document, QWidget* parent = nullptr);
  ~SceneView() override;

  SceneContent& content() { return *content_; }
  const SceneContent& content() const { return *content_; }

  void setTool(Tool tool);
  Tool tool() const { return tool_; }
  EditMode* activeMode() const;

  // The horizontal plane (paper z) that clicks land on and the grid is drawn at.
  double editPlaneZ() const { return editPlaneZ_; }
  void setEditPlaneZ(double z);
  double placementRadius() const { return placementRadius_; }
  void setPlacementRadius(double radius) { placementRadius_ = radius; }

  // Camera presets. Each one takes effect for picking at once, not only at the next frame.
  void fitAll();
  void viewTop();
  void viewSide();
  void viewIso();
  // Top and Side switch to a parallel projection (what a plan or elevation drawing shows),
  // Iso to perspective; the operator can toggle it.
  void setOrthographic(bool on);
  bool orthographic() const { return ortho_; }

  // Picking, in logical widget coordinates (as QMouseEvent::position()).
  std::optional<mpc::Vec3> pickOnHorizontalPlane(const QPointF& pos, double z) const;
  std::optional<mpc::Vec3> pickOnVerticalPlane(const QPointF& pos, const mpc::Vec3& through) const;
  PickTarget pickObject(const QPointF& pos, bool waypointsOnly) const;
  // Where a paper-frame point appears, in logical widget coordinates; nullopt when behind.
  std::optional<QPointF> project(const mpc::Vec3& p) const;
  // The labels of the last frame drawn and which of them the placement hid (label_placer.hpp).
  const LabelPlacer& labels() const { return *labels_; }

  // The newest simulation state (GUI thread). New records extend the trail.
  void applySnapshot(const SimSnapshot& snapshot, const std::vector<mpc::SampleRecord>& newRecords);
  // Replay: the vehicle and plan of a recorded sample; the trail stays the whole run's.
  void showReplay(const mpc::SampleRecord& record, const std::vector<mpc::Vec3>& plan, double detectionRange);
  // Moving obstacles drawn where they are at time t (s): the snapshot's and the replayed
  // sample's time do it; this is for replay times past the current run (kept runs only).
  void showObstaclesAt(double t);
  // Kept runs of the comparison, drawn beside the live one.
  void setOverlays(const std::vector<OverlayPath>& overlays);
  // The Monte Carlo envelope (envelope_layer.hpp); any change of the scenario clears it, since
  // the runs it shows flew the scenario as it was.
  void setEnvelope(const std::vector<EnvelopePath>& paths);
  void setHudText(const QString& status);
  // The 3D view as the operator sees it: the GL image with the text overlay painted on it.
  QImage renderImage();

  // Frames actually rendered over the last second.
  double framesPerSecond() const { return fps_; }
  int framesRendered() const { return frames_; }
  // Render every timer tick even when nothing changed (frame-rate measurements).
  void setContinuousRendering(bool on) { continuous_ = on; }

  void showMessage(const QString& message);
  // The selected waypoint's or obstacle's coordinates (and altitude), or fence's extent, in the status bar.
  void showSelectionPosition();
  // Per obstacle: drawn as known to the controller (or about to be, at t = 0).
  const std::vector<bool>& shownDetected() const { return detected_; }
  // A mouse button is held in the view: the operator is orbiting, panning or dragging.
  bool interacting() const { return interacting_; }

 signals:
  void statusMessage(const QString& message);
  void toolChanged(Tool tool);
  void projectionChanged(bool orthographic);
  void interactionChanged(bool interacting);
  // Where the pointer is on the edit plane (paper frame); nullopt off the plane.
  void pointerMoved(const std::optional<mpc::Vec3>& point);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  // The constructor's parts: the OSG viewer and camera, the document's signals, the text
  // overlay (scene_view_hud.cpp) and the frame timer.
  void setUpViewer();
  void connectDocument();
  void buildHud();
  void startFrameTimer();
  void rebuildReference();
  void rebuildObstacles();
  void rebuildCorners();  // the selected prism's or fence's handles
  void rebuildGrid();
  // The estimate's ghost and ellipsoid and the margin shells of a sample (estimate_layer.hpp).
  void showEstimate(const mpc::SampleRecord& record, const mpc::Scenario& scenario);
  void contentBounds(mpc::Vec3* lo, mpc::Vec3* hi) const;
  void setCameraLookAt(const osg::Vec3d& eye, const osg::Vec3d& center, const osg::Vec3d& up);
  void syncCameraMatrices() const;
  void updateProjection() const;
  void fitCenterDistance(osg::Vec3d* center, double* distance) const;
  // Fits the scene and looks at it from direction `toEye` (any length) with `up` up the screen.
  void lookAlong(osg::Vec3d toEye, const osg::Vec3d& up, bool orthographic);
  osg::Matrixd windowMatrix() const;  // view * projection * viewport, device pixels
  osg::Vec3d devicePoint(const QPointF& pos) const;
  bool rayAt(const QPointF& pos, osg::Vec3d* nearPoint, osg::Vec3d* farPoint) const;
  // The inclusion fence whose wall the ray through `pos` (from `from` to `to`, paper frame) meets,
  // or whose outline passes within a few pixels of `pos`; -1 for none.
  int pickFence(const QPointF& pos, const mpc::Vec3& from, const mpc::Vec3& to) const;
  void forwardButton(QMouseEvent* event, bool press);
  void noteButtons(Qt::MouseButtons buttons);
  void requestFrame();

  ScenarioDocument* document_;
  std::unique_ptr<SceneContent> content_;
  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<LabelPlacer> labels_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
  osg::ref_ptr<osgGA::OrbitManipulator> manipulator_;
  std::vector<std::unique_ptr<EditMode>> modes_;
  Tool tool_ = Tool::SelectMove;
  double editPlaneZ_ = 2.0;
  double placementRadius_ = 0.5;

  // Mouse routing (see edit_mode.hpp).
  bool leftDown_ = false;
  bool interacting_ = false;
  bool modeOwnsLeft_ = false;
  QPointF pressPos_;

  // Trail of the current run.
  std::uint64_t trailRunId_ = 0;
  std::vector<TrailPoint> trail_;
  std::vector<bool> detected_;

  // Text overlay as Qt child widgets: osgText costs several ms per frame on llvmpipe, a QLabel
  // is composed by Qt for free until its text changes.
  QLabel* hudStatus_ = nullptr;
  QLabel* hudTool_ = nullptr;
  QLabel* hudLegend_ = nullptr;
  QString hudText_;
  double contentDpr_ = 0.0;
  bool ortho_ = false;
  static constexpr double kFovyDeg = 35.0;
  bool continuous_ = false;
  QElapsedTimer fpsClock_;
  int frames_ = 0, framesAtMark_ = 0;
  double fps_ = 0.0;
  int lastWidthPx_ = 0, lastHeightPx_ = 0;
};

}  // namespace mpcui

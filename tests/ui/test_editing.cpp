// Mouse editing in the 3D view: clicks, drags and Delete, through the real event path
// (QMouseEvent -> SceneView -> edit tool -> ScenarioDocument). Also registered with
// QT_SCALE_FACTOR=2 to check that picking works in device pixels.
#include <QSignalSpy>

#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {
constexpr double kTolerance = 0.02;  // m; clicks are sub-pixel exact, this is float slack
}

class EditingTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup() { window_.reset(); }
  void placeSphereByClickDragAndDelete();
  void placeCylinderWithDragSetsRadius();
  void placementInObliqueViewLandsOnThePlane();
  void waypointsAddDragInsertDelete();
  void altitudeDragWithShift();
  void dragOnEmptySpaceOrbitsAndDoesNotEdit();

 private:
  std::unique_ptr<MainWindow> window_;
  SceneView* view_ = nullptr;
  ScenarioDocument* doc_ = nullptr;
};

void EditingTest::init() {
  window_ = test::openWindow(test::paperScenario());
  view_ = window_->sceneView();
  doc_ = window_->document();
  view_->viewTop();
  test::settle(*window_);
}

void EditingTest::placeSphereByClickDragAndDelete() {
  view_->setTool(SceneView::Tool::PlaceSphere);
  const double z = view_->editPlaneZ();
  QCOMPARE(z, 2.0);  // the paper's path altitude: the edit plane starts there
  const mpc::Vec3 target(4.0, 1.0, z);
  const auto p = view_->project(target);
  QVERIFY(p);
  QSignalSpy changed(doc_, &ScenarioDocument::obstaclesChanged);
  test::click(view_, *p);
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));
  QVERIFY(changed.count() >= 1);
  mpc::Obstacle o = doc_->scenario().obstacles.back();
  QCOMPARE(o.shape, mpc::ObstacleShape::Sphere);
  QVERIFY2((o.center - target).norm() < kTolerance,
           qPrintable(QStringLiteral("placed at %1 %2 %3").arg(o.center.x()).arg(o.center.y()).arg(o.center.z())));
  QCOMPARE(o.radius, view_->placementRadius());
  QCOMPARE(doc_->selectedObstacle(), 2);

  // Drag it in Select / move.
  view_->setTool(SceneView::Tool::SelectMove);
  test::settle(*window_);
  const mpc::Vec3 dest(5.5, 0.25, z);
  test::drag(view_, *view_->project(o.center), *view_->project(dest));
  o = doc_->scenario().obstacles.back();
  QVERIFY2((o.center - dest).norm() < kTolerance,
           qPrintable(QStringLiteral("moved to %1 %2 %3").arg(o.center.x()).arg(o.center.y()).arg(o.center.z())));
  QCOMPARE(o.radius, view_->placementRadius());

  // Delete removes the selected one, and only it.
  QCOMPARE(doc_->selectedObstacle(), 2);
  QTest::keyClick(view_, Qt::Key_Delete);
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(2));
  QCOMPARE(doc_->scenario().obstacles[0].center, mpc::Vec3(2, 2, 2));
  QCOMPARE(doc_->selectedObstacle(), -1);

  // The rendered scene follows: a click in the view now selects the sphere of the paper.
  test::settle(*window_);
  test::click(view_, *view_->project(mpc::Vec3(2.0, 2.3, 2.0)));
  QCOMPARE(doc_->selectedObstacle(), 0);
}

void EditingTest::placeCylinderWithDragSetsRadius() {
  view_->setTool(SceneView::Tool::PlaceCylinder);
  const double z = view_->editPlaneZ();
  const mpc::Vec3 c(1.0, 5.0, z);
  test::drag(view_, *view_->project(c), *view_->project(c + mpc::Vec3(0.0, 1.2, 0.0)), 12);
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));
  const mpc::Obstacle& o = doc_->scenario().obstacles.back();
  QCOMPARE(o.shape, mpc::ObstacleShape::Cylinder);
  QVERIFY((o.center - c).norm() < kTolerance);
  QVERIFY2(std::abs(o.radius - 1.2) < kTolerance, qPrintable(QString::number(o.radius)));
  QCOMPARE(o.constraintP, mpc::Vec3(1, 1, 0));  // a cylinder's metric ignores z
}

void EditingTest::placementInObliqueViewLandsOnThePlane() {
  // The ray-plane pick is exact in any view, not only from above.
  view_->viewIso();
  test::settle(*window_);
  view_->setTool(SceneView::Tool::PlaceSphere);
  const mpc::Vec3 target(1.0, 4.0, view_->editPlaneZ());
  test::click(view_, *view_->project(target));
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));
  QVERIFY((doc_->scenario().obstacles.back().center - target).norm() < kTolerance);
  // A different edit plane: the click lands at that altitude.
  view_->setEditPlaneZ(-1.0);  // altitude +1 m
  test::settle(*window_);
  const mpc::Vec3 high(3.0, 0.5, -1.0);
  test::click(view_, *view_->project(high));
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(4));
  QVERIFY((doc_->scenario().obstacles.back().center - high).norm() < kTolerance);
}

void EditingTest::waypointsAddDragInsertDelete() {
  view_->setTool(SceneView::Tool::EditPath);
  const double z = view_->editPlaneZ();
  const mpc::Vec3 target(3.0, 7.0, z);
  QSignalSpy changed(doc_, &ScenarioDocument::referenceChanged);
  test::click(view_, *view_->project(target));
  const auto& w = doc_->scenario().reference.waypoints;
  QCOMPARE(w.size(), size_t(3));
  QVERIFY(changed.count() >= 1);
  QVERIFY((w.back() - target).norm() < kTolerance);
  QCOMPARE(doc_->selectedWaypoint(), 2);
  // A second click on the same spot would make a zero-length segment: refused.
  test::click(view_, *view_->project(target));
  QCOMPARE(w.size(), size_t(3));

  // Drag the new handle.
  test::settle(*window_);
  const mpc::Vec3 dest(2.0, 7.5, z);
  test::drag(view_, *view_->project(w.back()), *view_->project(dest));
  QVERIFY2((w.back() - dest).norm() < kTolerance,
           qPrintable(QStringLiteral("%1 %2 %3").arg(w.back().x()).arg(w.back().y()).arg(w.back().z())));
  QCOMPARE(w.size(), size_t(3));  // a drag is not a click: nothing added

  // Ctrl+click inserts into the nearest segment, here the first one.
  test::settle(*window_);
  const mpc::Vec3 mid(4.0, 3.0, z);
  test::click(view_, *view_->project(mid), Qt::ControlModifier);
  QCOMPARE(w.size(), size_t(4));
  QVERIFY((w[1] - mid).norm() < kTolerance);
  QCOMPARE(doc_->selectedWaypoint(), 1);

  // Delete removes the selected waypoint; the path never drops below two.
  QTest::keyClick(view_, Qt::Key_Delete);
  QCOMPARE(w.size(), size_t(3));
  doc_->selectWaypoint(2);
  QTest::keyClick(view_, Qt::Key_Delete);
  QCOMPARE(w.size(), size_t(2));
  doc_->selectWaypoint(1);
  QTest::keyClick(view_, Qt::Key_Delete);
  QCOMPARE(w.size(), size_t(2));
  QCOMPARE(w.front(), mpc::Vec3(0, 0, 2));
}

void EditingTest::altitudeDragWithShift() {
  view_->viewSide();
  test::settle(*window_);
  view_->setTool(SceneView::Tool::SelectMove);
  // The sphere of the paper, dragged up by 1 m with Shift: only its altitude changes.
  const mpc::Vec3 c = doc_->scenario().obstacles[0].center;
  const mpc::Vec3 up = c - mpc::Vec3(0, 0, 1.0);
  test::drag(view_, *view_->project(c), *view_->project(up), 8, Qt::ShiftModifier);
  const mpc::Vec3 now = doc_->scenario().obstacles[0].center;
  QVERIFY2((now - up).norm() < kTolerance, qPrintable(QStringLiteral("%1 %2 %3").arg(now.x()).arg(now.y()).arg(now.z())));
}

void EditingTest::dragOnEmptySpaceOrbitsAndDoesNotEdit() {
  view_->viewIso();
  test::settle(*window_);
  view_->setTool(SceneView::Tool::SelectMove);
  const mpc::Scenario before = doc_->scenario();
  const auto p0 = view_->project(mpc::Vec3(8, 0, 2));  // empty corner of the grid
  QVERIFY(p0);
  test::drag(view_, *p0, *p0 + QPointF(120, 30), 10);
  test::settle(*window_);
  const auto p1 = view_->project(mpc::Vec3(8, 0, 2));
  QVERIFY2((*p1 - *p0).manhattanLength() > 20, "the camera should have orbited");
  QCOMPARE(doc_->scenario().obstacles.size(), before.obstacles.size());
  QCOMPARE(doc_->scenario().obstacles[0].center, before.obstacles[0].center);
  QCOMPARE(doc_->scenario().reference.waypoints.size(), before.reference.waypoints.size());
  QVERIFY(!doc_->isModified());
}

MPC_UI_TEST_MAIN(EditingTest)
#include "test_editing.moc"

// Moving obstacles and wind in the planner: the velocity handle dragged with the mouse through
// the real event path (one undo step per drag, the document changed), a handle dropped back on its
// anchor stops the obstacle, and the wind arrow appears when the scenario has wind.
#include <QUndoStack>

#include "ui/model/scenario_document.hpp"
#include "ui/view/motion_layer.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class MotionTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup() { window_.reset(); }
  void draggingTheHandleSetsTheVelocityInOneUndoStep();
  void droppingTheHandleOnItsAnchorStopsTheObstacle();
  void windArrowFollowsTheWindSetting();

 private:
  mpc::Vec3 handleOf(int obstacle) const {
    for (const MotionLayer::Handle& h : view_->content().motion().handles())
      if (h.obstacle == obstacle) return h.position;
    return mpc::Vec3::Constant(std::nan(""));
  }
  std::unique_ptr<MainWindow> window_;
  SceneView* view_ = nullptr;
  ScenarioDocument* doc_ = nullptr;
};

void MotionTest::init() {
  window_ = test::openWindow(test::paperScenario());
  view_ = window_->sceneView();
  doc_ = window_->document();
  view_->viewIso();
  test::settle(*window_);
}

void MotionTest::draggingTheHandleSetsTheVelocityInOneUndoStep() {
  // A still obstacle has no handle until it is selected; then its handle sits over it.
  QVERIFY(view_->content().motion().handles().empty());
  doc_->selectObstacle(0);
  test::settle(*window_);
  const mpc::Obstacle before = doc_->scenario().obstacles[0];
  QCOMPARE(before.velocity, mpc::Vec3::Zero());
  const mpc::Vec3 anchor = handleOf(0);
  QVERIFY(std::isfinite(anchor.x()));
  // Drag the handle 1 m along +x and 0.6 m along -y in its horizontal plane: 0.5 and -0.3 m/s.
  const mpc::Vec3 tip = anchor + mpc::Vec3(1.0, -0.6, 0.0);
  const int steps = doc_->undoStack()->count();
  test::drag(view_, *view_->project(anchor), *view_->project(tip), 12);
  const mpc::Obstacle after = doc_->scenario().obstacles[0];
  const mpc::Vec3 expected(1.0 / MotionLayer::kArrowSeconds, -0.6 / MotionLayer::kArrowSeconds, 0.0);
  QVERIFY2((after.velocity - expected).norm() < 0.01,
           qPrintable(QStringLiteral("velocity %1 %2 %3").arg(after.velocity.x()).arg(after.velocity.y()).arg(after.velocity.z())));
  QCOMPARE(after.center, before.center);  // the body did not move
  QVERIFY(doc_->isModified());
  QCOMPARE(doc_->undoStack()->count(), steps + 1);  // twelve mouse moves, one step
  // The arrow now ends where the obstacle will be in kArrowSeconds, and stays after deselection.
  QVERIFY((handleOf(0) - tip).norm() < 0.02);
  doc_->clearSelection();
  test::settle(*window_);
  QCOMPARE(view_->content().motion().handles().size(), size_t(1));
  test::saveShot(view_->renderImage(), QStringLiteral("motion-velocity-arrow"));
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().obstacles[0].velocity, mpc::Vec3::Zero());
}

void MotionTest::droppingTheHandleOnItsAnchorStopsTheObstacle() {
  mpc::Obstacle o = doc_->scenario().obstacles[0];
  o.velocity = mpc::Vec3(0.3, 0.2, 0.0);
  doc_->setObstacle(0, o);
  test::settle(*window_);
  const mpc::Vec3 handle = handleOf(0);
  const mpc::Vec3 anchor = MotionLayer::anchor(o, view_->content().drawnTop());
  QVERIFY((handle - anchor - MotionLayer::kArrowSeconds * o.velocity).norm() < 1e-9);
  test::drag(view_, *view_->project(handle), *view_->project(anchor), 10);
  QCOMPARE(doc_->scenario().obstacles[0].velocity, mpc::Vec3::Zero());
}

void MotionTest::windArrowFollowsTheWindSetting() {
  QVERIFY(view_->content().motion().windText().empty());
  mpc::Scenario s = doc_->scenario();
  s.environment.wind.mean = mpc::Vec3(2.0, 0.0, 0.0);
  s.environment.wind.turbulence = mpc::TurbulenceLevel::Light;
  doc_->replace(s, QString());
  test::settle(*window_);
  QCOMPARE(QString::fromStdString(view_->content().motion().windText()),
           QStringLiteral("wind 2.0 m/s, turbulence light"));
  test::saveShot(view_->renderImage(), QStringLiteral("motion-wind-arrow"));
  s.environment.wind = mpc::WindParams{};
  doc_->replace(s, QString());
  test::settle(*window_);
  QVERIFY(view_->content().motion().windText().empty());
}

MPC_UI_TEST_MAIN(MotionTest)
#include "test_motion.moc"

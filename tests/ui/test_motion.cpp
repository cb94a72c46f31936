// Moving obstacles and wind in the planner: the velocity handle dragged with the mouse through
// the real event path (one undo step per drag, the document changed), a handle dropped back on its
// anchor stops the obstacle, and the wind arrow appears when the scenario has wind. A moving
// obstacle and its arrow are drawn where the obstacle is at the run's time, the replayed time, and
// back at the scenario's centre after a reset.
#include <QSlider>
#include <QUndoStack>

#include <osg/MatrixTransform>

#include "ui/display_frame.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/timeline_bar.hpp"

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
  void movingObstacleIsDrawnWhereItIsAtTheShownTime();

 private:
  mpc::Vec3 handleOf(int obstacle) const {
    for (const MotionLayer::Handle& h : view_->content().motion().handles())
      if (h.obstacle == obstacle) return h.position;
    return mpc::Vec3::Constant(std::nan(""));
  }
  // Paper-frame centre of obstacle i's drawn body (its transform's translation).
  mpc::Vec3 drawnCentre(int i) const {
    const auto* node = dynamic_cast<const osg::MatrixTransform*>(view_->content().obstacleNode(i));
    return node ? fromDisplay(node->getMatrix().getTrans()) : mpc::Vec3::Constant(std::nan(""));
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

void MotionTest::movingObstacleIsDrawnWhereItIsAtTheShownTime() {
  // Obstacle 0 becomes a sphere crossing at 0.4 m/s in x and -0.3 m/s in y (0.5 m/s).
  mpc::Scenario s = doc_->scenario();
  const mpc::Obstacle still = s.obstacles[0];
  s.obstacles[0] = mpc::Obstacle::sphere(still.center, still.radius);
  s.obstacles[0].velocity = mpc::Vec3(0.4, -0.3, 0.0);
  doc_->replace(s, QString());
  test::settle(*window_);
  const mpc::Obstacle o = doc_->scenario().obstacles[0];
  const double zTop = view_->content().drawnTop();
  auto near = [](const mpc::Vec3& a, const mpc::Vec3& b) { return (a - b).norm() < 1e-6; };
  auto describe = [](const char* what, const mpc::Vec3& a, const mpc::Vec3& b) {
    return QStringLiteral("%1: drawn (%2 %3 %4), expected (%5 %6 %7)").arg(QLatin1String(what))
        .arg(a.x()).arg(a.y()).arg(a.z()).arg(b.x()).arg(b.y()).arg(b.z());
  };
  QVERIFY2(near(drawnCentre(0), o.center), qPrintable(describe("t = 0", drawnCentre(0), o.center)));

  // Step the run (paused, one control period per step) to about 2 s.
  SimulationWorker* worker = window_->worker();
  while (worker->snapshot().time < 2.0 - 1e-9) {
    window_->action("step")->trigger();
    QVERIFY(worker->waitUntilIdle(5000));
  }
  test::settle(*window_);
  const double t = worker->snapshot().time;
  QVERIFY(t > 1.9 && t < 2.2);
  const mpc::Vec3 expected = o.center + t * o.velocity;
  QVERIFY2(near(drawnCentre(0), expected), qPrintable(describe("live", drawnCentre(0), expected)));
  QVERIFY(near(handleOf(0), MotionLayer::handle(o, zTop) + t * o.velocity));  // the arrow follows
  // The obstacle is picked where it is drawn, not where it stood at t = 0.
  const mpc::Vec3 above = expected - 10.0 * mpc::Vec3::UnitZ(), below = expected + 10.0 * mpc::Vec3::UnitZ();
  QCOMPARE(view_->content().pickObstacle(toDisplay(above), toDisplay(below)), 0);
  test::saveShot(view_->renderImage(), QStringLiteral("motion-obstacle-at-2s"));

  // Replay: scrubbing to a sample draws the obstacle at that sample's time.
  const std::vector<mpc::SampleRecord> records = worker->allRecords();
  QVERIFY(records.size() > 8);
  window_->timeline()->slider()->setValue(5);
  test::settle(*window_);
  QVERIFY(window_->timeline()->replaying());
  const mpc::Vec3 replayed = o.center + records[5].t * o.velocity;
  QVERIFY(records[5].t > 0.0 && records[5].t < t);
  QVERIFY2(near(drawnCentre(0), replayed), qPrintable(describe("replay", drawnCentre(0), replayed)));
  QVERIFY(near(handleOf(0), MotionLayer::handle(o, zTop) + records[5].t * o.velocity));

  // Reset: back at the scenario's centre, arrow included.
  window_->action("reset")->trigger();
  QVERIFY(worker->waitUntilIdle(5000));
  test::settle(*window_, 200);
  QCOMPARE(worker->snapshot().time, 0.0);
  QVERIFY2(near(drawnCentre(0), o.center), qPrintable(describe("reset", drawnCentre(0), o.center)));
  QVERIFY(near(handleOf(0), MotionLayer::handle(o, zTop)));
}

MPC_UI_TEST_MAIN(MotionTest)
#include "test_motion.moc"

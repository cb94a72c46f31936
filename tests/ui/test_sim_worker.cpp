// The closed loop behind the window: panel edits reach the simulation the worker runs (read
// back from the core's Simulation through the worker's snapshot, not from any label), the run
// controls work, the drawn vehicle is the simulated one, and runs export as the core's CSV.
#include <QAction>
#include <QComboBox>
#include <QLabel>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSlider>
#include <QTemporaryDir>

#include "core/sim/run_csv.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class SimWorkerTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { window_ = test::openWindow(test::paperScenario()); }
  void cleanup() { window_.reset(); }
  void slidersChangeWhatTheWorkerUses();
  void runPauseVehicleMatchesCoreAndCsvExport();
  void stepAndReset();
  void liveObstacleEntersAtNextPeriod();
  void structureChangeRestarts();
  void collisionTurnsRedAndTrailShowsIt();
  void detectionRangeScenario();
  void operatorStoryNewPathObstacleGoAround();

 private:
  SimulationWorker* worker() const { return window_->worker(); }
  SimSnapshot idleSnapshot() const {
    worker()->waitUntilIdle(5000);
    return worker()->snapshot();
  }
  std::unique_ptr<MainWindow> window_;
};

void SimWorkerTest::slidersChangeWhatTheWorkerUses() {
  SidePanel* panel = window_->sidePanel();
  QCOMPARE(idleSnapshot().scenario.positionMpc.k1, 3.2);

  // k1 by the slider's keyboard (what a user does with PageUp on a focused slider).
  ParamRow* k1 = panel->row("position_mpc.k1");
  QVERIFY(k1);
  k1->slider()->setFocus();
  QTest::keyClick(k1->slider(), Qt::Key_PageUp);
  QTest::keyClick(k1->slider(), Qt::Key_PageUp);
  const double shown = k1->value();
  QVERIFY(std::abs(shown - 3.2) > 0.05);
  QCOMPARE(idleSnapshot().scenario.positionMpc.k1, shown);

  // lambda dragged to the end of its slider.
  ParamRow* lambda = panel->row("attitude_mpc.lambda");
  QTest::keyClick(lambda->slider(), Qt::Key_End);
  QCOMPARE(idleSnapshot().scenario.attitudeMpc.lambda, 50.0);

  // A diagonal entry of Q1 typed into its field.
  ParamRow* q = panel->row("position_mpc.Q[5]");
  q->spinBox()->setValue(7.5);
  QCOMPARE(idleSnapshot().scenario.positionMpc.Q(5), 7.5);
  QCOMPARE(idleSnapshot().scenario.positionMpc.Q(0), mpc::PositionMpcParams{}.Q(0));  // the others untouched

  // The selected obstacle's penalty gain and constraint metric.
  window_->document()->selectObstacle(1);
  panel->row("obstacles[i].penalty.K")->spinBox()->setValue(30.0);
  panel->row("obstacles[i].constraint.P[0]")->spinBox()->setValue(2.0);
  const SimSnapshot s = idleSnapshot();
  QCOMPARE(s.scenario.obstacles[1].penaltyK, 30.0);
  QCOMPARE(s.scenario.obstacles[1].constraintP.x(), 2.0);
  QCOMPARE(s.scenario.obstacles[0].penaltyK, 15.0);

  // Avoidance mode.
  QComboBox* mode = panel->avoidanceBox();
  mode->setCurrentIndex(mode->findData(static_cast<int>(mpc::AvoidanceMode::Penalty)));
  QCOMPARE(idleSnapshot().scenario.avoidance, mpc::AvoidanceMode::Penalty);
}

void SimWorkerTest::runPauseVehicleMatchesCoreAndCsvExport() {
  auto* speed = window_->findChild<QComboBox*>("speed");
  // 5x, not as fast as it goes: the whole run takes a tenth of a second then, too fast to pause
  // at a chosen time.
  speed->setCurrentIndex(speed->findData(static_cast<int>(SimSpeed::Five)));
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().time >= 3.0, 30000);
  QTRY_VERIFY(worker()->snapshot().running);
  window_->action("startPause")->trigger();  // pause
  QTRY_VERIFY_WITH_TIMEOUT(!worker()->snapshot().running, 5000);
  const SimSnapshot s = idleSnapshot();
  QTest::qWait(300);
  QCOMPARE(worker()->snapshot().time, s.time);  // really paused
  QVERIFY(s.time >= 3.0 && s.time < 20.0);
  QVERIFY(s.error.empty());

  // The display tick applies it; then the vehicle node must carry the core's pose exactly.
  window_->pollSimulation();
  test::settle(*window_);
  mpc::Mat3 R;
  mpc::Vec3 xi;
  displayToBodyPose(window_->sceneView()->content().vehicleNode()->getMatrix(), &R, &xi);
  QVERIFY2((xi - s.state.position).norm() < 1e-9, "vehicle node position differs from the core's");
  QVERIFY2((R - s.state.attitude).norm() < 1e-9, "vehicle node attitude differs from the core's");
  QVERIFY2((s.state.position - mpc::Vec3(0, 0, 2)).norm() > 0.05,  // it moved (the core stalls before the sphere for a while)
           qPrintable(QStringLiteral("t = %1, at %2 %3 %4").arg(s.time).arg(s.state.position.x())
                          .arg(s.state.position.y()).arg(s.state.position.z())));
  QVERIFY(s.haveRecord);
  QCOMPARE(s.recordCount, static_cast<int>(std::lround(s.time / s.scenario.sampleTime)));
  test::saveShot(window_->grab().toImage(), "window_paused_after_run");

  // Export: the core reads back as many rows as the run has samples.
  QTemporaryDir dir;
  const QString path = dir.filePath("run.csv");
  QVERIFY(window_->exports()->exportRunCsv(path));
  std::vector<mpc::SampleRecord> back;
  std::string error;
  QVERIFY2(mpc::readRunCsv(path.toStdString(), &back, &error), error.c_str());
  QCOMPARE(static_cast<int>(back.size()), s.recordCount);
  QVERIFY(std::abs(back.back().t - s.last.t) < 1e-9);
  QVERIFY((back.back().state.position - s.last.state.position).norm() < 1e-6);
}

void SimWorkerTest::stepAndReset() {
  // Through the keyboard shortcuts: S steps, R resets, Space starts and pauses.
  const double ts = idleSnapshot().scenario.sampleTime;
  window_->sceneView()->setFocus();
  QTest::keyClick(window_->sceneView(), Qt::Key_S);
  QTest::keyClick(window_->sceneView(), Qt::Key_S);
  QTRY_COMPARE_WITH_TIMEOUT(worker()->snapshot().recordCount, 2, 10000);
  SimSnapshot s = idleSnapshot();
  QVERIFY(std::abs(s.time - 2 * ts) < 1e-9);
  QVERIFY(!s.running);
  QTest::keyClick(window_->sceneView(), Qt::Key_R);
  s = idleSnapshot();
  QCOMPARE(s.time, 0.0);
  QCOMPARE(s.recordCount, 0);
  QVERIFY(worker()->allRecords().empty());
  QTest::keyClick(window_->sceneView(), Qt::Key_Space);
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().running, 5000);
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().recordCount >= 1, 10000);
  QTest::keyClick(window_->sceneView(), Qt::Key_Space);
  QTRY_VERIFY_WITH_TIMEOUT(!worker()->snapshot().running, 5000);
}

void SimWorkerTest::liveObstacleEntersAtNextPeriod() {
  SceneView* view = window_->sceneView();
  view->viewTop();
  test::settle(*window_);
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().time >= 0.3, 10000);
  // Drop a sphere ahead of the vehicle while it flies.
  view->setTool(SceneView::Tool::PlaceSphere);
  const double tEdit = worker()->snapshot().time;
  test::click(view, *view->project(mpc::Vec3(1.2, 1.0, 2.0)));
  QCOMPARE(window_->document()->scenario().obstacles.size(), size_t(3));
  // Within about a period the simulation has it, and a record made after the edit counts it
  // among the obstacles known to the controller.
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().scenario.obstacles.size() == 3, 3000);
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().last.t > tEdit && worker()->snapshot().last.detected == 3, 5000);
  QVERIFY(worker()->snapshot().running);
  window_->action("startPause")->trigger();
}

void SimWorkerTest::structureChangeRestarts() {
  window_->action("step")->trigger();
  QTRY_COMPARE_WITH_TIMEOUT(worker()->snapshot().recordCount, 1, 10000);
  QDoubleSpinBox* ts = window_->sidePanel()->row("sample_time")->spinBox();
  QVERIFY(ts);
  ts->setValue(0.05);
  QVERIFY(window_->sidePanel()->applyStructureButton()->isEnabled());
  QCOMPARE(idleSnapshot().scenario.sampleTime, 0.1);  // not before Apply
  QTest::mouseClick(window_->sidePanel()->applyStructureButton(), Qt::LeftButton);
  QVERIFY(!window_->sidePanel()->applyStructureButton()->isEnabled());
  // Issue 14: the restarted run plays (it used to be left paused at t = 0).
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().running && worker()->snapshot().recordCount >= 2, 10000);
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(!worker()->snapshot().running, 5000);
  const SimSnapshot s = idleSnapshot();
  QCOMPARE(s.scenario.sampleTime, 0.05);
  QCOMPARE(s.scenario.positionMpc.horizon, 3.0);
  // Restarted at t = 0 with the new period: n records, n periods of 0.05 s (the first run's
  // record at 0.1 s is gone).
  QVERIFY2(std::abs(s.time - 0.05 * s.recordCount) < 1e-9, qPrintable(QString::number(s.time)));
  const std::vector<mpc::SampleRecord> records = worker()->allRecords();
  QCOMPARE(static_cast<int>(records.size()), s.recordCount);
  for (std::size_t i = 1; i < records.size(); ++i) QVERIFY(std::abs(records[i].t - records[i - 1].t - 0.05) < 1e-9);
}

void SimWorkerTest::collisionTurnsRedAndTrailShowsIt() {
  // Without avoidance the paper's path goes through the sphere's centre.
  QComboBox* mode = window_->sidePanel()->avoidanceBox();
  mode->setCurrentIndex(mode->findData(static_cast<int>(mpc::AvoidanceMode::None)));
  // The run ends by itself past the sphere. Pausing it once t >= 9 raced the unpaced loop: on a
  // quiet machine it reached the end (28 s) between two polls, and Start then began a new run.
  window_->document()->setSettings({{"duration", 9.5}}, QStringLiteral("duration"));
  auto* speed = window_->findChild<QComboBox*>("speed");
  speed->setCurrentIndex(speed->findData(static_cast<int>(SimSpeed::AsFastAsPossible)));
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().finished, 30000);
  const SimSnapshot s = idleSnapshot();
  QVERIFY(std::abs(s.time - 9.5) < 1e-6);
  QVERIFY(s.collision);
  QVERIFY(s.minClearance < 0.0);
  // The display tick shows it: a red status badge, a red HUD word, red trail in the sphere.
  QTRY_VERIFY(window_->findChild<QLabel*>("clearanceLabel")->text().contains("COLLISION"));
  QVERIFY(window_->findChild<QLabel*>("clearanceLabel")->styleSheet().contains("#c0392b"));
  window_->sceneView()->viewTop();
  test::settle(*window_);
  const QImage image = window_->sceneView()->grabFramebuffer();
  const double dpr = image.devicePixelRatio();
  const auto centre = window_->sceneView()->project(mpc::Vec3(2, 2, 2));
  QVERIFY(centre);
  test::saveShot(image, "view_collision_top");
  // The vehicle tracks the smooth reference within millimetres, on either side of the path line as
  // seen from above: the path must not hide the trail (it writes no depth), or the red stretch
  // inside the sphere is lost under the orange line.
  QVERIFY2(test::hueFraction(image, *centre * dpr, 12.0 * dpr, colours::trailInside(), 12.0, 0.5) > 0.01,
           "no red trail inside the sphere");
  test::saveShot(window_->grab().toImage(), "window_collision_top");
}

void SimWorkerTest::detectionRangeScenario() {
  // A shipped scenario that no longer loads is a regression: it fails here, naming the loader's reason.
  const mpc::ScenarioLoadResult r = mpc::loadScenarioFile(MPC_SOURCE_DIR "/resources/scenarios/pop-up-obstacle.json");
  QVERIFY2(r.ok, r.error.c_str());
  QVERIFY(window_->files()->openFile(MPC_SOURCE_DIR "/resources/scenarios/pop-up-obstacle.json"));
  const double range = window_->document()->scenario().detectionRange;
  QVERIFY(std::isfinite(range));
  window_->action("step")->trigger();
  QTRY_COMPARE_WITH_TIMEOUT(worker()->snapshot().recordCount, 1, 10000);
  QCOMPARE(idleSnapshot().scenario.detectionRange, range);
  test::settle(*window_);
  test::saveShot(window_->grab().toImage(), "window_detection_range");
}

void SimWorkerTest::operatorStoryNewPathObstacleGoAround() {
  // The first minute: new scenario, edit the path, drop an obstacle in its way, run,
  // watch the vehicle go around it. All through the mouse and the toolbar.
  window_->action("new")->trigger();
  QCOMPARE(window_->document()->scenario().obstacles.size(), size_t(0));
  SceneView* view = window_->sceneView();
  view->viewTop();
  test::settle(*window_);
  // Path: append a waypoint beyond the default end, then drop a sphere on the first segment.
  window_->action("toolPath")->trigger();
  test::click(view, *view->project(mpc::Vec3(10.0, 6.0, 2.0)));
  QCOMPARE(window_->document()->scenario().reference.waypoints.size(), size_t(3));
  window_->action("toolSphere")->trigger();
  test::click(view, *view->project(mpc::Vec3(4.0, 4.0, 2.0)));
  QCOMPARE(window_->document()->scenario().obstacles.size(), size_t(1));
  auto* speed = window_->findChild<QComboBox*>("speed");
  speed->setCurrentIndex(speed->findData(static_cast<int>(SimSpeed::AsFastAsPossible)));
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(worker()->snapshot().finished, 60000);
  const SimSnapshot s = idleSnapshot();
  QVERIFY(s.error.empty());
  QVERIFY2(!s.collision, qPrintable(QStringLiteral("min clearance %1 m").arg(s.minClearance)));
  // It went around: somewhere its distance from the reference exceeds the sphere's radius.
  double maxDeviation = 0.0;
  for (const mpc::SampleRecord& r : worker()->allRecords())
    maxDeviation = std::max(maxDeviation, (r.state.position - r.referencePosition).norm());
  QVERIFY2(maxDeviation > 0.4, qPrintable(QString::number(maxDeviation)));
  window_->pollSimulation();
  test::settle(*window_);
  test::saveShot(window_->grab().toImage(), "window_operator_story_top");
  view->viewIso();
  test::settle(*window_);
  test::saveShot(window_->grab().toImage(), "window_operator_story_iso");
}

MPC_UI_TEST_MAIN(SimWorkerTest)
#include "test_sim_worker.moc"

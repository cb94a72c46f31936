// Undo and redo of scenario edits, driven through the real mouse path and the real menu actions:
// each undo restores the scenario exactly (every field, via the file format and directly), a drag
// is one step, and an undone setting reaches the running simulation like the edit did.
#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QMenu>
#include <QMenuBar>
#include <QSignalSpy>
#include <QSlider>
#include <QUndoStack>

#include "core/io/scenario_io.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {
constexpr double kTolerance = 0.02;  // m

// Exact equality of two scenarios: the obstacle and path fields one by one (so that a failure names
// them), and everything else through the file format, which writes every field round-trip exact.
bool sameScenario(const mpc::Scenario& a, const mpc::Scenario& b, QString* why) {
  if (a.obstacles.size() != b.obstacles.size()) {
    *why = QStringLiteral("obstacle count %1 vs %2").arg(a.obstacles.size()).arg(b.obstacles.size());
    return false;
  }
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    const mpc::Obstacle &x = a.obstacles[i], &y = b.obstacles[i];
    if (x.shape != y.shape || x.center != y.center || x.radius != y.radius || x.penaltyK != y.penaltyK ||
        x.penaltyQ != y.penaltyQ || x.constraintP != y.constraintP) {
      *why = QStringLiteral("obstacle %1 differs").arg(i);
      return false;
    }
  }
  if (a.reference.waypoints != b.reference.waypoints) {
    *why = QStringLiteral("waypoints differ");
    return false;
  }
  if (mpc::scenarioToJson(a) != mpc::scenarioToJson(b)) {
    *why = QStringLiteral("JSON differs:\n%1\n%2")
               .arg(QString::fromStdString(mpc::scenarioToJson(a)), QString::fromStdString(mpc::scenarioToJson(b)));
    return false;
  }
  return true;
}
}  // namespace

#define VERIFY_SAME(a, b)                                    \
  do {                                                       \
    QString why_;                                            \
    QVERIFY2(sameScenario((a), (b), &why_), qPrintable(why_)); \
  } while (0)

class UndoTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup() { window_.reset(); }
  void placeMoveDeleteRoundTrip();
  void waypointDragIsOneStep();
  void parameterUndoReachesSimulation();
  void sliderGestureIsOneStep();
  void modifiedFollowsCleanState();
  void openClearsHistory();

 private:
  QUndoStack* stack() const { return doc_->undoStack(); }
  std::unique_ptr<MainWindow> window_;
  SceneView* view_ = nullptr;
  ScenarioDocument* doc_ = nullptr;
};

void UndoTest::init() {
  window_ = test::openWindow(test::paperScenario());
  view_ = window_->sceneView();
  doc_ = window_->document();
  view_->viewTop();
  test::settle(*window_);
}

void UndoTest::placeMoveDeleteRoundTrip() {
  QAction* undo = window_->action("undo");
  QAction* redo = window_->action("redo");
  QVERIFY(undo && redo);
  QCOMPARE(undo->shortcut(), QKeySequence(QKeySequence::Undo));
  QVERIFY(redo->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)));
  QVERIFY(redo->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::Key_Y)));
  QVERIFY(!undo->isEnabled());
  QCOMPARE(stack()->count(), 0);

  const mpc::Scenario s0 = doc_->scenario();
  const double z = view_->editPlaneZ();
  view_->setTool(SceneView::Tool::PlaceSphere);
  test::click(view_, *view_->project(mpc::Vec3(4.0, 1.0, z)));
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));
  const mpc::Scenario s1 = doc_->scenario();
  QCOMPARE(stack()->count(), 1);
  QCOMPARE(undo->text(), QStringLiteral("&Undo Place sphere #3"));

  view_->setTool(SceneView::Tool::SelectMove);
  test::settle(*window_);
  const mpc::Vec3 dest(5.5, 0.25, z);
  test::drag(view_, *view_->project(s1.obstacles.back().center), *view_->project(dest), 10);
  QVERIFY((doc_->scenario().obstacles.back().center - dest).norm() < kTolerance);
  QCOMPARE(stack()->count(), 2);  // ten mouse moves, one step
  QCOMPARE(undo->text(), QStringLiteral("&Undo Move sphere #3"));
  const mpc::Scenario s2 = doc_->scenario();

  QCOMPARE(doc_->selectedObstacle(), 2);
  QTest::keyClick(view_, Qt::Key_Delete);
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(2));
  QCOMPARE(undo->text(), QStringLiteral("&Undo Delete sphere #3"));
  const mpc::Scenario s3 = doc_->scenario();
  QCOMPARE(stack()->count(), 3);
  // The Edit menu names the step the operator is about to undo.
  QMenu* editMenu = nullptr;
  for (QMenu* m : window_->menuBar()->findChildren<QMenu*>())
    if (m->title() == QStringLiteral("&Edit")) editMenu = m;
  QVERIFY(editMenu);
  QCOMPARE(editMenu->actions().value(0), undo);
  QCOMPARE(editMenu->actions().value(1), redo);
  editMenu->popup(window_->mapToGlobal(QPoint(40, 30)));
  QTest::qWait(100);
  test::saveShot(editMenu->grab().toImage(), "undo-edit-menu");
  editMenu->hide();

  // Undo by the keyboard, as an operator does; the scene and the worker hear the same signals.
  QSignalSpy obstacles(doc_, &ScenarioDocument::obstaclesChanged);
  QTest::keyClick(view_, Qt::Key_Z, Qt::ControlModifier);
  VERIFY_SAME(doc_->scenario(), s2);
  QCOMPARE(doc_->selectedObstacle(), 2);  // the restored sphere is selected again
  QCOMPARE(redo->text(), QStringLiteral("&Redo Delete sphere #3"));
  undo->trigger();
  VERIFY_SAME(doc_->scenario(), s1);
  undo->trigger();
  VERIFY_SAME(doc_->scenario(), s0);
  QVERIFY(!undo->isEnabled());
  QCOMPARE(obstacles.count(), 3);
  QVERIFY(!doc_->isModified());  // back at the opened state

  QTest::keyClick(view_, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  VERIFY_SAME(doc_->scenario(), s1);
  QTest::keyClick(view_, Qt::Key_Y, Qt::ControlModifier);
  VERIFY_SAME(doc_->scenario(), s2);
  redo->trigger();
  VERIFY_SAME(doc_->scenario(), s3);
  QVERIFY(!redo->isEnabled());
  QVERIFY(doc_->isModified());

  // The worker follows undo as it followed the edit.
  undo->trigger();
  window_->worker()->waitUntilIdle(5000);
  QCOMPARE(window_->worker()->snapshot().scenario.obstacles.size(), size_t(3));
  QCOMPARE(window_->worker()->snapshot().scenario.obstacles.back().center, s2.obstacles.back().center);
}

void UndoTest::waypointDragIsOneStep() {
  view_->setTool(SceneView::Tool::EditPath);
  const mpc::Scenario s0 = doc_->scenario();
  const mpc::Vec3 last = s0.reference.waypoints.back();
  const mpc::Vec3 dest = last + mpc::Vec3(-1.5, 0.5, 0.0);
  QSignalSpy reference(doc_, &ScenarioDocument::referenceChanged);
  test::drag(view_, *view_->project(last), *view_->project(dest), 12);
  QVERIFY(reference.count() > 2);  // the path followed the mouse on the way...
  QVERIFY((doc_->scenario().reference.waypoints.back() - dest).norm() < kTolerance);
  QCOMPARE(stack()->count(), 1);   // ...and the history has one step
  QCOMPARE(stack()->undoText(), QStringLiteral("Move waypoint #%1").arg(s0.reference.waypoints.size()));
  const mpc::Scenario s1 = doc_->scenario();
  stack()->undo();
  VERIFY_SAME(doc_->scenario(), s0);
  stack()->redo();
  VERIFY_SAME(doc_->scenario(), s1);

  // A second drag is a second step, not merged into the first.
  test::settle(*window_);
  test::drag(view_, *view_->project(dest), *view_->project(last), 6);
  QCOMPARE(stack()->count(), 2);
}

void UndoTest::parameterUndoReachesSimulation() {
  SimulationWorker* worker = window_->worker();
  ParamRow* k1 = window_->sidePanel()->row("position_mpc.k1");
  QVERIFY(k1);
  window_->action("step")->trigger();
  QTRY_COMPARE_WITH_TIMEOUT(worker->snapshot().recordCount, 1, 10000);

  k1->spinBox()->setValue(7.5);
  QCOMPARE(doc_->scenario().positionMpc.k1, 7.5);
  QCOMPARE(stack()->undoText(), QString::fromUtf8("Change k\xE2\x82\x81"));  // the description's label, k₁
  QVERIFY(worker->waitUntilIdle(5000));
  QCOMPARE(worker->snapshot().scenario.positionMpc.k1, 7.5);

  QSignalSpy position(doc_, &ScenarioDocument::positionParamsChanged);
  window_->action("undo")->trigger();
  QCOMPARE(position.count(), 1);
  QCOMPARE(doc_->scenario().positionMpc.k1, 3.2);
  QCOMPARE(k1->value(), 3.2);  // the panel shows the undone value
  QVERIFY(worker->waitUntilIdle(5000));
  const SimSnapshot s = worker->snapshot();
  QCOMPARE(s.scenario.positionMpc.k1, 3.2);
  QCOMPARE(s.recordCount, 1);  // a live change, not a restart

  // Avoidance from the combo box, likewise.
  QComboBox* mode = window_->sidePanel()->avoidanceBox();
  mode->setCurrentIndex(mode->findData(static_cast<int>(mpc::AvoidanceMode::Penalty)));
  QVERIFY(worker->waitUntilIdle(5000));
  QCOMPARE(worker->snapshot().scenario.avoidance, mpc::AvoidanceMode::Penalty);
  window_->action("undo")->trigger();
  QCOMPARE(mode->currentData().toInt(), static_cast<int>(mpc::AvoidanceMode::Constraints));
  QVERIFY(worker->waitUntilIdle(5000));
  QCOMPARE(worker->snapshot().scenario.avoidance, mpc::AvoidanceMode::Constraints);
}

void UndoTest::sliderGestureIsOneStep() {
  ParamRow* alpha = window_->sidePanel()->row("position_mpc.alpha");
  QVERIFY(alpha);
  QSlider* slider = alpha->slider();
  const double before = doc_->scenario().positionMpc.alpha;
  // What a mouse drag on the handle does: press, several values, release.
  slider->setSliderDown(true);
  for (int step = 1; step <= 5; ++step) slider->setValue(slider->value() + 3);
  slider->setSliderDown(false);
  QVERIFY(doc_->scenario().positionMpc.alpha != before);
  QCOMPARE(stack()->count(), 1);
  stack()->undo();
  QCOMPARE(doc_->scenario().positionMpc.alpha, before);
  QCOMPARE(alpha->value(), before);
}

void UndoTest::modifiedFollowsCleanState() {
  QVERIFY(!doc_->isModified());
  doc_->setSettings({{"reference.speed", 0.8}}, QStringLiteral("speed"));
  QVERIFY(doc_->isModified());
  QVERIFY(window_->isWindowModified());
  const QString path = QDir::temp().filePath(QStringLiteral("mpc-undo-test.json"));
  QVERIFY(window_->files()->saveFile(path));
  QVERIFY(!doc_->isModified());
  stack()->undo();  // away from the saved state
  QVERIFY(doc_->isModified());
  stack()->redo();  // back to it
  QVERIFY(!doc_->isModified());
  QVERIFY(!window_->isWindowModified());
  QFile::remove(path);
}

void UndoTest::openClearsHistory() {
  doc_->setSettings({{"reference.speed", 0.8}}, QStringLiteral("speed"));
  doc_->addObstacle(mpc::Obstacle::sphere(mpc::Vec3(1, 1, 2), 0.3));
  QCOMPARE(stack()->count(), 2);
  const QString path = QStringLiteral(MPC_SOURCE_DIR "/resources/scenarios/slalom.json");
  QVERIFY(window_->files()->openFile(path));
  QCOMPARE(stack()->count(), 0);
  QVERIFY(!window_->action("undo")->isEnabled());
  QVERIFY(!doc_->isModified());
  const mpc::Scenario opened = doc_->scenario();
  window_->action("undo")->trigger();  // nothing to undo: the opened file stays as it is
  VERIFY_SAME(doc_->scenario(), opened);
}

MPC_UI_TEST_MAIN(UndoTest)
#include "test_undo.moc"

// Replay: after a run, the timeline scrubs through its samples; the vehicle, its plan and the
// plots' cursor show the recorded sample; kept runs mark where they were at that time; dragging
// during a flight pauses it; Start, Step and Live go back to the live state.
#include <QAction>
#include <QComboBox>
#include <QLabel>
#include <QLineSeries>
#include <QSlider>
#include <QToolButton>
#include <osg/Geode>
#include <osg/Geometry>

#include "ui/compare/run_library.hpp"
#include "ui/display_frame.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/timeline_bar.hpp"
#include "ui/status/fit_label.hpp"
#include "ui/status/number_format.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class ReplayTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup() { window_.reset(); }
  void scrubbingShowsTheRecordedSample();
  void keptRunsMarkTheCursorTime();
  void draggingDuringAFlightPausesAndStartGoesLive();
  void aFiguresRunsCanBeScrubbedBeforeAnyFlight();
  void liveHandleFollowsTheLiveRunBesideKeptRuns();

 private:
  void flyToTheEnd();
  void setSpeed(SimSpeed s) {
    auto* speed = window_->findChild<QComboBox*>("speed");
    speed->setCurrentIndex(speed->findData(static_cast<int>(s)));
  }
  QSlider* slider() const { return window_->timeline()->slider(); }
  osg::Matrixd vehicleMatrix() const { return window_->sceneView()->content().vehicleNode()->getMatrix(); }
  std::unique_ptr<MainWindow> window_;
};

void ReplayTest::init() {
  mpc::Scenario s = test::paperScenario();
  s.duration = 6.0;  // onto the sphere and around it
  window_ = test::openWindow(s);
}

void ReplayTest::flyToTheEnd() {
  setSpeed(SimSpeed::AsFastAsPossible);
  window_->action("startPause")->trigger();
  [&] { QTRY_VERIFY_WITH_TIMEOUT(window_->worker()->snapshot().finished, 60000); }();
  window_->worker()->waitUntilIdle(5000);
  const size_t n = window_->worker()->allRecords().size();
  [&] { QTRY_COMPARE_WITH_TIMEOUT(window_->feed()->records().size(), n, 5000); }();
}

static bool sameMatrix(const osg::Matrixd& a, const osg::Matrixd& b) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (std::abs(a(i, j) - b(i, j)) > 1e-9) return false;
  return true;
}

void ReplayTest::scrubbingShowsTheRecordedSample() {
  QVERIFY(!slider()->isEnabled());  // nothing recorded yet
  flyToTheEnd();
  const std::vector<mpc::SampleRecord> records = window_->worker()->allRecords();
  QVERIFY(records.size() >= 50);
  QVERIFY(slider()->isEnabled());
  QCOMPARE(slider()->maximum(), static_cast<int>(records.size()) - 1);
  QCOMPARE(slider()->value(), slider()->maximum());  // live: at the newest sample
  QVERIFY(!window_->timeline()->replaying());
  const osg::Matrixd live = vehicleMatrix();

  const int k = 30;  // t = 3 s, while the sphere is being avoided
  slider()->setValue(k);  // as a drag or an arrow key would
  QVERIFY(window_->timeline()->replaying());
  const mpc::SampleRecord& r = records[k];
  QVERIFY(sameMatrix(vehicleMatrix(), bodyPoseToDisplay(r.state.attitude, r.state.position)));
  QVERIFY(!sameMatrix(vehicleMatrix(), live));
  // The plan shown is the one made at that sample, drawn from the vehicle's position then.
  const std::vector<mpc::Vec3> plan = window_->worker()->planAt(window_->worker()->snapshot().runId, k);
  QVERIFY(!plan.empty());
  const auto* v = static_cast<const osg::Vec3Array*>(window_->sceneView()->content().predictionGeometry()->getVertexArray());
  QCOMPARE(static_cast<size_t>(v->size()), plan.size() + 1);
  QVERIFY(((*v)[0] - osg::Vec3(toDisplay(r.state.position))).length() < 1e-5);
  QVERIFY(((*v)[v->size() - 1] - osg::Vec3(toDisplay(plan.back()))).length() < 1e-5);
  // The plots' cursor is at the sample's time, and the label says it is a replay.
  QVERIFY(window_->plotsPanel()->cursor().has_value());
  QCOMPARE(*window_->plotsPanel()->cursor(), r.t);
  const QLineSeries* cursor = window_->plotsPanel()->series("cursor_error");
  QVERIFY(cursor && cursor->count() == 3);
  QCOMPARE(cursor->at(0).x(), r.t);
  QVERIFY(window_->findChild<QLabel*>("timelineLabel")->text().contains("replay"));

  // A later sample moves the vehicle on; the worker's own state did not move.
  const double simTime = window_->worker()->snapshot().time;
  slider()->setValue(k + 20);
  QVERIFY(sameMatrix(vehicleMatrix(), bodyPoseToDisplay(records[k + 20].state.attitude, records[k + 20].state.position)));
  QCOMPARE(window_->worker()->snapshot().time, simTime);
  test::settle(*window_, 100);
  test::saveShot(window_->grab().toImage(), "replay");

  // Live returns to the newest state and hides the cursor.
  window_->findChild<QToolButton*>("timelineLive")->click();
  QVERIFY(!window_->timeline()->replaying());
  QVERIFY(!window_->plotsPanel()->cursor().has_value());
  test::settle(*window_, 50);
  QVERIFY(sameMatrix(vehicleMatrix(), live));
}

void ReplayTest::keptRunsMarkTheCursorTime() {
  flyToTheEnd();
  window_->action("keepRun")->trigger();
  QCOMPARE(window_->runLibrary()->runs().size(), size_t(1));
  osg::Group* overlays = window_->sceneView()->content().overlaysNode();
  QCOMPARE(overlays->getNumChildren(), 1u);
  QCOMPARE(overlays->getChild(0)->asGeode()->getNumDrawables(), 1u);  // live: no marker
  slider()->setValue(40);
  osg::Geode* geode = overlays->getChild(0)->asGeode();
  QCOMPARE(geode->getNumDrawables(), 2u);
  const auto* marker = static_cast<const osg::Vec3Array*>(geode->getDrawable(1)->asGeometry()->getVertexArray());
  const mpc::SampleRecord& r = window_->runLibrary()->runs()[0].run.records[40];
  QVERIFY(((*marker)[0] - osg::Vec3(toDisplay(r.state.position))).length() < 1e-5);
}

void ReplayTest::draggingDuringAFlightPausesAndStartGoesLive() {
  setSpeed(SimSpeed::RealTime);
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(window_->feed()->records().size() >= 10, 20000);
  slider()->setValue(5);
  QVERIFY(!window_->worker()->snapshot().running);  // the flight stopped where it was
  QVERIFY(window_->timeline()->replaying());
  QTest::qWait(300);  // several display ticks: the replay is not pulled back to live
  QVERIFY(window_->timeline()->replaying());
  QCOMPARE(slider()->value(), 5);

  window_->action("startPause")->trigger();
  QVERIFY(!window_->timeline()->replaying());
  QTRY_VERIFY_WITH_TIMEOUT(window_->worker()->snapshot().running, 5000);
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(!window_->worker()->snapshot().running, 5000);

  // Step from a replay goes live as well.
  slider()->setValue(2);
  QVERIFY(window_->timeline()->replaying());
  window_->action("step")->trigger();
  QVERIFY(!window_->timeline()->replaying());
}

void ReplayTest::aFiguresRunsCanBeScrubbedBeforeAnyFlight() {
  window_->action("figure3")->trigger();  // the paper's scenario again, at its full 28 s
  QTRY_VERIFY_WITH_TIMEOUT(window_->runLibrary()->runs().size() == 2, 120000);
  QVERIFY(window_->feed()->records().empty());
  const auto& runs = window_->runLibrary()->runs();
  QVERIFY(slider()->isEnabled());
  QCOMPARE(slider()->maximum(), static_cast<int>(runs[0].run.records.size()) - 1);
  const int k = 150;  // t = 15 s: at the cylinder
  slider()->setValue(k);
  QCOMPARE(*window_->plotsPanel()->cursor(), runs[0].run.records[k].t);
  osg::Group* overlays = window_->sceneView()->content().overlaysNode();
  QCOMPARE(overlays->getNumChildren(), 2u);
  for (unsigned i = 0; i < 2; ++i) {
    osg::Geode* geode = overlays->getChild(i)->asGeode();
    QCOMPARE(geode->getNumDrawables(), 2u);
    const auto* marker = static_cast<const osg::Vec3Array*>(geode->getDrawable(1)->asGeometry()->getVertexArray());
    QVERIFY(((*marker)[0] - osg::Vec3(toDisplay(runs[i].run.records[k].state.position))).length() < 1e-5);
  }
  test::settle(*window_, 100);
  test::saveShot(window_->grab().toImage(), "replay-figure3");
}

// Issue 14, defect 2: with a longer kept run, the handle and the label used to sit at the kept
// run's end ("t = 6.00 / 6.0 s") while the live run was at its first steps.
void ReplayTest::liveHandleFollowsTheLiveRunBesideKeptRuns() {
  flyToTheEnd();
  window_->action("keepRun")->trigger();
  window_->action("reset")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(window_->feed()->records().size() <= 1, 5000);
  for (int i = 0; i < 5; ++i) {
    window_->action("step")->trigger();
    window_->worker()->waitUntilIdle(2000);
  }
  window_->worker()->waitUntilIdle(2000);
  QTRY_COMPARE_WITH_TIMEOUT(window_->feed()->records().size(), window_->worker()->allRecords().size(), 5000);
  const size_t n = window_->feed()->records().size();
  QVERIFY(n >= 2 && n < 20);
  test::settle(*window_, 50);
  QVERIFY(!window_->timeline()->replaying());
  QVERIFY(slider()->maximum() > 50);  // the kept run's length: it can still be scrubbed
  QCOMPARE(slider()->value(), static_cast<int>(n) - 1);
  // Live, the label and the status bar show the same time: the state in the view (issue 25: the
  // label said 2.80 while the bar said 2.90).
  const QString liveTime = fmt::time(window_->feed()->snapshot().time);
  auto* label = window_->findChild<QLabel*>("timelineLabel");
  QVERIFY2(label->text().startsWith(QStringLiteral("t = ") + liveTime + QStringLiteral(" /")), qPrintable(label->text()));
  auto* bar = window_->findChild<FitLabel*>("timeLabel");
  QVERIFY2(bar->fullText().startsWith(QStringLiteral("t = ") + liveTime + QStringLiteral(" /")), qPrintable(bar->fullText()));
}

MPC_UI_TEST_MAIN(ReplayTest)
#include "test_replay.moc"

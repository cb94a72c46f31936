// The simulation worker's three parts without its thread (ui/sim/pacer.hpp, worker_run.hpp): the
// pace at each speed with a clock passed in, what each command does to the run, and what the GUI
// is shown. No sleeping, no waiting: each case is decided by its inputs alone.
#include <chrono>
#include <limits>
#include <memory>

#include <QCoreApplication>
#include <QtTest/QtTest>

#include "ui/sim/pacer.hpp"
#include "ui/sim/worker_run.hpp"

using mpcui::Pacer;
using mpcui::PublishedRun;
using mpcui::SimSpeed;
using mpcui::SimulationWorker;
using mpcui::WorkerRun;
using Commands = SimulationWorker::Commands;
using std::chrono::milliseconds;

class WorkerPartsTest : public QObject {
  Q_OBJECT

 private slots:
  void periodsAreDueAtTheChosenSpeed();
  void aLatePeriodReanchorsInsteadOfBursting();
  void realTimeFactorIsMeasuredOverAboutASecond();
  void startPauseAndToggleSetTheRunState();
  void queuedStepsAreCappedAndFlownWhilePaused();
  void resetReplaceAndRestartStartANewRun();
  void startingAFinishedRunStartsItOver();
  void aRefusedEditPausesWithTheReason();
  void publishingFollowsTheRunAndStartsOverWithANewOne();
};

namespace {

const Pacer::Clock::time_point kT0{milliseconds(1000000)};

// Within a microsecond: simulated times are doubles (0.3 - 0.2 is not 0.1), the clock counts
// nanoseconds.
bool near(Pacer::Clock::time_point a, Pacer::Clock::time_point b) {
  return std::chrono::abs(a - b) < std::chrono::microseconds(1);
}

mpc::Scenario shortScenario(double duration = 0.5) {
  mpc::Scenario s = mpc::paperScenario();
  s.duration = duration;
  return s;
}

WorkerRun runOf(const mpc::Scenario& scenario) {
  WorkerRun run;
  run.sim = std::make_unique<mpc::Simulation>(scenario);
  return run;
}

}  // namespace

void WorkerPartsTest::periodsAreDueAtTheChosenSpeed() {
  Pacer pacer;
  pacer.reanchor(2.0, kT0);
  // Real time: the period from t = 2.1 is due 100 ms after the anchor; at 5x, 20 ms after.
  QVERIFY(near(pacer.due(2.1, 1.0), kT0 + milliseconds(100)));
  QVERIFY(near(pacer.due(2.1, 5.0), kT0 + milliseconds(20)));
  QVERIFY(!pacer.stepDue(2.1, 1.0, kT0 + milliseconds(99)));
  QVERIFY(!pacer.stepDue(2.1, 5.0, kT0 + milliseconds(19)));
  QVERIFY(pacer.stepDue(2.1, 1.0, kT0 + milliseconds(100)));
  // As fast as possible: always due.
  QVERIFY(pacer.stepDue(50.0, mpcui::speedFactor(SimSpeed::AsFastAsPossible), kT0));
  QCOMPARE(mpcui::speedFactor(SimSpeed::Double), 2.0);
}

void WorkerPartsTest::aLatePeriodReanchorsInsteadOfBursting() {
  Pacer pacer;
  pacer.reanchor(0.0, kT0);
  // 200 ms late: flown, and the pace keeps its anchor (the next one is due at 200 ms).
  QVERIFY(pacer.stepDue(0.1, 1.0, kT0 + milliseconds(300)));
  QVERIFY(near(pacer.due(0.2, 1.0), kT0 + milliseconds(200)));
  // Over 250 ms late (a slow solve): flown, and the pace counts again from now, so the periods
  // after it are not all due at once.
  const auto late = kT0 + milliseconds(800);
  QVERIFY(pacer.stepDue(0.2, 1.0, late));
  QVERIFY(near(pacer.due(0.3, 1.0), late + milliseconds(100)));
  QVERIFY(!pacer.stepDue(0.3, 1.0, late + milliseconds(50)));
}

void WorkerPartsTest::realTimeFactorIsMeasuredOverAboutASecond() {
  Pacer pacer;
  pacer.reanchor(0.0, kT0);
  QCOMPARE(pacer.realTimeFactor(), 0.0);
  pacer.stepped(1.5, kT0 + milliseconds(900));  // under a second: not measured yet
  QCOMPARE(pacer.realTimeFactor(), 0.0);
  pacer.stepped(2.0, kT0 + milliseconds(1000));
  QCOMPARE(pacer.realTimeFactor(), 2.0);
  pacer.stepped(2.5, kT0 + milliseconds(2000));  // the next window: 0.5 s in 1 s
  QCOMPARE(pacer.realTimeFactor(), 0.5);
}

void WorkerPartsTest::startPauseAndToggleSetTheRunState() {
  WorkerRun run = runOf(shortScenario());
  Commands start;
  start.run = true;
  QVERIFY(mpcui::handleCommands(start, &run));  // a start counts the pace from now
  QVERIFY(run.running);
  Commands toggle;
  toggle.toggle = true;
  QVERIFY(mpcui::handleCommands(toggle, &run));
  QVERIFY(!run.running);
  QVERIFY(mpcui::handleCommands(toggle, &run));
  QVERIFY(run.running);
  Commands speed;
  speed.speed = SimSpeed::Five;
  QVERIFY(mpcui::handleCommands(speed, &run));
  QCOMPARE(run.speed, SimSpeed::Five);
  QVERIFY(run.running);
  // An edit that applies live neither pauses nor re-anchors.
  Commands edit;
  edit.scenario = shortScenario();
  edit.scenario->positionMpc.k1 = 4.0;
  QVERIFY(!mpcui::handleCommands(edit, &run));
  QVERIFY(run.running);
  QCOMPARE(run.sim->scenario().positionMpc.k1, 4.0);
  QCOMPARE(run.runId, std::uint64_t{1});
}

void WorkerPartsTest::queuedStepsAreCappedAndFlownWhilePaused() {
  WorkerRun run = runOf(shortScenario());
  Pacer pacer;
  pacer.reanchor(0.0, kT0);
  Commands steps;
  steps.steps = 3;
  mpcui::handleCommands(steps, &run);
  QCOMPARE(run.stepsToDo, 3);
  steps.steps = SimulationWorker::kMaxQueuedSteps;
  mpcui::handleCommands(steps, &run);
  QCOMPARE(run.stepsToDo, SimulationWorker::kMaxQueuedSteps);
  // A queued step is flown at once, paced or not; a paused run without steps flies nothing.
  QVERIFY(mpcui::takeStep(&run, &pacer, kT0));
  QCOMPARE(run.stepsToDo, SimulationWorker::kMaxQueuedSteps - 1);
  Commands pause;
  pause.run = false;
  mpcui::handleCommands(pause, &run);
  QCOMPARE(run.stepsToDo, 0);
  QVERIFY(!mpcui::takeStep(&run, &pacer, kT0 + milliseconds(5000)));
  // Running at real time: due by the clock.
  Commands start;
  start.run = true;
  mpcui::handleCommands(start, &run);
  pacer.reanchor(run.sim->time(), kT0);
  QVERIFY(mpcui::takeStep(&run, &pacer, kT0));
  run.sim->step();
  QVERIFY(!mpcui::takeStep(&run, &pacer, kT0 + milliseconds(50)));
  QVERIFY(mpcui::takeStep(&run, &pacer, kT0 + milliseconds(100)));
}

void WorkerPartsTest::resetReplaceAndRestartStartANewRun() {
  WorkerRun run = runOf(shortScenario());
  for (int i = 0; i < 3; ++i) run.sim->step();
  Commands reset;
  reset.reset = true;
  reset.steps = 2;
  QVERIFY(mpcui::handleCommands(reset, &run));
  QCOMPARE(run.runId, std::uint64_t{2});
  QCOMPARE(run.sim->time(), 0.0);
  QCOMPARE(run.stepsToDo, 0);  // steps queued for the old run are dropped
  // A restart setting (the sample time) restarts the run through applyScenario.
  run.sim->step();
  Commands restart;
  restart.scenario = shortScenario();
  restart.scenario->sampleTime = 0.05;
  QVERIFY(mpcui::handleCommands(restart, &run));
  QCOMPARE(run.runId, std::uint64_t{3});
  QCOMPARE(run.sim->time(), 0.0);
  QCOMPARE(run.sim->scenario().sampleTime, 0.05);
  // A replacement is a new simulation, paused, its errors forgotten.
  run.running = true;
  run.error = "old";
  Commands replace;
  replace.replace = shortScenario(2.0);
  QVERIFY(mpcui::handleCommands(replace, &run));
  QCOMPARE(run.runId, std::uint64_t{4});
  QVERIFY(!run.running);
  QVERIFY(run.error.empty());
  QCOMPARE(run.sim->scenario().duration, 2.0);
}

void WorkerPartsTest::startingAFinishedRunStartsItOver() {
  WorkerRun run = runOf(shortScenario(0.3));
  run.sim->runToEnd();
  QVERIFY(!run.canStep());
  Commands start;
  start.run = true;
  mpcui::handleCommands(start, &run);
  QVERIFY(run.running);
  QCOMPARE(run.runId, std::uint64_t{2});
  QCOMPARE(run.sim->time(), 0.0);
  QVERIFY(run.canStep());
}

void WorkerPartsTest::aRefusedEditPausesWithTheReason() {
  WorkerRun run = runOf(shortScenario());
  Commands edit;
  edit.scenario = shortScenario();
  edit.scenario->positionMpc.alpha = 1.0;  // the document would have refused it
  mpcui::handleCommands(edit, &run);
  QCOMPARE(QString::fromStdString(run.error), QStringLiteral("applying an edit: position_mpc.alpha: must be in [0, 1) (got 1)"));
  QVERIFY(!run.canStep());
  Commands reset;
  reset.reset = true;
  mpcui::handleCommands(reset, &run);
  QVERIFY(run.error.empty());
  QVERIFY(run.canStep());
}

void WorkerPartsTest::publishingFollowsTheRunAndStartsOverWithANewOne() {
  mpc::Scenario s = shortScenario(1.0);
  s.avoidance = mpc::AvoidanceMode::None;
  s.obstacles[0].center = s.reference.waypoints[0];  // on the start: every sample collides
  s.obstacles[0].radius = 0.5;
  WorkerRun run = runOf(s);
  PublishedRun published;
  mpcui::publishRun(run, 0.0, false, &published);
  QCOMPARE(published.snapshot.runId, run.runId);
  QVERIFY(!published.snapshot.haveRecord);
  QCOMPARE(published.snapshot.recordCount, 0);
  const std::uint64_t v0 = published.snapshot.version;
  for (int i = 0; i < 3; ++i) {
    run.sim->step();
    mpcui::publishRun(run, 1.5, true, &published);
  }
  QCOMPARE(published.snapshot.version, v0 + 3);
  QCOMPARE(published.records.size(), size_t{3});
  QCOMPARE(published.plans.size(), size_t{3});
  QCOMPARE(published.snapshot.recordCount, 3);
  QCOMPARE(published.snapshot.time, run.sim->time());
  QVERIFY(published.snapshot.haveRecord);
  QCOMPARE(published.snapshot.last.t, run.sim->records().back().t);
  QVERIFY(published.snapshot.collision);
  QVERIFY(published.snapshot.minClearance < 0.0);
  QCOMPARE(published.snapshot.realTimeFactor, 1.5);
  // Published without a new record (a command applied): nothing is appended twice.
  mpcui::publishRun(run, 1.5, false, &published);
  QCOMPARE(published.records.size(), size_t{3});
  // A new run: records, plans and the collision flag start over.
  Commands reset;
  reset.reset = true;
  mpcui::handleCommands(reset, &run);
  mpcui::publishRun(run, 0.0, false, &published);
  QCOMPARE(published.snapshot.runId, run.runId);
  QVERIFY(published.records.empty());
  QVERIFY(published.plans.empty());
  QVERIFY(!published.snapshot.collision);
  QVERIFY(!published.snapshot.haveRecord);
  QCOMPARE(published.snapshot.minClearance, std::numeric_limits<double>::infinity());
}

QTEST_GUILESS_MAIN(WorkerPartsTest)
#include "test_worker_parts.moc"

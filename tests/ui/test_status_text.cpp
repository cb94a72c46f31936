// The status bar's badges and the HUD's text from snapshots alone (no window, no GL): what the
// operator reads for each state of a run.
#include <limits>

#include <QCoreApplication>
#include <QtTest/QtTest>

#include "ui/status/status_text.hpp"

using mpcui::SimSnapshot;
using mpcui::StatusText;

class StatusTextTest : public QObject {
  Q_OBJECT

 private slots:
  void beforeTheFirstSampleEverythingIsADash();
  void healthySampleIsPlain();
  void fallbackRelaxedContractionAndCollisionAreFlagged();
  void liveHudSaysStateSpeedAndDetection();
  void replayHudSaysErrorAndClearance();
};

namespace {
SimSnapshot withSample() {
  SimSnapshot s;
  s.time = 2.5;
  s.scenario = mpc::paperScenario();
  s.scenario.duration = 20.0;
  s.haveRecord = true;
  s.last.t = 2.5;
  s.last.positionStatus = mpc::SolveStatus::Converged;
  s.last.attitudeStatus = mpc::SolveStatus::ClosedForm;
  s.last.positionSolveMs = 3.24;
  s.last.attitudeSolveMs = 0.5;
  s.last.minClearance = 1.2345;
  return s;
}
}  // namespace

void StatusTextTest::beforeTheFirstSampleEverythingIsADash() {
  SimSnapshot s;
  s.scenario.duration = 12.0;
  const mpcui::StatusBadges b = StatusText::badges(s);
  QCOMPARE(b.time.text, QStringLiteral("t = 0.00 / 12.00 s"));
  QCOMPARE(b.position.text, QString::fromUtf8("position: \xE2\x80\x94"));
  QCOMPARE(b.clearance.text, QString::fromUtf8("clearance: \xE2\x80\x94"));
  QVERIFY(b.position.background.isEmpty() && b.clearance.background.isEmpty());
}

void StatusTextTest::healthySampleIsPlain() {
  const mpcui::StatusBadges b = StatusText::badges(withSample());
  QCOMPARE(b.time.text, QStringLiteral("t = 2.50 / 20.00 s"));
  QCOMPARE(b.position.text, QStringLiteral("position: %1 3.2 ms").arg(QLatin1String(mpc::toString(mpc::SolveStatus::Converged))));
  QCOMPARE(b.contraction.text, QStringLiteral("contraction held"));
  QCOMPARE(b.clearance.text, QStringLiteral("clearance 1.234 m"));
  for (const mpcui::Badge* badge : {&b.time, &b.position, &b.attitude, &b.contraction, &b.clearance})
    QVERIFY2(badge->background.isEmpty(), qPrintable(badge->text));
}

void StatusTextTest::fallbackRelaxedContractionAndCollisionAreFlagged() {
  SimSnapshot s = withSample();
  s.last.positionStatus = mpc::SolveStatus::Fallback;
  s.last.attitudeContractionOk = false;
  s.last.minClearance = -0.05;
  s.collision = true;
  s.minClearance = -0.125;
  const mpcui::StatusBadges b = StatusText::badges(s);
  QCOMPARE(b.position.background, QLatin1String(StatusText::kWarning));
  QVERIFY(b.attitude.background.isEmpty());  // its own solve was fine
  QCOMPARE(b.contraction.text, QStringLiteral("contraction relaxed (attitude)"));
  QCOMPARE(b.contraction.background, QLatin1String(StatusText::kWarning));
  QVERIFY2(b.clearance.text.startsWith(QLatin1String("COLLISION (min -0.125 m)")), qPrintable(b.clearance.text));
  QCOMPARE(b.clearance.background, QLatin1String(StatusText::kCollision));
  s.last.positionContractionOk = false;
  QCOMPARE(StatusText::badges(s).contraction.text, QStringLiteral("contraction relaxed (position, attitude)"));
}

void StatusTextTest::liveHudSaysStateSpeedAndDetection() {
  SimSnapshot s = withSample();
  s.running = true;
  s.scenario.obstacles = {mpc::Obstacle::sphere(mpc::Vec3(1, 0, 2), 0.5), mpc::Obstacle::sphere(mpc::Vec3(3, 0, 2), 0.5)};
  s.scenario.detectionRange = 3.0;
  s.detected = {true, false};
  const QString hud = StatusText::liveHud(s, mpcui::SimSpeed::Five);
  QVERIFY2(hud.contains(QString::fromUtf8("running, 5\xC3\x97")), qPrintable(hud));
  QVERIFY2(hud.contains(QLatin1String("obstacles detected: 1/2 (range 3 m)")), qPrintable(hud));
  QVERIFY(!hud.contains(QLatin1String("COLLISION")));
  s.running = false;
  s.finished = true;
  s.collision = true;
  s.scenario.detectionRange = std::numeric_limits<double>::infinity();
  const QString done = StatusText::liveHud(s, mpcui::SimSpeed::Five);
  QVERIFY2(done.contains(QLatin1String("finished")) && done.contains(QLatin1String("2 obstacle(s), all known")) &&
               done.contains(QLatin1String("COLLISION")),
           qPrintable(done));
  s.error = "solver threw";
  QVERIFY(StatusText::liveHud(s, mpcui::SimSpeed::RealTime).contains(QLatin1String("stopped on an error")));
}

void StatusTextTest::replayHudSaysErrorAndClearance() {
  mpc::SampleRecord r = withSample().last;
  r.state.position = mpc::Vec3(3, 4, 0);
  r.referencePosition = mpc::Vec3::Zero();
  r.minClearance = std::numeric_limits<double>::infinity();
  const QString hud = StatusText::replayHud(r);
  QVERIFY2(hud.startsWith(QLatin1String("replay t = 2.50 s")), qPrintable(hud));
  QVERIFY2(hud.contains(QLatin1String("position error 5.000 m")), qPrintable(hud));
  QVERIFY2(hud.contains(QString::fromUtf8("clearance \xE2\x88\x9E")), qPrintable(hud));
}

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  StatusTextTest tc;
  return QTest::qExec(&tc, argc, argv);
}

#include "test_status_text.moc"

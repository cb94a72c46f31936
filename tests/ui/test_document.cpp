// ScenarioDocument without a window (offscreen platform, no GL): every edit is validated, one
// undo step, announced, and undone exactly; refused edits change nothing and say why.
#include <QApplication>
#include <QSignalSpy>
#include <QUndoStack>
#include <QtTest/QtTest>

#include "core/scenario.hpp"
#include "ui/model/scenario_document.hpp"

using mpcui::ScenarioDocument;

class DocumentTest : public QObject {
  Q_OBJECT

 private slots:
  void editIsOneUndoStepAndUndoRestoresIt();
  void refusedEditChangesNothingAndNamesTheField();
  void gestureMergesIntoOneStepNamedAfterItsFirstEdit();
  void pathKeepsTwoWaypoints();
  void replaceClearsHistorySelectionAndModified();
  void saveMarksCleanAndAnEditAfterItModifies();
};

namespace {
mpc::Scenario twoObstacles() {
  mpc::Scenario s = mpc::paperScenario();
  s.obstacles = {mpc::Obstacle::sphere(mpc::Vec3(1, 0, 2), 0.5), mpc::Obstacle::cylinder(mpc::Vec3(3, 1, 0), 0.4)};
  return s;
}
}  // namespace

void DocumentTest::editIsOneUndoStepAndUndoRestoresIt() {
  ScenarioDocument doc;
  doc.replace(twoObstacles(), QString());
  QSignalSpy obstacles(&doc, &ScenarioDocument::obstaclesChanged);
  const mpc::Scenario before = doc.scenario();
  doc.moveObstacle(0, mpc::Vec3(1.5, -0.5, 2));
  QCOMPARE(doc.scenario().obstacles[0].center, mpc::Vec3(1.5, -0.5, 2));
  QCOMPARE(obstacles.count(), 1);
  QVERIFY(doc.isModified());
  QCOMPARE(doc.undoStack()->count(), 1);
  QCOMPARE(doc.undoStack()->undoText(), QStringLiteral("Move sphere #1"));

  doc.undoStack()->undo();
  QCOMPARE(doc.scenario().obstacles[0].center, before.obstacles[0].center);
  QCOMPARE(obstacles.count(), 2);  // undo announces itself through the same signal
  QVERIFY(!doc.isModified());      // back at the clean state
  doc.undoStack()->redo();
  QCOMPARE(doc.scenario().obstacles[0].center, mpc::Vec3(1.5, -0.5, 2));
  QVERIFY(doc.isModified());
}

void DocumentTest::refusedEditChangesNothingAndNamesTheField() {
  ScenarioDocument doc;
  doc.replace(twoObstacles(), QString());
  QSignalSpy refused(&doc, &ScenarioDocument::editRefused);
  QSignalSpy obstacles(&doc, &ScenarioDocument::obstaclesChanged);
  mpc::Obstacle bad = doc.scenario().obstacles[1];
  bad.radius = -0.5;
  doc.setObstacle(1, bad, QStringLiteral("radius"));
  QCOMPARE(doc.scenario().obstacles[1].radius, 0.4);
  QCOMPARE(obstacles.count(), 0);
  QCOMPARE(doc.undoStack()->count(), 0);
  QVERIFY(!doc.isModified());
  QCOMPARE(refused.count(), 1);
  const QString message = refused.front().front().toString();
  QVERIFY2(message.contains(QLatin1String("obstacles[1].radius")), qPrintable(message));
}

void DocumentTest::gestureMergesIntoOneStepNamedAfterItsFirstEdit() {
  ScenarioDocument doc;
  doc.replace(twoObstacles(), QString());
  doc.beginGesture();
  for (int i = 1; i <= 5; ++i) doc.moveObstacle(1, mpc::Vec3(3 + 0.1 * i, 1, 0));
  doc.endGesture();
  QCOMPARE(doc.undoStack()->count(), 1);
  QCOMPARE(doc.undoStack()->undoText(), QStringLiteral("Move cylinder #2"));
  doc.undoStack()->undo();
  QCOMPARE(doc.scenario().obstacles[1].center, mpc::Vec3(3, 1, 0));
}

void DocumentTest::pathKeepsTwoWaypoints() {
  ScenarioDocument doc;
  mpc::Scenario s = twoObstacles();
  s.reference.waypoints = {mpc::Vec3(0, 0, 2), mpc::Vec3(4, 0, 2)};
  doc.replace(s, QString());
  QVERIFY(!doc.removeWaypoint(0));
  QCOMPARE(doc.scenario().reference.waypoints.size(), size_t(2));
  QCOMPARE(doc.undoStack()->count(), 0);
  QCOMPARE(doc.addWaypoint(mpc::Vec3(4, 0.005, 2)), -1);  // a zero-length segment has no direction
  QCOMPARE(doc.addWaypoint(mpc::Vec3(6, 2, 2)), 2);
  QVERIFY(doc.removeWaypoint(0));
  QCOMPARE(doc.scenario().reference.waypoints.front(), mpc::Vec3(4, 0, 2));
}

void DocumentTest::replaceClearsHistorySelectionAndModified() {
  ScenarioDocument doc;
  doc.replace(twoObstacles(), QString());
  doc.selectObstacle(1);
  doc.moveObstacle(1, mpc::Vec3(2, 2, 0));
  QVERIFY(doc.isModified());
  QSignalSpy replaced(&doc, &ScenarioDocument::scenarioReplaced);
  doc.replace(mpc::Scenario(), QStringLiteral("/tmp/x.json"));
  QCOMPARE(replaced.count(), 1);
  QCOMPARE(doc.undoStack()->count(), 0);
  QCOMPARE(doc.selectedObstacle(), -1);
  QVERIFY(!doc.isModified());
  QCOMPARE(doc.filePath(), QStringLiteral("/tmp/x.json"));
  QVERIFY(doc.scenario().obstacles.empty());
}

void DocumentTest::saveMarksCleanAndAnEditAfterItModifies() {
  ScenarioDocument doc;
  doc.replace(twoObstacles(), QString());
  doc.moveObstacle(0, mpc::Vec3(0, 0, 2));
  doc.setModified(false);  // what a save does
  QVERIFY(!doc.isModified());
  doc.undoStack()->undo();  // away from the saved state
  QVERIFY(doc.isModified());
  doc.undoStack()->redo();  // back to it
  QVERIFY(!doc.isModified());
}

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  DocumentTest tc;
  return QTest::qExec(&tc, argc, argv);
}

#include "test_document.moc"

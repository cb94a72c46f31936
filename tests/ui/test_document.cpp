// ScenarioDocument without a window (offscreen platform, no GL): every edit is validated, one
// undo step, announced, and undone exactly; refused edits change nothing and say why.
#include <QApplication>
#include <QSignalSpy>
#include <QUndoStack>
#include <QtTest/QtTest>

#include <cmath>
#include <vector>

#include "core/io/scenario.hpp"
#include "core/io/settings.hpp"
#include "ui/model/scenario_document.hpp"

using mpcui::ScenarioDocument;

class DocumentTest : public QObject {
  Q_OBJECT

 private slots:
  void editIsOneUndoStepAndUndoRestoresIt();
  void refusedEditChangesNothingAndNamesTheField();
  void gestureMergesIntoOneStepNamedAfterItsFirstEdit();
  void pathKeepsTwoWaypoints();
  void severalRowsAreOneStepAndTheSelectionFollows();
  void replaceClearsHistorySelectionAndModified();
  void saveMarksCleanAndAnEditAfterItModifies();
  void aSettingsChangeSetFollowsItsRecord();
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

// The mission table's Duplicate / Delete of several rows: one step each, the selected item kept
// wherever the edit moved it (or dropped when it was deleted), the path's rules kept.
void DocumentTest::severalRowsAreOneStepAndTheSelectionFollows() {
  ScenarioDocument doc;
  mpc::Scenario s = twoObstacles();
  s.obstacles.push_back(mpc::Obstacle::sphere(mpc::Vec3(5, 5, 2), 0.3));
  s.reference.waypoints = {mpc::Vec3(0, 0, 2), mpc::Vec3(4, 0, 2), mpc::Vec3(4, 4, 2)};
  s.reference.segmentSpeeds = {0.5, 1.0};
  doc.replace(s, QString());
  doc.selectObstacle(2);
  QVERIFY(doc.removeObstacles({0, 1, 1}));  // repeats are one
  QCOMPARE(doc.scenario().obstacles.size(), size_t(1));
  QCOMPARE(doc.selectedObstacle(), 0);  // the same sphere, now first
  doc.undoStack()->undo();
  QCOMPARE(doc.scenario().obstacles.size(), size_t(3));
  QCOMPARE(doc.selectedObstacle(), 2);
  QVERIFY(doc.removeObstacles({2}));
  QCOMPARE(doc.selectedObstacle(), -1);  // it was deleted
  doc.undoStack()->undo();

  // Duplicating the middle and the last waypoint: halfway along the next segment (its speed on
  // both halves), three quarters along the last one; the selected waypoint follows its row.
  doc.selectWaypoint(2);
  QCOMPARE(doc.duplicateWaypoints({2, 1}), (std::vector<int>{2, 3}));
  const auto& w = doc.scenario().reference.waypoints;
  QCOMPARE(w.size(), size_t(5));
  QCOMPARE(w[2], mpc::Vec3(4, 2, 2));
  QCOMPARE(w[3], mpc::Vec3(4, 3, 2));
  QCOMPARE(doc.selectedWaypoint(), 4);
  QCOMPARE(doc.scenario().reference.segmentSpeed(1), 1.0);
  QCOMPARE(doc.scenario().reference.segmentSpeed(2), 1.0);
  QCOMPARE(doc.undoStack()->undoText(), QStringLiteral("Duplicate 2 waypoints"));
  QVERIFY(doc.removeWaypoints({2, 3}));
  QCOMPARE(doc.scenario().reference.waypoints, s.reference.waypoints);
  QCOMPARE(doc.scenario().reference.segmentSpeeds, s.reference.segmentSpeeds);
  // A path keeps two waypoints; a segment speed must be > 0 (refused by the file's rule, by name).
  QVERIFY(!doc.removeWaypoints({0, 1}));
  QSignalSpy refused(&doc, &ScenarioDocument::editRefused);
  QVERIFY(!doc.setSegmentSpeed(0, 0.0));
  QCOMPARE(refused.count(), 1);
  QVERIFY2(refused.at(0).at(0).toString().contains(QLatin1String("segment_speeds")), qPrintable(refused.at(0).at(0).toString()));
  const int steps = doc.undoStack()->count();
  QVERIFY(doc.setSegmentSpeed(1, 2.0));
  QCOMPARE(doc.undoStack()->count(), steps + 1);
  QCOMPARE(doc.scenario().reference.segmentSpeed(1), 2.0);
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

// Every setting of the table, edited alone: Structure exactly when its record restarts the run
// (the simulation's own rule), and the part of the scenario its path lies in.
using mpcui::ChangeSet;

void DocumentTest::aSettingsChangeSetFollowsItsRecord() {
  const mpc::Scenario base = twoObstacles();
  int restarts = 0, checked = 0;
  for (const mpc::SettingRef& ref : mpc::concreteSettings(base)) {
    const mpc::Setting& s = *ref.setting;
    // A legal value other than the current one: the other end of the display range, or a choice's next name.
    const double now = mpc::settingValue(base, ref);
    double next = s.kind == mpc::SettingKind::Choice ? std::fmod(now + 1, static_cast<double>(s.choices.size()))
                                                     : (now == s.displayMax ? s.displayMin : s.displayMax);
    if (s.path == "duration") next = 30;
    ScenarioDocument doc;
    doc.replace(base, QString());
    std::vector<ChangeSet> changes;
    QObject::connect(&doc, &ScenarioDocument::changed, [&changes](const ChangeSet& c) { changes.push_back(c); });
    const std::string path = mpc::settingPath(ref);
    if (!doc.setSettings({{path, next}}, QString::fromStdString(s.label))) continue;  // refused by a rule elsewhere
    QCOMPARE(changes.size(), std::size_t{1});
    const ChangeSet c = changes.front();
    const bool restart = s.apply == mpc::SettingApply::Restart;
    QVERIFY2(((c.kinds & ChangeSet::Structure) != 0) == restart, path.c_str());
    QCOMPARE(mpc::needsRestart(base, doc.scenario()), restart);
    const bool obstacle = s.list == mpc::SettingList::Obstacles, reference = s.path.rfind("reference.", 0) == 0;
    QVERIFY2(((c.kinds & ChangeSet::Obstacles) != 0) == obstacle, path.c_str());
    QVERIFY2(((c.kinds & ChangeSet::Reference) != 0) == reference, path.c_str());
    restarts += restart;
    ++checked;
  }
  QVERIFY(checked > 80);
  QVERIFY(restarts > 10);
}

#include "test_document.moc"

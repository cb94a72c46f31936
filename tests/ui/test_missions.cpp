// Missions in the planner: File ▸ Import Mission… opens a QGroundControl plan as the document
// (its name, notes, geo origin and the inclusion fence shown), the status bar gives the pointer's
// latitude / longitude / altitude on the edit plane, the geo origin is editable with undo, and
// File ▸ Export Flown Path as Mission… writes a plan that imports again.
#include <QComboBox>
#include <QFile>
#include <QLabel>
#include <QStatusBar>
#include <QTemporaryDir>

#include <QAction>
#include <QUndoStack>

#include "core/io/mission.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/model/document_files.hpp"
#include "ui/mission/mission_controls.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/status/fit_label.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class MissionsTest : public QObject {
  Q_OBJECT

 private slots:
  void importShowsTheMissionAndThePointerOnTheGlobe();
  void openingAMissionShowsItsWaypointsNameAndSkippedItems();
  void refusedImportKeepsTheScenario();
  void geoOriginIsEditableAndUndoable();
  void flownPathExportsAsAPlan();
  void importObstaclesAddsAMapsBuildingsAsOneUndoStep();
};

namespace {
QString fixture(const char* name) { return QStringLiteral(MPC_SOURCE_DIR "/tests/core/fixtures/missions/") + name; }
}  // namespace

void MissionsTest::importShowsTheMissionAndThePointerOnTheGlobe() {
  auto w = test::openWindow(test::paperScenario());
  MissionControls* m = w->missionControls();
  QVERIFY(m);
  QVERIFY(m->originLabel()->fullText().contains("none"));
  QVERIFY(m->importFile(fixture("inclusion-polygon.plan")));
  const mpc::Scenario& s = w->document()->scenario();
  QVERIFY(s.geoOrigin.has_value());
  QCOMPARE(s.boundaries.size(), size_t(1));
  QCOMPARE(s.avoidance, mpc::AvoidanceMode::Constraints);
  QVERIFY(w->document()->filePath().isEmpty());  // Save must not write JSON over the .plan
  QVERIFY(w->windowTitle().contains("inclusion-polygon.plan"));
  // Its last waypoint lies beyond its own fence: the status bar says so as soon as it is set, before the
  // mission's name (at 1400 px, beside the import's message, there is room for one of them).
  auto* warning = w->statusBar()->findChild<FitLabel*>("setupWarningsLabel");
  QTRY_VERIFY2(warning->isVisible() && warning->text().startsWith(QStringLiteral("\u26A0 reference.waypoints")),
               qPrintable(warning->text()));
  QVERIFY2(warning->toolTip().contains("reference.waypoints[3]: 18.9 m outside boundaries[0]"), qPrintable(warning->toolTip()));
  w->statusBar()->clearMessage();  // as when the import's message times out
  QTRY_VERIFY2(m->missionLabel()->isVisible() && m->missionLabel()->fullText().contains("inclusion-polygon.plan"),
           qPrintable(m->missionLabel()->fullText()));
  QVERIFY(warning->isVisible());
  // The import warns of its waypoint outside its own fence (the fence is enforced in constraint mode).
  QVERIFY2(m->missionLabel()->toolTip().contains("outside the inclusion fence"), qPrintable(m->missionLabel()->toolTip()));
  QVERIFY(m->originLabel()->fullText().contains("47.397742"));

  // The view fits the mission; the pointer over the view's centre reads as a place near home.
  w->sceneView()->viewTop();
  test::settle(*w, 200);
  SceneView* view = w->sceneView();
  const QPointF centre(view->width() / 2.0, view->height() / 2.0);
  test::moveTo(view, centre);
  test::moveTo(view, centre + QPointF(3, 3));
  const QString text = m->pointerLabel()->fullText();
  QVERIFY2(text.startsWith("47.39"), qPrintable(text));
  QVERIFY2(text.contains(", 8.54"), qPrintable(text));
  const auto p = view->pickOnHorizontalPlane(centre + QPointF(3, 3), view->editPlaneZ());
  QVERIFY(p.has_value());
  const mpc::GeoPoint g = mpc::LocalFrame(*s.geoOrigin).toGeo(*p);
  QVERIFY2(text.contains(QString::number(g.latitude, 'f', 6)), qPrintable(text));
  QVERIFY2(text.contains(QStringLiteral(", %1 m").arg(g.altitude, 0, 'f', 2)), qPrintable(text));
  test::saveShot(w->grab().toImage(), "mission-imported");
}

void MissionsTest::openingAMissionShowsItsWaypointsNameAndSkippedItems() {
  // File > Open and the command line (DocumentFiles::openFile / openAtStart) take a mission through
  // the same import as File > Import Mission: the document holds what the core's importer made of it.
  auto w = test::openWindow(test::paperScenario());
  const QString path = fixture("current-form.plan");
  const mpc::MissionImport core = mpc::importMissionFile(path.toStdString());
  QVERIFY2(core.ok, core.error.c_str());
  QVERIFY(w->files()->openFile(path));
  const mpc::Scenario& s = w->document()->scenario();
  QCOMPARE(s.reference.waypoints.size(), core.scenario.reference.waypoints.size());
  for (size_t i = 0; i < s.reference.waypoints.size(); ++i)
    QVERIFY2((s.reference.waypoints[i] - core.scenario.reference.waypoints[i]).norm() < 1e-9, qPrintable(QString::number(i)));
  QCOMPARE(s.reference.holdTimes, core.scenario.reference.holdTimes);
  QCOMPARE(s.reference.segmentSpeeds, core.scenario.reference.segmentSpeeds);
  QVERIFY(s.obstacles.empty());  // the paper's two obstacles are gone: a new document
  QVERIFY(w->document()->filePath().isEmpty());
  QVERIFY(w->windowTitle().contains("current-form.plan"));
  FitLabel* label = w->missionControls()->missionLabel();
  QTRY_VERIFY2(label->isVisible() && label->fullText().contains("current-form.plan") && label->fullText().contains("1 note"),
           qPrintable(label->fullText()));
  QVERIFY2(label->toolTip().contains("mission.items[3]: command 201 (DO_SET_ROI) skipped"), qPrintable(label->toolTip()));
  QCOMPARE(w->missionControls()->notes().size(), 1);

  // A scenario opened afterwards is not the mission: its name and notes go.
  w->files()->newScenario();
  QVERIFY(!label->isVisible());
  QVERIFY(w->missionControls()->notes().isEmpty());
}

void MissionsTest::refusedImportKeepsTheScenario() {
  auto w = test::openWindow(test::paperScenario());
  QString said;
  connect(w->missionControls(), &MissionControls::message, this, [&](const QString& t, int) { said = t; });
  QVERIFY(!w->missionControls()->importFile(fixture("bad-terrain-frame.plan")));
  QVERIFY2(said.contains("mission.items[5]: altitude is terrain-relative (frame 10)"), qPrintable(said));
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(2));  // the paper's, untouched
  QVERIFY(!w->document()->scenario().geoOrigin);
}

void MissionsTest::geoOriginIsEditableAndUndoable() {
  auto w = test::openWindow(test::paperScenario());
  w->document()->setGeoOrigin(mpc::GeoPoint{46.5, 6.6, 372});
  QVERIFY(w->missionControls()->originLabel()->fullText().contains("46.500000"));
  QVERIFY(w->document()->isModified());
  w->action("undo")->trigger();
  QVERIFY(!w->document()->scenario().geoOrigin);
  QVERIFY(w->missionControls()->originLabel()->fullText().contains("none"));
}

void MissionsTest::flownPathExportsAsAPlan() {
  auto w = test::openWindow(test::paperScenario());
  QVERIFY(w->missionControls()->importFile(fixture("fence-circle.plan")));
  auto* speed = w->findChild<QComboBox*>("speed");
  speed->setCurrentIndex(speed->findData(static_cast<int>(SimSpeed::AsFastAsPossible)));
  w->action("startPause")->trigger();
  [&] { QTRY_VERIFY_WITH_TIMEOUT(w->worker()->snapshot().finished, 120000); }();
  w->worker()->waitUntilIdle(5000);
  QTemporaryDir dir;
  const QString out = dir.filePath("flown.plan");
  QVERIFY(w->missionControls()->exportTo(out));
  QFile f(out);
  QVERIFY(f.open(QIODevice::ReadOnly));
  const mpc::MissionImport back = mpc::importMissionText(f.readAll().toStdString());
  QVERIFY2(back.ok, back.error.c_str());
  QCOMPARE(back.scenario.obstacles.size(), size_t(1));
  QCOMPARE(back.scenario.obstacles[0].radius, 2.0);
  const mpc::Obstacle& flownAround = w->document()->scenario().obstacles.at(0);
  QVERIFY((back.scenario.obstacles[0].center.head<2>() - flownAround.center.head<2>()).norm() < 1e-3);
  // Every exported waypoint is a flown sample (to the geodesy's round trip).
  const std::vector<mpc::SampleRecord> records = w->worker()->allRecords();
  for (const mpc::MissionTarget& t : back.targets) {
    if (t.where == "mission.items[0]") continue;  // the takeoff's climb from home
    double best = 1e9;
    for (const mpc::SampleRecord& r : records) best = std::min(best, (r.state.position - t.position).norm());
    QVERIFY2(best < 1e-3, t.where.c_str());
  }
  test::saveShot(w->grab().toImage(), "mission-flown");

  // And the planner imports its own export again: the same fence, the decimated path.
  QVERIFY(w->missionControls()->importFile(out));
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(1));
  QCOMPARE(w->document()->scenario().reference.waypoints.size(), back.scenario.reference.waypoints.size());
  QVERIFY(w->missionControls()->missionLabel()->fullText().contains("flown.plan"));
}

// File > Import Obstacles...: a GeoJSON map's buildings and mast join the scenario's obstacles as one
// undo step, placed through its geo origin; a bad map is refused by feature and adds nothing.
void MissionsTest::importObstaclesAddsAMapsBuildingsAsOneUndoStep() {
  const QString maps = QStringLiteral(MPC_SOURCE_DIR "/tests/core/fixtures/maps/");
  const mpc::ScenarioLoadResult street = mpc::loadScenarioFile((maps + "street.json").toStdString());
  QVERIFY2(street.ok, street.error.c_str());
  auto w = test::openWindow(street.scenario);
  QAction* action = w->findChild<QAction*>(QStringLiteral("importObstacles"));
  QVERIFY(action);
  QVERIFY(action->text().contains("Import"));
  MissionControls* m = w->missionControls();
  QString said;
  connect(m, &MissionControls::message, this, [&](const QString& t, int) { said = t; });
  QVERIFY(m->importObstaclesFile(maps + "street.geojson"));
  const mpc::Scenario& s = w->document()->scenario();
  QCOMPARE(s.obstacles.size(), size_t(5));
  QCOMPARE(s.obstacles[0].shape, mpc::ObstacleShape::Prism);
  QCOMPARE(s.obstacles[0].top, 12.0);
  QCOMPARE(s.obstacles[4].shape, mpc::ObstacleShape::Cylinder);
  QVERIFY2(said.contains("Imported 5 obstacles from street.geojson") && said.contains("LineString"), qPrintable(said));
  w->document()->undoStack()->undo();
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(0));
  QString error;
  QVERIFY(!m->importObstaclesFile(maps + "bad-short-ring.geojson", &error));
  QVERIFY2(error.contains("features[3].geometry.coordinates[0]: ring needs at least 4 positions (got 3)"), qPrintable(error));
  QVERIFY2(said.contains("Obstacles not imported"), qPrintable(said));
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(0));
}

MPC_UI_TEST_MAIN(MissionsTest)
#include "test_missions.moc"

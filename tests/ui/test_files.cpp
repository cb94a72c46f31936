// File menu behaviour: bad files are refused with the field named and the scenario kept;
// save/open round-trips; recent files; PNG export.
#include <QFile>
#include <QTemporaryDir>

#include "ui/model/scenario_document.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class FilesTest : public QObject {
  Q_OBJECT

 private slots:
  void badScenarioNamesFieldAndKeepsCurrent();
  void saveOpenRoundTripAndRecentFiles();
  void exportPngAndEmptyCsv();
};

namespace {
QString write(const QTemporaryDir& dir, const QString& name, const QByteArray& text) {
  const QString path = dir.filePath(name);
  QFile f(path);
  f.open(QIODevice::WriteOnly);
  f.write(text);
  return path;
}
}  // namespace

void FilesTest::badScenarioNamesFieldAndKeepsCurrent() {
  auto w = test::openWindow(test::paperScenario());
  QTemporaryDir dir;
  const QString bad = write(dir, "bad.json", R"({
    "format": "mpc-planner-scenario", "version": 1,
    "obstacles": [
      {"shape": "sphere", "center": [1, 1, 1], "radius": 0.5},
      {"shape": "cylinder", "center": [2, 2, 2], "radius": -1}
    ]
  })");
  bool ok = true;
  const QString text = test::captureMessageBox([&] { ok = w->files()->openFile(bad); });
  QVERIFY(!ok);
  QVERIFY2(text.contains("obstacles[1].radius"), qPrintable(text));
  QVERIFY(text.contains("kept"));
  // Nothing changed: document, file path, and the simulation.
  const mpc::Scenario& s = w->document()->scenario();
  QCOMPARE(s.obstacles.size(), size_t(2));
  QCOMPARE(s.obstacles[1].center, mpc::Vec3(6, 6, 2));
  QVERIFY(!w->document()->filePath().endsWith("bad.json"));
  w->worker()->waitUntilIdle(5000);
  QCOMPARE(w->worker()->snapshot().scenario.obstacles.size(), size_t(2));

  // Not JSON at all: still a message naming the file, still nothing changed.
  const QString junk = write(dir, "junk.json", "{ this is not json");
  const QString text2 = test::captureMessageBox([&] { ok = w->files()->openFile(junk); });
  QVERIFY(!ok);
  QVERIFY2(text2.contains("junk.json"), qPrintable(text2));
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(2));

  // A missing file, too.
  const QString text3 = test::captureMessageBox([&] { ok = w->files()->openFile(dir.filePath("missing.json")); });
  QVERIFY(!ok);
  QVERIFY(!text3.isEmpty());
}

void FilesTest::saveOpenRoundTripAndRecentFiles() {
  auto w = test::openWindow(test::paperScenario());
  QTemporaryDir dir;
  w->document()->addObstacle(mpc::Obstacle::sphere(mpc::Vec3(4, 1, 2), 0.75));
  w->document()->addWaypoint(mpc::Vec3(9, 4, 1.5));
  QVERIFY(w->document()->isModified());
  const QString path = dir.filePath("edited.json");
  QVERIFY(w->files()->saveFile(path));
  QVERIFY(!w->document()->isModified());
  QVERIFY(w->windowTitle().contains("edited.json"));

  w->document()->replace(mpc::Scenario{}, QString());
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(0));
  QVERIFY(w->files()->openFile(path));
  const mpc::Scenario& s = w->document()->scenario();
  QCOMPARE(s.obstacles.size(), size_t(3));
  QVERIFY((s.obstacles[2].center - mpc::Vec3(4, 1, 2)).norm() < 1e-12);
  QCOMPARE(s.obstacles[2].radius, 0.75);
  QCOMPARE(s.reference.waypoints.size(), size_t(3));
  QVERIFY((s.reference.waypoints[2] - mpc::Vec3(9, 4, 1.5)).norm() < 1e-12);
  w->worker()->waitUntilIdle(5000);
  QCOMPARE(w->worker()->snapshot().scenario.obstacles.size(), size_t(3));
  QVERIFY(!w->files()->recentFiles().isEmpty());
  QCOMPARE(w->files()->recentFiles().front(), QFileInfo(path).absoluteFilePath());
}

void FilesTest::exportPngAndEmptyCsv() {
  auto w = test::openWindow(test::paperScenario());
  QTemporaryDir dir;
  const QString png = dir.filePath("view.png");
  QVERIFY(w->exports()->exportViewPng(png));
  QImage back(png);
  QVERIFY(!back.isNull());
  const double dpr = w->sceneView()->devicePixelRatioF();
  QCOMPARE(back.width(), static_cast<int>(std::lround(w->sceneView()->width() * dpr)));

  bool ok = true;
  const QString text = test::captureMessageBox([&] { ok = w->exports()->exportRunCsv(dir.filePath("run.csv")); });
  QVERIFY(!ok);
  QVERIFY2(text.contains("no samples"), qPrintable(text));
  QVERIFY(!QFile::exists(dir.filePath("run.csv")));
}

MPC_UI_TEST_MAIN(FilesTest)
#include "test_files.moc"

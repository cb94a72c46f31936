// Nothing the operator made is lost: unsaved edits are autosaved and offered back after a crash,
// a clean exit leaves no copy behind, an unreadable copy is reported and set aside without
// stopping the start-up, and closing, New and Open over unsaved changes ask Save / Discard / Cancel.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QUndoStack>

#include "core/io/scenario_io.hpp"
#include "ui/model/autosave.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class UnsavedWorkTest : public QObject {
  Q_OBJECT

 private slots:
  void editIsAutosaved();
  void crashedSessionIsOfferedBackAndRestored();
  void discardingTheOfferDeletesTheCopy();
  void secondPlannerIsNotOfferedALiveCopy();
  void cleanCloseAndSaveLeaveNoCopy();
  void unreadableCopyIsReportedAndSetAside();
  void closeAsksSaveDiscardCancel();
  void newAndOpenOverUnsavedChangesAsk();
};

namespace {
constexpr int kDelayMs = 50;

std::string json(const mpc::Scenario& s) { return mpc::scenarioToJson(s); }

// Two edits of different kinds, so that a restore that drops one of them shows.
void edit(MainWindow& w) {
  w.document()->addObstacle(mpc::Obstacle::sphere(mpc::Vec3(4, 1, 2), 0.75));
  w.document()->setSettings({{"position_mpc.k1", 4.5}}, QStringLiteral("k1"));
}

mpc::ScenarioLoadResult load(const QString& path) { return mpc::loadScenarioFile(path.toStdString()); }

// A window autosaving into `dir` whose edits (edit()) are on disk; null if they never got there.
std::unique_ptr<MainWindow> editedAndAutosaved(const QString& dir) {
  auto w = test::openWindow(test::paperScenario());
  w->files()->startAutosave(dir, kDelayMs);
  edit(*w);
  if (!QTest::qWaitFor([&] { return QFile::exists(w->files()->autosave()->filePath()); }, 5000)) return nullptr;
  return w;
}

bool save(MainWindow& w, const QString& path) {
  bool ok = false;
  test::captureMessageBox([&] { ok = w.files()->saveFile(path); });
  return ok;
}
}  // namespace

void UnsavedWorkTest::editIsAutosaved() {
  QTemporaryDir dir;
  auto w = test::openWindow(test::paperScenario());
  const QString none = test::captureMessageBox([&] { w->files()->startAutosave(dir.path(), kDelayMs); });
  QVERIFY2(none.isEmpty(), qPrintable(none));  // a fresh folder has nothing to offer
  QVERIFY(w->files()->autosave()->active());
  const QString copy = w->files()->autosave()->filePath();
  QTest::qWait(3 * kDelayMs);
  QVERIFY2(!QFile::exists(copy), "nothing unsaved, nothing to autosave");

  edit(*w);
  QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(copy), 5000);
  const mpc::ScenarioLoadResult r = load(copy);
  QVERIFY2(r.ok, r.error.c_str());
  QCOMPARE(json(r.scenario), json(w->document()->scenario()));
  QCOMPARE(r.scenario.obstacles.size(), size_t(3));
  QCOMPARE(r.scenario.positionMpc.k1, 4.5);

  // A later edit reaches the copy too.
  w->document()->moveObstacle(2, mpc::Vec3(5, 1, 2));
  QTRY_VERIFY_WITH_TIMEOUT(load(copy).ok && load(copy).scenario.obstacles[2].center.x() == 5.0, 5000);
}

void UnsavedWorkTest::crashedSessionIsOfferedBackAndRestored() {
  QTemporaryDir dir;
  QTemporaryDir files;
  const QString path = files.filePath("mission.json");
  mpc::Scenario edited;
  {
    auto w = test::openWindow(test::paperScenario());
    QVERIFY(save(*w, path));
    w->files()->startAutosave(dir.path(), kDelayMs);
    edit(*w);
    edited = w->document()->scenario();
    QTRY_VERIFY_WITH_TIMEOUT(load(w->files()->autosave()->filePath()).ok, 5000);
    // The window goes without a close event: what a crash leaves behind.
  }

  auto w = test::openWindow(test::paperScenario());
  const QString text =
      test::answerMessageBox([&] { w->files()->startAutosave(dir.path(), kDelayMs); }, QStringLiteral("Restore"),
                             QStringLiteral("autosave-restore-offer"));
  QVERIFY2(text.contains("did not exit cleanly"), qPrintable(text));
  QVERIFY2(text.contains("mission.json"), qPrintable(text));  // names what was being edited
  QCOMPARE(json(w->document()->scenario()), json(edited));
  QVERIFY2(w->document()->isModified(), "restored edits are still unsaved");
  QVERIFY(w->isWindowModified());
  QCOMPARE(w->document()->filePath(), path);  // Save goes where the edited scenario came from
  QVERIFY(w->worker()->waitUntilIdle(5000));
  QCOMPARE(w->worker()->snapshot().scenario.obstacles.size(), size_t(3));
  QCOMPARE(w->worker()->snapshot().scenario.positionMpc.k1, 4.5);
  // Still protected: the restored edits stay on disk until saved or discarded.
  QVERIFY(QFile::exists(w->files()->autosave()->filePath()));
  QCOMPARE(load(path).scenario.obstacles.size(), size_t(2));  // the file itself was never touched
}

void UnsavedWorkTest::discardingTheOfferDeletesTheCopy() {
  QTemporaryDir dir;
  QVERIFY(editedAndAutosaved(dir.path()));  // and gone without a close event
  auto w = test::openWindow(test::paperScenario());
  const QString text =
      test::answerMessageBox([&] { w->files()->startAutosave(dir.path(), kDelayMs); }, QStringLiteral("Discard"));
  QVERIFY2(text.contains("did not exit cleanly"), qPrintable(text));
  QCOMPARE(json(w->document()->scenario()), json(test::paperScenario()));
  QVERIFY(!w->document()->isModified());
  QVERIFY(!QFile::exists(w->files()->autosave()->filePath()));
}

void UnsavedWorkTest::secondPlannerIsNotOfferedALiveCopy() {
  QTemporaryDir dir;
  auto first = editedAndAutosaved(dir.path());
  QVERIFY(first);

  auto second = test::openWindow(test::paperScenario());
  const QString text = test::captureMessageBox([&] { second->files()->startAutosave(dir.path(), kDelayMs); });
  QVERIFY2(text.isEmpty(), qPrintable(text));
  QVERIFY(second->files()->autosave()->active());
  QVERIFY(second->files()->autosave()->filePath() != first->files()->autosave()->filePath());
  second->document()->addObstacle(mpc::Obstacle::cylinder(mpc::Vec3(1, 5, 2), 0.3));
  QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(second->files()->autosave()->filePath()), 5000);
  QCOMPARE(load(first->files()->autosave()->filePath()).scenario.obstacles.size(), size_t(3));
  QCOMPARE(load(second->files()->autosave()->filePath()).scenario.obstacles.size(), size_t(3));
  QVERIFY(load(second->files()->autosave()->filePath()).scenario.obstacles[2].shape == mpc::ObstacleShape::Cylinder);
}

void UnsavedWorkTest::cleanCloseAndSaveLeaveNoCopy() {
  QTemporaryDir dir;
  QTemporaryDir files;
  {
    auto w = test::openWindow(test::paperScenario());
    w->files()->startAutosave(dir.path(), kDelayMs);
    const QString copy = w->files()->autosave()->filePath();
    edit(*w);
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(copy), 5000);
    // Saving removes the copy at once: nothing is unsaved any more.
    QVERIFY(save(*w, files.filePath("saved.json")));
    QVERIFY(!QFile::exists(copy));
    // Undo past the saved state makes it unsaved again, and the copy comes back.
    w->document()->undoStack()->undo();
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(copy), 5000);
    // New, discarding the edits: nothing unsaved, no copy.
    test::answerMessageBox([&] { w->action("new")->trigger(); }, QStringLiteral("Discard"));
    QVERIFY(!QFile::exists(copy));
    edit(*w);
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(copy), 5000);

    bool closed = false;
    test::answerMessageBox([&] { closed = w->close(); }, QStringLiteral("Discard"));
    QVERIFY(closed);
    QVERIFY2(!QFile::exists(copy), "a clean exit leaves no copy");
    QVERIFY(QDir(dir.path()).entryList(QStringList{QStringLiteral("*.json")}, QDir::Files).isEmpty());
  }
  auto w = test::openWindow(test::paperScenario());
  const QString text = test::captureMessageBox([&] { w->files()->startAutosave(dir.path(), kDelayMs); });
  QVERIFY2(text.isEmpty(), qPrintable(text));
  QCOMPARE(json(w->document()->scenario()), json(test::paperScenario()));
}

void UnsavedWorkTest::unreadableCopyIsReportedAndSetAside() {
  QTemporaryDir dir;
  {
    QFile f(QDir(dir.path()).filePath("slot-0.json"));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"format\": \"mpc-planner-scenario\", \"version\": 1, \"obstacles\": [{\"shape\": \"sph");  // cut short
  }
  auto w = test::openWindow(test::paperScenario());
  const QString text = test::answerMessageBox([&] { w->files()->startAutosave(dir.path(), kDelayMs); }, QStringLiteral("OK"),
                                               QStringLiteral("autosave-unreadable"));
  QVERIFY2(text.contains("cannot be read"), qPrintable(text));
  QVERIFY2(text.contains("JSON syntax error"), qPrintable(text));  // the loader's own words
  QVERIFY2(text.contains("slot-0.json.unreadable-"), qPrintable(text));  // says where it went
  // The start-up went on with the scenario it was given, and the planner works.
  QCOMPARE(json(w->document()->scenario()), json(test::paperScenario()));
  QVERIFY(!w->document()->isModified());
  const QStringList aside = QDir(dir.path()).entryList(QStringList{QStringLiteral("slot-0.json.unreadable-*")});
  QCOMPARE(aside.size(), 1);
  QVERIFY(QFile(QDir(dir.path()).filePath(aside.front())).size() > 0);  // kept as it was, not deleted
  QVERIFY(w->files()->autosave()->active());
  edit(*w);
  QTRY_VERIFY_WITH_TIMEOUT(load(w->files()->autosave()->filePath()).ok, 5000);
}

void UnsavedWorkTest::closeAsksSaveDiscardCancel() {
  QTemporaryDir files;
  const QString path = files.filePath("mission.json");
  auto w = test::openWindow(test::paperScenario());
  QVERIFY(save(*w, path));
  edit(*w);
  const std::string edited = json(w->document()->scenario());

  // Cancel: the window stays, with the edits, still unsaved.
  bool closed = true;
  const QString text =
      test::answerMessageBox([&] { closed = w->close(); }, QStringLiteral("Cancel"), QStringLiteral("close-unsaved"));
  QVERIFY2(text.contains("mission.json has unsaved changes"), qPrintable(text));
  QVERIFY(!closed);
  QVERIFY(w->isVisible());
  QCOMPARE(json(w->document()->scenario()), edited);
  QVERIFY(w->document()->isModified());
  QCOMPARE(load(path).scenario.obstacles.size(), size_t(2));

  // Save: written to its file, then closed.
  test::answerMessageBox([&] { closed = w->close(); }, QStringLiteral("Save"));
  QVERIFY(closed);
  QVERIFY(!w->isVisible());
  QCOMPARE(json(load(path).scenario), edited);

  // Discard: closed, the file keeps what was saved before.
  auto w2 = test::openWindow(test::paperScenario());
  QVERIFY(w2->files()->openFile(path));
  w2->document()->removeObstacle(0);
  test::answerMessageBox([&] { closed = w2->close(); }, QStringLiteral("Discard"));
  QVERIFY(closed);
  QCOMPARE(json(load(path).scenario), edited);

  // Nothing unsaved: no question at all.
  auto w3 = test::openWindow(test::paperScenario());
  const QString none = test::captureMessageBox([&] { closed = w3->close(); });
  QVERIFY2(none.isEmpty(), qPrintable(none));
  QVERIFY(closed);
}

void UnsavedWorkTest::newAndOpenOverUnsavedChangesAsk() {
  QTemporaryDir files;
  const QString other = files.filePath("other.json");
  auto w = test::openWindow(test::paperScenario());
  w->document()->addObstacle(mpc::Obstacle::cylinder(mpc::Vec3(3, 7, 2), 0.4));
  QVERIFY(save(*w, other));  // also puts it in the recent files
  w->document()->replace(test::paperScenario(), QString(), QStringLiteral("paper scenario"));
  edit(*w);
  const std::string edited = json(w->document()->scenario());

  QString text = test::answerMessageBox([&] { w->action("new")->trigger(); }, QStringLiteral("Cancel"));
  QVERIFY2(text.contains("unsaved changes"), qPrintable(text));
  QCOMPARE(json(w->document()->scenario()), edited);
  text = test::answerMessageBox([&] { w->action("open")->trigger(); }, QStringLiteral("Cancel"));
  QVERIFY2(text.contains("unsaved changes"), qPrintable(text));
  QCOMPARE(json(w->document()->scenario()), edited);

  // Open Recent ▸ other.json, discarding the edits.
  QAction* recent = nullptr;
  for (QAction* a : w->findChildren<QAction*>())
    if (a->toolTip() == QFileInfo(other).absoluteFilePath()) recent = a;
  QVERIFY(recent);
  text = test::answerMessageBox([&] { recent->trigger(); }, QStringLiteral("Cancel"));
  QVERIFY(!text.isEmpty());
  QCOMPARE(json(w->document()->scenario()), edited);
  test::answerMessageBox([&] { recent->trigger(); }, QStringLiteral("Discard"));
  QCOMPARE(w->document()->filePath(), other);
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(3));
  QVERIFY(w->document()->scenario().obstacles[2].shape == mpc::ObstacleShape::Cylinder);

  // New, discarding: the blank scenario.
  w->document()->removeObstacle(0);
  test::answerMessageBox([&] { w->action("new")->trigger(); }, QStringLiteral("Discard"));
  QCOMPARE(w->document()->scenario().obstacles.size(), size_t(0));
  QVERIFY(!w->document()->isModified());
}

MPC_UI_TEST_MAIN(UnsavedWorkTest)
#include "test_unsaved_work.moc"

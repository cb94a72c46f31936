// The file life-cycle against the world outside the planner, without a GL window: a file
// changed on disk is not overwritten silently and is offered for reloading, a broken or missing
// file given at start is reported with the loader's message, an autosave failure is reported
// whole and logged, and a discarded copy that cannot be deleted is not offered again.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QWidget>

#include "core/io/scenario_io.hpp"
#include "ui/model/autosave.hpp"
#include "ui/model/document_files.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class FileLifecycleTest : public QObject {
  Q_OBJECT

 private slots:
  void saveOverAFileChangedOnDiskAsks();
  void aFileChangedWhileOpenIsOfferedForReload();
  void aBrokenOrMissingFileAtStartIsReportedAndTheDefaultKept();
  void anAutosaveFailureIsReportedWholeAndLogged();
  void aDiscardedCopyThatCannotBeDeletedIsNotOfferedAgain();
};

namespace {

mpc::Scenario withObstacles(int n) {
  mpc::Scenario s = mpc::paperScenario();
  s.obstacles.clear();
  for (int i = 0; i < n; ++i) s.obstacles.push_back(mpc::Obstacle::sphere(mpc::Vec3(i, 0, 2), 0.5));
  return s;
}

void writeScenario(const QString& path, const mpc::Scenario& s) {
  std::string error;
  QVERIFY2(mpc::saveScenarioFile(s, path.toStdString(), &error), error.c_str());
}

size_t obstaclesIn(const QString& path) {
  const mpc::ScenarioLoadResult r = mpc::loadScenarioFile(path.toStdString());
  return r.ok ? r.scenario.obstacles.size() : 0;
}

}  // namespace

void FileLifecycleTest::saveOverAFileChangedOnDiskAsks() {
  QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("mission.json"));
  writeScenario(path, withObstacles(1));
  QWidget parent;
  ScenarioDocument doc;
  DocumentFiles files(&doc, &parent);
  QVERIFY(files.openFile(path));
  doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(5, 5, 2), 0.5));  // two obstacles here

  // Unchanged on disk: Save writes without a question.
  QString asked = test::answerMessageBox([&] { QVERIFY(files.save()); }, QStringLiteral("Cancel"));
  QVERIFY2(asked.isEmpty(), qPrintable(asked));
  QCOMPARE(obstaclesIn(path), size_t(2));

  // Another program writes it (three obstacles): Cancel keeps its version.
  writeScenario(path, withObstacles(3));
  doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(6, 5, 2), 0.5));  // three here, different ones
  asked = test::answerMessageBox([&] { QVERIFY(!files.save()); }, QStringLiteral("Cancel"));
  QVERIFY2(asked.contains(QStringLiteral("changed on disk")), qPrintable(asked));
  QVERIFY2(asked.contains(QStringLiteral("Overwrite")), qPrintable(asked));
  QVERIFY(doc.isModified());
  QCOMPARE(mpc::loadScenarioFile(path.toStdString()).scenario.obstacles[2].center, mpc::Vec3(2, 0, 2));

  // Overwrite writes this window's scenario; the next Save asks no more.
  asked = test::answerMessageBox([&] { QVERIFY(files.save()); }, QStringLiteral("Overwrite"));
  QVERIFY(asked.contains(QStringLiteral("changed on disk")));
  QCOMPARE(mpc::loadScenarioFile(path.toStdString()).scenario.obstacles[2].center, mpc::Vec3(6, 5, 2));
  QVERIFY(!doc.isModified());
  doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(7, 5, 2), 0.5));
  asked = test::answerMessageBox([&] { QVERIFY(files.save()); }, QStringLiteral("Cancel"));
  QVERIFY2(asked.isEmpty(), qPrintable(asked));

  // Removed on disk: asked too (Overwrite writes it again).
  QVERIFY(QFile::remove(path));
  doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(8, 5, 2), 0.5));
  asked = test::answerMessageBox([&] { QVERIFY(files.save()); }, QStringLiteral("Overwrite"));
  QVERIFY2(asked.contains(QStringLiteral("removed")), qPrintable(asked));
  QCOMPARE(obstaclesIn(path), size_t(5));
}

void FileLifecycleTest::aFileChangedWhileOpenIsOfferedForReload() {
  QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("mission.json"));
  writeScenario(path, withObstacles(1));
  QWidget parent;
  ScenarioDocument doc;
  DocumentFiles files(&doc, &parent);
  QVERIFY(files.openFile(path));

  // Saving from this window is no outside change: nothing is asked.
  QString asked = test::answerMessageBox([&] {
    QVERIFY(files.save());
    QTest::qWait(1000);
  }, QStringLiteral("Keep Mine"));
  QVERIFY2(asked.isEmpty(), qPrintable(asked));

  // Another program replaces it (written beside and renamed, as editors do): Reload takes it.
  asked = test::answerMessageBox([&] {
    writeScenario(path, withObstacles(4));
    QTRY_COMPARE_WITH_TIMEOUT(doc.scenario().obstacles.size(), size_t(4), 5000);
  }, QStringLiteral("Reload"));
  QVERIFY2(asked.contains(QStringLiteral("changed on disk")), qPrintable(asked));
  QCOMPARE(doc.filePath(), path);
  QVERIFY(!doc.isModified());

  // Changed again and kept: this window's scenario stays, and Save then asks before overwriting.
  asked = test::answerMessageBox([&] {
    writeScenario(path, withObstacles(2));
    QTest::qWait(1500);
  }, QStringLiteral("Keep Mine"));
  QVERIFY2(asked.contains(QStringLiteral("changed on disk")), qPrintable(asked));
  QCOMPARE(doc.scenario().obstacles.size(), size_t(4));
  asked = test::answerMessageBox([&] { QVERIFY(!files.save()); }, QStringLiteral("Cancel"));
  QVERIFY2(asked.contains(QStringLiteral("changed on disk")), qPrintable(asked));
}

void FileLifecycleTest::aBrokenOrMissingFileAtStartIsReportedAndTheDefaultKept() {
  QTemporaryDir dir;
  const QString broken = dir.filePath(QStringLiteral("broken.json"));
  {
    QFile f(broken);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"format\": \"mpc-planner-scenario\", \"obstacles\": [");
  }
  for (const QString& path : {broken, dir.filePath(QStringLiteral("missing.json"))}) {
    QWidget parent;
    ScenarioDocument doc;
    doc.replace(withObstacles(2), QString(), QStringLiteral("paper scenario"));
    DocumentFiles files(&doc, &parent);
    const std::string loaderError = mpc::loadScenarioFile(path.toStdString()).error;
    QVERIFY(!loaderError.empty());
    const QString shown = test::answerMessageBox([&] { QVERIFY(!files.openAtStart(path)); }, QStringLiteral("OK"));
    QVERIFY2(shown.contains(QString::fromStdString(loaderError)), qPrintable(shown));
    QVERIFY2(shown.contains(QStringLiteral("starts with paper scenario")), qPrintable(shown));
    QCOMPARE(doc.scenario().obstacles.size(), size_t(2));
    QVERIFY(doc.filePath().isEmpty());
  }
  // A good file at start opens as usual.
  const QString good = dir.filePath(QStringLiteral("good.json"));
  writeScenario(good, withObstacles(3));
  QWidget parent;
  ScenarioDocument doc;
  DocumentFiles files(&doc, &parent);
  QVERIFY(files.openAtStart(good));
  QCOMPARE(doc.scenario().obstacles.size(), size_t(3));
  QCOMPARE(doc.filePath(), good);
}

void FileLifecycleTest::anAutosaveFailureIsReportedWholeAndLogged() {
  QTemporaryDir dir;
  QWidget parent;
  ScenarioDocument doc;
  doc.replace(withObstacles(1), QString(), QStringLiteral("paper scenario"));
  DocumentFiles files(&doc, &parent);
  QSignalSpy messages(&files, &DocumentFiles::message);
  files.startAutosave(dir.path(), 10);
  QVERIFY(files.autosave()->active());
  // A folder where the copy goes: every write of it fails (root too cannot write it).
  QVERIFY(QDir().mkpath(files.autosave()->filePath()));
  QTest::ignoreMessage(QtWarningMsg, QRegularExpression(QStringLiteral("Autosave failed: .*") +
                                                        QRegularExpression::escape(files.autosave()->filePath())));
  doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(5, 5, 2), 0.5));
  QTRY_VERIFY_WITH_TIMEOUT(!messages.isEmpty(), 5000);
  const QString message = messages.back().front().toString();
  // The whole reason: the file and why, not a status-bar-wide prefix.
  QVERIFY2(message.startsWith(QStringLiteral("Autosave failed: ")), qPrintable(message));
  QVERIFY2(message.contains(files.autosave()->filePath()), qPrintable(message));
  QVERIFY2(message.size() > QStringLiteral("Autosave failed: cannot write \"\": ").size() + files.autosave()->filePath().size(),
           qPrintable(message));
  files.finish();
}

void FileLifecycleTest::aDiscardedCopyThatCannotBeDeletedIsNotOfferedAgain() {
  QTemporaryDir dir;
  {  // A session that ends without finish() (killed) leaves its copy.
    ScenarioDocument doc;
    doc.replace(withObstacles(1), QString(), QStringLiteral("paper scenario"));
    Autosave session(&doc, dir.path(), 10);
    session.start();
    doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(5, 5, 2), 0.5));
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(session.filePath()), 5000);
  }
  QString copy;
  {  // The next one is offered it and discards it, but the folder refuses the deletion.
    ScenarioDocument doc;
    Autosave next(&doc, dir.path(), 10);
    QCOMPARE(next.found().kind, Autosave::Found::Kind::Readable);
    copy = next.filePath();
    bool (*const remove)(const QString&) = Autosave::removeFile;
    Autosave::removeFile = [](const QString&) { return false; };
    QTest::ignoreMessage(QtWarningMsg, QRegularExpression(QStringLiteral("marked discarded")));
    next.discardFound();
    Autosave::removeFile = remove;
    QVERIFY(QFile::exists(copy));  // still there: the folder refused
  }
  {  // The one after that is not offered it again (and removes it now that it can).
    ScenarioDocument doc;
    Autosave third(&doc, dir.path(), 10);
    QCOMPARE(third.filePath(), copy);
    QCOMPARE(third.found().kind, Autosave::Found::Kind::None);
    QVERIFY(!QFile::exists(copy));
  }
  {  // A new unclean session's copy in the same place is offered as usual.
    ScenarioDocument doc;
    doc.replace(withObstacles(1), QString(), QStringLiteral("paper scenario"));
    Autosave session(&doc, dir.path(), 10);
    session.start();
    doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(6, 5, 2), 0.5));
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(session.filePath()), 5000);
  }
  ScenarioDocument doc;
  Autosave fourth(&doc, dir.path(), 10);
  QCOMPARE(fourth.found().kind, Autosave::Found::Kind::Readable);
  fourth.discardFound();
}

MPC_UI_TEST_MAIN(FileLifecycleTest)
#include "test_file_lifecycle.moc"

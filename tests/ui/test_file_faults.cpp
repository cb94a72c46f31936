// The planner's Save, Save As, autosave and exports under faults (a full disk, a read-only disk, a
// FIFO nobody reads, a device): each keeps the old file, shows the system's reason, keeps the
// title's unsaved mark and the autosave copy; a FIFO or a device given to Open is refused at once.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <sys/stat.h>
#include <unistd.h>

#include "core/io/scenario_io.hpp"
#include "tests/support/small_disk.hpp"
#include "ui/model/autosave.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class FileFaultsTest : public QObject {
  Q_OBJECT

 private slots:
  void saveOnAFullDiskKeepsTheFileTheMarkAndTheAutosave();
  void saveAsOnAFullDiskKeepsTheAutosaveAndTheName();
  void autosaveOnAFullDiskSaysWhy();
  void exportsOnAFullDiskKeepTheOldFileAndSayWhy();
  void aReadOnlyDiskIsReportedAsSuch();
  void aFifoOrADeviceIsNeitherSavedToNorOpened();
};

namespace {

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

QString onDisk(const mpctest::SmallDisk& disk, const char* name) { return QString::fromStdString(disk.path(name)); }

#define NEED_SMALL_DISK(disk)     \
  mpctest::SmallDisk disk;        \
  if (!disk.mounted()) QSKIP(disk.why().c_str());

// A window on a scenario saved on the small disk, then edited (one sphere added).
std::unique_ptr<MainWindow> editedWindowOn(const QString& path, const QString& autosaveFolder) {
  std::string error;
  if (!mpc::saveScenarioFile(test::paperScenario(), path.toStdString(), &error)) qFatal("%s", error.c_str());
  auto w = test::openWindow(test::paperScenario());
  w->files()->openFile(path);
  w->files()->startAutosave(autosaveFolder, 10);
  w->document()->addObstacle(mpc::Obstacle::sphere(mpc::Vec3(4, 1, 2), 0.75));
  return w;
}

}  // namespace

void FileFaultsTest::saveOnAFullDiskKeepsTheFileTheMarkAndTheAutosave() {
  NEED_SMALL_DISK(disk);
  QTemporaryDir autosaves;
  const QString path = onDisk(disk, "mission.json");
  auto w = editedWindowOn(path, autosaves.path());
  const QByteArray before = readAll(path);
  QVERIFY(!before.isEmpty());
  QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(w->files()->autosave()->filePath()), 5000);
  disk.fill();
  bool saved = true;
  const QString text = test::captureMessageBox([&] { saved = w->files()->save(); });  // "Saved" and 0 bytes before
  QVERIFY(!saved);
  QVERIFY2(text.contains(QStringLiteral("No space left on device")), qPrintable(text));
  QVERIFY2(text.contains(QStringLiteral("kept here, unsaved")), qPrintable(text));
  QCOMPARE(readAll(path), before);
  QVERIFY(w->document()->isModified());
  QVERIFY(w->isWindowModified());
  QVERIFY(QFile::exists(w->files()->autosave()->filePath()));
  // Room again: the same Save succeeds, and only then the mark and the copy go.
  disk.empty();
  QVERIFY(w->files()->save());
  QVERIFY(!w->isWindowModified());
  QCOMPARE(mpc::loadScenarioFile(path.toStdString()).scenario.obstacles.size(), size_t(3));
  QVERIFY(!QFile::exists(w->files()->autosave()->filePath()));
  w->files()->finish();
}

void FileFaultsTest::saveAsOnAFullDiskKeepsTheAutosaveAndTheName() {
  NEED_SMALL_DISK(disk);
  QTemporaryDir autosaves;
  const QString path = onDisk(disk, "mission.json");
  auto w = editedWindowOn(path, autosaves.path());
  QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(w->files()->autosave()->filePath()), 5000);
  disk.fill();
  bool saved = true;
  const QString other = onDisk(disk, "other.json");
  const QString text = test::captureMessageBox([&] { saved = w->files()->saveFile(other); });
  QVERIFY(!saved);
  QVERIFY2(text.contains(QStringLiteral("No space left on device")), qPrintable(text));
  QVERIFY(!QFile::exists(other));
  QCOMPARE(w->document()->filePath(), path);
  QVERIFY(w->document()->isModified());
  QVERIFY(w->isWindowModified());
  QVERIFY(QFile::exists(w->files()->autosave()->filePath()));  // deleted with the "saved" file before
  w->files()->finish();
}

void FileFaultsTest::autosaveOnAFullDiskSaysWhy() {
  NEED_SMALL_DISK(disk);
  QWidget parent;
  ScenarioDocument doc;
  doc.replace(test::paperScenario(), QString(), QStringLiteral("paper"));
  DocumentFiles files(&doc, &parent);
  QSignalSpy messages(&files, &DocumentFiles::message);
  files.startAutosave(onDisk(disk, "autosave"), 10);
  QVERIFY(files.autosave()->active());
  disk.fill();
  QTest::ignoreMessage(QtWarningMsg, QRegularExpression(QStringLiteral("Autosave failed: .*No space left on device")));
  doc.addObstacle(mpc::Obstacle::sphere(mpc::Vec3(5, 5, 2), 0.5));
  QTRY_VERIFY_WITH_TIMEOUT(!messages.isEmpty(), 5000);
  QVERIFY2(messages.back().front().toString().contains(QStringLiteral("No space left on device")),
           qPrintable(messages.back().front().toString()));
  files.finish();
}

void FileFaultsTest::exportsOnAFullDiskKeepTheOldFileAndSayWhy() {
  NEED_SMALL_DISK(disk);
  auto w = test::openWindow(test::paperScenario());
  w->worker()->waitUntilIdle(5000);
  const QString old = QStringLiteral("old export\n");
  struct Export {
    const char* name;
    std::function<bool(const QString&)> write;
  };
  const std::vector<Export> exports = {
      {"view.png", [&](const QString& p) { return w->exports()->exportViewPng(p); }},
      {"plots.png", [&](const QString& p) { return w->exports()->exportPlots(p); }},
      {"plots.svg", [&](const QString& p) { return w->exports()->exportPlots(p); }},
  };
  for (const Export& e : exports) {
    disk.empty();
    const QString path = onDisk(disk, e.name);
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(old.toUtf8());
    f.close();
    disk.fill();
    bool ok = true;
    const QString text = test::captureMessageBox([&] { ok = e.write(path); });
    QVERIFY2(!ok, e.name);
    QVERIFY2(text.contains(QStringLiteral("No space left on device")), qPrintable(e.name + (": " + text)));
    QCOMPARE(readAll(path), old.toUtf8());
  }
}

void FileFaultsTest::aReadOnlyDiskIsReportedAsSuch() {
  NEED_SMALL_DISK(disk);
  QTemporaryDir autosaves;
  const QString path = onDisk(disk, "mission.json");
  auto w = editedWindowOn(path, autosaves.path());
  const QByteArray before = readAll(path);
  if (!disk.makeReadOnly()) QSKIP("cannot remount the small disk read-only");
  bool saved = true;
  QString text = test::captureMessageBox([&] { saved = w->files()->save(); });
  QVERIFY(!saved);
  QVERIFY2(text.contains(QStringLiteral("Read-only file system")), qPrintable(text));
  QCOMPARE(readAll(path), before);
  QVERIFY(w->isWindowModified());
  text = test::captureMessageBox([&] { saved = w->exports()->exportViewPng(onDisk(disk, "view.png")); });
  QVERIFY(!saved);
  QVERIFY2(text.contains(QStringLiteral("Read-only file system")), qPrintable(text));
  w->files()->finish();
}

void FileFaultsTest::aFifoOrADeviceIsNeitherSavedToNorOpened() {
  QTemporaryDir dir;
  const QString fifo = dir.filePath(QStringLiteral("scenario.json"));
  QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0644), 0);
  // A null device of our own: a regression replaces it, not the machine's /dev/null.
  const QString device = dir.filePath(QStringLiteral("null-device"));
  if (const std::string why = mpctest::makeNullDevice(device.toStdString()); !why.empty()) QSKIP(why.c_str());
  auto w = test::openWindow(test::paperScenario());
  w->document()->addObstacle(mpc::Obstacle::sphere(mpc::Vec3(4, 1, 2), 0.75));
  for (const QString& target : {fifo, device}) {
    bool saved = true;
    const QString text = test::captureMessageBox([&] { saved = w->files()->saveFile(target); });
    QVERIFY(!saved);
    QVERIFY2(text.contains(target == fifo ? QStringLiteral("FIFO") : QStringLiteral("character device")), qPrintable(text));
    QVERIFY(w->isWindowModified());
    struct stat st {};
    QCOMPARE(::stat(QFile::encodeName(target).constData(), &st), 0);
    QVERIFY(target == fifo ? S_ISFIFO(st.st_mode) : S_ISCHR(st.st_mode));
    // Open: refused at once (it waited for a writer for ever, the window frozen).
    bool opened = true;
    const QString refusal = test::captureMessageBox([&] { opened = w->files()->openFile(target); });
    QVERIFY(!opened);
    QVERIFY2(refusal.contains(target == fifo ? QStringLiteral("FIFO") : QStringLiteral("character device")),
             qPrintable(refusal));
  }
}

MPC_UI_TEST_MAIN(FileFaultsTest)
#include "test_file_faults.moc"

#include "document_files.hpp"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFileSystemWatcher>
#include <QLocale>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QTimer>
#include <sys/stat.h>

#include "core/io/mission.hpp"
#include "core/io/output_file.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/mission/mission_actions.hpp"
#include "ui/model/autosave.hpp"
#include "ui/files/file_dialogs.hpp"
#include "ui/model/scenario_document.hpp"

namespace mpcui {

namespace {
constexpr int kMaxRecentFiles = 8;
const char* const kRecentKey = "recentFiles";
const char* const kScenarioFilter = "Scenarios (*.json);;All files (*)";
// Open also takes a mission: it goes through importMission like File > Import Mission.
const char* const kOpenFilter = "Scenarios and missions (*.json *.plan *.waypoints);;Scenarios (*.json);;"
                                "QGroundControl missions (*.plan *.waypoints);;All files (*)";
}  // namespace

void showError(QWidget* parent, const QString& title, const QString& text) {
  QMessageBox::critical(parent, title, text);
}

DocumentFiles::DocumentFiles(ScenarioDocument* document, QWidget* dialogParent)
    : QObject(dialogParent), document_(document), parent_(dialogParent) {
  watcher_ = new QFileSystemWatcher(this);
  // Editors write in steps (truncate, write, rename): one look once the file has settled.
  changeDelay_ = new QTimer(this);
  changeDelay_->setSingleShot(true);
  changeDelay_->setInterval(300);
  connect(watcher_, &QFileSystemWatcher::fileChanged, changeDelay_, qOverload<>(&QTimer::start));
  connect(changeDelay_, &QTimer::timeout, this, &DocumentFiles::fileChangedOnDisk);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, &DocumentFiles::noteDiskState);
  noteDiskState();
}

DocumentFiles::DiskState DocumentFiles::diskState(const QString& path) {
  DiskState d;
  struct stat st {};
  if (path.isEmpty() || ::stat(QFile::encodeName(path).constData(), &st) != 0) return d;
  d.exists = true;
  d.modifiedMs = static_cast<qint64>(st.st_mtim.tv_sec) * 1000 + st.st_mtim.tv_nsec / 1000000;
  d.size = static_cast<qint64>(st.st_size);
  d.inode = static_cast<quint64>(st.st_ino);
  return d;
}

void DocumentFiles::noteDiskState() {
  const QString path = document_->filePath();
  known_ = diskState(path);
  if (!watcher_->files().isEmpty()) watcher_->removePaths(watcher_->files());
  if (known_.exists) watcher_->addPath(path);
}

bool DocumentFiles::changedOnDisk() const {
  return !document_->filePath().isEmpty() && !(diskState(document_->filePath()) == known_);
}

void DocumentFiles::fileChangedOnDisk() {
  const QString path = document_->filePath();
  if (path.isEmpty()) return;
  // A file replaced by a rename is a new inode: watch that one from now on.
  if (!watcher_->files().isEmpty()) watcher_->removePaths(watcher_->files());
  if (QFileInfo::exists(path)) watcher_->addPath(path);
  if (!changedOnDisk() || asking_ || diskState(path) == acknowledged_) return;
  if (!QFileInfo::exists(path)) {
    emit message(tr("%1 was removed or renamed on disk; Save writes it again.").arg(QDir::toNativeSeparators(path)), 15000);
    return;
  }
  asking_ = true;
  QMessageBox box(QMessageBox::Question, tr("File changed on disk"),
                  tr("%1 was changed on disk by another program.").arg(QDir::toNativeSeparators(path)),
                  QMessageBox::NoButton, parent_);
  box.setInformativeText(document_->isModified() ? tr("Reload it? Your unsaved changes here would be lost.")
                                                 : tr("Reload it?"));
  QPushButton* reload = box.addButton(tr("Reload"), QMessageBox::AcceptRole);
  box.addButton(tr("Keep Mine"), QMessageBox::RejectRole);
  box.setDefaultButton(reload);
  acknowledged_ = diskState(path);
  box.exec();
  asking_ = false;
  if (box.clickedButton() == reload) openFile(path);
  // Kept: the file on disk is still not what this window holds, so Save asks before overwriting.
}

bool DocumentFiles::maybeDiscardChanges() {
  if (replaceGuard_ && !replaceGuard_()) return false;
  if (!document_->isModified()) return true;
  QMessageBox box(QMessageBox::Warning, tr("Unsaved changes"), tr("%1 has unsaved changes.").arg(documentName()),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, parent_);
  box.setInformativeText(tr("Save them before going on?"));
  box.setDefaultButton(QMessageBox::Save);
  box.setEscapeButton(QMessageBox::Cancel);
  switch (box.exec()) {
    case QMessageBox::Save:
      return save();  // a failed or cancelled save keeps everything
    case QMessageBox::Discard:
      return true;
    default:
      return false;
  }
}

void DocumentFiles::newScenario() {
  if (!maybeDiscardChanges()) return;
  mpc::Scenario blank;  // the reference's default straight segment, no obstacles
  document_->replace(blank, QString());
  emit message(tr("New scenario: add obstacles with the place tools (3, 4)."), 8000);
}

void DocumentFiles::openDialog() {
  if (!maybeDiscardChanges()) return;
  const QString path = askOpenPath(parent_, tr("Open scenario"), tr(kOpenFilter));
  if (!path.isEmpty()) openFile(path);
}

bool DocumentFiles::importMission(const QString& path, QString* error) {
  const OpenedMission m = openMission(path);
  if (!m.ok) {
    if (error) *error = m.error;
    return false;
  }
  // No file of its own: Save asks where the scenario goes instead of writing JSON over the mission.
  document_->replace(m.scenario, QString(), m.title);
  addRecentFile(path);
  const QString name = QFileInfo(path).fileName();
  emit missionImported(name, m.skipped);
  emit message(m.skipped.isEmpty() ? tr("Imported %1").arg(name)
                                   : tr("Imported %1: %2").arg(name, m.skipped.join(QStringLiteral("; "))),
               15000);
  return true;
}

bool DocumentFiles::openFile(const QString& path) {
  if (mpc::looksLikeMissionFile(path.toStdString())) {
    QString error;
    if (importMission(path, &error)) return true;
    showError(parent_, tr("Cannot import mission"),
              tr("%1\n\n%2\n\nThe current scenario is kept.").arg(QDir::toNativeSeparators(path), error));
    return false;
  }
  const mpc::ScenarioLoadResult result = mpc::loadScenarioFile(path.toStdString());
  if (!result.ok) {
    showError(parent_, tr("Cannot open scenario"),
              tr("%1\n\n%2\n\nThe current scenario is kept.")
                  .arg(QDir::toNativeSeparators(path), QString::fromStdString(result.error)));
    return false;
  }
  return adoptLoaded(path, result);
}

bool DocumentFiles::adoptLoaded(const QString& path, const mpc::ScenarioLoadResult& result) {
  document_->replace(result.scenario, path);
  addRecentFile(path);
  QString msg = tr("Opened %1").arg(QFileInfo(path).fileName());
  if (!result.warnings.empty())
    msg += tr(" (%1 warning(s): %2)").arg(result.warnings.size()).arg(QString::fromStdString(result.warnings.front()));
  emit message(msg, 10000);
  return true;
}

bool DocumentFiles::openAtStart(const QString& path) {
  if (mpc::looksLikeMissionFile(path.toStdString())) {
    QString error;
    if (importMission(path, &error)) return true;
    showError(parent_, tr("Cannot import mission"),
              tr("%1\n\n%2\n\nThe planner starts with %3 instead.")
                  .arg(QDir::toNativeSeparators(path), error, documentName()));
    return false;
  }
  const mpc::ScenarioLoadResult result = mpc::loadScenarioFile(path.toStdString());
  if (!result.ok) {
    showError(parent_, tr("Cannot open scenario"),
              tr("%1\n\n%2\n\nThe planner starts with %3 instead.")
                  .arg(QDir::toNativeSeparators(path), QString::fromStdString(result.error), documentName()));
    return false;
  }
  return adoptLoaded(path, result);  // read once: a second read could see another file
}

bool DocumentFiles::save() {
  if (document_->filePath().isEmpty()) return saveAs();
  return saveFile(document_->filePath());
}

bool DocumentFiles::saveAs() {
  const QString path = askSavePath(parent_, tr("Save scenario"), suggestedSavePath(parent_, QString(), QStringLiteral("json")),
                                   tr(kScenarioFilter));
  return !path.isEmpty() && saveFile(path);
}

bool DocumentFiles::saveFile(const QString& path) {
  if (!path.isEmpty() && QFileInfo(path) == QFileInfo(document_->filePath()) && changedOnDisk()) {
    const bool gone = !QFileInfo::exists(path);
    QMessageBox box(QMessageBox::Warning, tr("File changed on disk"),
                    gone ? tr("%1 was removed or renamed on disk since it was opened.").arg(QDir::toNativeSeparators(path))
                         : tr("%1 was changed on disk since it was opened or saved here.").arg(QDir::toNativeSeparators(path)),
                    QMessageBox::NoButton, parent_);
    box.setInformativeText(tr("Overwrite it with this scenario, save this one under another name, or cancel?"));
    QPushButton* overwrite = box.addButton(tr("Overwrite"), QMessageBox::DestructiveRole);
    QPushButton* saveAsButton = box.addButton(tr("Save As\xE2\x80\xA6"), QMessageBox::ActionRole);
    QPushButton* cancel = box.addButton(QMessageBox::Cancel);
    box.setDefaultButton(cancel);
    box.setEscapeButton(cancel);
    // Answered here, the change needs no second question from the watcher.
    acknowledged_ = diskState(path);
    asking_ = true;
    box.exec();
    asking_ = false;
    if (box.clickedButton() == saveAsButton) return saveAs();
    if (box.clickedButton() != overwrite) return false;
  }
  // A scenario goes to a file: "saved" to /dev/null or a pipe, the work would be gone while the
  // title and the autosave said it was safe.
  if (const std::string notFile = mpc::notARegularFile(path.toStdString()); !notFile.empty()) {
    showError(parent_, tr("Cannot save scenario"),
              tr("%1\n\n%2: a scenario is saved to a file. Your changes are kept here, unsaved.")
                  .arg(QDir::toNativeSeparators(path), QString::fromStdString(notFile)));
    return false;
  }
  const std::string invalid = mpc::validateScenario(document_->scenario());
  if (!invalid.empty()) {
    showError(parent_, tr("Cannot save scenario"),
              tr("The scenario is not valid: %1").arg(QString::fromStdString(invalid)));
    return false;
  }
  std::string error;
  if (!mpc::saveScenarioFile(document_->scenario(), path.toStdString(), &error)) {
    if (autosave_) autosave_->saveNow();  // the work is on disk somewhere before the dialog waits
    const bool copied = autosave_ && autosave_->active() && QFileInfo::exists(autosave_->filePath());
    showError(parent_, tr("Cannot save scenario"),
              tr("%1\n\n%2\n\nYour changes are kept here, unsaved%3.")
                  .arg(QDir::toNativeSeparators(path), QString::fromStdString(error),
                       copied ? tr(", and in the autosave copy %1").arg(QDir::toNativeSeparators(autosave_->filePath()))
                              : QString()));
    return false;
  }
  document_->setFilePath(path);
  document_->setModified(false);
  noteDiskState();  // what is on disk now is this window's
  addRecentFile(path);
  emit titleChanged();
  emit message(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 8000);
  return true;
}

QStringList DocumentFiles::recentFiles() const { return QSettings().value(kRecentKey).toStringList(); }

void DocumentFiles::setRecentMenu(QMenu* menu) {
  recentMenu_ = menu;
  refreshRecentMenu();
}

void DocumentFiles::addRecentFile(const QString& path) {
  QStringList files = recentFiles();
  const QString absolute = QFileInfo(path).absoluteFilePath();
  files.removeAll(absolute);
  files.prepend(absolute);
  while (files.size() > kMaxRecentFiles) files.removeLast();
  QSettings().setValue(kRecentKey, files);
  refreshRecentMenu();
}

void DocumentFiles::refreshRecentMenu() {
  if (!recentMenu_) return;
  recentMenu_->clear();
  const QStringList files = recentFiles();
  for (const QString& f : files) {
    recentMenu_
        ->addAction(recentLabel(files, f), this,
                    [this, f] {
                      // A file gone since it was listed is dropped and said so, before any question.
                      if (!QFileInfo::exists(f)) {
                        forgetRecentFile(f);
                        emit message(tr("%1 no longer exists: removed from Open Recent").arg(QDir::toNativeSeparators(f)),
                                     12000);
                        return;
                      }
                      if (maybeDiscardChanges()) openFile(f);
                    })
        ->setToolTip(QDir::toNativeSeparators(f));
  }
  recentMenu_->setEnabled(!files.isEmpty());
}

QString DocumentFiles::recentLabel(const QStringList& files, const QString& file) {
  const QFileInfo info(file);
  int same = 0;
  for (const QString& f : files) same += QFileInfo(f).fileName() == info.fileName();
  if (same < 2) return info.fileName();
  // Two entries with one name: the folder tells them apart (the home folder as "~").
  QString folder = QDir::toNativeSeparators(info.absolutePath());
  const QString home = QDir::toNativeSeparators(QDir::homePath());
  if (folder.startsWith(home)) folder = QStringLiteral("~") + folder.mid(home.size());
  return tr("%1 (%2)").arg(info.fileName(), folder);
}

void DocumentFiles::forgetRecentFile(const QString& path) {
  QStringList files = recentFiles();
  files.removeAll(path);
  QSettings().setValue(kRecentKey, files);
  refreshRecentMenu();
}

QString DocumentFiles::documentName() const {
  return !document_->filePath().isEmpty()      ? QFileInfo(document_->filePath()).fileName()
         : !document_->displayName().isEmpty() ? document_->displayName()
                                               : tr("untitled");
}

QString DocumentFiles::windowTitle() const { return tr("%1[*] \xE2\x80\x94 mpc-planner").arg(documentName()); }

void DocumentFiles::finish() {
  if (autosave_) autosave_->finish();
}

void DocumentFiles::startAutosave(const QString& directory, int delayMs) {
  if (autosave_) return;
  autosave_ = new Autosave(document_, directory, delayMs, this);
  connect(autosave_, &Autosave::failed, this, [this](const QString& m) { emit message(m, 15000); });
  if (!autosave_->active()) {
    emit message(tr("Unsaved edits are not autosaved: %1").arg(autosave_->error()), 15000);
    return;
  }
  const Autosave::Found found = autosave_->found();  // a copy: setting the copy aside clears it
  if (found.kind == Autosave::Found::Kind::Unreadable) {
    const QString aside = autosave_->setAsideUnreadable();
    showError(parent_, tr("Cannot restore the autosave"),
              tr("The planner did not exit cleanly last time, but its autosave cannot be read:\n%1\n\n%2\n\nThe "
                 "planner starts with the scenario it was given.")
                  .arg(found.error)
                  .arg(aside.isEmpty() ? tr("It could not be moved aside and was left at %1; this session does not "
                                            "autosave, so as not to overwrite it.")
                                             .arg(QDir::toNativeSeparators(autosave_->filePath()))
                                       : tr("It was moved to %1.").arg(QDir::toNativeSeparators(aside))));
    if (aside.isEmpty()) return;
  } else if (found.kind == Autosave::Found::Kind::Readable) {
    const QString name = !found.documentPath.isEmpty()  ? QFileInfo(found.documentPath).fileName()
                         : !found.displayName.isEmpty() ? found.displayName
                                                        : tr("an untitled scenario");
    QMessageBox box(QMessageBox::Question, tr("Restore unsaved changes?"),
                    tr("The planner did not exit cleanly last time. Unsaved changes to %1 were autosaved at %2.")
                        .arg(name, QLocale().toString(found.savedAt, QLocale::ShortFormat)),
                    QMessageBox::NoButton, parent_);
    box.setInformativeText(tr("Restore them, or discard them and keep the scenario this session opened?"));
    QPushButton* restore = box.addButton(tr("Restore"), QMessageBox::AcceptRole);
    box.addButton(QMessageBox::Discard);
    box.setDefaultButton(restore);
    box.exec();
    if (box.clickedButton() == restore) {
      document_->replace(found.scenario, found.documentPath, found.displayName);
      document_->setModified(true);  // restored, not saved: Save still has work to do
      emit message(tr("Restored the unsaved changes to %1.").arg(name), 10000);
    } else {
      autosave_->discardFound();
    }
  }
  autosave_->start();
}

}  // namespace mpcui

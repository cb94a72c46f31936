#pragma once
// The document's file life-cycle: New, Open, Save, Save As, the recent files,
// the Save / Discard / Cancel prompt over unsaved changes and the restore of an
// autosaved copy. Dialogs open over `dialogParent`; what went well is said
// through message() (the window's status bar), what went wrong in a message
// box, and the scenario in the document is never touched by a failure.
#include <QObject>
#include <functional>
#include <QStringList>

#include "core/io/scenario_io.hpp"
#include "ui/files/file_dialogs.hpp"

class QFileSystemWatcher;
class QMenu;
class QTimer;
class QWidget;

namespace mpcui {

class Autosave;
class ScenarioDocument;

void showError(QWidget* parent, const QString& title, const QString& text);

class DocumentFiles : public QObject {
  Q_OBJECT

 public:
  DocumentFiles(ScenarioDocument* document, QWidget* dialogParent);

  // Save / Discard / Cancel over unsaved changes; true when the caller may go on.
  bool maybeDiscardChanges();
  // Asked first by maybeDiscardChanges (before every replacement of the document: New, Open, Open
  // Recent, Import Mission, a paper figure): false cancels. The comparison's Keep / Discard / Cancel.
  void setReplaceGuard(std::function<bool()> guard) { replaceGuard_ = std::move(guard); }
  void newScenario();
  void openDialog();
  bool save();
  bool saveAs();
  // Without a dialog for the path (errors still show a message box).
  bool openFile(const QString& path);
  // Saving over the opened file when it changed on disk since it was opened or saved (another
  // program wrote, replaced or removed it) first asks: Overwrite, Save As or Cancel.
  bool saveFile(const QString& path);
  // A QGroundControl mission (.plan, QGC WPL .waypoints; mpc::looksLikeMissionFile) as a new
  // document without a file of its own, so that Save asks where the scenario goes. openFile and
  // openAtStart come here for a mission. A refusal leaves the document untouched and puts the
  // importer's message (naming the item and field) in `*error`; no dialog.
  bool importMission(const QString& path, QString* error);
  // The file given on the command line: a file that cannot be opened (missing, broken) is
  // reported in a dialog with the loader's message and the window keeps its scenario.
  bool openAtStart(const QString& path);

  QStringList recentFiles() const;
  // `menu` lists the recent files from now on (each entry asks about unsaved changes first).
  void setRecentMenu(QMenu* menu);
  QMenu* recentMenu() const { return recentMenu_; }
  // The file's name, the display name, or "untitled".
  QString documentName() const;
  QString windowTitle() const;  // with Qt's "[*]" placeholder for the modified mark

  // Keeps a copy of unsaved edits in `directory` and, when the last session
  // there did not end cleanly, first offers to restore its copy. Off unless
  // called, so that a test's window never finds another test's copy.
  void startAutosave(const QString& directory, int delayMs = 3000);
  Autosave* autosave() const { return autosave_; }
  // The window closes: a clean exit leaves nothing to restore.
  void finish();

 signals:
  void message(const QString& text, int timeoutMs);
  // The document's name may have changed (Save As): windowTitle() is worth reading again.
  void titleChanged();
  // A mission was imported: its file's name and the importer's notes (items skipped, fences not
  // enforced), one line each.
  void missionImported(const QString& fileName, const QStringList& notes);

 private:
  // The document takes a scenario loaded from `path`, with the message naming its warnings.
  bool adoptLoaded(const QString& path, const mpc::ScenarioLoadResult& result);
  void addRecentFile(const QString& path);
  void refreshRecentMenu();
  void forgetRecentFile(const QString& path);
  // The menu's text for `file`: its name, and its folder when another entry has the same name.
  static QString recentLabel(const QStringList& files, const QString& file);
  // What the open file on disk was when last read or written: a change of either means
  // another program changed it. Empty path: no file.
  struct DiskState {
    bool exists = false;
    qint64 modifiedMs = 0, size = 0;
    quint64 inode = 0;  // a replaced file (written beside and renamed) has a new one
    bool operator==(const DiskState& o) const {
      return exists == o.exists && modifiedMs == o.modifiedMs && size == o.size && inode == o.inode;
    }
  };
  static DiskState diskState(const QString& path);
  void noteDiskState();  // the document's file as it is now is "ours"; watched for changes
  void fileChangedOnDisk();
  bool changedOnDisk() const;

  ScenarioDocument* document_;
  QWidget* parent_;
  std::function<bool()> replaceGuard_;
  QMenu* recentMenu_ = nullptr;
  Autosave* autosave_ = nullptr;
  DiskState known_;
  QFileSystemWatcher* watcher_ = nullptr;
  QTimer* changeDelay_ = nullptr;
  DiskState acknowledged_;  // a change the operator was already asked about
  bool asking_ = false;     // a question about the file on disk is open
};

}  // namespace mpcui

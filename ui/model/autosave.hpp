#pragma once
// Crash protection for the open scenario. While the document has unsaved edits a copy of it is
// kept on disk, written by the core's atomic scenario writer at most `delayMs` after an edit;
// saving, new, open, an undo back to the saved state and a clean exit remove it. A copy found at
// start-up therefore comes from a session that did not end cleanly (a crash, a kill, a power cut).
//
// Each running planner holds a slot of the directory through a lock file, so that two planners
// never write the same copy and neither offers the other's live copy for restoring; a lock left by
// a dead process is taken over.
#include <memory>

#include <QDateTime>
#include <QObject>
#include <QString>

#include "core/io/scenario.hpp"

class QLockFile;
class QTimer;

namespace mpcui {

class ScenarioDocument;

class Autosave : public QObject {
  Q_OBJECT

 public:
  // <AppDataLocation>/autosave.
  static QString defaultDirectory();

  // Takes a free slot of `directory` (creating it) and reads what an earlier session left in it;
  // writes nothing until start().
  Autosave(ScenarioDocument* document, const QString& directory, int delayMs = 3000, QObject* parent = nullptr);
  // Leaves the copy in place: only finish() means the session ended cleanly.
  ~Autosave() override;

  // False when no slot could be taken (the reason in error()): nothing is then autosaved.
  bool active() const { return lock_ != nullptr; }
  const QString& error() const { return error_; }
  // Where this session's copy goes.
  QString filePath() const;

  // The copy an unclean session left in this slot, read when the slot was taken.
  struct Found {
    enum class Kind { None, Readable, Unreadable } kind = Kind::None;
    mpc::Scenario scenario;
    QString documentPath;  // the file the edited scenario came from ("" = never saved)
    QString displayName;
    QDateTime savedAt;
    QString error;  // Unreadable: the loader's message
  };
  const Found& found() const { return found_; }
  // The operator declined the found copy: delete it. A copy that cannot be deleted (a read-only
  // folder) is marked discarded in the settings and never offered again; a later copy written
  // in its place clears the mark.
  void discardFound();
  // How files are removed; tests replace it to play a folder that refuses deletions (which root
  // cannot otherwise be shown).
  static bool (*removeFile)(const QString& path);
  // An unreadable copy is never deleted (it may still be repaired by hand): it is renamed to
  // <file>.unreadable-<time> and that path returned ("" if the rename failed).
  QString setAsideUnreadable();

  // Follows the document from now on (after any restore, so that the restore itself neither
  // removes the found copy nor writes it back before the operator edits).
  void start();
  // Writes the copy now if the document has unsaved changes, removes it otherwise.
  void saveNow();
  // A clean end of the session: removes the copy (if start() was called) and frees the slot.
  void finish();

 signals:
  // A copy could not be written (e.g. the disk is full); repeated only when the reason changes.
  // The message is whole (file and system reason); it is also written to the log.
  void failed(const QString& message);

 private:
  void schedule();
  void removeCopy();
  QString metaPath() const;
  void readFound();

  ScenarioDocument* document_;
  QString directory_;
  int slot_ = -1;
  std::unique_ptr<QLockFile> lock_;
  QTimer* timer_ = nullptr;
  QString error_;
  QString lastFailure_;
  Found found_;
  bool started_ = false;
};

}  // namespace mpcui

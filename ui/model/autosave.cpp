#include "autosave.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLockFile>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <QUndoStack>

#include "core/io/output_file.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/model/scenario_document.hpp"

namespace mpcui {

namespace {
// More planners than this at once share nothing: the next one runs without autosave.
constexpr int kSlots = 8;

QString slotBase(const QString& directory, int slot) {
  return QDir(directory).filePath(QStringLiteral("slot-%1").arg(slot));
}
}  // namespace

QString Autosave::defaultDirectory() {
  return QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).filePath(QStringLiteral("autosave"));
}

Autosave::Autosave(ScenarioDocument* document, const QString& directory, int delayMs, QObject* parent)
    : QObject(parent), document_(document), directory_(directory) {
  timer_ = new QTimer(this);
  timer_->setSingleShot(true);
  timer_->setInterval(delayMs);
  connect(timer_, &QTimer::timeout, this, &Autosave::saveNow);

  if (!QDir().mkpath(directory_)) {
    error_ = tr("cannot create the autosave folder %1").arg(QDir::toNativeSeparators(directory_));
    return;
  }
  // Prefer a free slot that holds a copy, so that a crashed session's work is offered at the next
  // start even when it did not run in the first slot.
  std::unique_ptr<QLockFile> candidate;
  int candidateSlot = -1;
  for (int i = 0; i < kSlots; ++i) {
    auto lock = std::make_unique<QLockFile>(slotBase(directory_, i) + QStringLiteral(".lock"));
    // Only a dead owner makes a lock stale: a planner left open for days keeps its slot.
    lock->setStaleLockTime(0);
    if (!lock->tryLock(0)) continue;
    if (QFileInfo::exists(slotBase(directory_, i) + QStringLiteral(".json"))) {
      candidate = std::move(lock);
      candidateSlot = i;
      break;
    }
    if (!candidate) {
      candidate = std::move(lock);
      candidateSlot = i;
    }
  }
  if (!candidate) {
    error_ = tr("%1 other planners hold every autosave slot in %2").arg(kSlots).arg(QDir::toNativeSeparators(directory_));
    return;
  }
  lock_ = std::move(candidate);
  slot_ = candidateSlot;
  readFound();
}

Autosave::~Autosave() = default;

QString Autosave::filePath() const {
  return slot_ < 0 ? QString() : slotBase(directory_, slot_) + QStringLiteral(".json");
}

QString Autosave::metaPath() const {
  return slot_ < 0 ? QString() : slotBase(directory_, slot_) + QStringLiteral(".meta.json");
}

namespace {
bool removeWithQt(const QString& path) { return QFile::remove(path); }
// The settings key marking a copy discarded: the copy's path, valued with its time stamp.
QString discardedKey(const QString& copy) {
  return QStringLiteral("autosave/discarded/") + QString::fromLatin1(copy.toUtf8().toHex());
}
QString stampOf(const QString& path) {
  const QFileInfo info(path);
  return info.lastModified().toString(Qt::ISODateWithMs) + QLatin1Char('/') + QString::number(info.size());
}
}  // namespace

bool (*Autosave::removeFile)(const QString& path) = &removeWithQt;

void Autosave::readFound() {
  if (!QFileInfo::exists(filePath())) return;
  QSettings settings;
  const QString mark = settings.value(discardedKey(filePath())).toString();
  if (!mark.isEmpty()) {
    if (mark == stampOf(filePath())) {  // declined before and still undeletable: not offered again
      if (removeFile(filePath())) settings.remove(discardedKey(filePath()));
      return;
    }
    settings.remove(discardedKey(filePath()));  // a newer copy took its place
  }
  const mpc::ScenarioLoadResult r = mpc::loadScenarioFile(filePath().toStdString());
  found_.kind = r.ok ? Found::Kind::Readable : Found::Kind::Unreadable;
  found_.scenario = r.scenario;
  found_.error = QString::fromStdString(r.error);
  found_.savedAt = QFileInfo(filePath()).lastModified();
  // The side file only names the document; without it the copy is still restorable, untitled.
  std::string meta, unread;
  if (mpc::readRegularFile(metaPath().toStdString(), 1 << 20, &meta, &unread)) {
    const QJsonObject o = QJsonDocument::fromJson(QByteArray::fromStdString(meta)).object();
    found_.documentPath = o.value(QStringLiteral("document")).toString();
    found_.displayName = o.value(QStringLiteral("display_name")).toString();
  }
}

void Autosave::discardFound() {
  if (found_.kind == Found::Kind::None) return;
  removeCopy();
  if (QFileInfo::exists(filePath())) {
    QSettings().setValue(discardedKey(filePath()), stampOf(filePath()));
    qWarning("mpc-planner: autosave: the discarded copy %s cannot be removed; it is marked discarded and will not be "
             "offered again", qPrintable(QDir::toNativeSeparators(filePath())));
  }
  found_ = Found();
}

QString Autosave::setAsideUnreadable() {
  if (found_.kind != Found::Kind::Unreadable) return QString();
  const QString aside =
      filePath() + QStringLiteral(".unreadable-") + QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-hhmmss"));
  if (!QFile::rename(filePath(), aside)) return QString();
  QFile::remove(metaPath());
  found_ = Found();
  return aside;
}

void Autosave::start() {
  if (!active() || started_) return;
  started_ = true;
  // Every edit, undo and redo moves the stack's index. A save, an undo back to the saved state,
  // new and open (replace() always announces a clean document) clear the modified flag.
  connect(document_->undoStack(), &QUndoStack::indexChanged, this, &Autosave::schedule);
  connect(document_, &ScenarioDocument::modifiedChanged, this, [this](bool modified) {
    if (modified)
      schedule();
    else
      saveNow();  // nothing unsaved any more: remove the copy at once
  });
  if (document_->isModified()) schedule();
}

void Autosave::schedule() {
  // Not restarted by later edits: a long drag still gets its copy `delayMs` after it began.
  if (started_ && !timer_->isActive()) timer_->start();
}

void Autosave::saveNow() {
  timer_->stop();
  if (!active() || !started_) return;
  if (!document_->isModified()) {
    removeCopy();
    return;
  }
  // The side file first: a copy is never newer than the name it is shown under.
  QJsonObject meta;
  meta.insert(QStringLiteral("document"), document_->filePath());
  meta.insert(QStringLiteral("display_name"), document_->displayName());
  std::string error;
  if (mpc::writeFileAtomically(metaPath().toStdString(), QJsonDocument(meta).toJson().toStdString(), mpc::FileSync::Durable,
                               &error))
    mpc::saveScenarioFile(document_->scenario(), filePath().toStdString(), &error);
  if (error.empty()) {
    lastFailure_.clear();
    QSettings().remove(discardedKey(filePath()));  // this session's copy is no discarded one
    return;
  }
  const QString message = tr("Autosave failed: %1").arg(QString::fromStdString(error));
  if (message != lastFailure_) {
    qWarning("mpc-planner: %s", qPrintable(message));
    emit failed(message);
  }
  lastFailure_ = message;
}

void Autosave::removeCopy() {
  if (slot_ < 0) return;
  removeFile(filePath());
  removeFile(metaPath());
}

void Autosave::finish() {
  if (!active()) return;
  timer_->stop();
  if (started_) removeCopy();  // never started: the slot may still hold a copy nobody has seen
  started_ = false;
  disconnect(document_, nullptr, this, nullptr);
  disconnect(document_->undoStack(), nullptr, this, nullptr);
  lock_.reset();  // unlocks and removes the lock file
  slot_ = -1;
}

}  // namespace mpcui

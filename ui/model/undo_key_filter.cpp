#include "undo_key_filter.hpp"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QKeyEvent>
#include <QAction>
#include <QLineEdit>
#include <QUndoStack>

namespace mpcui {

void addUndoActions(QWidget* window, QUndoStack* history) {
  // The stack's own actions keep their text ("Undo Move sphere #1") and enabled state current.
  QAction* undo = history->createUndoAction(window, QObject::tr("&Undo"));
  undo->setObjectName(QStringLiteral("undo"));
  undo->setShortcuts(QKeySequence::Undo);
  undo->setStatusTip(QObject::tr("Undo the last edit of the scenario"));
  window->addAction(undo);
  QAction* redo = history->createRedoAction(window, QObject::tr("&Redo"));
  redo->setObjectName(QStringLiteral("redo"));
  // Both conventions: Ctrl+Shift+Z (and whatever the platform adds) and Ctrl+Y.
  QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
  for (const QKeySequence& k : {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)})
    if (!redoKeys.contains(k)) redoKeys.append(k);
  redo->setShortcuts(redoKeys);
  redo->setStatusTip(QObject::tr("Redo the last undone edit"));
  window->addAction(redo);
  new UndoKeyFilter(window);
}

UndoKeyFilter::UndoKeyFilter(QWidget* window) : QObject(window), window_(window) { qApp->installEventFilter(this); }

bool UndoKeyFilter::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::ShortcutOverride) return false;
  auto* widget = qobject_cast<QWidget*>(watched);
  if (!widget || widget->window() != window_) return false;
  auto* key = static_cast<QKeyEvent*>(event);
  const bool undo = key->matches(QKeySequence::Undo);
  const bool redo = key->matches(QKeySequence::Redo) || key->keyCombination() == QKeyCombination(Qt::CTRL, Qt::Key_Y);
  if (!undo && !redo) return false;
  // A spin box takes the override for its line edit.
  QLineEdit* edit = qobject_cast<QLineEdit*>(widget);
  if (!edit)
    if (auto* spin = qobject_cast<QAbstractSpinBox*>(widget)) edit = spin->findChild<QLineEdit*>();
  if (!edit) return false;
  const bool own = undo ? edit->isUndoAvailable() : edit->isRedoAvailable();
  if (own) return false;
  // Not accepted: the shortcut map goes on to the window's Undo / Redo action.
  event->ignore();
  return true;
}

}  // namespace mpcui

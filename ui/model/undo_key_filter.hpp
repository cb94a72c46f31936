#pragma once
// Ctrl+Z / Ctrl+Shift+Z (and Ctrl+Y) in a focused text field or spin box of `window`: a field
// with an edit of its own to undo (redo) keeps the key, as every text field does; a field
// without one lets it through to the window's Undo (Redo), which undoes the scene edit.
// Installed on the application, it looks only at fields inside `window`.
#include <QObject>

class QUndoStack;
class QWidget;

namespace mpcui {

// The window's Undo and Redo actions (object names "undo", "redo") on `history`, with their
// shortcuts (Redo: Ctrl+Shift+Z and Ctrl+Y), and the UndoKeyFilter that hands them the fields' keys.
void addUndoActions(QWidget* window, QUndoStack* history);

class UndoKeyFilter : public QObject {
  Q_OBJECT

 public:
  explicit UndoKeyFilter(QWidget* window);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QWidget* window_;
};

}  // namespace mpcui

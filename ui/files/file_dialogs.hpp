#pragma once
// Every file dialog of the planner (Open, Save As, Import Mission, the exports) starts in one
// remembered folder: the folder of the last file chosen in any of them, or the user's documents
// folder (QStandardPaths::DocumentsLocation) the first time. Save dialogs suggest a file name
// made of the document's base name and what is saved ("paper-constraints-run.csv").
#include <QString>

class QWidget;

namespace mpcui {

// The folder the next dialog starts in (exists, or the home folder).
QString dialogFolder();
// Remembers the folder of `path` (a file chosen in a dialog) for the next dialog.
void rememberDialogFolder(const QString& path);
class DocumentFiles;
// The document whose name the save dialogs over `window` suggest (its file's base name, the
// display name or "untitled"), read when a dialog opens.
void setDialogDocument(QWidget* window, DocumentFiles* files);
QString documentBaseName(const QWidget* parent);
// `<base>-<what>.<suffix>` in the remembered folder; `what` empty: `<base>.<suffix>`.
QString suggestedSavePath(const QWidget* parent, const QString& what, const QString& suffix);

// A save dialog starting at `start` (a suggested path); without a typed suffix the chosen
// filter's is added. Empty when cancelled; otherwise the folder is remembered.
QString askSavePath(QWidget* parent, const QString& title, const QString& start, const QString& filters);
// An open dialog in the remembered folder. Empty when cancelled; otherwise the folder is remembered.
QString askOpenPath(QWidget* parent, const QString& title, const QString& filters);

}  // namespace mpcui

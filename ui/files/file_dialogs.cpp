#include "file_dialogs.hpp"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QRegularExpression>
#include <QSettings>
#include <QStandardPaths>
#include <QWidget>

#include "ui/model/document_files.hpp"

namespace mpcui {

namespace {
const char* const kFolderKey = "dialogFolder";
const char* const kDocumentProperty = "mpcDialogDocument";
}  // namespace

QString dialogFolder() {
  const QString remembered = QSettings().value(kFolderKey).toString();
  if (!remembered.isEmpty() && QFileInfo(remembered).isDir()) return remembered;
  const QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  if (!documents.isEmpty() && QFileInfo(documents).isDir()) return documents;
  return QDir::homePath();
}

void rememberDialogFolder(const QString& path) {
  if (path.isEmpty()) return;
  QSettings().setValue(kFolderKey, QFileInfo(path).absolutePath());
}

void setDialogDocument(QWidget* window, DocumentFiles* files) {
  if (window) window->window()->setProperty(kDocumentProperty, QVariant::fromValue<QObject*>(files));
}

QString documentBaseName(const QWidget* parent) {
  const auto* files =
      parent ? qobject_cast<const DocumentFiles*>(parent->window()->property(kDocumentProperty).value<QObject*>()) : nullptr;
  const QString base = files ? QFileInfo(files->documentName()).completeBaseName() : QString();
  return base.isEmpty() ? QStringLiteral("untitled") : base;
}

QString suggestedSavePath(const QWidget* parent, const QString& what, const QString& suffix) {
  const QString base = documentBaseName(parent);
  const QString name = what.isEmpty() ? base : base + QLatin1Char('-') + what;
  return QDir(dialogFolder()).filePath(name + QLatin1Char('.') + suffix);
}

QString askSavePath(QWidget* parent, const QString& title, const QString& start, const QString& filters) {
  QString chosen;
  QString path = QFileDialog::getSaveFileName(parent, title, start, filters, &chosen);
  if (path.isEmpty()) return path;
  rememberDialogFolder(path);
  if (!QFileInfo(path).suffix().isEmpty()) return path;
  // No suffix typed: the chosen filter's ("All files (*)" has none: the first filter's).
  static const QRegularExpression extension(QStringLiteral("\\*\\.(\\w+)"));
  QRegularExpressionMatch m = extension.match(chosen);
  if (!m.hasMatch()) m = extension.match(filters);
  return m.hasMatch() ? path + QLatin1Char('.') + m.captured(1) : path;
}

QString askOpenPath(QWidget* parent, const QString& title, const QString& filters) {
  const QString path = QFileDialog::getOpenFileName(parent, title, dialogFolder(), filters);
  rememberDialogFolder(path);
  return path;
}

}  // namespace mpcui

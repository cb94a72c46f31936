#include "exports.hpp"

#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QWidget>

#include "core/sim/run_csv.hpp"
#include "ui/files/write_file.hpp"
#include "ui/model/document_files.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/record_feed.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

Exports::Exports(RecordFeed* feed, SceneView* view, PlotsPanel* plots, QWidget* dialogParent)
    : QObject(dialogParent), feed_(feed), view_(view), plots_(plots), parent_(dialogParent) {}

void Exports::exportRunCsvDialog() {
  const QString path = askSavePath(parent_, tr("Export run"), suggestedSavePath(parent_, QStringLiteral("run"), QStringLiteral("csv")), tr("CSV (*.csv)"));
  if (!path.isEmpty()) exportRunCsv(path);
}

bool Exports::exportRunCsv(const QString& path) {
  feed_->poll();  // every sample published so far, not only those the last
                  // display tick saw
  const std::vector<mpc::SampleRecord>& records = feed_->records();
  if (records.empty()) {
    showError(parent_, tr("Nothing to export"),
              tr("The current run has no samples yet: start or step the simulation first."));
    return false;
  }
  std::string error;
  if (!mpc::writeRunCsv(records, path.toStdString(), &error)) {
    showError(parent_, tr("Cannot export run"),
              tr("%1\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(error)));
    return false;
  }
  emit message(tr("Wrote %1 samples to %2").arg(records.size()).arg(QDir::toNativeSeparators(path)), 8000);
  return true;
}

void Exports::exportViewPngDialog() {
  const QString path = askSavePath(parent_, tr("Export view"), suggestedSavePath(parent_, QStringLiteral("view"), QStringLiteral("png")), tr("PNG images (*.png)"));
  if (!path.isEmpty()) exportViewPng(path);
}

void Exports::exportPlotsDialog() {
  const QString path =
      askSavePath(parent_, tr("Export plots"), suggestedSavePath(parent_, QStringLiteral("plots"), QStringLiteral("png")), tr("PNG images (*.png);;SVG drawings (*.svg)"));
  if (!path.isEmpty()) exportPlots(path);
}

bool Exports::reportImageWrite(bool written, const QString& path, const QString& what, const QString& error) {
  if (!written) {
    showError(parent_, tr("Cannot export %1").arg(what),
              tr("Could not write %1\n\n%2\n\nAn existing file of that name is kept as it was.")
                  .arg(QDir::toNativeSeparators(path), error));
    return false;
  }
  emit message(tr("Saved the %1 to %2").arg(what, QDir::toNativeSeparators(path)), 8000);
  return true;
}

bool Exports::exportPlots(const QString& path) {
  const bool svg = QFileInfo(path).suffix().compare(QLatin1String("svg"), Qt::CaseInsensitive) == 0;
  QString error;
  const bool written = svg ? plots_->exportSvg(path, &error) : plots_->exportPng(path, &error);
  return reportImageWrite(written, path, tr("plots"), error);
}

bool Exports::exportPlotsPng(const QString& path) {
  QString error;
  const bool written = plots_->exportPng(path, &error);
  return reportImageWrite(written, path, tr("plots"), error);
}

bool Exports::exportViewPng(const QString& path) {
  QString error;
  const bool written = writePng(view_->renderImage(), path, &error);
  return reportImageWrite(written, path, tr("view"), error);
}

}  // namespace mpcui

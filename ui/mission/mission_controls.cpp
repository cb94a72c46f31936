#include "mission_controls.hpp"

#include "ui/status/fit_label.hpp"

#include <utility>

#include <QAction>
#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QStatusBar>

#include "core/io/obstacles_geojson.hpp"
#include "ui/mission/mission_actions.hpp"
#include "ui/model/document_files.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

MissionControls::MissionControls(ScenarioDocument* document, DocumentFiles* files, SceneView* view, QStatusBar* bar,
                                 RecordsFn flownRecords, QWidget* dialogParent)
    : QObject(dialogParent), document_(document), files_(files), parent_(dialogParent),
      flownRecords_(std::move(flownRecords)) {
  import_ = new QAction(tr("Import &Mission\xE2\x80\xA6"), this);
  import_->setStatusTip(tr("Open a QGroundControl mission (.plan or QGC WPL .waypoints) as a new scenario"));
  import_->setObjectName(QStringLiteral("importMission"));
  connect(import_, &QAction::triggered, this, &MissionControls::importDialog);
  importObstacles_ = new QAction(tr("Import &Obstacles\xE2\x80\xA6"), this);
  importObstacles_->setStatusTip(
      tr("Add a GeoJSON map's buildings (polygons: prisms from the ground) and masts (points with a radius) as obstacles"));
  importObstacles_->setObjectName(QStringLiteral("importObstacles"));
  connect(importObstacles_, &QAction::triggered, this, &MissionControls::importObstaclesDialog);
  export_ = new QAction(tr("Export Flown Path as M&ission\xE2\x80\xA6"), this);
  export_->setStatusTip(tr("Write the path the vehicle flew as a QGroundControl mission, obstacles as geofence circles"));
  export_->setObjectName(QStringLiteral("exportMission"));
  connect(export_, &QAction::triggered, this, &MissionControls::exportDialog);
  geoOrigin_ = new QAction(tr("&Geo Origin\xE2\x80\xA6"), this);
  geoOrigin_->setStatusTip(tr("Where the scenario's origin is on the globe (latitude, longitude, altitude AMSL)"));
  geoOrigin_->setObjectName(QStringLiteral("geoOrigin"));
  connect(geoOrigin_, &QAction::triggered, this, &MissionControls::editGeoOrigin);

  mission_ = new FitLabel(QString(), bar);
  mission_->setObjectName(QStringLiteral("missionLabel"));
  origin_ = new FitLabel(QString(), bar);
  origin_->setObjectName(QStringLiteral("geoOriginLabel"));
  pointer_ = new FitLabel(
      tr("The pointer on the edit plane: latitude, longitude, altitude AMSL (x, y, z without a geo origin)"), bar);
  pointer_->setObjectName(QStringLiteral("pointerLabel"));
  bar->addPermanentWidget(mission_);
  bar->addPermanentWidget(origin_);
  bar->addPermanentWidget(pointer_);

  connect(view, &SceneView::pointerMoved, this, [this](const std::optional<mpc::Vec3>& p) {
    pointer_->setFullText(pointerText(document_->scenario(), p));  // empty (hidden) off the view
  });
  connect(document_, &ScenarioDocument::geoOriginChanged, this, &MissionControls::refreshOrigin);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, [this] {
    refreshOrigin();
    // Any new document is not the imported mission any more; an import says so right after.
    notes_.clear();
    mission_->setFullText(QString());
  });
  // Saved as a scenario file, the document is that file now, not the imported mission.
  connect(files_, &DocumentFiles::titleChanged, this, [this] {
    if (!document_->filePath().isEmpty()) mission_->setFullText(QString());
  });
  connect(files_, &DocumentFiles::missionImported, this, &MissionControls::showImported);
  refreshOrigin();
}

void MissionControls::refreshOrigin() {
  const std::optional<mpc::GeoPoint>& o = document_->scenario().geoOrigin;
  origin_->setFullText(tr("origin %1").arg(geoOriginText(o)));
  origin_->setMeaning(
      (o ? tr("Geo origin of the local frame (x north, y east, z down): %1\u00b0, %2\u00b0, %3 m AMSL")
               .arg(o->latitude, 0, 'f', 8)
               .arg(o->longitude, 0, 'f', 8)
               .arg(o->altitude, 0, 'f', 3)
         : tr("No geo origin: a local-only scenario")) +
      tr("; Edit \xE2\x96\xB8 Geo Origin\xE2\x80\xA6 changes it"));
}

bool MissionControls::importFile(const QString& path) {
  QString error;
  if (files_->importMission(path, &error)) return true;
  emit message(tr("Mission not imported: %1").arg(error), 15000);
  return false;
}

void MissionControls::showImported(const QString& fileName, const QStringList& notes) {
  notes_ = notes;
  mission_->setMeaning(tr("Imported mission %1 (not saved: Save asks for a scenario file)\n%2")
                           .arg(fileName, notes_.isEmpty() ? tr("Every item was imported") : notes_.join(QLatin1Char('\n'))));
  mission_->setFullText(missionSummary(fileName, notes_));
}

void MissionControls::importDialog() {
  if (!files_->maybeDiscardChanges()) return;
  const QString path = askOpenPath(parent_, tr("Import mission"), tr("Missions (*.plan *.waypoints *.txt);;All files (*)"));
  if (path.isEmpty()) return;
  QString error;
  if (!files_->importMission(path, &error)) {
    QMessageBox::warning(parent_, tr("Cannot import mission"),
                         tr("%1\n\n%2\n\nThe current scenario is kept.").arg(QDir::toNativeSeparators(path), error));
  }
}

bool MissionControls::importObstaclesFile(const QString& path, QString* error) {
  const mpc::MapObstacles map = mpc::loadMapObstaclesFile(path.toStdString(), document_->scenario());
  const QString name = QFileInfo(path).fileName();
  if (!map.ok) {
    if (error) *error = QString::fromStdString(map.error);
    emit message(tr("Obstacles not imported: %1").arg(QString::fromStdString(map.error)), 15000);
    return false;
  }
  if (!document_->addObstacles(map.obstacles, tr("Import %1 obstacles from %2").arg(map.obstacles.size()).arg(name))) return false;
  QStringList notes;
  for (const std::string& w : map.warnings) notes << QString::fromStdString(w);
  emit message(notes.isEmpty() ? tr("Imported %1 obstacles from %2").arg(map.obstacles.size()).arg(name)
                               : tr("Imported %1 obstacles from %2: %3").arg(map.obstacles.size()).arg(name, notes.join(QStringLiteral("; "))),
               15000);
  return true;
}

bool MissionControls::ensureGeoOrigin(const QString& title) {
  if (document_->scenario().geoOrigin) return true;
  std::optional<mpc::GeoPoint> origin;
  if (!askGeoOrigin(parent_, title, std::nullopt, false, &origin) || !origin) return false;
  document_->setGeoOrigin(origin);
  return true;
}

void MissionControls::importObstaclesDialog() {
  if (!ensureGeoOrigin(tr("Geo origin for the map"))) return;
  const QString path = askOpenPath(parent_, tr("Import obstacles"), tr("GeoJSON maps (*.geojson *.json);;All files (*)"));
  if (path.isEmpty()) return;
  QString error;
  if (!importObstaclesFile(path, &error))
    QMessageBox::warning(parent_, tr("Cannot import obstacles"), tr("%1\n\n%2").arg(QDir::toNativeSeparators(path), error));
}

bool MissionControls::exportTo(const QString& path, double tolerance) {
  const mpc::Scenario& s = document_->scenario();
  if (!s.geoOrigin) {
    emit message(tr("Export refused: the scenario has no geo origin (Edit \xE2\x96\xB8 Geo Origin\xE2\x80\xA6)"), 12000);
    return false;
  }
  bool ok = false;
  const QString text = exportFlownPath(s, flownRecords_ ? flownRecords_() : std::vector<mpc::SampleRecord>{},
                                       *s.geoOrigin, path, tolerance, &ok);
  emit message(text, 15000);
  return ok;
}

void MissionControls::exportDialog() {
  if (!ensureGeoOrigin(tr("Geo origin for the export"))) return;
  const QString path = askSavePath(parent_, tr("Export flown path as mission"),
                                   suggestedSavePath(parent_, QStringLiteral("flown"), QStringLiteral("plan")),
                                   tr("QGroundControl plan (*.plan);;QGC WPL waypoints (*.waypoints)"));
  if (path.isEmpty()) return;
  if (!exportTo(path)) QMessageBox::warning(parent_, tr("Cannot export mission"), tr("The flown path was not written: see the status bar."));
}

void MissionControls::editGeoOrigin() {
  std::optional<mpc::GeoPoint> origin;
  if (askGeoOrigin(parent_, tr("Geo origin"), document_->scenario().geoOrigin, true, &origin)) document_->setGeoOrigin(origin);
}

}  // namespace mpcui

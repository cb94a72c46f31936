#pragma once
// The planner's mission controls: File ▸ Import Mission…, File ▸ Export Flown Path as Mission…,
// Edit ▸ Geo Origin…, and three permanent status bar labels (the pointer's latitude / longitude /
// altitude on the edit plane, the geo origin, the imported mission's name and notes). The window
// only puts the actions (objectNames importMission, exportMission, geoOrigin) in its menus; a
// mission is opened by DocumentFiles::importMission, the same path as File ▸ Open and the command
// line, and the labels follow DocumentFiles::missionImported.
#include <functional>
#include <vector>

#include <QObject>
#include <QStringList>

#include "core/sim/sample_record.hpp"

class QAction;
class QStatusBar;
class QWidget;

namespace mpcui {

class FitLabel;

class DocumentFiles;
class ScenarioDocument;
class SceneView;

class MissionControls : public QObject {
  Q_OBJECT

 public:
  using RecordsFn = std::function<std::vector<mpc::SampleRecord>()>;  // the current run's records
  MissionControls(ScenarioDocument* document, DocumentFiles* files, SceneView* view, QStatusBar* bar,
                  RecordsFn flownRecords, QWidget* dialogParent);

  QAction* importAction() const { return import_; }
  QAction* exportAction() const { return export_; }
  QAction* geoOriginAction() const { return geoOrigin_; }

  // Without dialogs (the command line, tests). The document is untouched by a refusal.
  bool importFile(const QString& path);
  bool exportTo(const QString& path, double tolerance = 0.05);
  // A GeoJSON map's buildings and masts added as obstacles (one undo step), placed through the
  // scenario's geo origin; false with the message when refused (nothing added).
  bool importObstaclesFile(const QString& path, QString* error = nullptr);
  // The notes of the last import (items skipped, fences not enforced), one line each.
  const QStringList& notes() const { return notes_; }

  FitLabel* pointerLabel() const { return pointer_; }
  FitLabel* originLabel() const { return origin_; }
  FitLabel* missionLabel() const { return mission_; }

 signals:
  void message(const QString& text, int timeoutMs);

 private:
  void importDialog();
  // The scenario's geo origin, asked for (titled `title`) when it has none; false: none given.
  bool ensureGeoOrigin(const QString& title);
  void importObstaclesDialog();
  void exportDialog();
  void editGeoOrigin();
  void refreshOrigin();
  void showImported(const QString& fileName, const QStringList& notes);

  ScenarioDocument* document_;
  DocumentFiles* files_;
  QWidget* parent_;
  RecordsFn flownRecords_;
  QAction* import_ = nullptr;
  QAction* importObstacles_ = nullptr;
  QAction* export_ = nullptr;
  QAction* geoOrigin_ = nullptr;
  FitLabel* pointer_ = nullptr;
  FitLabel* origin_ = nullptr;
  FitLabel* mission_ = nullptr;
  QStringList notes_;
};

}  // namespace mpcui

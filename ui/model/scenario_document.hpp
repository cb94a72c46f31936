#pragma once
// The editable scenario. Every edit of the GUI (mouse tools, side panel, file menu) goes through
// this object, which validates it, stores it and announces it; the scene, the panel and the
// simulation worker only listen. Keeping one entry point is what will let an undo stack be added
// later without touching the tools.
#include <QObject>
#include <QString>

#include "core/scenario.hpp"

namespace mpcui {

class ScenarioDocument : public QObject {
  Q_OBJECT

 public:
  explicit ScenarioDocument(QObject* parent = nullptr);

  const mpc::Scenario& scenario() const { return scenario_; }
  const QString& filePath() const { return filePath_; }
  bool isModified() const { return modified_; }
  void setFilePath(const QString& path);
  void setModified(bool modified);

  // Replaces everything (new/open); clears the selection and the modified flag. `displayName`
  // titles a document that has no file of its own yet (e.g. the built-in paper scenario).
  void replace(const mpc::Scenario& scenario, const QString& filePath, const QString& displayName = QString());
  const QString& displayName() const { return displayName_; }

  // Reference path. A path keeps at least two waypoints: removal below that is refused.
  // Consecutive waypoints closer than kMinSegment would make a zero-length segment (no
  // direction to fly): such an add/insert is refused (-1/false) and such a move ignored.
  static constexpr int kMinWaypoints = 2;
  static constexpr double kMinSegment = 0.01;  // m
  int addWaypoint(const mpc::Vec3& p);  // appended; returns its index, or -1 when refused
  bool insertWaypoint(int index, const mpc::Vec3& p);
  bool moveWaypoint(int index, const mpc::Vec3& p);
  bool removeWaypoint(int index);
  void setReferenceSpeed(double speed);
  void setReferenceYaw(double yaw);

  // Obstacles.
  int addObstacle(const mpc::Obstacle& obstacle);  // returns its index
  void setObstacle(int index, const mpc::Obstacle& obstacle);
  void moveObstacle(int index, const mpc::Vec3& center);
  bool removeObstacle(int index);

  // Settings that the worker applies live.
  void setAvoidance(mpc::AvoidanceMode mode);
  void setPositionParams(const mpc::PositionMpcParams& params);
  void setAttitudeParams(const mpc::AttitudeMpcParams& params);
  void setDetectionRange(double range);
  void setDuration(double duration);
  // Settings that change the problem's structure: the run restarts.
  void setStructure(double sampleTime, double positionHorizon, double attitudeHorizon);

  // Selection (not part of the saved scenario). -1 = none. Selecting one kind clears the other.
  int selectedObstacle() const { return selectedObstacle_; }
  int selectedWaypoint() const { return selectedWaypoint_; }
  void selectObstacle(int index);
  void selectWaypoint(int index);
  void clearSelection();

 signals:
  void scenarioReplaced();
  void referenceChanged();
  void obstaclesChanged();
  void avoidanceChanged();
  void positionParamsChanged();
  void attitudeParamsChanged();
  void detectionRangeChanged();
  void durationChanged();
  void structureChanged();
  void selectionChanged();
  void modifiedChanged(bool modified);

 private:
  void touched();
  bool validWaypoint(int index) const;
  bool validObstacle(int index) const;
  // Whether `p` at position `index` of `w` (already in place) keeps every segment long enough.
  static bool segmentsOk(const std::vector<mpc::Vec3>& w, size_t index);

  mpc::Scenario scenario_;
  QString filePath_;
  QString displayName_;
  bool modified_ = false;
  int selectedObstacle_ = -1;
  int selectedWaypoint_ = -1;
};

}  // namespace mpcui

#pragma once
// The editable scenario. Every edit of the GUI (mouse tools, side panel, file menu) goes through
// this object, which validates it, stores it and announces it; the scene, the panel and the
// simulation worker only listen. Each accepted edit is an undo command holding the scenario before
// and after, so undo and redo announce themselves through the very signals the edit used and
// reach the scene, the panel and the running simulation the same way.
#include <QObject>
#include <QString>

#include <string>
#include <utility>
#include <vector>

#include "core/io/scenario.hpp"
#include "ui/model/change_set.hpp"

class QUndoStack;

namespace mpcui {

class ScenarioEditCommand;

class ScenarioDocument : public QObject {
  Q_OBJECT

 public:
  explicit ScenarioDocument(QObject* parent = nullptr);

  const mpc::Scenario& scenario() const { return scenario_; }
  const QString& filePath() const { return filePath_; }
  bool isModified() const { return modified_; }
  void setFilePath(const QString& path);
  // false marks the current undo state as the saved one; true forces "modified" until then.
  void setModified(bool modified);

  // Undo history of the edits; cleared by replace(). Its clean state is the saved state.
  QUndoStack* undoStack() const { return undoStack_; }
  // Every edit between begin and end (a mouse drag, a slider gesture) is one undo step, named
  // after its first edit. Nesting is counted; an unmatched end is ignored.
  void beginGesture();
  void endGesture();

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
  // Several waypoints at once (the mission table's rows), one undo step. Refused (false) when
  // fewer than kMinWaypoints would remain or a remaining segment would be shorter than kMinSegment.
  bool removeWaypoints(std::vector<int> indices);
  // Inserts a copy of each waypoint halfway along the segment that leaves it (for the last one,
  // three quarters along the segment that reaches it: a copy on the spot would be a zero-length
  // segment), keeping the split segment's speed on both halves; one undo step. Returns the copies'
  // indices, empty when refused.
  std::vector<int> duplicateWaypoints(std::vector<int> indices);
  // What a refused removal tells the operator.
  static QString tooFewWaypointsMessage();
  // Speed (m/s) of segment `index`, from waypoint `index` to `index + 1` (reference.segment_speeds);
  // false when refused (editRefused says why, e.g. a speed <= 0).
  bool setSegmentSpeed(int index, double speed);

  // Obstacles.
  int addObstacle(const mpc::Obstacle& obstacle);  // returns its index, or -1 when refused
  // Appended, one undo step named `what` (an import); false when refused.
  bool addObstacles(const std::vector<mpc::Obstacle>& obstacles, const QString& what);
  void setObstacle(int index, const mpc::Obstacle& obstacle, const QString& what = QString());
  void moveObstacle(int index, const mpc::Vec3& center);
  bool removeObstacle(int index);
  // Several obstacles at once, one undo step.
  bool removeObstacles(std::vector<int> indices);
  // Appends a copy of each, beside it (east by two radii: a copy on the spot could not be told
  // apart or picked), one undo step. Returns the copies' indices, empty when refused.
  std::vector<int> duplicateObstacles(std::vector<int> indices);

  // Inclusion fences (boundaries), one undo step each; refused (-1 / false) as the loader refuses
  // a polygon (fewer than 3 corners, crossing edges).
  int addBoundary(const mpc::Boundary& boundary);  // appended; returns its index, or -1 when refused
  bool removeBoundary(int index);
  // Replaces fence `index` (a corner dragged), named "Change `what` of fence #n"; false when refused.
  bool setBoundary(int index, const mpc::Boundary& boundary, const QString& what);

  // The wind's gusts (environment.wind.gusts), one undo step each; a change restarts the run.
  int addGust(const mpc::Gust& gust);  // appended; returns its index, or -1 when refused
  bool removeGust(int index);

  // Any settings of the description (core/io/settings.hpp) by concrete path, as one undo step named
  // "Change `what`" (the panel passes the description's label). Values equal to the current ones
  // are no edit (true, nothing recorded); an unknown path or a scenario the loader would refuse is
  // refused (false, editRefused). The change set follows the records: the part of the scenario a
  // path lies in ("position_mpc.k1": PositionParams, "vehicle.mass": Settings), and Structure for a
  // setting whose change restarts the run ("sample_time", the horizons, "vehicle.mass").
  bool setSettings(const std::vector<std::pair<std::string, double>>& values, const QString& what);
  // Where the local frame sits on the globe (nullopt: a local-only scenario). No effect on a run.
  void setGeoOrigin(const std::optional<mpc::GeoPoint>& origin);

  // Selection (not part of the saved scenario). -1 = none. Selecting one kind clears the others.
  int selectedObstacle() const { return selectedObstacle_; }
  int selectedWaypoint() const { return selectedWaypoint_; }
  int selectedBoundary() const { return selectedBoundary_; }  // an inclusion fence
  void selectObstacle(int index);
  void selectWaypoint(int index);
  void selectBoundary(int index);
  void clearSelection();

 signals:
  // Every change of the scenario (an edit, its undo or redo, a replacement), with what changed:
  // the one signal the simulation worker follows. The signals below say the same per kind, for
  // the views that redraw one part.
  void changed(const mpcui::ChangeSet& changes);
  void scenarioReplaced();
  void referenceChanged();
  void obstaclesChanged();
  void positionParamsChanged();
  void geoOriginChanged();
  void boundariesChanged();
  void selectionChanged();
  void modifiedChanged(bool modified);
  // After an undo or a redo (not after the edit itself), once its own signals went out: for
  // widgets that show values they otherwise only write, such as the side panel's fields.
  void historyApplied();
  // An edit was refused because the scenario would break a rule of the file format (every rule
  // of mpc::validateScenario, e.g. alpha < 1, radius > 0); `message` names the edit and the field.
  void editRefused(const QString& message);

 private:
  friend class ScenarioEditCommand;
  // What an edit announces (on redo and on undo alike).
  using Change = ChangeSet::Kind;
  static constexpr Change Reference = ChangeSet::Reference, Obstacles = ChangeSet::Obstacles,
                          PositionParams = ChangeSet::PositionParams, GeoOrigin = ChangeSet::GeoOrigin,
                          Settings = ChangeSet::Settings, Boundaries = ChangeSet::Boundaries;
  struct Selection {
    int obstacle = -1;
    int waypoint = -1;
    int boundary = -1;
  };
  Selection selection() const { return {selectedObstacle_, selectedWaypoint_, selectedBoundary_}; }
  // Selects exactly `next` (one kind at most), announcing it when it moved.
  void select(Selection next);
  // Records `next` (with `selection` after it) as one undo step and applies it.
  // false (and editRefused) when `next` is not a valid scenario: nothing changes then.
  bool commit(const QString& text, unsigned changes, const mpc::Scenario& next, Selection selection);
  bool commit(const QString& text, unsigned changes, const mpc::Scenario& next) {
    return commit(text, changes, next, selection());
  }
  void apply(const mpc::Scenario& scenario, Selection selection, unsigned changes);
  QString obstacleName(int index) const;
  void setModifiedFlag(bool modified);
  bool validWaypoint(int index) const;
  bool validObstacle(int index) const;
  bool validBoundary(int index) const;
  // Whether `p` at position `index` of `w` (already in place) keeps every segment long enough.
  static bool segmentsOk(const std::vector<mpc::Vec3>& w, size_t index);

  mpc::Scenario scenario_;
  QString filePath_;
  QString displayName_;
  bool modified_ = false;
  QUndoStack* undoStack_ = nullptr;
  int gestureDepth_ = 0;
  quint64 gesture_ = 0;  // id of the open gesture, 0 = none
  quint64 lastGesture_ = 0;
  int selectedObstacle_ = -1;
  int selectedWaypoint_ = -1;
  int selectedBoundary_ = -1;
};

}  // namespace mpcui

#include "scenario_document.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <QUndoCommand>
#include <QUndoStack>

#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"

namespace mpcui {

// Holds whole scenarios: they are a few hundred bytes, and a snapshot cannot get out of step with
// an index shifted by another edit the way a replayed "insert at i" could.
class ScenarioEditCommand : public QUndoCommand {
 public:
  ScenarioEditCommand(ScenarioDocument* document, const QString& text, unsigned changes, mpc::Scenario before,
                      ScenarioDocument::Selection selectionBefore, mpc::Scenario after,
                      ScenarioDocument::Selection selectionAfter, quint64 gesture)
      : QUndoCommand(text),
        document_(document),
        changes_(changes),
        before_(std::move(before)),
        after_(std::move(after)),
        selectionBefore_(selectionBefore),
        selectionAfter_(selectionAfter),
        gesture_(gesture) {}

  void undo() override {
    document_->apply(before_, selectionBefore_, changes_);
    emit document_->historyApplied();
  }
  void redo() override {
    document_->apply(after_, selectionAfter_, changes_);
    // The push itself runs redo(): only a later redo is history.
    if (pushed_) emit document_->historyApplied();
    pushed_ = true;
  }
  int id() const override { return 1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const ScenarioEditCommand*>(other);
    if (gesture_ == 0 || o->gesture_ != gesture_) return false;
    after_ = o->after_;
    selectionAfter_ = o->selectionAfter_;
    changes_ |= o->changes_;
    return true;
  }

 private:
  ScenarioDocument* document_;
  unsigned changes_;
  mpc::Scenario before_, after_;
  ScenarioDocument::Selection selectionBefore_, selectionAfter_;
  quint64 gesture_;
  bool pushed_ = false;
};

ScenarioDocument::ScenarioDocument(QObject* parent)
    : QObject(parent), scenario_(mpc::paperScenario()), undoStack_(new QUndoStack(this)) {
  connect(undoStack_, &QUndoStack::cleanChanged, this, [this](bool clean) { setModifiedFlag(!clean); });
}

void ScenarioDocument::setFilePath(const QString& path) { filePath_ = path; }

void ScenarioDocument::setModifiedFlag(bool modified) {
  if (modified_ == modified) return;
  modified_ = modified;
  emit modifiedChanged(modified_);
}

void ScenarioDocument::setModified(bool modified) {
  if (!modified) undoStack_->setClean();
  setModifiedFlag(modified);
}

void ScenarioDocument::beginGesture() {
  if (gestureDepth_++ == 0) gesture_ = ++lastGesture_;
}

void ScenarioDocument::endGesture() {
  if (gestureDepth_ == 0) return;
  if (--gestureDepth_ == 0) gesture_ = 0;
}

bool ScenarioDocument::commit(const QString& text, unsigned changes, const mpc::Scenario& next, Selection selection) {
  // The last line of defence: whatever a widget or a tool lets through, a scenario the loader
  // would refuse never reaches the history, the view or the simulation.
  if (const std::string invalid = mpc::validateScenario(next); !invalid.empty()) {
    emit editRefused(QStringLiteral("%1 refused: %2").arg(text, QString::fromStdString(invalid)));
    return false;
  }
  undoStack_->push(new ScenarioEditCommand(this, text, changes, scenario_, this->selection(),
                                           next, selection, gesture_));
  return true;
}

void ScenarioDocument::apply(const mpc::Scenario& scenario, Selection selection, unsigned changes) {
  scenario_ = scenario;
  // The selection may have moved on since the command was recorded: keep only what still exists.
  if (!validObstacle(selection.obstacle)) selection.obstacle = -1;
  if (!validWaypoint(selection.waypoint)) selection.waypoint = -1;
  if (!validBoundary(selection.boundary)) selection.boundary = -1;
  const bool selectionMoved = selection.obstacle != selectedObstacle_ || selection.waypoint != selectedWaypoint_ ||
                              selection.boundary != selectedBoundary_;
  selectedObstacle_ = selection.obstacle;
  selectedWaypoint_ = selection.waypoint;
  selectedBoundary_ = selection.boundary;
  emit changed(ChangeSet{changes, false});
  if (changes & Reference) emit referenceChanged();
  if (changes & Obstacles) emit obstaclesChanged();
  if (changes & PositionParams) emit positionParamsChanged();
  if (changes & GeoOrigin) emit geoOriginChanged();
  if (changes & Boundaries) emit boundariesChanged();
  if (selectionMoved) emit selectionChanged();
}

QString ScenarioDocument::obstacleName(int index) const {
  if (!validObstacle(index)) return QStringLiteral("obstacle #%1").arg(index + 1);
  return QStringLiteral("%1 #%2").arg(QLatin1String(mpc::toString(scenario_.obstacles[static_cast<size_t>(index)].shape))).arg(index + 1);
}

bool ScenarioDocument::validWaypoint(int index) const {
  return index >= 0 && index < static_cast<int>(scenario_.reference.waypoints.size());
}

bool ScenarioDocument::validObstacle(int index) const {
  return index >= 0 && index < static_cast<int>(scenario_.obstacles.size());
}

bool ScenarioDocument::validBoundary(int index) const {
  return index >= 0 && index < static_cast<int>(scenario_.boundaries.size());
}

void ScenarioDocument::replace(const mpc::Scenario& scenario, const QString& filePath, const QString& displayName) {
  // Commands hold scenarios of the old document: none of them applies to the new one.
  undoStack_->clear();
  gestureDepth_ = 0;
  gesture_ = 0;
  scenario_ = scenario;
  filePath_ = filePath;
  displayName_ = displayName;
  selectedObstacle_ = -1;
  selectedWaypoint_ = -1;
  selectedBoundary_ = -1;
  emit changed(ChangeSet{0, true});
  emit scenarioReplaced();
  emit selectionChanged();
  modified_ = true;  // force the signal so that titles refresh
  setModified(false);
}

bool ScenarioDocument::segmentsOk(const std::vector<mpc::Vec3>& w, size_t index) {
  if (index > 0 && (w[index] - w[index - 1]).norm() < kMinSegment) return false;
  if (index + 1 < w.size() && (w[index + 1] - w[index]).norm() < kMinSegment) return false;
  return true;
}

int ScenarioDocument::addWaypoint(const mpc::Vec3& p) {
  const auto& w = scenario_.reference.waypoints;
  if (!p.allFinite() || (!w.empty() && (p - w.back()).norm() < kMinSegment)) return -1;
  mpc::Scenario next = scenario_;
  next.reference.waypoints.push_back(p);
  const int index = static_cast<int>(next.reference.waypoints.size()) - 1;
  return commit(QStringLiteral("Add waypoint #%1").arg(index + 1), Reference, next) ? index : -1;
}

bool ScenarioDocument::insertWaypoint(int index, const mpc::Vec3& p) {
  if (!p.allFinite()) return false;
  mpc::Scenario next = scenario_;
  auto& w = next.reference.waypoints;
  index = std::clamp(index, 0, static_cast<int>(w.size()));
  mpc::insertWaypoint(next.reference, static_cast<size_t>(index), p);  // its hold and speed stay in step
  if (!segmentsOk(w, static_cast<size_t>(index))) return false;
  Selection selection = this->selection();
  if (selection.waypoint >= index) ++selection.waypoint;
  return commit(QStringLiteral("Insert waypoint #%1").arg(index + 1), Reference, next, selection);
}

bool ScenarioDocument::moveWaypoint(int index, const mpc::Vec3& p) {
  if (!validWaypoint(index) || !p.allFinite()) return false;
  mpc::Scenario next = scenario_;
  auto& w = next.reference.waypoints;
  if (w[static_cast<size_t>(index)] == p) return true;
  w[static_cast<size_t>(index)] = p;
  if (!segmentsOk(w, static_cast<size_t>(index))) return false;
  return commit(QStringLiteral("Move waypoint #%1").arg(index + 1), Reference, next);
}

bool ScenarioDocument::removeWaypoint(int index) {
  if (!validWaypoint(index) || static_cast<int>(scenario_.reference.waypoints.size()) <= kMinWaypoints) return false;
  mpc::Scenario next = scenario_;
  mpc::removeWaypoint(next.reference, static_cast<size_t>(index));
  Selection selection = this->selection();
  if (selection.waypoint == index)
    selection.waypoint = -1;
  else if (selection.waypoint > index)
    --selection.waypoint;
  return commit(QStringLiteral("Delete waypoint #%1").arg(index + 1), Reference, next, selection);
}

namespace {
// `indices` sorted, without repeats and without any outside [0, count).
std::vector<int> validIndices(std::vector<int> indices, int count) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  indices.erase(std::remove_if(indices.begin(), indices.end(), [count](int i) { return i < 0 || i >= count; }),
                indices.end());
  return indices;
}

// "waypoint #3" or "3 waypoints".
QString countedName(const std::vector<int>& indices, const QString& one, const QString& many) {
  return indices.size() == 1 ? QStringLiteral("%1 #%2").arg(one).arg(indices.front() + 1)
                             : QStringLiteral("%1 %2").arg(indices.size()).arg(many);
}

// The selected index after the items at `removed` (sorted) are gone: -1 when it was one of them.
int indexAfterRemoval(int selected, const std::vector<int>& removed) {
  if (selected < 0 || std::binary_search(removed.begin(), removed.end(), selected)) return -1;
  return selected - static_cast<int>(std::lower_bound(removed.begin(), removed.end(), selected) - removed.begin());
}
}  // namespace

QString ScenarioDocument::tooFewWaypointsMessage() {
  return QStringLiteral("A path needs at least %1 waypoints: add one before deleting this one.").arg(kMinWaypoints);
}

bool ScenarioDocument::removeWaypoints(std::vector<int> indices) {
  const auto& current = scenario_.reference.waypoints;
  indices = validIndices(std::move(indices), static_cast<int>(current.size()));
  if (indices.empty() || static_cast<int>(current.size() - indices.size()) < kMinWaypoints) return false;
  mpc::Scenario next = scenario_;
  for (auto i = indices.rbegin(); i != indices.rend(); ++i) mpc::removeWaypoint(next.reference, static_cast<size_t>(*i));
  const auto& w = next.reference.waypoints;
  for (size_t i = 0; i < w.size(); ++i)
    if (!segmentsOk(w, i)) return false;
  Selection selection = this->selection();
  selection.waypoint = indexAfterRemoval(selectedWaypoint_, indices);
  return commit(QStringLiteral("Delete %1").arg(countedName(indices, QStringLiteral("waypoint"), QStringLiteral("waypoints"))),
                Reference, next, selection);
}

std::vector<int> ScenarioDocument::duplicateWaypoints(std::vector<int> indices) {
  const auto& w = scenario_.reference.waypoints;
  const int n = static_cast<int>(w.size());
  indices = validIndices(std::move(indices), n);
  if (indices.empty() || n < 2) return {};
  mpc::Scenario next = scenario_;
  std::vector<bool> copy(w.size(), false);  // parallel to next's waypoints: which ones are the copies
  // From the back, so that the original indices still hold for the insertions left to make.
  for (auto it = indices.rbegin(); it != indices.rend(); ++it) {
    const auto i = static_cast<size_t>(*it);
    const bool last = *it == n - 1;
    const mpc::Vec3 p = last ? mpc::Vec3(w[i - 1] + 0.75 * (w[i] - w[i - 1])) : mpc::Vec3(0.5 * (w[i] + w[i + 1]));
    const size_t at = last ? i : i + 1;
    mpc::insertWaypoint(next.reference, at, p);
    copy.insert(copy.begin() + static_cast<std::ptrdiff_t>(at), true);
  }
  std::vector<int> copies;
  for (size_t i = 0; i < copy.size(); ++i) {
    if (!segmentsOk(next.reference.waypoints, i)) return {};
    if (copy[i]) copies.push_back(static_cast<int>(i));
  }
  Selection selection = this->selection();
  if (selection.waypoint >= 0)  // the same waypoint, wherever the copies pushed it
    for (size_t i = 0, original = 0; i < copy.size(); ++i)
      if (!copy[i] && static_cast<int>(original++) == selectedWaypoint_) {
        selection.waypoint = static_cast<int>(i);
        break;
      }
  const QString name = countedName(indices, QStringLiteral("waypoint"), QStringLiteral("waypoints"));
  return commit(QStringLiteral("Duplicate %1").arg(name), Reference, next, selection) ? copies : std::vector<int>{};
}

bool ScenarioDocument::setSegmentSpeed(int index, double speed) {
  if (index < 0 || index + 1 >= static_cast<int>(scenario_.reference.waypoints.size())) return false;
  const auto i = static_cast<size_t>(index);
  if (scenario_.reference.segmentSpeed(i) == speed) return true;
  mpc::Scenario next = scenario_;
  auto& speeds = next.reference.segmentSpeeds;
  if (speeds.size() <= i) speeds.resize(i + 1, next.reference.speed);  // missing entries fly `speed`
  speeds[i] = speed;
  return commit(QStringLiteral("Change speed of segment #%1").arg(index + 1), Reference, next);
}

int ScenarioDocument::addObstacle(const mpc::Obstacle& obstacle) {
  mpc::Scenario next = scenario_;
  next.obstacles.push_back(obstacle);
  const int index = static_cast<int>(next.obstacles.size()) - 1;
  const bool done =
      commit(QStringLiteral("Place %1 #%2").arg(QLatin1String(mpc::toString(obstacle.shape))).arg(index + 1), Obstacles, next);
  return done ? index : -1;
}

bool ScenarioDocument::addObstacles(const std::vector<mpc::Obstacle>& obstacles, const QString& what) {
  mpc::Scenario next = scenario_;
  next.obstacles.insert(next.obstacles.end(), obstacles.begin(), obstacles.end());
  return commit(what, Obstacles, next);
}

int ScenarioDocument::addBoundary(const mpc::Boundary& boundary) {
  mpc::Scenario next = scenario_;
  next.boundaries.push_back(boundary);
  const int index = static_cast<int>(next.boundaries.size()) - 1;
  return commit(QStringLiteral("Draw fence #%1").arg(index + 1), Boundaries, next) ? index : -1;
}

bool ScenarioDocument::removeBoundary(int index) {
  if (!validBoundary(index)) return false;
  mpc::Scenario next = scenario_;
  next.boundaries.erase(next.boundaries.begin() + index);
  Selection selection = this->selection();
  selection.boundary = indexAfterRemoval(selectedBoundary_, {index});
  return commit(QStringLiteral("Delete fence #%1").arg(index + 1), Boundaries, next, selection);
}

bool ScenarioDocument::setBoundary(int index, const mpc::Boundary& boundary, const QString& what) {
  if (!validBoundary(index)) return false;
  if (scenario_.boundaries[static_cast<size_t>(index)] == boundary) return true;
  mpc::Scenario next = scenario_;
  next.boundaries[static_cast<size_t>(index)] = boundary;
  return commit(QStringLiteral("Change %1 of fence #%2").arg(what).arg(index + 1), Boundaries, next);
}

void ScenarioDocument::setObstacle(int index, const mpc::Obstacle& obstacle, const QString& what) {
  if (!validObstacle(index)) return;
  mpc::Scenario next = scenario_;
  mpc::Obstacle& o = next.obstacles[static_cast<size_t>(index)];
  const bool onlyRadius = o.radius != obstacle.radius && o.center == obstacle.center && o.shape == obstacle.shape;
  o = obstacle;
  const QString text = !what.isEmpty() ? QStringLiteral("Change %1 of %2").arg(what, obstacleName(index))
                       : onlyRadius    ? QStringLiteral("Resize %1").arg(obstacleName(index))
                                       : QStringLiteral("Edit %1").arg(obstacleName(index));
  commit(text, Obstacles, next);
}

void ScenarioDocument::moveObstacle(int index, const mpc::Vec3& center) {
  if (!validObstacle(index) || !center.allFinite()) return;
  if (scenario_.obstacles[static_cast<size_t>(index)].center == center) return;
  mpc::Scenario next = scenario_;
  next.obstacles[static_cast<size_t>(index)].center = center;
  commit(QStringLiteral("Move %1").arg(obstacleName(index)), Obstacles, next);
}

bool ScenarioDocument::removeObstacle(int index) {
  if (!validObstacle(index)) return false;
  const QString text = QStringLiteral("Delete %1").arg(obstacleName(index));
  mpc::Scenario next = scenario_;
  next.obstacles.erase(next.obstacles.begin() + index);
  Selection selection = this->selection();
  if (selection.obstacle == index)
    selection.obstacle = -1;
  else if (selection.obstacle > index)
    --selection.obstacle;
  return commit(text, Obstacles, next, selection);
}

bool ScenarioDocument::removeObstacles(std::vector<int> indices) {
  indices = validIndices(std::move(indices), static_cast<int>(scenario_.obstacles.size()));
  if (indices.empty()) return false;
  const QString text = indices.size() == 1 ? QStringLiteral("Delete %1").arg(obstacleName(indices.front()))
                                           : QStringLiteral("Delete %1 obstacles").arg(indices.size());
  mpc::Scenario next = scenario_;
  for (auto i = indices.rbegin(); i != indices.rend(); ++i) next.obstacles.erase(next.obstacles.begin() + *i);
  Selection selection = this->selection();
  selection.obstacle = indexAfterRemoval(selectedObstacle_, indices);
  return commit(text, Obstacles, next, selection);
}

std::vector<int> ScenarioDocument::duplicateObstacles(std::vector<int> indices) {
  indices = validIndices(std::move(indices), static_cast<int>(scenario_.obstacles.size()));
  if (indices.empty()) return {};
  const QString text = indices.size() == 1 ? QStringLiteral("Duplicate %1").arg(obstacleName(indices.front()))
                                           : QStringLiteral("Duplicate %1 obstacles").arg(indices.size());
  mpc::Scenario next = scenario_;
  std::vector<int> copies;
  for (int i : indices) {
    mpc::Obstacle o = scenario_.obstacles[static_cast<size_t>(i)];
    o.center.y() += 2.0 * o.radius;
    copies.push_back(static_cast<int>(next.obstacles.size()));
    next.obstacles.push_back(o);
  }
  return commit(text, Obstacles, next) ? copies : std::vector<int>{};
}

int ScenarioDocument::addGust(const mpc::Gust& gust) {
  mpc::Scenario next = scenario_;
  next.environment.wind.gusts.push_back(gust);
  const int index = static_cast<int>(next.environment.wind.gusts.size()) - 1;
  return commit(QStringLiteral("Add gust #%1").arg(index + 1), Settings, next) ? index : -1;
}

bool ScenarioDocument::removeGust(int index) {
  if (index < 0 || index >= static_cast<int>(scenario_.environment.wind.gusts.size())) return false;
  mpc::Scenario next = scenario_;
  next.environment.wind.gusts.erase(next.environment.wind.gusts.begin() + index);
  return commit(QStringLiteral("Remove gust #%1").arg(index + 1), Settings, next);
}

void ScenarioDocument::setGeoOrigin(const std::optional<mpc::GeoPoint>& origin) {
  if (origin == scenario_.geoOrigin) return;
  mpc::Scenario next = scenario_;
  next.geoOrigin = origin;
  commit(origin ? QStringLiteral("Change geo origin") : QStringLiteral("Remove geo origin"), GeoOrigin, next);
}

namespace {
// What an edit of a setting announces, from its record: the part of the scenario that holds it (the
// first step of its path: the views that draw one part listen to that part), and Structure when
// its record says a change restarts the run. The simulation decides live or restart itself, from
// the same record.
unsigned changeOf(const mpc::Setting& setting) {
  static const std::map<std::string, ChangeSet::Kind> parts{
      {"reference", ChangeSet::Reference},       {"obstacles", ChangeSet::Obstacles},
      {"avoidance", ChangeSet::Avoidance},       {"detection_range", ChangeSet::DetectionRange},
      {"duration", ChangeSet::Duration},         {"position_mpc", ChangeSet::PositionParams},
      {"attitude_mpc", ChangeSet::AttitudeParams}};
  const auto part = parts.find(setting.path.substr(0, setting.path.find_first_of(".[")));
  const unsigned kinds = part == parts.end() ? ChangeSet::Settings : part->second;
  return setting.apply == mpc::SettingApply::Restart ? kinds | ChangeSet::Structure : kinds;
}
}  // namespace

bool ScenarioDocument::setSettings(const std::vector<std::pair<std::string, double>>& values, const QString& what) {
  mpc::Scenario next = scenario_;
  unsigned changes = 0;
  for (const auto& [path, value] : values) {
    mpc::SettingRef ref;
    std::string error;
    if (!mpc::resolveSetting(next, path, &ref, &error)) {
      emit editRefused(QStringLiteral("Change %1 refused: %2").arg(what, QString::fromStdString(error)));
      return false;
    }
    const double old = mpc::settingValue(next, ref);
    if (old == value || (std::isnan(old) && std::isnan(value))) continue;
    mpc::setSettingValue(next, ref, value);
    changes |= changeOf(*ref.setting);
  }
  if (changes == 0) return true;
  return commit(QStringLiteral("Change %1").arg(what), changes, next);
}

void ScenarioDocument::select(Selection next) {
  if (next.obstacle == selectedObstacle_ && next.waypoint == selectedWaypoint_ && next.boundary == selectedBoundary_) return;
  selectedObstacle_ = next.obstacle;
  selectedWaypoint_ = next.waypoint;
  selectedBoundary_ = next.boundary;
  emit selectionChanged();
}

// Selecting none of one kind leaves a selection of another kind as it is.
void ScenarioDocument::selectObstacle(int index) {
  Selection next = selection();
  next.obstacle = -1;
  select(validObstacle(index) ? Selection{index, -1, -1} : next);
}

void ScenarioDocument::selectWaypoint(int index) {
  Selection next = selection();
  next.waypoint = -1;
  select(validWaypoint(index) ? Selection{-1, index, -1} : next);
}

void ScenarioDocument::selectBoundary(int index) {
  Selection next = selection();
  next.boundary = -1;
  select(validBoundary(index) ? Selection{-1, -1, index} : next);
}

void ScenarioDocument::clearSelection() { select({}); }

}  // namespace mpcui

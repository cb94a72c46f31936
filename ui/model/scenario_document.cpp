#include "scenario_document.hpp"

#include <algorithm>
#include <cmath>

namespace mpcui {

ScenarioDocument::ScenarioDocument(QObject* parent) : QObject(parent), scenario_(mpc::paperScenario()) {}

void ScenarioDocument::setFilePath(const QString& path) { filePath_ = path; }

void ScenarioDocument::setModified(bool modified) {
  if (modified_ == modified) return;
  modified_ = modified;
  emit modifiedChanged(modified_);
}

void ScenarioDocument::touched() { setModified(true); }

bool ScenarioDocument::validWaypoint(int index) const {
  return index >= 0 && index < static_cast<int>(scenario_.reference.waypoints.size());
}

bool ScenarioDocument::validObstacle(int index) const {
  return index >= 0 && index < static_cast<int>(scenario_.obstacles.size());
}

void ScenarioDocument::replace(const mpc::Scenario& scenario, const QString& filePath, const QString& displayName) {
  scenario_ = scenario;
  filePath_ = filePath;
  displayName_ = displayName;
  selectedObstacle_ = -1;
  selectedWaypoint_ = -1;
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
  auto& w = scenario_.reference.waypoints;
  if (!p.allFinite() || (!w.empty() && (p - w.back()).norm() < kMinSegment)) return -1;
  w.push_back(p);
  touched();
  emit referenceChanged();
  return static_cast<int>(w.size()) - 1;
}

bool ScenarioDocument::insertWaypoint(int index, const mpc::Vec3& p) {
  auto& w = scenario_.reference.waypoints;
  if (!p.allFinite()) return false;
  index = std::clamp(index, 0, static_cast<int>(w.size()));
  w.insert(w.begin() + index, p);
  if (!segmentsOk(w, static_cast<size_t>(index))) {
    w.erase(w.begin() + index);
    return false;
  }
  if (selectedWaypoint_ >= index) ++selectedWaypoint_;
  touched();
  emit referenceChanged();
  return true;
}

bool ScenarioDocument::moveWaypoint(int index, const mpc::Vec3& p) {
  if (!validWaypoint(index) || !p.allFinite()) return false;
  auto& w = scenario_.reference.waypoints;
  const mpc::Vec3 old = w[static_cast<size_t>(index)];
  w[static_cast<size_t>(index)] = p;
  if (!segmentsOk(w, static_cast<size_t>(index))) {
    w[static_cast<size_t>(index)] = old;
    return false;
  }
  touched();
  emit referenceChanged();
  return true;
}

bool ScenarioDocument::removeWaypoint(int index) {
  auto& w = scenario_.reference.waypoints;
  if (!validWaypoint(index) || static_cast<int>(w.size()) <= kMinWaypoints) return false;
  w.erase(w.begin() + index);
  if (selectedWaypoint_ == index) {
    selectedWaypoint_ = -1;
    emit selectionChanged();
  } else if (selectedWaypoint_ > index) {
    --selectedWaypoint_;
  }
  touched();
  emit referenceChanged();
  return true;
}

void ScenarioDocument::setReferenceSpeed(double speed) {
  if (!(speed > 0.0) || speed == scenario_.reference.speed) return;
  scenario_.reference.speed = speed;
  touched();
  emit referenceChanged();
}

void ScenarioDocument::setReferenceYaw(double yaw) {
  if (!std::isfinite(yaw) || yaw == scenario_.reference.yaw) return;
  scenario_.reference.yaw = yaw;
  touched();
  emit referenceChanged();
}

int ScenarioDocument::addObstacle(const mpc::Obstacle& obstacle) {
  scenario_.obstacles.push_back(obstacle);
  touched();
  emit obstaclesChanged();
  return static_cast<int>(scenario_.obstacles.size()) - 1;
}

void ScenarioDocument::setObstacle(int index, const mpc::Obstacle& obstacle) {
  if (!validObstacle(index) || !(obstacle.radius > 0.0)) return;
  scenario_.obstacles[static_cast<size_t>(index)] = obstacle;
  touched();
  emit obstaclesChanged();
}

void ScenarioDocument::moveObstacle(int index, const mpc::Vec3& center) {
  if (!validObstacle(index) || !center.allFinite()) return;
  scenario_.obstacles[static_cast<size_t>(index)].center = center;
  touched();
  emit obstaclesChanged();
}

bool ScenarioDocument::removeObstacle(int index) {
  if (!validObstacle(index)) return false;
  scenario_.obstacles.erase(scenario_.obstacles.begin() + index);
  if (selectedObstacle_ == index) {
    selectedObstacle_ = -1;
    emit selectionChanged();
  } else if (selectedObstacle_ > index) {
    --selectedObstacle_;
  }
  touched();
  emit obstaclesChanged();
  return true;
}

void ScenarioDocument::setAvoidance(mpc::AvoidanceMode mode) {
  if (mode == scenario_.avoidance) return;
  scenario_.avoidance = mode;
  touched();
  emit avoidanceChanged();
}

void ScenarioDocument::setPositionParams(const mpc::PositionMpcParams& params) {
  scenario_.positionMpc = params;
  touched();
  emit positionParamsChanged();
}

void ScenarioDocument::setAttitudeParams(const mpc::AttitudeMpcParams& params) {
  scenario_.attitudeMpc = params;
  touched();
  emit attitudeParamsChanged();
}

void ScenarioDocument::setDetectionRange(double range) {
  if (!(range > 0.0) || range == scenario_.detectionRange) return;
  scenario_.detectionRange = range;
  touched();
  emit detectionRangeChanged();
}

void ScenarioDocument::setDuration(double duration) {
  if (!(duration > 0.0) || duration == scenario_.duration) return;
  scenario_.duration = duration;
  touched();
  emit durationChanged();
}

void ScenarioDocument::setStructure(double sampleTime, double positionHorizon, double attitudeHorizon) {
  if (!(sampleTime > 0.0) || !(positionHorizon > 0.0) || !(attitudeHorizon > 0.0)) return;
  scenario_.sampleTime = sampleTime;
  scenario_.positionMpc.horizon = positionHorizon;
  scenario_.attitudeMpc.horizon = attitudeHorizon;
  touched();
  emit structureChanged();
}

void ScenarioDocument::selectObstacle(int index) {
  if (!validObstacle(index)) index = -1;
  if (index == selectedObstacle_ && (index < 0 || selectedWaypoint_ < 0)) return;
  selectedObstacle_ = index;
  if (index >= 0) selectedWaypoint_ = -1;
  emit selectionChanged();
}

void ScenarioDocument::selectWaypoint(int index) {
  if (!validWaypoint(index)) index = -1;
  if (index == selectedWaypoint_ && (index < 0 || selectedObstacle_ < 0)) return;
  selectedWaypoint_ = index;
  if (index >= 0) selectedObstacle_ = -1;
  emit selectionChanged();
}

void ScenarioDocument::clearSelection() {
  if (selectedObstacle_ < 0 && selectedWaypoint_ < 0) return;
  selectedObstacle_ = -1;
  selectedWaypoint_ = -1;
  emit selectionChanged();
}

}  // namespace mpcui

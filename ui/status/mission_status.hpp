#pragma once
// The mission in the status bar: the reference path's length (m) and its arrival time (s),
// following every edit of the path, and after a run that ended short of the last waypoint
// (farther than mpc::kArrivalTolerance) a "not arrived" note until the next run starts.
#include <QObject>

#include "core/io/scenario.hpp"

class QStatusBar;

namespace mpcui {

class FitLabel;
class RecordFeed;
class ScenarioDocument;

class MissionStatus : public QObject {
  Q_OBJECT

 public:
  MissionStatus(ScenarioDocument* document, RecordFeed* feed, QStatusBar* bar);

  // "mission 14.3 m · arrives at 28.6 s"
  static QString missionText(const mpc::Scenario& scenario);
  // The distance from the vehicle's last position to the last waypoint, m.
  static double distanceToGoal(const mpc::Scenario& scenario, const mpc::Vec3& position);
  FitLabel* label() const { return label_; }

 private:
  void refresh();

  ScenarioDocument* document_;
  RecordFeed* feed_;
  FitLabel* label_ = nullptr;
  double shortBy_ = -1.0;  // > 0: the finished run ended this far off the last waypoint
};

}  // namespace mpcui

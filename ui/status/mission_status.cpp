#include "mission_status.hpp"

#include <QStatusBar>

#include "core/control/reference.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/sim/record_feed.hpp"
#include "ui/status/fit_label.hpp"
#include "ui/status/number_format.hpp"
#include "ui/status/status_text.hpp"

namespace mpcui {

MissionStatus::MissionStatus(ScenarioDocument* document, RecordFeed* feed, QStatusBar* bar)
    : QObject(bar), document_(document), feed_(feed) {
  label_ = new FitLabel(tr("Length of the reference path and the time its reference reaches the last waypoint; "
                        "a run that ends farther than %1 m from it has not arrived")
                         .arg(mpc::kArrivalTolerance, 0, 'f', 2), bar);
  label_->setObjectName(QStringLiteral("missionLengthLabel"));
  bar->addPermanentWidget(label_);
  connect(document_, &ScenarioDocument::changed, this, &MissionStatus::refresh);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, &MissionStatus::refresh);
  connect(feed_, &RecordFeed::restarted, this, [this] {
    shortBy_ = -1.0;
    refresh();
  });
  connect(feed_, &RecordFeed::updated, this, [this](const SimSnapshot& s) {
    const double shortBy = s.finished && s.haveRecord ? distanceToGoal(s.scenario, s.last.state.position) : -1.0;
    const double was = shortBy_;
    shortBy_ = shortBy > mpc::kArrivalTolerance ? shortBy : -1.0;
    if (shortBy_ != was) refresh();
  });
  refresh();
}

QString MissionStatus::missionText(const mpc::Scenario& scenario) {
  const mpc::PolylineReference reference(scenario.reference);
  return tr("mission %1 \xC2\xB7 arrives at %2").arg(fmt::metres(reference.length()), fmt::seconds(mpc::arrivalTime(scenario)));
}

double MissionStatus::distanceToGoal(const mpc::Scenario& scenario, const mpc::Vec3& position) {
  const auto& w = scenario.reference.waypoints;
  return w.empty() ? 0.0 : (position - w.back()).norm();
}

void MissionStatus::refresh() {
  QString text = missionText(document_->scenario());
  // First, so that an elided field still says it.
  if (shortBy_ > 0.0) text = tr("NOT ARRIVED (%1 off) \xC2\xB7 ").arg(fmt::metres(shortBy_)) + text;
  label_->setFullText(text);
  label_->setAlarm(shortBy_ > 0.0);
  label_->setStyleSheet(shortBy_ > 0.0
                            ? QStringLiteral("QLabel { background: %1; color: white; padding: 0 4px; }").arg(QLatin1String(StatusText::kWarning))
                            : QStringLiteral("QLabel { padding: 0 4px; }"));
}

}  // namespace mpcui

#include "status_labels.hpp"

#include <QStatusBar>

#include "ui/status/fit_label.hpp"

namespace mpcui {

namespace {
void setBadge(FitLabel* label, const Badge& badge) {
  label->setFullText(badge.text);
  label->setAlarm(!badge.background.isEmpty());
  label->setStyleSheet(
      !badge.background.isEmpty()
          ? QStringLiteral("QLabel { background: %1; color: white; padding: 0 4px; }").arg(badge.background)
          : QStringLiteral("QLabel { padding: 0 4px; }"));
}
}  // namespace

StatusLabels::StatusLabels(QStatusBar* bar) : QObject(bar) {
  time_ = add(bar, "timeLabel", tr("Simulated time"));
  position_ = add(bar, "positionLabel", tr("How the last position-MPC solve ended, and its time"));
  attitude_ = add(bar, "attitudeLabel", tr("How the last attitude-MPC solve ended, and its time"));
  contraction_ = add(bar, "contractionLabel", tr("Whether both contractive constraints held at the last sample"));
  clearance_ = add(bar, "clearanceLabel",
                   tr("Distance from the vehicle to the nearest obstacle surface now; red after a collision"));
  rate_ = add(bar, "rateLabel",
              tr("Simulated seconds per wall second while running, and frames drawn in the last second (the view "
                 "redraws only when something changes)"));
  setBadge(time_, StatusText::idleBadges().time);
}

FitLabel* StatusLabels::add(QStatusBar* bar, const char* name, const QString& tip) {
  auto* l = new FitLabel(tip, bar);
  l->setObjectName(QLatin1String(name));
  bar->addPermanentWidget(l);
  return l;
}

void StatusLabels::show(const StatusBadges& b) {
  setBadge(time_, b.time);
  setBadge(position_, b.position);
  setBadge(attitude_, b.attitude);
  setBadge(contraction_, b.contraction);
  setBadge(clearance_, b.clearance);
}

void StatusLabels::showRate(const QString& text) { rate_->setFullText(text); }

}  // namespace mpcui

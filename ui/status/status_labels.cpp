#include "status_labels.hpp"

#include <QLabel>
#include <QPointer>
#include <QStatusBar>

namespace mpcui {

namespace {
void setBadge(QLabel* label, const Badge& badge) {
  label->setText(badge.text);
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
  rate_ = add(bar, nullptr,
              tr("Simulated seconds per wall second while running, and frames drawn in the last second (the view "
                 "redraws only when something changes)"));
  setBadge(time_, StatusText::idleBadges().time);
  connect(bar, &QStatusBar::messageChanged, this, [this, bar](const QString& m) { fitMessage(bar, m); });
}

void StatusLabels::fitMessage(QStatusBar* bar, const QString& message) {
  // The bar's permanent labels give way, least needed first, until the message fits beside the
  // rest; the contraction and the clearance (a collision) stay. Without a message they come back.
  for (const QPointer<QLabel>& l : yielded_)
    if (l) l->setVisible(true);
  yielded_.clear();
  if (message.isEmpty()) return;
  const int need = bar->fontMetrics().horizontalAdvance(message) + 24;
  QList<QLabel*> order{rate_, attitude_, position_};
  for (QLabel* l : bar->findChildren<QLabel*>(Qt::FindDirectChildrenOnly))  // the others' labels (mission, pointer)
    // The imported mission's name stays too: it is what the import message is about.
    if (!order.contains(l) && l != time_ && l != contraction_ && l != clearance_ &&
        l->objectName() != QLatin1String("missionLabel"))
      order.prepend(l);
  order.append(time_);
  auto shown = [&] {
    int w = 0;
    for (QLabel* l : bar->findChildren<QLabel*>(Qt::FindDirectChildrenOnly))
      if (!l->isHidden()) w += l->sizeHint().width() + 8;
    return w;
  };
  for (QLabel* l : order) {
    if (bar->width() - shown() >= need) break;
    if (l->isHidden()) continue;
    l->setVisible(false);
    yielded_.append(l);
  }
}

QLabel* StatusLabels::add(QStatusBar* bar, const char* name, const QString& tip) {
  auto* l = new QLabel(bar);
  if (name) l->setObjectName(QLatin1String(name));
  l->setToolTip(tip);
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

void StatusLabels::showRate(const QString& text) { rate_->setText(text); }

}  // namespace mpcui

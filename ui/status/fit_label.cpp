#include "fit_label.hpp"

#include <algorithm>

#include <QEvent>
#include <QStatusBar>
#include <QTimer>

namespace mpcui {

namespace {
constexpr int kSlack = 2;         // rounding of text widths
constexpr int kSpacing = 10;      // between the bar's fields (layout spacing and the frames)
constexpr int kMinChars = 6;      // narrower than this, a field is hidden instead of elided
constexpr int kGrip = 24;         // the size grip and the bar's margins
}  // namespace

FitLabel::FitLabel(const QString& meaning, QWidget* parent) : QLabel(parent), meaning_(meaning) {
  setTextFormat(Qt::PlainText);
  setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
  setToolTip(meaning_);
}

void FitLabel::setMeaning(const QString& meaning) {
  meaning_ = meaning;
  setToolTip(meaning_.isEmpty() ? full_ : full_ + QStringLiteral("\n") + meaning_);
}

void FitLabel::setFullText(const QString& text) {
  if (text == full_) return;
  full_ = text;
  setMeaning(meaning_);
  updateGeometry();
  elide();
  emit fullTextChanged();
}

void FitLabel::setAlarm(bool alarm) {
  if (alarm == alarm_) return;
  alarm_ = alarm;
  emit fullTextChanged();
}

int FitLabel::margins() const { return width() - contentsRect().width(); }

QSize FitLabel::sizeHint() const {
  return {fontMetrics().horizontalAdvance(full_) + margins() + kSlack, QLabel::sizeHint().height()};
}

QSize FitLabel::minimumSizeHint() const {
  return {fontMetrics().horizontalAdvance(QStringLiteral("\u2026")) + margins() + kSlack, QLabel::minimumSizeHint().height()};
}

void FitLabel::resizeEvent(QResizeEvent* event) {
  QLabel::resizeEvent(event);
  elide();
}

void FitLabel::elide() {
  const int room = std::max(0, contentsRect().width() - kSlack);
  QLabel::setText(fontMetrics().horizontalAdvance(full_) <= room ? full_
                                                                 : fontMetrics().elidedText(full_, Qt::ElideRight, room));
}

StatusFit::StatusFit(QStatusBar* bar) : QObject(bar), bar_(bar) {
  setObjectName(QStringLiteral("statusFit"));
  bar->installEventFilter(this);
  expiry_ = new QTimer(this);
  expiry_->setSingleShot(true);
  connect(expiry_, &QTimer::timeout, this, [this] {
    message_.clear();
    showing_ = true;
    bar_->clearMessage();
    showing_ = false;
    refit();
  });
  connect(bar, &QStatusBar::messageChanged, this, [this](const QString& shown) {
    if (showing_) return;
    // A message not given through showMessage (an action's status tip while hovering a menu), or
    // its end.
    expiry_->stop();
    message_ = shown;
    refit();
  });
}

StatusFit* StatusFit::of(QStatusBar* bar) { return bar->findChild<StatusFit*>(QStringLiteral("statusFit")); }

void StatusFit::add(FitLabel* label) {
  fields_.append(label);
  // Text changes arrive many times a second while flying: fitted once per event-loop pass.
  connect(label, &FitLabel::fullTextChanged, this, [this] {
    if (pending_) return;
    pending_ = true;
    QTimer::singleShot(0, this, [this] {
      pending_ = false;
      refit();
    });
  });
  refit();
}

void StatusFit::showMessage(const QString& text, int timeoutMs) {
  message_ = text;
  bar_->setToolTip(text);  // whole, where it is elided
  if (timeoutMs > 0)
    expiry_->start(timeoutMs);
  else
    expiry_->stop();
  refit();
}

bool StatusFit::eventFilter(QObject* watched, QEvent* event) {
  if (watched == bar_ && event->type() == QEvent::Resize) refit();
  return QObject::eventFilter(watched, event);
}

void StatusFit::refit() {
  const QFontMetrics fm = bar_->fontMetrics();
  int room = bar_->width() - kGrip;
  QList<FitLabel*> order;
  for (const QPointer<FitLabel>& l : fields_)
    if (l && l->alarm()) order.append(l);
  const int firstOrdinary = static_cast<int>(order.size());
  for (const QPointer<FitLabel>& l : fields_)
    if (l && !l->alarm()) order.append(l);
  const int minWidth = fm.horizontalAdvance(QStringLiteral("x")) * kMinChars;
  // The message is fitted after the alarms; what it leaves goes to the other fields.
  const bool message = !message_.isEmpty();
  int messageWidth = 0;
  for (int k = 0; k < order.size(); ++k) {
    if (k == firstOrdinary && message) {
      messageWidth = std::min({fm.horizontalAdvance(message_) + kSpacing + kSlack, room / 2 + room / 4, std::max(room, 0)});
      room -= messageWidth;
    }
    FitLabel* l = order[k];
    const bool empty = l->fullText().isEmpty();
    const int want = l->sizeHint().width();
    const int give = empty ? 0 : std::min(want, room - kSpacing);
    if (empty || give < std::min(want, minWidth)) {
      l->setVisible(false);
      continue;
    }
    l->setMaximumWidth(give);
    l->setVisible(true);
    room -= give + kSpacing;
  }
  if (message && order.size() == firstOrdinary) messageWidth = std::max(room, 0);
  if (message) {
    const QString fitted = fm.elidedText(message_, Qt::ElideRight, std::max(0, messageWidth - kSpacing + kSlack));
    if (fitted != bar_->currentMessage()) {
      showing_ = true;
      bar_->showMessage(fitted);  // the expiry timer ends it
      showing_ = false;
    }
  }
}

}  // namespace mpcui

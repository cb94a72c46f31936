#include "timeline_bar.hpp"

#include "ui/status/number_format.hpp"

#include <algorithm>

#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QToolButton>

namespace mpcui {

TimelineBar::TimelineBar(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 2, 6, 2);
  auto* title = new QLabel(tr("Replay"), this);
  layout->addWidget(title);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setObjectName(QStringLiteral("timeline"));
  slider_->setRange(0, 0);
  slider_->setEnabled(false);
  slider_->setToolTip(tr("Drag through the recorded run: the vehicle, its plan and the plots' cursor follow. "
                         "Dragging pauses a running simulation."));
  layout->addWidget(slider_, 1);
  label_ = new QLabel(this);
  label_->setObjectName(QStringLiteral("timelineLabel"));
  label_->setMinimumWidth(label_->fontMetrics().horizontalAdvance(QStringLiteral("t = 888.88 / 888.8 s (replay)")));
  layout->addWidget(label_);
  live_ = new QToolButton(this);
  live_->setObjectName(QStringLiteral("timelineLive"));
  live_->setText(tr("Live"));
  live_->setToolTip(tr("Back to the simulation's current state"));
  live_->setEnabled(false);
  layout->addWidget(live_);
  connect(live_, &QToolButton::clicked, this, &TimelineBar::liveRequested);
  connect(slider_, &QSlider::valueChanged, this, [this](int value) {
    if (programmatic_) return;
    replaying_ = true;
    live_->setEnabled(true);
    emit scrubbed(value);
  });
  updateLabel(0.0);
}

int TimelineBar::cursor() const { return slider_->value(); }

void TimelineBar::setRunLength(int samples, double lastTime, double duration, int liveSample, double liveTime) {
  lastTime_ = lastTime;
  duration_ = duration;
  liveSample_ = std::clamp(liveSample, 0, std::max(0, samples - 1));
  liveTime_ = liveTime;
  programmatic_ = true;
  slider_->setRange(0, std::max(0, samples - 1));
  slider_->setEnabled(samples > 0);
  if (!replaying_) slider_->setValue(liveSample_);
  programmatic_ = false;
  if (!replaying_) updateLabel(liveTime_);
}

void TimelineBar::showSample(int sample, double time) {
  programmatic_ = true;
  slider_->setValue(sample);
  programmatic_ = false;
  replaying_ = true;
  live_->setEnabled(true);
  updateLabel(time);
}

void TimelineBar::showLive() {
  replaying_ = false;
  live_->setEnabled(false);
  programmatic_ = true;
  slider_->setValue(liveSample_);
  programmatic_ = false;
  updateLabel(liveTime_);
}

void TimelineBar::updateLabel(double time) {
  // The status bar's words and numbers for the same sample (fmt::time).
  label_->setText(replaying_ ? tr("t = %1 / %2 s (replay)").arg(fmt::time(time), fmt::time(lastTime_))
                             : tr("t = %1 / %2 s").arg(fmt::time(time), fmt::time(duration_)));
}

}  // namespace mpcui

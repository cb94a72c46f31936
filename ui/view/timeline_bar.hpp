#pragma once
// The replay timeline under the 3D view: one slider position per recorded sample of the current
// run. Dragging it (or the arrow keys on it) scrubs: the window shows that sample's vehicle, plan
// and plot cursor; "Live" (or new samples arriving) goes back to the newest state.
#include <QWidget>

class QLabel;
class QSlider;
class QToolButton;

namespace mpcui {

class TimelineBar : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineBar(QWidget* parent = nullptr);

  // The timeline now holds `samples` records (the current run's and the shown kept runs'), the last
  // at `lastTime`, of a run `duration` long; the live run is at sample `liveSample` (-1: none yet),
  // time `liveTime`. Live, the handle and the label follow the live run, not the longest kept one.
  void setRunLength(int samples, double lastTime, double duration, int liveSample, double liveTime);
  // Puts the cursor on `sample` (replay) without emitting scrubbed().
  void showSample(int sample, double time);
  // Back to the newest sample, replay off.
  void showLive();
  bool replaying() const { return replaying_; }
  int cursor() const;
  QSlider* slider() const { return slider_; }

 signals:
  void scrubbed(int sample);
  void liveRequested();  // the Live button: the owner calls showLive() once it has gone live

 private:
  void updateLabel(double time);

  QSlider* slider_ = nullptr;
  QLabel* label_ = nullptr;
  QToolButton* live_ = nullptr;
  bool replaying_ = false;
  bool programmatic_ = false;
  double lastTime_ = 0.0, duration_ = 0.0, liveTime_ = 0.0;
  int liveSample_ = 0;
};

}  // namespace mpcui

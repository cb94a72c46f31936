#pragma once
// Replay: the timeline under the view scrubs through the recorded samples of
// the current run (from the RecordFeed) and, past its end, of the kept runs
// shown; the view shows that sample's vehicle and plan, the plots a cursor at
// its time, the kept runs' paths a dot each. Going live hands the view back to the newest snapshot.
#include <QObject>

#include "core/sim/sample_record.hpp"

namespace mpcui {

class PlotsPanel;
class RecordFeed;
class RunLibrary;
class ScenarioDocument;
class SceneView;
class TimelineBar;

class ReplayController : public QObject {
  Q_OBJECT

 public:
  ReplayController(RecordFeed* feed, ScenarioDocument* document, TimelineBar* timeline, SceneView* view,
                   PlotsPanel* plots, RunLibrary* library, QObject* parent = nullptr);

  // Shows recorded sample `sample`; the flight pauses first if it was running.
  void scrubTo(int sample);
  // Back to the live state (no-op when not replaying).
  void goLive();
  bool replaying() const;
  // The timeline's length: the current run's records and the shown kept runs'.
  void refreshTimeline();
  // The kept runs' paths in the view, each with its dot at the replayed time.
  void refreshOverlays();

 private:
  // Sample `sample` of the timeline: the current run's, or past its end a shown kept run's.
  const mpc::SampleRecord* timelineSample(int sample) const;
  void followFeed();

  RecordFeed* feed_;
  ScenarioDocument* document_;
  TimelineBar* timeline_;
  SceneView* view_;
  PlotsPanel* plots_;
  RunLibrary* library_;
};

}  // namespace mpcui

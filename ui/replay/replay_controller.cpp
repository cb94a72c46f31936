#include "replay_controller.hpp"

#include <algorithm>
#include <optional>

#include "core/io/scenario.hpp"
#include "ui/compare/run_library.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/record_feed.hpp"
#include "ui/status/status_text.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/timeline_bar.hpp"

namespace mpcui {

namespace {
osg::Vec4 toOsg(const QColor& c) {
  return osg::Vec4(static_cast<float>(c.redF()), static_cast<float>(c.greenF()), static_cast<float>(c.blueF()), 1.0f);
}
}  // namespace

ReplayController::ReplayController(RecordFeed* feed, ScenarioDocument* document, TimelineBar* timeline, SceneView* view,
                                   PlotsPanel* plots, RunLibrary* library, QObject* parent)
    : QObject(parent),
      feed_(feed),
      document_(document),
      timeline_(timeline),
      view_(view),
      plots_(plots),
      library_(library) {
  connect(timeline_, &TimelineBar::scrubbed, this, &ReplayController::scrubTo);
  connect(timeline_, &TimelineBar::liveRequested, this, &ReplayController::goLive);
  connect(library_, &RunLibrary::changed, this, [this] {
    refreshOverlays();
    refreshTimeline();
  });
  connect(feed_, &RecordFeed::restarted, this, &ReplayController::goLive);
  connect(feed_, &RecordFeed::updated, this, &ReplayController::followFeed);
}

bool ReplayController::replaying() const { return timeline_->replaying(); }

void ReplayController::followFeed() {
  if (feed_->snapshot().running) goLive();  // started again: the replay gives way to the flight
  refreshTimeline();
}

const mpc::SampleRecord* ReplayController::timelineSample(int sample) const {
  if (sample < 0) return nullptr;
  const auto k = static_cast<size_t>(sample);
  if (k < feed_->records().size()) return &feed_->records()[k];
  for (const KeptRun& kept : library_->runs())
    if (kept.visible && k < kept.run.records.size()) return &kept.run.records[k];
  return nullptr;
}

void ReplayController::refreshTimeline() {
  // The current run and the shown kept runs: right after a figure is flown
  // there is no current run yet, and its runs are what the operator wants to scrub through.
  size_t length = feed_->records().size();
  for (const KeptRun& kept : library_->runs())
    if (kept.visible) length = std::max(length, kept.run.records.size());
  const int n = static_cast<int>(length);
  const mpc::SampleRecord* last = timelineSample(n - 1);
  const int live = static_cast<int>(feed_->records().size()) - 1;
  // Live, the label shows the time of the state in the view and the status bar (the snapshot's),
  // not the last record's (one control period earlier).
  const double liveTime = live >= 0 ? feed_->snapshot().time : 0.0;
  timeline_->setRunLength(n, last ? last->t : 0.0, mpc::runDuration(document_->scenario()), live, liveTime);
}

void ReplayController::scrubTo(int sample) {
  const mpc::SampleRecord* at = timelineSample(sample);
  if (!at) return;
  SimulationWorker* worker = feed_->worker();
  if (worker->snapshot().running) {
    // The operator took the timeline: the flight stops where it is, and the
    // pause is applied before the next poll so that no newer sample pulls the view back to live.
    worker->pause();
    worker->waitUntilIdle(2000);
  }
  timeline_->showSample(sample, at->t);
  plots_->setCursor(at->t);
  refreshOverlays();
  if (static_cast<size_t>(sample) < feed_->records().size()) {
    view_->showReplay(*at, worker->planAt(feed_->runId(), static_cast<size_t>(sample)),
                      feed_->snapshot().scenario.detectionRange);
    view_->setHudText(StatusText::replayHud(*at));
  } else {
    // Past the current run's end only the kept runs' markers and the moving obstacles move; the
    // vehicle stays where it is.
    view_->showObstaclesAt(at->t);
    view_->setHudText(StatusText::replayPastEndHud(at->t));
  }
}

void ReplayController::goLive() {
  if (!timeline_->replaying()) return;
  timeline_->showLive();
  plots_->setCursor(std::nullopt);
  refreshOverlays();
  feed_->republish();  // the next poll redraws the live state, even when nothing
                       // new was published
}

void ReplayController::refreshOverlays() {
  std::optional<double> cursor;
  if (const mpc::SampleRecord* at = timelineSample(timeline_->cursor()); at && timeline_->replaying()) cursor = at->t;
  std::vector<OverlayPath> paths;
  for (const KeptRun& k : library_->runs()) {
    if (!k.visible) continue;
    OverlayPath path{toOsg(k.colour), {}, {}, std::nullopt};
    path.points.reserve(k.run.records.size());
    path.inside.reserve(k.run.records.size());
    for (const mpc::SampleRecord& r : k.run.records) {
      path.points.push_back(r.state.position);
      path.inside.push_back(r.minClearance < 0.0);
      if (cursor && r.t <= *cursor + 1e-9) path.marker = r.state.position;
    }
    paths.push_back(std::move(path));
  }
  view_->setOverlays(paths);
}

}  // namespace mpcui

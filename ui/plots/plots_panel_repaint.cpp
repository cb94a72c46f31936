// When and what the live charts repaint (plots_panel.hpp, onTick). On a software GL stack every
// repaint of a widget beside the 3D view is a compose of the whole window with the view's frame
// and a swap, and every pixel a chart repaints is the GUI thread's time, taken from the view.
//
// Qt's own way costs both: each chart's scene takes a poll's changes in an event-loop turn of its
// own and then paints the window at once (QGraphicsScene's dirty-item pass dispatches the window's
// pending update request), ten charts ten composes; and a chart repaints its titles, legends and
// tick labels, rich text laid out anew, whenever a curve under them moved. So during a poll the
// views ignore their scenes' changes, and on the next tick that draws a frame each chart repaints
// its plot area, with the tick labels of an axis that moved: its title and legend only when its
// layout changed.
#include "plots_panel.hpp"

#include <algorithm>
#include <array>
#include <utility>

#include <QChart>
#include <QChartView>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFontMetrics>
#include <QGraphicsScene>
#include <QValueAxis>

#include "ui/sim/record_feed.hpp"

namespace mpcui {

namespace {
constexpr int kPollMs = 100;  // 10 Hz: a curve moves on by 5 samples at 5x, 1 at 1x
constexpr int kMaxPollMs = 1000;
constexpr double kCostFactor = 10.0;
}  // namespace

void PlotsPanel::setHeld(bool held) {
  if (held == held_) return;
  held_ = held;
  if (!held_ && feed_ && isVisible()) poll(*feed_);
}

void PlotsPanel::start(const RecordFeed* feed) {
  if (feed_) disconnect(feed_, nullptr, this, nullptr);
  feed_ = feed;
  // Polled on the display tick, so that the charts' repaint goes out in the window's one compose
  // with the 3D view's frame (onTick). A timer of their own made each poll a compose of the whole
  // window (a second swap): on a software GL stack, half the view's frames at 5x (bench/RESULTS.md).
  connect(feed_, &RecordFeed::updated, this, [this] { frameThisTick_ = true; });
  connect(feed_, &RecordFeed::ticked, this, &PlotsPanel::onTick);
}

void PlotsPanel::onTick() {
  const bool frame = std::exchange(frameThisTick_, false);
  if (repaintDue_) {
    // The view draws its new snapshot in the window's next pass: the charts' repaint goes with it.
    if (!frame && ++ticksWaited_ < 3) return;
    repaintCharts(false);
    return;
  }
  if (!feed_ || !isVisible() || held_ || sincePoll_.elapsed() < pollIntervalMs_) return;
  sincePoll_.restart();
  QElapsedTimer cost;
  cost.start();
  pollQuietly();
  lastPollMs_ = static_cast<double>(cost.nsecsElapsed()) * 1e-6;
  // A poll costs milliseconds, more on a loaded machine: waiting kCostFactor times its cost keeps
  // the charts to a tenth of the GUI thread.
  pollIntervalMs_ = std::clamp(static_cast<int>(kCostFactor * lastPollMs_), kPollMs, kMaxPollMs);
}

void PlotsPanel::pollQuietly() {
  // Nothing new to draw (a finished run, a replay): its few changes repaint as Qt does them.
  if (feed_->records().size() <= samples_ && feed_->snapshot().runId == runId_) {
    poll(*feed_);
    return;
  }
  quiet_.layouts.clear();
  for (const Chart& c : charts_) quiet_.layouts.push_back(chartLayout(c));
  quiet_.samples = samples_;
  quiet_.runId = runId_;
  for (QChartView* v : views_) v->setViewportUpdateMode(QGraphicsView::NoViewportUpdate);
  polling_ = true;
  poll(*feed_);
  polling_ = false;
  repaintDue_ = true;
}

std::array<double, 8> PlotsPanel::chartLayout(const Chart& c) {
  const QRectF plot = c.view->chart()->plotArea();
  return {c.x->min(), c.x->max(), c.y->min(), c.y->max(), plot.x(), plot.y(), plot.width(), plot.height()};
}

void PlotsPanel::repaintCharts(bool whole) {
  repaintDue_ = false;
  ticksWaited_ = 0;
  whole = whole || runId_ != quiet_.runId;  // a new run: every chart laid out anew
  const bool drawn = samples_ != quiet_.samples;
  for (size_t i = 0; i < charts_.size(); ++i) {
    Chart& c = charts_[i];
    c.view->setViewportUpdateMode(QGraphicsView::MinimalViewportUpdate);
    const std::array<double, 8> now = chartLayout(c), &then = quiet_.layouts[i];
    const bool xMoved = now[0] != then[0] || now[1] != then[1], yMoved = now[2] != then[2] || now[3] != then[3];
    if (whole || !std::equal(now.begin() + 4, now.end(), then.begin() + 4)) {
      c.view->viewport()->update();  // the plot area moved (wider tick labels): all of it
      continue;
    }
    if (!drawn && !xMoved && !yMoved) continue;
    // The curves, and the tick labels of an axis that moved; the title and the legend stay.
    const QRect plot = plotRect(c), all = c.view->viewport()->rect();
    QRegion region(plot);
    if (xMoved) region += QRect(all.left(), plot.bottom(), all.width(), all.bottom() - plot.bottom() + 1);
    if (yMoved) {
      const int label = QFontMetrics(c.y->labelsFont()).height();  // the end ticks' labels reach past the plot
      region += QRect(all.left(), plot.top() - label, plot.left() - all.left() + 1, plot.height() + 2 * label);
    }
    c.view->viewport()->update(region);
  }
}

void PlotsPanel::endQuiet() {
  // A change from outside a poll (a kept run, the replay's cursor) while the views wait for the
  // last poll's repaint: it is shown now, whole, as Qt would have.
  if (repaintDue_ && !polling_) repaintCharts(true);
}

QRect PlotsPanel::plotRect(const Chart& c) const {
  const QChart* chart = c.view->chart();
  // A pen's width past the plot's edge: a curve on the border is drawn half outside it.
  return c.view->mapFromScene(chart->mapToScene(chart->plotArea())).boundingRect().adjusted(-2, -2, 2, 2);
}

}  // namespace mpcui

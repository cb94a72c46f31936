// The live run's curves against Qt Charts' cost (plots_panel.hpp, Trace): each series shows what
// the time axis shows, its window while flying and the whole run, thinned, once shown whole.
#include "plots_panel.hpp"

#include <algorithm>

#include <QChart>
#include <QLineSeries>
#include <QValueAxis>

namespace mpcui {

PlotsPanel::Trace& PlotsPanel::trace(const char* name) {
  for (Trace& t : traces_)
    if (t.series->objectName() == QLatin1String(name)) return t;
  Trace t;
  t.series = series(QLatin1String(name));
  traces_.push_back(t);
  return traces_.back();
}

QList<QPointF> PlotsPanel::thinned(const QList<QPointF>& points, qsizetype most) {
  if (points.size() <= most) return points;
  // Each bucket keeps its lowest and its highest point, in time order: peaks (a collision's
  // clearance, a solve's spike) survive, the curve's envelope is the run's.
  const qsizetype buckets = most / 2;
  QList<QPointF> out;
  out.reserve(most + 1);
  for (qsizetype b = 0; b < buckets; ++b) {
    const qsizetype from = points.size() * b / buckets, to = points.size() * (b + 1) / buckets;
    qsizetype lo = from, hi = from;
    for (qsizetype i = from + 1; i < to; ++i) {
      if (points[i].y() < points[lo].y()) lo = i;
      if (points[i].y() > points[hi].y()) hi = i;
    }
    out.append(points[std::min(lo, hi)]);
    if (lo != hi) out.append(points[std::max(lo, hi)]);
  }
  if (out.back() != points.back()) out.append(points.back());
  return out;
}

void PlotsPanel::emptyTraces(const QChart* chart) {
  // Before an axis of the chart (nullptr: of every chart) changes: Qt Charts strokes each of its
  // series anew for the new range, and showTraces() then strokes the new points once more; emptied
  // first, a series is stroked once.
  for (Trace& tr : traces_) {
    if ((chart && tr.series->chart() != chart) || tr.series->count() == 0) continue;
    tr.series->clear();
    tr.shownWhole = false;
    tr.shownTo = -1;
  }
}

void PlotsPanel::showTraces() {
  const bool whole = (finished_ || cursor_) && tLast_ > tFirst_;
  const double t0 = charts_.front().x->min();
  for (Trace& tr : traces_) {
    const qsizetype n = tr.points.size();
    if (whole) {
      if (tr.shownWhole && tr.shownTo == n) continue;
      tr.series->replace(thinned(tr.points, kMaxShown));
      tr.shownWhole = true;
      tr.shownFrom = 0;
      tr.shownTo = n;
      continue;
    }
    // From the last point before the axis' left end, so that the curve enters from the edge.
    const auto first = std::lower_bound(tr.points.cbegin(), tr.points.cend(), t0,
                                        [](const QPointF& p, double t) { return p.x() < t; });
    const qsizetype from = std::max<qsizetype>(0, (first - tr.points.cbegin()) - 1);
    // One replace, never an append: QXYSeries::append(QList) adds the points one at a time and
    // Qt Charts strokes the whole series again for each (five strokes a poll at 5x); a replace
    // strokes the window once.
    if (!tr.shownWhole && tr.shownFrom == from && tr.shownTo == n) continue;
    tr.series->replace(tr.points.mid(from));
    tr.shownWhole = false;
    tr.shownFrom = from;
    tr.shownTo = n;
  }
}

}  // namespace mpcui

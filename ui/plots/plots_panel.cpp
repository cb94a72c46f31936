#include "plots_panel.hpp"

#include "ui/status/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <QChart>
#include <QChartView>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QGraphicsLayout>
#include <QImage>
#include <QLabel>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QPainter>
#include <QPen>
#include <QBuffer>
#include <QSvgGenerator>
#include <QVBoxLayout>
#include <QValueAxis>

#include "ui/files/write_file.hpp"
#include "ui/sim/record_feed.hpp"

namespace mpcui {

namespace {
const QColor kX(0xd6, 0x27, 0x28), kY(0x2c, 0xa0, 0x2c), kZ(0x1f, 0x77, 0xb4), kNorm(0x30, 0x30, 0x30);
const QColor kBound(0x80, 0x80, 0x80);
const char* const kAxisNames[] = {"x", "y", "z"};
}  // namespace

PlotsPanel::PlotsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  charts_.reserve(10);  // Chart& references stay valid while building
  // The kept runs' colours, above the charts: a legend entry per run in a 340 px chart elides away.
  key_ = new QLabel(this);
  key_->setObjectName(QStringLiteral("overlayKey"));
  key_->setWordWrap(true);
  key_->setTextFormat(Qt::RichText);
  key_->hide();
  layout->addWidget(key_);

  Chart& error = addChart("error", tr("Position error"), "m");
  addSeries(error, "error_x", "x", kX);
  addSeries(error, "error_y", "y", kY);
  addSeries(error, "error_z", "z", kZ);
  addSeries(error, "error_norm", "|e|", kNorm);

  Chart& thrust = addChart("thrust", tr("Thrust"), "N");
  addSeries(thrust, "thrust", "T", kNorm);

  Chart& torque = addChart("torque", tr("Torques"), "N\xC2\xB7m");
  addSeries(torque, "tau1", "\xCE\x93\xE2\x82\x81", kX);
  addSeries(torque, "tau2", "\xCE\x93\xE2\x82\x82", kY);
  addSeries(torque, "tau3", "\xCE\x93\xE2\x82\x83", kZ);
  // Thrust and torques have no bounds of their own: gamma_min/max bound the torque minus its
  // feed-forward (eq. 21), which is not recorded. The bounded input that is recorded is u.
  Chart& u = addChart("u", tr("Position MPC control u (eq. 7)"), "");
  addSeries(u, "ux", "x", kX);
  addSeries(u, "uy", "y", kY);
  addSeries(u, "uz", "z", kZ);
  const QColor axis[3] = {kX, kY, kZ};
  for (int k = 0; k < 3; ++k) {
    uMin_[k] = addSeries(u, QStringLiteral("u%1_min").arg(kAxisNames[k]), QString(), axis[k].lighter(140), true);
    uMax_[k] = addSeries(u, QStringLiteral("u%1_max").arg(kAxisNames[k]), QString(), axis[k].lighter(140), true);
  }

  Chart& clearance = addChart("clearance", tr("Minimum clearance"), "m");
  clearance.fixedZero = true;
  addSeries(clearance, "clearance", tr("clearance"), kZ);
  zeroLine_ = addSeries(clearance, "clearance_zero", QString(), kX, true);

  Chart& l1 = addChart("L1", tr("Position contraction"), "");
  addSeries(l1, "L1", "L\xE2\x82\x81", kZ);
  addSeries(l1, "L1_bound", "\xCE\xB1\xE2\x82\x81L\xE2\x82\x81(X\xE2\x82\x96)", kBound, true);

  Chart& l2 = addChart("L2", tr("Attitude contraction"), "");
  addSeries(l2, "L2", "L\xE2\x82\x82", kY);
  addSeries(l2, "L2_bound", "\xCE\xB1\xE2\x82\x82L\xE2\x82\x82", kBound, true);

  Chart& solve = addChart("solve", tr("Solve time"), "ms");
  addSeries(solve, "pos_solve_ms", tr("position"), kZ);
  addSeries(solve, "att_solve_ms", tr("attitude"), kY);

  // What the controllers flew on (docs/estimation.md): how far the estimate is from the truth, and
  // the force the filter attributes to wind, drag or a wrong mass.
  Chart& estimate = addChart("estimate", tr("Estimation error"), "m");
  addSeries(estimate, "est_error", tr("|estimate \xE2\x88\x92 truth|"), kNorm);
  Chart& disturbance = addChart("disturbance", tr("Disturbance estimate"), "m/s\xC2\xB2");
  addSeries(disturbance, "dx_est", "dx", kX);
  addSeries(disturbance, "dy_est", "dy", kY);
  addSeries(disturbance, "dz_est", "dz", kZ);

  for (Chart& c : charts_)
    c.cursor = addSeries(c, QStringLiteral("cursor_%1").arg(c.view->objectName()), QString(), QColor(0xe0, 0x8a, 0x00), true);
  for (QLineSeries* s : series_)
    if (s->name().isEmpty()) {
      // Bound, zero and cursor lines: no legend entry of their own.
      for (QLegendMarker* m : s->chart()->legend()->markers(s)) m->setVisible(false);
    }
  layout->addStretch(0);

  sincePoll_.start();
  updateAxes();
}

PlotsPanel::Chart& PlotsPanel::addChart(const QString& name, const QString& title, const QString& unit) {
  auto* chart = new QChart();
  chart->setTitle(unit.isEmpty() ? title : QStringLiteral("%1 (%2)").arg(title, unit));
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->layout()->setContentsMargins(0, 0, 0, 0);
  chart->setBackgroundRoundness(0);
  chart->legend()->setAlignment(Qt::AlignTop);
  QFont small = chart->titleFont();
  small.setPointSizeF(small.pointSizeF() * 0.9);
  chart->setTitleFont(small);
  chart->legend()->setFont(small);
  auto* x = new QValueAxis(chart);
  auto* y = new QValueAxis(chart);
  for (QValueAxis* a : {x, y}) {
    a->setLabelsFont(small);
    a->setTickCount(5);
    a->setTruncateLabels(false);  // an elided "…" tick label says nothing
  }
  x->setTickType(QValueAxis::TicksDynamic);
  x->setLabelFormat("%.0f");
  // Round steps anchored at 0 (a tick at exactly 0, never "-0.00"), one format for the whole axis
  // (fmt::tickFormat), whatever range a rescale or a rubber-band zoom gives it.
  y->setTickType(QValueAxis::TicksDynamic);
  y->setTickAnchor(0.0);
  const auto retick = [y](qreal lo, qreal hi) {
    const double step = fmt::tickStep(lo, hi, 5);
    y->setTickInterval(step);
    y->setLabelFormat(fmt::tickFormat(step));
  };
  connect(y, &QValueAxis::rangeChanged, this, retick);
  retick(y->min(), y->max());
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  auto* view = new QChartView(chart, this);
  view->setObjectName(name);
  // No antialiasing: on a software GL stack it multiplies the cost of every repaint.
  view->setRubberBand(QChartView::RectangleRubberBand);
  view->setMinimumHeight(150);
  layout()->addWidget(view);
  views_.push_back(view);
  Chart entry;
  entry.view = view;
  entry.x = x;
  entry.y = y;
  charts_.push_back(entry);
  return charts_.back();
}

QLineSeries* PlotsPanel::addSeries(Chart& chart, const QString& name, const QString& label, const QColor& colour,
                                   bool dashed) {
  auto* s = new QLineSeries(chart.view->chart());
  s->setObjectName(name);
  s->setName(label);
  QPen pen(colour);
  pen.setWidthF(1.0);  // thin solid lines take the raster engine's fast path
  if (dashed) pen.setStyle(Qt::DashLine);
  s->setPen(pen);
  chart.view->chart()->addSeries(s);
  s->attachAxis(chart.x);
  s->attachAxis(chart.y);
  series_.push_back(s);
  return s;
}

QLineSeries* PlotsPanel::series(const QString& name) const {
  for (QLineSeries* s : series_)
    if (s->objectName() == name) return s;
  return nullptr;
}

QChartView* PlotsPanel::chartView(const QString& name) const {
  for (QChartView* v : views_)
    if (v->objectName() == name) return v;
  return nullptr;
}

void PlotsPanel::poll(const RecordFeed& feed) {
  const SimSnapshot& s = feed.snapshot();
  if (s.runId != runId_) {
    runId_ = s.runId;
    clear();
  }
  if (s.scenario.positionMpc.uMin != scenario_.positionMpc.uMin ||
      s.scenario.positionMpc.uMax != scenario_.positionMpc.uMax)
    setScenario(s.scenario);
  const std::vector<mpc::SampleRecord>& records = feed.records();
  if (records.size() > samples_)
    appendRecords(std::vector<mpc::SampleRecord>(records.begin() + static_cast<std::ptrdiff_t>(samples_), records.end()));
  setFinished(s.finished);
}

void PlotsPanel::clear() {
  for (QLineSeries* s : series_) s->clear();
  for (Trace& t : traces_) t = Trace{t.series, {}, 0, 0, false};
  for (Chart& c : charts_) {
    c.empty = true;
    c.rescale = true;
  }
  samples_ = 0;
  tFirst_ = tLast_ = 0.0;
  finished_ = false;
  updateAxes();
}

void PlotsPanel::setScenario(const mpc::Scenario& scenario) {
  scenario_ = scenario;
  for (Chart& c : charts_) c.rescale = true;
  updateAxes();
}

void PlotsPanel::setFinished(bool finished) {
  if (finished == finished_) return;
  finished_ = finished;
  updateAxes();
}

void PlotsPanel::extend(Chart& chart, double y) {
  if (!std::isfinite(y)) return;
  if (chart.empty) {
    chart.lo = chart.hi = y;
    chart.empty = false;
  } else {
    chart.lo = std::min(chart.lo, y);
    chart.hi = std::max(chart.hi, y);
  }
}

void PlotsPanel::appendRecords(const std::vector<mpc::SampleRecord>& records) {
  if (records.empty()) return;
  // One batch per quantity, added to its trace; showTraces() hands each series its window once.
  QList<QPointF> ex, ey, ez, en, thrust, t1, t2, t3, ux, uy, uz, clearance, l1, l1b, l2, l2b, ps, as, ee, dx, dy, dz;
  for (const mpc::SampleRecord& r : records) {
    const mpc::Vec3 e = r.state.position - r.referencePosition;
    const double t = r.t;
    ex.append({t, e.x()});
    ey.append({t, e.y()});
    ez.append({t, e.z()});
    en.append({t, e.norm()});
    thrust.append({t, r.thrust});
    t1.append({t, r.torque.x()});
    t2.append({t, r.torque.y()});
    t3.append({t, r.torque.z()});
    ux.append({t, r.u.x()});
    uy.append({t, r.u.y()});
    uz.append({t, r.u.z()});
    // No obstacle: minClearance is +inf, which a chart cannot draw.
    if (std::isfinite(r.minClearance)) clearance.append({t, r.minClearance});
    l1.append({t, r.L1});
    l1b.append({t, r.L1Bound});
    l2.append({t, r.L2});
    l2b.append({t, r.L2Bound});
    ps.append({t, r.positionSolveMs});
    as.append({t, r.attitudeSolveMs});
    extend(charts_[0], e.x());
    extend(charts_[0], e.y());
    extend(charts_[0], e.z());
    extend(charts_[0], e.norm());
    extend(charts_[1], r.thrust);
    for (int k = 0; k < 3; ++k) extend(charts_[2], r.torque(k));
    for (int k = 0; k < 3; ++k) extend(charts_[3], r.u(k));
    extend(charts_[4], r.minClearance);
    extend(charts_[5], r.L1);
    extend(charts_[5], r.L1Bound);
    extend(charts_[6], r.L2);
    extend(charts_[6], r.L2Bound);
    extend(charts_[7], r.positionSolveMs);
    extend(charts_[7], r.attitudeSolveMs);
    const double estimateError = (r.estimated.position - r.state.position).norm();
    ee.append({t, estimateError});
    dx.append({t, r.disturbanceEstimate.x()});
    dy.append({t, r.disturbanceEstimate.y()});
    dz.append({t, r.disturbanceEstimate.z()});
    extend(charts_[8], estimateError);
    for (int k = 0; k < 3; ++k) extend(charts_[9], r.disturbanceEstimate(k));
  }
  if (samples_ == 0) tFirst_ = records.front().t;
  tLast_ = records.back().t;
  samples_ += records.size();
  const std::pair<const char*, QList<QPointF>*> batches[] = {
      {"error_x", &ex}, {"error_y", &ey}, {"error_z", &ez}, {"error_norm", &en}, {"thrust", &thrust},
      {"tau1", &t1}, {"tau2", &t2}, {"tau3", &t3}, {"ux", &ux}, {"uy", &uy}, {"uz", &uz}, {"clearance", &clearance}, {"L1", &l1}, {"L1_bound", &l1b},
      {"L2", &l2}, {"L2_bound", &l2b}, {"pos_solve_ms", &ps}, {"att_solve_ms", &as}, {"est_error", &ee},
      {"dx_est", &dx}, {"dy_est", &dy}, {"dz_est", &dz}};
  for (const auto& [name, points] : batches) trace(name).points.append(*points);
  updateAxes();
}

namespace {
// What an overlay shows in each chart, in the order the charts are built: one curve per run
// keeps a comparison of several runs readable.
using Quantity = double (*)(const mpc::SampleRecord&);
const Quantity kOverlayQuantities[] = {
    [](const mpc::SampleRecord& r) { return (r.state.position - r.referencePosition).norm(); },
    [](const mpc::SampleRecord& r) { return r.thrust; },
    [](const mpc::SampleRecord& r) { return r.torque.norm(); },
    [](const mpc::SampleRecord& r) { return r.u.norm(); },
    [](const mpc::SampleRecord& r) { return r.minClearance; },
    [](const mpc::SampleRecord& r) { return r.L1; },
    [](const mpc::SampleRecord& r) { return r.L2; },
    [](const mpc::SampleRecord& r) { return r.positionSolveMs; },
    [](const mpc::SampleRecord& r) { return (r.estimated.position - r.state.position).norm(); },
    [](const mpc::SampleRecord& r) { return r.disturbanceEstimate.norm(); }};
}  // namespace

void PlotsPanel::setOverlays(const std::vector<Overlay>& overlays) {
  endQuiet();
  static_assert(std::size(kOverlayQuantities) == 10, "one overlay quantity per chart");
  for (Chart& c : charts_) {
    for (QLineSeries* s : c.overlays) {
      c.view->chart()->removeSeries(s);
      delete s;
    }
    c.overlays.clear();
    c.overlayEmpty = true;
    c.rescale = true;
  }
  overlayCount_ = overlays.size();
  overlayT0_ = overlayT1_ = 0.0;
  bool anyTime = false;
  for (const Overlay& o : overlays) {
    if (!o.records.empty()) {
      overlayT0_ = anyTime ? std::min(overlayT0_, o.records.front().t) : o.records.front().t;
      overlayT1_ = anyTime ? std::max(overlayT1_, o.records.back().t) : o.records.back().t;
      anyTime = true;
    }
    for (size_t i = 0; i < charts_.size(); ++i) {
      Chart& c = charts_[i];
      QList<QPointF> points;
      points.reserve(static_cast<qsizetype>(o.records.size()));
      for (const mpc::SampleRecord& r : o.records) {
        const double y = kOverlayQuantities[i](r);
        if (!std::isfinite(y)) continue;
        points.append({r.t, y});
        if (c.overlayEmpty) {
          c.overlayLo = c.overlayHi = y;
          c.overlayEmpty = false;
        } else {
          c.overlayLo = std::min(c.overlayLo, y);
          c.overlayHi = std::max(c.overlayHi, y);
        }
      }
      auto* s = new QLineSeries(c.view->chart());
      s->setName(o.label);
      QPen pen(o.colour);
      pen.setWidthF(1.5);
      s->setPen(pen);
      c.view->chart()->addSeries(s);
      s->attachAxis(c.x);
      s->attachAxis(c.y);
      s->replace(points);
      // The legend names the runs in their colours ("#1", "#2": the key above spells them out),
      // not the live run's x / y / z.
      for (QLegendMarker* m : c.view->chart()->legend()->markers(s)) m->setLabel(QStringLiteral("#%1").arg(c.overlays.size() + 1));
      c.overlays.push_back(s);
    }
  }
  // The live run's markers only without kept runs (their swatches would name the runs' curves x / y / z).
  for (QLineSeries* s : series_)
    if (!s->name().isEmpty())
      for (QLegendMarker* m : s->chart()->legend()->markers(s)) m->setVisible(overlays.empty());
  QStringList key;
  int number = 0;
  for (const Overlay& o : overlays)
    key << QStringLiteral("<span style='color:%1'>&#9632;</span>&nbsp;#%2 %3")
               .arg(o.colour.name())
               .arg(++number)
               .arg(o.label.toHtmlEscaped());
  key_->setText(tr("Kept runs (|e|, T, |\u0393|, |u|, clearance, L\u2081, L\u2082, position solve, estimation error, |d|): %1")
                    .arg(key.join(QStringLiteral(" &nbsp; "))));
  key_->setVisible(!overlays.empty());
  updateAxes();
}

QLineSeries* PlotsPanel::overlaySeries(const QString& chartName, size_t index) const {
  for (const Chart& c : charts_)
    if (c.view->objectName() == chartName) return index < c.overlays.size() ? c.overlays[index] : nullptr;
  return nullptr;
}

void PlotsPanel::setCursor(std::optional<double> t) {
  endQuiet();
  if (t && !std::isfinite(*t)) t.reset();
  if (t == cursor_) return;
  const bool toggled = t.has_value() != cursor_.has_value();
  cursor_ = t;
  if (toggled)
    updateAxes();  // a replay shows the whole run, as a finished one; updates the cursor too
  else
    updateCursor();
}

void PlotsPanel::updateCursor() {
  for (Chart& c : charts_) {
    if (!cursor_) {
      if (c.cursor->count() > 0) c.cursor->clear();
      continue;
    }
    // Three points, as for the bound lines: Qt Charts drops a segment with both ends on the edge.
    const double lo = c.y->min(), hi = c.y->max();
    c.cursor->replace(QList<QPointF>{{*cursor_, lo}, {*cursor_, 0.5 * (lo + hi)}, {*cursor_, hi}});
  }
}

void PlotsPanel::updateAxes() {
  // Changing an axis re-lays the whole chart out, which costs far more than drawing a few new
  // points: the time axis therefore moves in steps of kStep, and a value axis only grows, so most
  // polls change no axis at all and the GUI thread stays free for the 3D view.
  double t0 = 0.0, t1 = kWindow;
  const bool overlays = overlayT1_ > overlayT0_;
  // A finished run, or one being replayed, is shown whole.
  if ((finished_ || cursor_) && tLast_ > tFirst_) {
    t0 = overlays ? std::min(tFirst_, overlayT0_) : tFirst_;
    t1 = overlays ? std::max(tLast_, overlayT1_) : tLast_;
  } else if (overlays && samples_ == 0) {
    // Kept runs and no live one yet: show them whole.
    t0 = overlayT0_;
    t1 = overlayT1_;
  } else if (tLast_ > kWindow) {
    t1 = std::ceil(tLast_ / kStep) * kStep;
    t0 = t1 - kWindow;
  }
  const double span = t1 - t0;
  const double tick = span <= 6 ? 1.0 : span <= 12 ? 2.0 : span <= 30 ? 5.0 : span <= 60 ? 10.0 : 30.0;
  if (charts_.front().x->min() != t0 || charts_.front().x->max() != t1) emptyTraces(nullptr);
  for (Chart& c : charts_) {
    if (c.x->min() == t0 && c.x->max() == t1) continue;
    c.x->setRange(t0, t1);
    c.x->setTickAnchor(0.0);
    c.x->setTickInterval(tick);
  }
  // Every time, not only when the span moved: Qt Charts (6.4) skips drawing lines that were last
  // set before the chart's first layout. Three points each, so this is free.
  updateBoundLines(t0, t1);

  const auto& p = scenario_.positionMpc;
  for (size_t i = 0; i < charts_.size(); ++i) {
    Chart& c = charts_[i];
    double lo = c.empty ? 0.0 : c.lo, hi = c.empty ? 1.0 : c.hi;
    if (!c.overlayEmpty) {
      lo = c.empty ? c.overlayLo : std::min(lo, c.overlayLo);
      hi = c.empty ? c.overlayHi : std::max(hi, c.overlayHi);
    }
    if (i == 3)  // u: its bounds are always in view
      for (int k = 0; k < 3; ++k) {
        lo = std::min(lo, p.uMin(k));
        hi = std::max(hi, p.uMax(k));
      }
    if (c.fixedZero) {
      lo = std::min(lo, 0.0);
      hi = std::max(hi, 0.0);
    }
    if (!c.rescale && lo >= c.y->min() && hi <= c.y->max()) continue;
    // An empty chart's placeholder range must not stay: the first samples fit the axis to them
    // (centimetres of estimation error would sit flat in a metre-high chart for the whole run).
    c.rescale = c.empty && c.overlayEmpty;
    emptyTraces(c.view->chart());
    const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(1e-3, 0.1 * std::abs(hi));
    // The step first: Qt Charts lays the ticks out for a new range before rangeChanged reaches the
    // retick slot, so the old step over a range a million times wider (a 100 km sphere's
    // clearance) built millions of tick items (a minute and half a GiB in the random-input test).
    c.y->setTickInterval(fmt::tickStep(lo - pad, hi + pad, 5));
    c.y->setRange(lo - pad, hi + pad);
    c.y->applyNiceNumbers();
  }
  showTraces();
  updateCursor();
}

void PlotsPanel::updateBoundLines(double t0, double t1) {
  // The shown time span, with a point inside it: without antialiasing Qt Charts drops a segment
  // whose two ends both lie on or outside the plot's edge.
  const double tm = 0.5 * (t0 + t1);
  const auto line = [&](double y) { return QList<QPointF>{{t0, y}, {tm, y}, {t1, y}}; };
  const auto& p = scenario_.positionMpc;
  for (int k = 0; k < 3; ++k) {
    uMin_[k]->replace(line(p.uMin(k)));
    uMax_[k]->replace(line(p.uMax(k)));
  }
  zeroLine_->replace(line(0.0));
}

QSize PlotsPanel::stackSize() const {
  int height = key_->isVisible() ? key_->height() : 0, width = 0;
  for (QChartView* v : views_) {
    height += v->height();
    width = std::max(width, v->width());
  }
  return {width, height};
}

void PlotsPanel::paintStack(QPainter* painter) const {
  int y = 0;
  if (key_->isVisible()) {
    key_->render(painter, QPoint(0, 0), QRegion(), QWidget::DrawChildren);
    y += key_->height();
  }
  for (QChartView* v : views_) {
    v->render(painter, QRectF(0, y, v->width(), v->height()));
    y += v->height();
  }
}

QImage PlotsPanel::render() const {
  // A chart applies new axis ranges in its next layout: an image right after a poll needs it.
  QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents);
  const qreal dpr = devicePixelRatioF();
  QImage image(stackSize() * dpr, QImage::Format_ARGB32_Premultiplied);
  image.setDevicePixelRatio(dpr);
  image.fill(Qt::white);
  QPainter painter(&image);
  paintStack(&painter);
  return image;
}

// Both exports are made in memory and written through the one write path (write_file.hpp): a
// failure midway leaves the previous file as it was.
bool PlotsPanel::exportPng(const QString& path, QString* error) const { return writePng(render(), path, error); }

bool PlotsPanel::exportSvg(const QString& path, QString* error) const {
  QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents);
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  const QSize size = stackSize();
  QSvgGenerator svg;
  svg.setOutputDevice(&buffer);
  svg.setSize(size);
  svg.setViewBox(QRect(QPoint(0, 0), size));
  svg.setTitle(QStringLiteral("mpc-planner plots"));
  QPainter painter;
  if (!painter.begin(&svg)) {
    if (error) *error = QStringLiteral("the SVG drawing could not be started");
    return false;
  }
  painter.fillRect(QRect(QPoint(0, 0), size), Qt::white);
  paintStack(&painter);
  if (!painter.end()) {
    if (error) *error = QStringLiteral("the SVG drawing could not be finished");
    return false;
  }
  buffer.close();
  return writeFileSafely(path, bytes, error);
}

}  // namespace mpcui

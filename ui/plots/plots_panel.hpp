#pragma once
// Live plots of the run beside the 3D view: tracking error, thrust, torques, the position control u
// with its bounds, clearance,
// both contraction conditions, the solve times, the estimation error and the disturbance estimate. Fed from the worker's records on the GUI thread
// at a modest rate: each poll appends only the records it has not seen, so the cost per poll is the
// new samples, not the run.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <QColor>
#include <QElapsedTimer>
#include <QRect>
#include <QString>
#include <QWidget>

#include "core/sim/sample_record.hpp"
#include "core/io/scenario.hpp"

class QChart;
class QPainter;
class QChartView;
class QLabel;
class QLineSeries;
class QValueAxis;

namespace mpcui {

class RecordFeed;

class PlotsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PlotsPanel(QWidget* parent = nullptr);

  // Reads the feed's records it has not shown yet (of a new run: starts over). Once start() was
  // called, the feed's display tick calls it at 10 Hz at most; tests call it directly.
  void poll(const RecordFeed& feed);
  void start(const RecordFeed* feed);
  // While held, the ticks leave the charts as they are; they catch up when released. Each chart
  // repaint makes Qt compose the whole window with the GL view again, which on a software GL
  // stack costs the 3D view frames while the operator moves the camera.
  void setHeld(bool held);
  bool held() const { return held_; }
  // Wall-clock cost of the timer's last poll (ms) and the interval it set for the next (ms).
  double lastPollMs() const { return lastPollMs_; }
  int pollIntervalMs() const { return pollIntervalMs_; }
  void appendRecords(const std::vector<mpc::SampleRecord>& records);
  void clear();
  // Bound lines drawn with u (u_min/u_max of the position MPC).
  void setScenario(const mpc::Scenario& scenario);
  // While running the time axes scroll over the last kWindow seconds in kStep steps (the newest
  // 8 s or more always in view); a finished run is shown whole and can be zoomed with the rubber
  // band (right click zooms out).
  void setFinished(bool finished);
  static constexpr double kWindow = 12.0;  // s
  // A move of the time axis lays out all ten charts anew and draws their time labels again: the
  // costliest poll by far, once in two seconds of wall time at 5x with 4 s steps.
  static constexpr double kStep = 4.0;  // s

  // Series by name ("error_x", "error_norm", "thrust", "tau1", "ux", "ux_min", "clearance", "L1", "L1_bound", ...,
  // "est_error", "dx_est").
  QLineSeries* series(const QString& name) const;
  QChartView* chartView(const QString& name) const;  // "error", "thrust", "torque", ...
  std::vector<QChartView*> chartViews() const { return views_; }
  size_t sampleCount() const { return samples_; }

  // Kept runs drawn over the live curves, each in its own colour: one quantity per chart (|e|,
  // T, |Gamma|, |u|, clearance, L1, L2, position solve time, estimation error, |d|), with a key of colours above.
  struct Overlay {
    QString label;
    QColor colour;
    std::vector<mpc::SampleRecord> records;
  };
  void setOverlays(const std::vector<Overlay>& overlays);
  // Series of overlay `index` in the chart `chartName` ("error", "thrust", ...).
  QLineSeries* overlaySeries(const QString& chartName, size_t index) const;
  size_t overlayCount() const { return overlayCount_; }

  // The replay cursor: a vertical line at time t on every chart; nullopt hides it.
  void setCursor(std::optional<double> t);
  std::optional<double> cursor() const { return cursor_; }

  // Every chart, stacked, as one image: PNG (raster) or SVG (vector, for papers and reports).
  // False with the cause ("cannot write "PATH": No space left on device") in *error.
  bool exportPng(const QString& path, QString* error = nullptr) const;
  bool exportSvg(const QString& path, QString* error = nullptr) const;
  QImage render() const;

 private:
  struct Chart {
    QChartView* view = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
    double lo = 0.0, hi = 0.0;  // data range of the y values so far
    bool empty = true;
    bool fixedZero = false;     // keep 0 in range (clearance's zero line)
    bool rescale = true;        // fit the y axis anew (after a clear), not only grow it
    double overlayLo = 0.0, overlayHi = 0.0;  // data range of the overlays
    bool overlayEmpty = true;
    QLineSeries* cursor = nullptr;
    std::vector<QLineSeries*> overlays;  // one per overlay run
  };
  QRect plotRect(const Chart& chart) const;
  static std::array<double, 8> chartLayout(const Chart& chart);  // axis ranges and plot area
  Chart& addChart(const QString& name, const QString& title, const QString& unit);
  QLineSeries* addSeries(Chart& chart, const QString& name, const QString& label, const QColor& colour,
                         bool dashed = false);
  void extend(Chart& chart, double y);
  void updateAxes();
  void updateBoundLines(double t0, double t1);
  void updateCursor();
  void paintStack(QPainter* painter) const;
  void onTick();
  void pollQuietly();
  void repaintCharts(bool whole);
  void endQuiet();
  QSize stackSize() const;

  // A recorded quantity of the live run: every point is kept here, and its series shows what the
  // time axis shows. Qt Charts strokes a series' whole path again on each append (its hover
  // shape), so a series holding the whole run made each poll cost in proportion to the run's
  // length; it holds its window while running, and the whole run thinned to kMaxShown
  // points once it is shown whole (finished or replayed).
  struct Trace {
    QLineSeries* series = nullptr;
    QList<QPointF> points;
    qsizetype shownFrom = 0, shownTo = 0;  // points[shownFrom, shownTo) are in the series (unthinned)
    bool shownWhole = false;
  };
  static constexpr qsizetype kMaxShown = 1600;  // a few points per pixel column of a dock-wide chart
  static QList<QPointF> thinned(const QList<QPointF>& points, qsizetype most);
  Trace& trace(const char* name);
  void showTraces();
  void emptyTraces(const QChart* chart);

  std::vector<Chart> charts_;
  std::vector<Trace> traces_;
  std::vector<QChartView*> views_;
  std::vector<QLineSeries*> series_;
  QLineSeries* uMin_[3] = {nullptr, nullptr, nullptr};
  QLineSeries* uMax_[3] = {nullptr, nullptr, nullptr};
  QLineSeries* zeroLine_ = nullptr;
  mpc::Scenario scenario_;
  QElapsedTimer sincePoll_;
  int pollIntervalMs_ = 100;
  // From a poll with new samples to the next tick with a frame, the views ignore their scenes'
  // changes (plots_panel_repaint.cpp); what the poll started from, to know what to repaint.
  bool repaintDue_ = false;
  bool polling_ = false;
  struct {
    std::vector<std::array<double, 8>> layouts;  // each chart's chartLayout()
    size_t samples = 0;
    std::uint64_t runId = 0;
  } quiet_;
  bool frameThisTick_ = false;
  int ticksWaited_ = 0;
  QLabel* key_ = nullptr;
  const RecordFeed* feed_ = nullptr;
  std::uint64_t runId_ = 0;
  size_t samples_ = 0;
  double tFirst_ = 0.0, tLast_ = 0.0;
  bool finished_ = false;
  bool held_ = false;
  size_t overlayCount_ = 0;
  double overlayT0_ = 0.0, overlayT1_ = 0.0;  // time span of the overlays (0, 0 without)
  std::optional<double> cursor_;
  double lastPollMs_ = 0.0;
};

}  // namespace mpcui

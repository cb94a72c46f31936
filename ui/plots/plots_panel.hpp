#pragma once
// Live plots of the run beside the 3D view: tracking error, thrust, torques, the position control u
// with its bounds, clearance,
// both contraction conditions and the solve times. Fed from the worker's records on the GUI thread
// at a modest rate: each poll appends only the records it has not seen, so the cost per poll is the
// new samples, not the run.
#include <cstdint>
#include <vector>

#include <QString>
#include <QWidget>

#include "core/sample_record.hpp"
#include "core/scenario.hpp"

class QChart;
class QChartView;
class QLineSeries;
class QValueAxis;
class QTimer;

namespace mpcui {

class SimulationWorker;

class PlotsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PlotsPanel(QWidget* parent = nullptr);

  // Reads the worker's new records (of a new run: starts over). The panel's own timer calls it at
  // 10 Hz once start() was called; tests call it directly.
  void poll(const SimulationWorker& worker);
  void start(const SimulationWorker* worker);
  void appendRecords(const std::vector<mpc::SampleRecord>& records);
  void clear();
  // Bound lines drawn with u (u_min/u_max of the position MPC).
  void setScenario(const mpc::Scenario& scenario);
  // While running the time axes scroll over the last kWindow seconds (in 2 s steps); a finished run is shown
  // whole and can be zoomed with the rubber band (right click zooms out).
  void setFinished(bool finished);
  static constexpr double kWindow = 10.0;  // s

  // Series by name ("error_x", "error_norm", "thrust", "tau1", "ux", "ux_min", "clearance", "L1", "L1_bound", ...).
  QLineSeries* series(const QString& name) const;
  QChartView* chartView(const QString& name) const;  // "error", "thrust", "torque", ...
  std::vector<QChartView*> chartViews() const { return views_; }
  size_t sampleCount() const { return samples_; }

  // Every chart, stacked, as one PNG (Qt SVG is not available on the target: no SVG export).
  bool exportPng(const QString& path) const;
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
  };
  Chart& addChart(const QString& name, const QString& title, const QString& unit);
  QLineSeries* addSeries(Chart& chart, const QString& name, const QString& label, const QColor& colour,
                         bool dashed = false);
  void extend(Chart& chart, double y);
  void updateAxes();
  void updateBoundLines(double t0, double t1);

  std::vector<Chart> charts_;
  std::vector<QChartView*> views_;
  std::vector<QLineSeries*> series_;
  QLineSeries* uMin_[3] = {nullptr, nullptr, nullptr};
  QLineSeries* uMax_[3] = {nullptr, nullptr, nullptr};
  QLineSeries* zeroLine_ = nullptr;
  mpc::Scenario scenario_;
  QTimer* timer_ = nullptr;
  const SimulationWorker* worker_ = nullptr;
  std::uint64_t runId_ = 0;
  size_t samples_ = 0;
  double tFirst_ = 0.0, tLast_ = 0.0;
  bool finished_ = false;
};

}  // namespace mpcui

// The live plots: after a few seconds of flight every series holds exactly the values of the
// worker's records at the records' times, polling appends only what is new, a reset empties the
// plots, and the export writes an image of them.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QFileInfo>
#include <QLineSeries>
#include <QValueAxis>
#include <QChartView>
#include <QPaintEvent>
#include <QSignalSpy>

#include "ui/plots/plots_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class PlotsTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup() { window_.reset(); }
  void seriesEqualTheRecords();
  void resetClearsThePlots();
  void exportWritesPng();
  void exportWritesSvg();
  void chartsWaitWhileTheCameraMoves();
  void chartsRepaintInTheViewsFrame();
  void aLongRunShowsItsWindowWhileFlyingAndItsPeaksWhenWhole();
  void aPollChangesEachSeriesOnce();

 private:
  // Flies at full speed until t >= `seconds`, then pauses and lets the plots catch up.
  std::vector<mpc::SampleRecord> fly(double seconds);
  std::unique_ptr<MainWindow> window_;
  PlotsPanel* plots_ = nullptr;
};

void PlotsTest::init() {
  window_ = test::openWindow(test::paperScenario());
  plots_ = window_->plotsPanel();
  QVERIFY(plots_);
  // The dock starts open (the 3D view keeps its frame rate with it, docs/measurements.md); the
  // operator closes and opens it from View.
  auto* dock = window_->findChild<QDockWidget*>("plotsDock");
  QVERIFY(dock && dock->isVisible());
  dock->toggleViewAction()->trigger();
  QVERIFY(!dock->isVisible());
  dock->toggleViewAction()->trigger();
  QVERIFY(dock->isVisible());
}

std::vector<mpc::SampleRecord> PlotsTest::fly(double seconds) {
  SimulationWorker* worker = window_->worker();
  auto* speed = window_->findChild<QComboBox*>("speed");
  // 5x, not as fast as it goes: the whole run takes a tenth of a second then, too fast to pause
  // at a chosen time.
  speed->setCurrentIndex(speed->findData(static_cast<int>(SimSpeed::Five)));
  window_->action("startPause")->trigger();
  [&] { QTRY_VERIFY_WITH_TIMEOUT(worker->snapshot().time >= seconds, 30000); }();
  window_->action("startPause")->trigger();
  [&] { QTRY_VERIFY_WITH_TIMEOUT(!worker->snapshot().running, 5000); }();
  worker->waitUntilIdle(5000);
  const std::vector<mpc::SampleRecord> records = worker->allRecords();
  // The panel's own 10 Hz timer feeds it; wait for it rather than calling poll().
  [&] { QTRY_COMPARE_WITH_TIMEOUT(plots_->sampleCount(), records.size(), 5000); }();
  return records;
}

void PlotsTest::seriesEqualTheRecords() {
  const std::vector<mpc::SampleRecord> records = fly(3.0);
  QVERIFY(records.size() >= 30);
  auto check = [&](const char* name, const std::function<double(const mpc::SampleRecord&)>& value) {
    const QLineSeries* s = plots_->series(QLatin1String(name));
    QVERIFY2(s, name);
    QCOMPARE(static_cast<size_t>(s->count()), records.size());
    for (size_t i = 0; i < records.size(); ++i) {
      const QPointF p = s->at(static_cast<int>(i));
      QCOMPARE(p.x(), records[i].t);
      QVERIFY2(p.y() == value(records[i]),
               qPrintable(QStringLiteral("%1[%2] = %3, record says %4").arg(name).arg(i).arg(p.y()).arg(value(records[i]))));
    }
  };
  check("error_x", [](const auto& r) { return (r.state.position - r.referencePosition).x(); });
  check("error_y", [](const auto& r) { return (r.state.position - r.referencePosition).y(); });
  check("error_z", [](const auto& r) { return (r.state.position - r.referencePosition).z(); });
  check("error_norm", [](const auto& r) { return (r.state.position - r.referencePosition).norm(); });
  check("thrust", [](const auto& r) { return r.thrust; });
  check("tau1", [](const auto& r) { return r.torque.x(); });
  check("tau2", [](const auto& r) { return r.torque.y(); });
  check("tau3", [](const auto& r) { return r.torque.z(); });
  check("ux", [](const auto& r) { return r.u.x(); });
  check("uy", [](const auto& r) { return r.u.y(); });
  check("uz", [](const auto& r) { return r.u.z(); });
  check("clearance", [](const auto& r) { return r.minClearance; });
  check("L1", [](const auto& r) { return r.L1; });
  check("L1_bound", [](const auto& r) { return r.L1Bound; });
  check("L2", [](const auto& r) { return r.L2; });
  check("L2_bound", [](const auto& r) { return r.L2Bound; });
  check("pos_solve_ms", [](const auto& r) { return r.positionSolveMs; });
  check("att_solve_ms", [](const auto& r) { return r.attitudeSolveMs; });

  // The bounds: u's limits in the scenario and the clearance's zero line.
  const mpc::Scenario s = window_->worker()->snapshot().scenario;
  QCOMPARE(plots_->series("ux_max")->at(0).y(), s.positionMpc.uMax(0));
  QCOMPARE(plots_->series("uz_min")->at(1).y(), s.positionMpc.uMin(2));
  QCOMPARE(plots_->series("clearance_zero")->at(0).y(), 0.0);

  // The time axis scrolls with the run: the newest sample is in view, within the window.
  const auto axes = plots_->chartView("error")->chart()->axes(Qt::Horizontal);
  QCOMPARE(axes.size(), 1);
  const auto* x = static_cast<const QValueAxis*>(axes.front());
  QVERIFY(x->min() <= records.back().t && records.back().t <= x->max());
  QCOMPARE(x->max() - x->min(), PlotsPanel::kWindow);

  // Polling again without new records appends nothing.
  window_->pollSimulation();
  plots_->poll(*window_->feed());
  QCOMPARE(plots_->series("thrust")->count(), static_cast<int>(records.size()));
  test::saveShot(window_->grab().toImage(), "plots-window");
}

void PlotsTest::resetClearsThePlots() {
  fly(1.0);
  QVERIFY(plots_->series("L1")->count() > 0);
  window_->action("reset")->trigger();
  QTRY_COMPARE_WITH_TIMEOUT(plots_->sampleCount(), size_t(0), 5000);
  for (const char* name : {"error_norm", "thrust", "tau2", "clearance", "L1", "L2_bound", "pos_solve_ms"})
    QCOMPARE(plots_->series(QLatin1String(name))->count(), 0);
}

void PlotsTest::exportWritesPng() {
  fly(1.0);
  const QString path = QDir::temp().filePath(QStringLiteral("mpc-plots-test.png"));
  QFile::remove(path);
  QVERIFY(window_->exports()->exportPlotsPng(path));
  const QImage image(path);
  QVERIFY(!image.isNull());
  QVERIFY(image.height() > image.width());  // the charts, stacked
  test::saveShot(image, "plots-export");
  QFile::remove(path);
}

void PlotsTest::exportWritesSvg() {
  fly(1.0);
  const QString path = QDir::temp().filePath(QStringLiteral("mpc-plots-test.svg"));
  QFile::remove(path);
  QVERIFY(window_->exports()->exportPlots(path));
  QFile file(path);
  QVERIFY(file.open(QIODevice::ReadOnly));
  const QByteArray svg = file.readAll();
  // A vector drawing: the charts' titles as text and their curves as paths, not one bitmap.
  QVERIFY(svg.contains("<svg"));
  QVERIFY(svg.contains("Position error"));
  QVERIFY(svg.contains("Attitude contraction"));
  QVERIFY(svg.count("<path") + svg.count("<polyline") >= 8);
  QVERIFY(!svg.contains("<image"));
  file.close();
  QFile::remove(path);
}

void PlotsTest::chartsWaitWhileTheCameraMoves() {
  SimulationWorker* worker = window_->worker();
  worker->setSpeed(SimSpeed::RealTime);
  worker->start();
  QTRY_VERIFY_WITH_TIMEOUT(plots_->sampleCount() >= 5, 10000);
  // A drag on empty space orbits: the charts hold still meanwhile (each repaint would cost the
  // 3D view a composition of the whole window).
  SceneView* view = window_->sceneView();
  const QPointF corner(40, view->height() - 40.0);
  test::press(view, corner);
  QVERIFY(plots_->held());
  const size_t before = plots_->sampleCount();
  for (int i = 0; i < 10; ++i) {
    test::moveTo(view, corner + QPointF(3.0 * i, 0.0));
    QTest::qWait(60);
  }
  QCOMPARE(plots_->sampleCount(), before);
  QVERIFY(worker->snapshot().recordCount > static_cast<int>(before));  // the flight went on
  test::release(view, corner + QPointF(27.0, 0.0));
  QVERIFY(!plots_->held());
  QVERIFY(plots_->sampleCount() > before);  // caught up at once
  worker->pause();
}

namespace {
// Numbers the window's repaint passes (each one a compose of the whole window with the GL view's
// texture and a swap) and notes which passes painted a chart and which the 3D view.
class PassRecorder : public QObject {
 public:
  PassRecorder(QWidget* window, QWidget* view, const std::vector<QChartView*>& charts) : window_(window), view_(view) {
    for (QChartView* c : charts) charts_.insert(c->viewport());
  }
  int pass = 0;
  std::set<int> chartPasses, viewPasses;
  int chartPaints = 0, wholeChartPaints = 0;  // a whole chart: its title, legend and tick labels too
  bool eventFilter(QObject* o, QEvent* e) override {
    if (o == window_ && e->type() == QEvent::UpdateRequest) ++pass;
    if (e->type() == QEvent::Paint) {
      if (o == view_) viewPasses.insert(pass);
      if (charts_.count(o)) {
        chartPasses.insert(pass);
        ++chartPaints;
        const auto* w = static_cast<QWidget*>(o);
        if (static_cast<QPaintEvent*>(e)->region().boundingRect().contains(w->rect())) ++wholeChartPaints;
      }
    }
    return false;
  }

 private:
  QWidget* window_;
  QWidget* view_;
  std::set<QObject*> charts_;
};
}  // namespace

// Each chart repaint of its own made Qt compose the whole window with the 3D view again and swap:
// at 5x on a software renderer the view lost half its frames with the dock open (bench/RESULTS.md).
// The charts now repaint in the passes that draw the view's frame, and they still follow the flight.
// And a repaint is the curves' plot area: a whole chart (its title, legend and tick labels, rich
// text laid out anew, half a chart's painting) only where an axis moved.
void PlotsTest::chartsRepaintInTheViewsFrame() {
  SimulationWorker* worker = window_->worker();
  worker->setSpeed(SimSpeed::Five);
  worker->start();
  QTRY_VERIFY_WITH_TIMEOUT(plots_->sampleCount() >= 5, 10000);
  PassRecorder passes(window_.get(), window_->sceneView(), plots_->chartViews());
  qApp->installEventFilter(&passes);
  const size_t before = plots_->sampleCount();
  QTest::qWait(2000);
  qApp->removeEventFilter(&passes);
  worker->pause();
  QVERIFY(plots_->sampleCount() > before + 20);  // live: 2 s at 5x are 100 samples
  std::vector<int> alone;
  std::set_difference(passes.chartPasses.begin(), passes.chartPasses.end(), passes.viewPasses.begin(),
                      passes.viewPasses.end(), std::back_inserter(alone));
  qInfo("%zu passes painted charts, %zu of them without the view's frame; %zu passes drew the view; %d chart paints, %d whole",
        passes.chartPasses.size(), alone.size(), passes.viewPasses.size(), passes.chartPaints, passes.wholeChartPaints);
  QVERIFY(passes.chartPasses.size() >= 5);  // about 10 a second
  // A repaint may still fall in a pass of its own when the GUI thread waits for a core longer than a tick.
  QVERIFY2(alone.size() * 5 <= passes.chartPasses.size(), "the charts repaint in passes of their own");
  QVERIFY2(passes.wholeChartPaints * 2 <= passes.chartPaints, "the charts repaint whole for new samples");
}

// A series used to hold the whole run, and Qt Charts strokes all of it again on each append: at
// five minutes of flight a poll took 100 ms of the GUI thread (bench/RESULTS.md). While flying, a
// series now holds its window; shown whole, the run thinned to its envelope.
void PlotsTest::aLongRunShowsItsWindowWhileFlyingAndItsPeaksWhenWhole() {
  PlotsPanel panel;
  panel.resize(340, 1200);
  panel.show();
  std::vector<mpc::SampleRecord> all;
  double t = 0.0;
  for (int poll = 0; poll < 1200; ++poll) {  // 600 s at Ts = 0.1 s, five samples a poll
    std::vector<mpc::SampleRecord> batch(5);
    for (mpc::SampleRecord& r : batch) {
      r.t = t;
      r.thrust = 9.81 + std::sin(0.7 * t);
      r.minClearance = 1.0 + std::cos(0.3 * t);
      t += 0.1;
    }
    batch[2].thrust = poll == 777 ? 40.0 : batch[2].thrust;  // one spike, a few minutes in
    batch[3].minClearance = poll == 311 ? -0.25 : batch[3].minClearance;  // one brief collision
    panel.appendRecords(batch);
    all.insert(all.end(), batch.begin(), batch.end());
    if (poll % 100 == 99) {
      const QLineSeries* thrust = panel.series("thrust");
      const auto* x = static_cast<const QValueAxis*>(panel.chartView("thrust")->chart()->axes(Qt::Horizontal).front());
      QVERIFY2(thrust->count() <= static_cast<int>(PlotsPanel::kWindow / 0.1) + 3,  // and the point entering it
               qPrintable(QStringLiteral("%1 points at t = %2 s").arg(thrust->count()).arg(t)));
      QCOMPARE(thrust->at(thrust->count() - 1).x(), all.back().t);  // the newest sample is drawn
      QVERIFY(thrust->at(0).x() <= x->min());                     // the curve enters from the edge
      QCOMPARE(thrust->at(thrust->count() - 1).y(), all.back().thrust);
    }
  }
  panel.setFinished(true);
  for (const char* name : {"thrust", "clearance", "error_norm"}) {
    const QLineSeries* s = panel.series(QLatin1String(name));
    QVERIFY2(s->count() >= 800 && s->count() <= 1601, qPrintable(QStringLiteral("%1: %2").arg(name).arg(s->count())));
    QCOMPARE(s->at(0).x(), all.front().t);
    QCOMPARE(s->at(s->count() - 1).x(), all.back().t);
  }
  double top = -1e9, least = 1e9;
  for (const QPointF& p : panel.series("thrust")->points()) top = std::max(top, p.y());
  for (const QPointF& p : panel.series("clearance")->points()) least = std::min(least, p.y());
  QCOMPARE(top, 40.0);     // the spike survives the thinning
  QCOMPARE(least, -0.25);  // and so does the collision
  // Flying again (a new run): the window again, from its own samples.
  panel.clear();
  panel.setFinished(false);
  QCOMPARE(panel.series("thrust")->count(), 0);
  panel.appendRecords(std::vector<mpc::SampleRecord>(all.begin(), all.begin() + 50));
  QCOMPARE(panel.series("thrust")->count(), 50);
}

// QXYSeries::append(QList) adds its points one by one and Qt Charts strokes the whole series
// again for each: five strokes per series per poll at 5x, three quarters of a poll's cost
// (bench/RESULTS.md). A poll hands each series its window once (emptied first when the time axis
// moves, so that the new range does not stroke the old points).
void PlotsTest::aPollChangesEachSeriesOnce() {
  PlotsPanel panel;
  panel.resize(340, 1200);
  panel.show();
  std::vector<mpc::SampleRecord> batch(5);
  double t = 0.0;
  const auto next = [&] {
    for (mpc::SampleRecord& r : batch) {
      r.t = t;
      r.thrust = 9.81 + std::sin(t);
      t += 0.1;
    }
  };
  next();
  panel.appendRecords(batch);
  QLineSeries* thrust = panel.series("thrust");
  QSignalSpy added(thrust, &QXYSeries::pointAdded), replaced(thrust, &QXYSeries::pointsReplaced),
      removed(thrust, &QXYSeries::pointsRemoved);
  for (int poll = 0; poll < 60; ++poll) {  // 30 s: the time axis moves too
    next();
    const qsizetype before = replaced.count() + removed.count();
    panel.appendRecords(batch);
    QCOMPARE(added.count(), 0);
    QVERIFY2(replaced.count() + removed.count() - before <= 2, qPrintable(QStringLiteral("poll %1").arg(poll)));
    QCOMPARE(thrust->at(thrust->count() - 1), QPointF(batch.back().t, batch.back().thrust));
  }
}

MPC_UI_TEST_MAIN(PlotsTest)
#include "test_plots.moc"

// Responsiveness: frames drawn per second by the 3D view while the camera orbits and the
// simulation runs at real time on the paper's scene. Prints the measurement; the floor it
// asserts is below the 60 fps target so that a loaded CI machine does not flake
// (MPC_UI_MIN_FPS overrides it). MPC_UI_TABLE=1 opens the mission table. MPC_UI_DRAG_RADIUS=1 first drags out a sphere at the largest
// legal radius. MPC_UI_ZOOM=N turns the wheel N notches towards the scene first (a near view);
// MPC_UI_SHOT=NAME saves the view as NAME.png (saveShot) before the orbit. MPC_UI_SPEED=5 flies at 5x real time.
// MPC_UI_PLOTS=0 closes the plots dock (open by default). MPC_UI_ORBIT=0 watches without orbiting.
// MPC_UI_ALTERNATE=N watches with the dock closed and open in turn (alternatePlotsDock).
// It also prints the GUI thread's CPU time per frame (plots open minus closed is the plots' share)
// and the label placer's own cost per frame, replaying the last frame's labels through it.
#include <algorithm>
#include <ctime>
#include <map>
#include <vector>

#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QTimer>
#include <QWheelEvent>

#include "core/io/scenario_io.hpp"
#include "ui/model/obstacle_limits.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The placer's bookkeeping for one frame (record every label, then resolve), with the labels of
// the last frame drawn; the cull callback's projection per label comes on top (a few matrix
// products).
double labelPlacerMicroseconds(const SceneView& view) {
  auto& placer = const_cast<LabelPlacer&>(view.labels());
  const std::vector<LabelPlacer::Label> labels = placer.lastFrame();
  constexpr int kRounds = 2000;
  QElapsedTimer t;
  t.start();
  for (int i = 0; i < kRounds; ++i) {
    for (const LabelPlacer::Label& l : labels) placer.record(l.text, l.rect, l.priority);
    placer.resolve();
  }
  return static_cast<double>(t.nsecsElapsed()) * 1e-3 / kRounds;
}

QString loadAverage() {
  QFile f(QStringLiteral("/proc/loadavg"));
  return f.open(QIODevice::ReadOnly) ? QString::fromLatin1(f.readAll()).section(QLatin1Char(' '), 0, 2) : QString();
}

// MPC_UI_PAINTS=1: which widgets repaint while measuring (each repaint is a compose of the window
// with the GL view, and so a frame's worth of the software renderer's time).
class PaintCounter : public QObject {
 public:
  std::map<QString, int> counts;
  bool eventFilter(QObject* o, QEvent* e) override {
    if (e->type() == QEvent::Paint) {
      QObject* named = o;
      while (named && named->objectName().isEmpty()) named = named->parent();
      ++counts[QStringLiteral("%1 in %2").arg(QString::fromLatin1(o->metaObject()->className()),
                                              named ? named->objectName() : QStringLiteral("?"))];
    }
    return false;
  }
};


// CPU time of the software renderer's threads (Mesa's llvmpipe-N), from the kernel's per-thread
// schedstat (ns on a CPU): with the GUI thread's, what a frame costs the machine, whatever the load.
double rasterCpuSeconds() {
  double ns = 0.0;
  for (const QString& tid : QDir(QStringLiteral("/proc/self/task")).entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
    QFile comm(QStringLiteral("/proc/self/task/%1/comm").arg(tid)), stat(QStringLiteral("/proc/self/task/%1/schedstat").arg(tid));
    if (!comm.open(QIODevice::ReadOnly) || !comm.readAll().startsWith("llvmpipe") || !stat.open(QIODevice::ReadOnly)) continue;
    ns += QString::fromLatin1(stat.readAll()).section(QLatin1Char(' '), 0, 0).toDouble();
  }
  return ns * 1e-9;
}

// Runs the event loop for `ms` (QTest::qWait sleeps in 10 ms slices, which would cap the rate).
void runLoop(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

// MPC_UI_ALTERNATE=N: the plots dock closed and open in turn, N phases each, counted over each
// phase's last second after half a second to settle (the view's new size, the charts' catch-up).
// Phases a second apart see the same load on a shared machine, where two runs a minute apart do
// not: the open / closed ratio holds where each frame rate alone swings by a third. The flight
// starts anew every four phases (30 s at 5x, the paper's flight through its obstacles), closed,
// open, open, closed, then open, closed, closed, open: each part of the flight and each place in a
// pair is seen as often with the dock open as closed.
void alternatePlotsDock(SimulationWorker* worker, SceneView* view, QDockWidget* dock, int phasesEach) {
  struct Phase {
    bool open;
    double seconds, frames, cpu, raster;
  };
  std::vector<Phase> phases;
  for (int i = 0; i < 2 * phasesEach; ++i) {
    const bool open = (((i % 4) + 1) / 2 % 2 == 1) != ((i / 4) % 2 == 1);
    if (i % 4 == 0) {
      worker->reset();
      worker->start();
    }
    dock->setVisible(open);
    runLoop(500);
    const int frames0 = view->framesRendered();
    const double cpu0 = threadCpuSeconds(), raster0 = rasterCpuSeconds();
    QElapsedTimer clock;
    clock.start();
    runLoop(1000);
    phases.push_back({open, clock.elapsed() / 1000.0, double(view->framesRendered() - frames0), threadCpuSeconds() - cpu0,
                      rasterCpuSeconds() - raster0});
  }
  double seconds[2] = {0, 0}, frames[2] = {0, 0}, cpu[2] = {0, 0}, raster[2] = {0, 0};
  std::vector<double> ratios;
  for (size_t i = 0; i < phases.size(); ++i) {
    const Phase& p = phases[i];
    seconds[p.open] += p.seconds;
    frames[p.open] += p.frames;
    cpu[p.open] += p.cpu;
    raster[p.open] += p.raster;
    if (i % 2 == 1) {
      const Phase& o = p.open ? p : phases[i - 1];
      const Phase& c = p.open ? phases[i - 1] : p;
      ratios.push_back((o.frames / o.seconds) / std::max(1e-9, c.frames / c.seconds));
    }
  }
  std::sort(ratios.begin(), ratios.end());
  QStringList each;
  for (double r : ratios) each << QString::number(r, 'f', 2);
  const double fpsOpen = frames[1] / seconds[1], fpsClosed = frames[0] / seconds[0];
  const auto perFrame = [&](const double* x, int open) { return 1e3 * x[open] / std::max(1.0, frames[open]); };
  qInfo("alternating %d phases each: dock closed %.1f fps (per frame: GUI thread %.2f ms, llvmpipe %.2f ms), "
        "open %.1f fps (GUI thread %.2f ms, llvmpipe %.2f ms); open / closed %.3f; pairs' ratios %s (median %.3f); load %s",
        phasesEach, fpsClosed, perFrame(cpu, 0), perFrame(raster, 0), fpsOpen, perFrame(cpu, 1), perFrame(raster, 1),
        fpsOpen / fpsClosed, qPrintable(each.join(QLatin1Char(' '))), ratios[ratios.size() / 2], qPrintable(loadAverage()));
}
}  // namespace

class FrameRateTest : public QObject {
  Q_OBJECT

 private slots:
  void orbitWhileSimulatingAtRealTime();
};

void FrameRateTest::orbitWhileSimulatingAtRealTime() {
  // MPC_UI_SCENARIO=FILE: on that scenario instead (large scenes: a 47 km sphere, 10,000 obstacles).
  mpc::Scenario scenario = test::paperScenario();
  if (qEnvironmentVariableIsSet("MPC_UI_SCENARIO")) {
    const mpc::ScenarioLoadResult r = mpc::loadScenarioFile(qEnvironmentVariable("MPC_UI_SCENARIO").toStdString());
    QVERIFY2(r.ok, r.error.c_str());
    scenario = r.scenario;
  }
  auto w = test::openWindow(scenario);
  // The live plots dock starts open, as an operator watching the curves has it; MPC_UI_PLOTS=0
  // closes it, MPC_UI_FLOAT=1 floats it.
  auto* plotsDock = w->findChild<QDockWidget*>("plotsDock");
  if (qEnvironmentVariableIsSet("MPC_UI_PLOTS") && qEnvironmentVariableIntValue("MPC_UI_PLOTS") == 0) plotsDock->hide();
  if (qEnvironmentVariableIntValue("MPC_UI_FLOAT") == 1) plotsDock->setFloating(true);
  test::settle(*w, 200);
  // MPC_UI_TABLE=1: with the mission table open (it follows the document, not the run).
  if (qEnvironmentVariableIntValue("MPC_UI_TABLE") == 1) {
    w->findChild<QDockWidget*>("missionTableDock")->show();
    test::settle(*w, 200);
  }
  SceneView* view = w->sceneView();
  if (qEnvironmentVariableIntValue("MPC_UI_DRAG_RADIUS") == 1) {
    // As an operator would: drag a sphere from the centre to the corner, fit all, again, until
    // the drag reaches the largest radius the tools allow.
    view->setTool(SceneView::Tool::PlaceSphere);
    double radius = 0.0;
    for (int i = 0; i < 40 && radius < limits::kObstacleRadiusMax; ++i) {
      const QPointF centre(view->width() / 2.0, view->height() / 2.0);
      test::press(view, centre);
      for (int s = 1; s <= 10; ++s) test::moveTo(view, centre + (QPointF(5, 5) - centre) * (s / 10.0));
      test::release(view, QPointF(5, 5));
      radius = w->document()->scenario().obstacles.back().radius;
      view->fitAll();
      test::settle(*w, 50);
    }
    qInfo("dragged out a sphere of radius %.1f m", radius);
  }
  view->setTool(SceneView::Tool::SelectMove);
  view->setContinuousRendering(true);
  // MPC_UI_SPEED=5: fly at five times real time (2: twice), as an operator watching a long run would.
  const int speed = qEnvironmentVariableIntValue("MPC_UI_SPEED");
  w->worker()->setSpeed(speed == 5 ? SimSpeed::Five : speed == 2 ? SimSpeed::Double : SimSpeed::RealTime);
  // MPC_UI_NO_SIM=1: orbit a paused scene (the rendering alone; a 10,000-obstacle run is slow).
  if (qEnvironmentVariableIntValue("MPC_UI_NO_SIM") != 1) w->worker()->start();
  for (int i = 0; i < qEnvironmentVariableIntValue("MPC_UI_ZOOM"); ++i) {
    const QPointF at(view->width() / 2.0, view->height() / 2.0);
    QWheelEvent e(at, view->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase,
                  false);
    QApplication::sendEvent(view, &e);
    test::settle(*w, 20);
  }
  QTest::qWait(1000);  // warm-up: GL objects compiled, solver running
  if (qEnvironmentVariableIsSet("MPC_UI_SHOT")) test::saveShot(view->renderImage(), qEnvironmentVariable("MPC_UI_SHOT"));

  if (qEnvironmentVariableIsSet("MPC_UI_ALTERNATE")) {
    alternatePlotsDock(w->worker(), view, plotsDock, std::max(1, qEnvironmentVariableIntValue("MPC_UI_ALTERNATE")));
    w->worker()->pause();
    return;
  }
  const QPointF start(40, view->height() - 40.0);  // empty corner: a drag there orbits
  // MPC_UI_ORBIT=0: no orbit, the view redrawn by its timer alone: the plots keep polling (a held
  // mouse button in the view holds them, so the orbit measures the view without their updates).
  const bool orbiting = !qEnvironmentVariableIsSet("MPC_UI_ORBIT") || qEnvironmentVariableIntValue("MPC_UI_ORBIT") != 0;
  if (orbiting) test::press(view, start);
  const int frames0 = view->framesRendered();
  const double t0 = w->worker()->snapshot().time;
  QElapsedTimer clock;
  clock.start();
  const double cpu0 = threadCpuSeconds();
  // The orbit is driven from the event loop: QTest::qWait sleeps in 10 ms slices, which would
  // cap the measured rate by itself.
  int k = 0;
  QTimer orbit;
  orbit.setInterval(8);
  QObject::connect(&orbit, &QTimer::timeout, [&] {
    test::moveTo(view, start + QPointF(40.0 * std::sin(k * 0.05), 10.0 * std::cos(k * 0.05)));
    ++k;
  });
  if (orbiting) orbit.start();
  PaintCounter paints;
  if (qEnvironmentVariableIntValue("MPC_UI_PAINTS") == 1) qApp->installEventFilter(&paints);
  QEventLoop loop;
  QTimer::singleShot(4000, &loop, &QEventLoop::quit);
  loop.exec();
  orbit.stop();
  if (orbiting) test::release(view, start);
  const double seconds = clock.elapsed() / 1000.0;
  const int frames = view->framesRendered() - frames0;
  const double guiMsPerFrame = (threadCpuSeconds() - cpu0) * 1e3 / std::max(1, frames);
  const double fps = frames / seconds;
  const double rtf = (w->worker()->snapshot().time - t0) / seconds;
  w->worker()->pause();
  qApp->removeEventFilter(&paints);
  for (const auto& [name, n] : paints.counts) qInfo("paints per second: %5.1f %s", n / seconds, qPrintable(name));
  qInfo("frame rate while %s and simulating: %.1f fps (view %dx%d logical, dpr %.1f); "
        "simulation advanced at %.2fx real time",
        orbiting ? "orbiting" : "watching", fps, view->width(), view->height(), view->devicePixelRatioF(), rtf);
  qInfo("GUI thread CPU %.2f ms per frame (plots dock %s, last poll %.1f ms, next in %d ms); label placer %.1f us "
        "per frame (%zu labels); load %s",
        guiMsPerFrame, plotsDock->isVisible() ? "open" : "closed", w->plotsPanel()->lastPollMs(),
        w->plotsPanel()->pollIntervalMs(), labelPlacerMicroseconds(*view),
        view->labels().lastFrame().size(), qPrintable(loadAverage()));
  const double minimum = qEnvironmentVariableIsSet("MPC_UI_MIN_FPS") ? qEnvironmentVariable("MPC_UI_MIN_FPS").toDouble() : 24.0;
  QVERIFY2(fps >= minimum, qPrintable(QStringLiteral("%1 fps < %2").arg(fps).arg(minimum)));
}

MPC_UI_TEST_MAIN(FrameRateTest)
#include "test_frame_rate.moc"

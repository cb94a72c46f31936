// Seeded random input, as a QA engineer drives the planner: a few hundred clicks, drags, wheel
// turns, tool and view keys, side-panel and toolbar edits, runs and undos, in a random order.
// After every action: the document is a valid scenario, the simulation worker answers, no
// number the view or the simulation shows is NaN, and resident memory stays bounded.
//
// MPC_UI_SEED=N replays a seed (a failure prints the seed, the action number and the last
// actions), MPC_UI_SEED=random draws one; MPC_UI_ACTIONS=N sets the number of actions.
#include <QPushButton>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QRandomGenerator>
#include <QSlider>
#include <QUndoStack>
#include <QWheelEvent>
#include <cmath>
#include <deque>

#include "core/io/scenario_io.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {

double residentMiB() {
  QFile status(QStringLiteral("/proc/self/status"));
  if (!status.open(QIODevice::ReadOnly)) return 0.0;
  for (const QByteArray& line : status.readAll().split('\n'))
    if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ').front().toDouble() / 1024.0;
  return 0.0;
}

bool finite(const mpc::Vec3& v) { return v.allFinite(); }

}  // namespace

class RandomInputTest : public QObject {
  Q_OBJECT

 private slots:
  void randomActionsKeepThePlannerConsistent();
};

void RandomInputTest::randomActionsKeepThePlannerConsistent() {
  quint32 seed = 20261215;
  if (qEnvironmentVariable("MPC_UI_SEED") == QLatin1String("random"))
    seed = QRandomGenerator::global()->generate();
  else if (qEnvironmentVariableIsSet("MPC_UI_SEED"))
    seed = qEnvironmentVariable("MPC_UI_SEED").toUInt();
  const int actions = qEnvironmentVariableIsSet("MPC_UI_ACTIONS") ? qEnvironmentVariableIntValue("MPC_UI_ACTIONS") : 300;
  qInfo("random input: seed %u, %d actions (replay: MPC_UI_SEED=%u)", seed, actions, seed);
  QRandomGenerator rng(seed);

  auto w = test::openWindow(test::paperScenario());
  SceneView* view = w->sceneView();
  ScenarioDocument* doc = w->document();
  const QList<ParamRow*> rows = w->sidePanel()->findChildren<ParamRow*>();
  QVERIFY(!rows.isEmpty());
  auto* radius = w->findChild<QDoubleSpinBox*>(QStringLiteral("placementRadius"));
  auto* plane = w->findChild<QDoubleSpinBox*>(QStringLiteral("planeAltitude"));
  QVERIFY(radius && plane);
  const double startMiB = residentMiB();

  std::deque<QString> recent;  // the last actions, printed with a failure
  auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * rng.generateDouble(); };
  auto inView = [&] { return QPointF(uniform(5, view->width() - 5), uniform(5, view->height() - 5)); };
  // Keys with window shortcuts or view bindings; none opens a modal dialog.
  const struct {
    int key;
    Qt::KeyboardModifiers mods;
    const char* name;
  } keys[] = {{Qt::Key_1, {}, "1"},          {Qt::Key_2, {}, "2"},          {Qt::Key_3, {}, "3"},
              {Qt::Key_4, {}, "4"},          {Qt::Key_5, {}, "5"},          {Qt::Key_6, {}, "6"},
              {Qt::Key_7, {}, "7"},          {Qt::Key_Return, {}, "Return"}, {Qt::Key_Backspace, {}, "Backspace"},
              {Qt::Key_F, {}, "F"},          {Qt::Key_T, {}, "T"},
              {Qt::Key_I, {}, "I"},          {Qt::Key_P, {}, "P"},          {Qt::Key_S, {}, "S"},
              {Qt::Key_S, Qt::ShiftModifier, "Shift+S"}, {Qt::Key_R, {}, "R"}, {Qt::Key_Space, {}, "Space"},
              {Qt::Key_Delete, {}, "Delete"}, {Qt::Key_Escape, {}, "Escape"},
              {Qt::Key_Z, Qt::ControlModifier, "Ctrl+Z"},
              {Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier, "Ctrl+Shift+Z"}};

  QElapsedTimer clock;
  clock.start();
  int done = 0;
  for (int i = 0; i < actions && clock.elapsed() < 30000; ++i, ++done) {
    QString what;
    const int kind = static_cast<int>(rng.bounded(100));
    if (kind < 20) {  // a click in the view with the current tool
      const QPointF p = inView();
      what = QStringLiteral("click %1,%2").arg(p.x(), 0, 'f', 0).arg(p.y(), 0, 'f', 0);
      test::click(view, p);
    } else if (kind < 40) {  // a drag: moves, sizes, orbits; sometimes with Alt (orbit always)
      const QPointF a = inView(), b = inView();
      const Qt::KeyboardModifiers mods = rng.bounded(4) == 0 ? Qt::AltModifier : Qt::NoModifier;
      what = QStringLiteral("drag %1,%2 -> %3,%4%5").arg(a.x(), 0, 'f', 0).arg(a.y(), 0, 'f', 0).arg(b.x(), 0, 'f', 0)
                 .arg(b.y(), 0, 'f', 0).arg(mods ? " alt" : "");
      test::drag(view, a, b, 6, mods);
    } else if (kind < 48) {  // wheel: zoom in or out
      const int delta = rng.bounded(2) ? 120 : -120;
      const QPointF p = inView();
      what = QStringLiteral("wheel %1").arg(delta);
      QWheelEvent e(p, view->mapToGlobal(p), QPoint(), QPoint(0, delta), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase,
                    false);
      QApplication::sendEvent(view, &e);
    } else if (kind < 70) {  // a shortcut
      const auto& k = keys[rng.bounded(static_cast<quint32>(std::size(keys)))];
      what = QStringLiteral("key %1").arg(QLatin1String(k.name));
      QTest::keyClick(rng.bounded(2) ? static_cast<QWidget*>(view) : static_cast<QWidget*>(w.get()), static_cast<Qt::Key>(k.key),
                      k.mods);
    } else if (kind < 88) {  // a side-panel row: typed value or slider, anywhere in its range
      ParamRow* row = rows[static_cast<qsizetype>(rng.bounded(static_cast<quint32>(rows.size())))];
      if (!row->isVisible() || !row->isEnabled()) {
        what = QStringLiteral("(hidden row %1)").arg(row->objectName());
      } else if (rng.bounded(2)) {
        QDoubleSpinBox* box = row->spinBox();
        const double v = uniform(box->minimum(), box->maximum());
        what = QStringLiteral("row %1 = %2").arg(row->objectName()).arg(v);
        box->setValue(v);
      } else {
        const int position = static_cast<int>(rng.bounded(static_cast<quint32>(row->slider()->maximum() + 1)));
        what = QStringLiteral("row %1 slider %2").arg(row->objectName()).arg(position);
        row->slider()->setValue(position);
      }
    } else if (kind < 94) {  // toolbar fields
      QDoubleSpinBox* box = rng.bounded(2) ? radius : plane;
      // Mostly near the scene, sometimes anywhere in the legal range.
      const double v = rng.bounded(4) == 0 ? uniform(box->minimum(), box->maximum())
                                           : uniform(std::max(box->minimum(), -5.0), std::min(box->maximum(), 5.0));
      what = QStringLiteral("%1 = %2").arg(box->objectName()).arg(v);
      box->setValue(v);
    } else {  // Apply structure (when something is pending) or undo a random number of steps
      QPushButton* apply = w->sidePanel()->applyStructureButton();
      if (apply->isEnabled() && rng.bounded(2)) {
        what = QStringLiteral("apply structure");
        apply->click();
      } else {
        const int n = static_cast<int>(rng.bounded(5));
        what = QStringLiteral("undo x%1").arg(n);
        for (int k = 0; k < n; ++k) doc->undoStack()->undo();
      }
    }
    recent.push_back(what);
    if (recent.size() > 8) recent.pop_front();
    test::settle(*w, 5);

    // The checks; a failure names the seed to replay and what led to it.
    auto context = [&](const QString& problem) {
      QStringList last(recent.begin(), recent.end());
      return QStringLiteral("%1 after action %2 of seed %3 (replay: MPC_UI_SEED=%3 MPC_UI_ACTIONS=%4); last actions: %5")
          .arg(problem).arg(i + 1).arg(seed).arg(i + 1).arg(last.join(QStringLiteral("; ")));
    };
    const std::string invalid = mpc::validateScenario(doc->scenario());
    QVERIFY2(invalid.empty(), qPrintable(context(QString::fromStdString("invalid document: " + invalid))));
    QVERIFY2(w->worker()->waitUntilIdle(10000), qPrintable(context(QStringLiteral("the worker did not answer"))));
    const SimSnapshot s = w->worker()->snapshot();
    QVERIFY2(finite(s.state.position) && finite(s.state.velocity) && s.state.attitude.allFinite() && std::isfinite(s.time),
             qPrintable(context(QStringLiteral("NaN in the simulation state"))));
    for (const mpc::Vec3& p : s.predictedPath) QVERIFY2(finite(p), qPrintable(context(QStringLiteral("NaN in the plan"))));
    if (const std::optional<QPointF> origin = view->project(mpc::Vec3::Zero()))
      QVERIFY2(std::isfinite(origin->x()) && std::isfinite(origin->y()), qPrintable(context(QStringLiteral("NaN camera"))));
    const double mib = residentMiB();
    QVERIFY2(mib < startMiB + 768.0, qPrintable(context(QStringLiteral("resident memory %1 MiB (started at %2 MiB)")
                                                           .arg(mib, 0, 'f', 0).arg(startMiB, 0, 'f', 0))));
  }
  w->worker()->pause();
  qInfo("random input: seed %u, %d actions done in %.1f s; %zu obstacles, %zu waypoints, resident %.0f MiB (started %.0f)",
        seed, done, clock.elapsed() / 1000.0, doc->scenario().obstacles.size(), doc->scenario().reference.waypoints.size(),
        residentMiB(), startMiB);
  QVERIFY2(done >= std::min(actions, 100), "fewer than 100 actions within the time bound");
}

MPC_UI_TEST_MAIN(RandomInputTest)
#include "test_random_input.moc"

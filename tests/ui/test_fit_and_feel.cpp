// The planner in an operator's hands, second round (issue 25): a status bar that always fits (the
// collision and NOT ARRIVED in sight at 1024 px, nothing cut), a toolbar that fits at 1024 px,
// nothing discarded without asking (Paper Figure 2 over kept runs), obstacles resized in the view.
#include <cmath>
#include <limits>

#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QSettings>
#include <QSignalSpy>
#include <QLabel>
#include <QScreen>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>

#include "core/io/scenario_io.hpp"
#include "ui/compare/run_library.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/status/fit_label.hpp"
#include "ui/status/number_format.hpp"
#include "ui/status/setup_warnings.hpp"
#include "ui/view/label_placer.hpp"
#include "ui/view/motion_layer.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/window_layout.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class FitAndFeelTest : public QObject {
  Q_OBJECT

 private slots:
  void cleanup() {
    window_.reset();
    QSettings().clear();  // each test starts from a first start
  }
  void statusFitsAt1024WithCollisionAndNotArrived();
  void toolbarsFitAt1024();
  void paperFigureAsksBeforeDroppingKeptRuns();
  void placeToolDragOnASphereResizesIt();
  void windowLayoutAndSpeedComeBack();
  void aWindowKeptOnALargerScreenIsFittedToThisOne();
  void noTwoVisibleLabelsOverlap();
  void topViewTrapsAndStaleText();
  void oneFormatPerQuantity();
  void aSettingTooFastToAvoidIsNamedInTheStatusBar();

 private:
  // Every field of the bar shows its whole text or an elided one ending in "…", inside its width.
  static void verifyNothingCut(QStatusBar* bar);
  // Closes the window (which keeps its layout) and opens the next start's.
  void reopenWindow();
  std::unique_ptr<MainWindow> window_;
};

void FitAndFeelTest::verifyNothingCut(QStatusBar* bar) {
  for (FitLabel* l : bar->findChildren<FitLabel*>()) {
    if (!l->isVisible()) continue;
    const int need = l->fontMetrics().horizontalAdvance(l->text());
    QVERIFY2(need <= l->contentsRect().width(),
             qPrintable(QStringLiteral("%1: \"%2\" needs %3 px in %4").arg(l->objectName(), l->text()).arg(need).arg(l->width())));
    QVERIFY2(l->whole() || l->text().endsWith(QChar(0x2026)), qPrintable(l->objectName()));
    QVERIFY(l->toolTip().contains(l->fullText()));
    QVERIFY(l->geometry().right() <= bar->width());
  }
  const QString message = bar->currentMessage();
  QVERIFY2(bar->fontMetrics().horizontalAdvance(message) <= bar->width(), qPrintable(message));
}

void FitAndFeelTest::reopenWindow() {
  test::settle(*window_, 50);
  QVERIFY(window_->close());
  window_.reset();
  window_ = std::make_unique<MainWindow>(test::paperScenario());
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  test::settle(*window_, 50);
}

// Issue 25: at 1600 px "arrives at …" was cut and NOT ARRIVED could be off-screen.
void FitAndFeelTest::statusFitsAt1024WithCollisionAndNotArrived() {
  window_ = test::openWindow(test::paperScenario());
  window_->resize(1024, 768);
  test::settle(*window_, 100);
  QCOMPARE(window_->width(), 1024);
  // Without avoidance the paper's path goes through the sphere; 9.5 s is far short of the goal.
  QComboBox* mode = window_->sidePanel()->avoidanceBox();
  mode->setCurrentIndex(mode->findData(static_cast<int>(mpc::AvoidanceMode::None)));
  window_->document()->setSettings({{"duration", 9.5}}, QStringLiteral("duration"));
  window_->worker()->setSpeed(SimSpeed::AsFastAsPossible);
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(window_->worker()->snapshot().finished, 60000);
  QStatusBar* bar = window_->statusBar();
  auto* clearance = bar->findChild<FitLabel*>("clearanceLabel");
  auto* mission = bar->findChild<FitLabel*>("missionLengthLabel");
  QTRY_VERIFY_WITH_TIMEOUT(clearance->fullText().contains("COLLISION") && mission->fullText().contains("NOT ARRIVED"),
                           5000);
  // A long message on top: the alarms stay whole, the message and the rest give way.
  window_->showMessage(QStringLiteral("A long hint that would not fit beside every field of the status bar at this "
                                      "width: it is elided, and the whole text is in the tooltip of the bar."),
                       20000);
  test::settle(*window_, 100);
  QVERIFY(clearance->isVisible() && clearance->whole());
  QVERIFY2(mission->isVisible() && mission->text().contains("NOT ARRIVED"), qPrintable(mission->text()));
  QVERIFY(clearance->alarm() && mission->alarm());
  verifyNothingCut(bar);
  QVERIFY(bar->toolTip().startsWith(QLatin1String("A long hint")));
  test::saveShot(window_->grab().toImage(), "fit-status-1024");
  // Wider again, every field comes back whole.
  bar->clearMessage();
  window_->resize(1600, 1000);
  test::settle(*window_, 100);
  verifyNothingCut(bar);
  QVERIFY(bar->findChild<FitLabel*>("timeLabel")->isVisible());
  QVERIFY(bar->findChild<FitLabel*>("timeLabel")->whole());
  QVERIFY(mission->whole());
  test::saveShot(window_->grab().toImage(), "fit-status-1600");
  // Narrower than anyone should go: still nothing cut.
  window_->resize(700, 600);
  test::settle(*window_, 100);
  verifyNothingCut(bar);
}

// Issue 25: at 1400 px the toolbar spilled into "»".
void FitAndFeelTest::toolbarsFitAt1024() {
  window_ = test::openWindow(test::paperScenario());
  window_->resize(1024, 768);
  test::settle(*window_, 100);
  for (QToolBar* bar : window_->findChildren<QToolBar*>()) {
    if (!bar->isVisible()) continue;
    auto* more = bar->findChild<QToolButton*>(QStringLiteral("qt_toolbar_ext_button"));
    QVERIFY2(!more || !more->isVisible(), qPrintable(bar->objectName()));
    QVERIFY2(bar->geometry().right() < window_->width(), qPrintable(bar->objectName()));
  }
  test::saveShot(window_->grab().toImage(), "fit-toolbar-1024");
}

// Issue 25: Paper Figure 2 asked only about saving, then dropped 4 kept runs.
void FitAndFeelTest::paperFigureAsksBeforeDroppingKeptRuns() {
  mpc::Scenario other;  // not the paper's layout: the figure opens the paper's scenario first
  other.duration = 3.0;
  window_ = test::openWindow(other);
  window_->action("step")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(window_->worker()->snapshot().recordCount > 0, 10000);
  window_->action("keepRun")->trigger();
  RunLibrary* library = window_->runLibrary();
  QCOMPARE(library->runs().size(), std::size_t(1));

  const QString asked =
      test::answerMessageBox([&] { window_->action("figure2")->trigger(); }, QStringLiteral("Cancel"), "fit-keep-runs");
  QVERIFY2(asked.contains("1 kept run") && asked.contains("Keep"), qPrintable(asked));
  QCOMPARE(library->runs().size(), std::size_t(1));
  QCOMPARE(window_->document()->scenario().obstacles.size(), std::size_t(0));  // nothing opened

  test::answerMessageBox([&] { window_->action("figure2")->trigger(); }, QStringLiteral("Keep"));
  QCOMPARE(window_->document()->scenario().obstacles.size(), mpc::paperScenario().obstacles.size());
  QVERIFY(library->runs().size() >= 1);
  QCOMPARE(library->runs().front().label.left(6), QStringLiteral("run 1:"));  // the kept run is still there
}

// Issue 25: a Place-tool drag starting on a sphere made a second sphere over it.
void FitAndFeelTest::placeToolDragOnASphereResizesIt() {
  window_ = test::openWindow(test::paperScenario());
  SceneView* view = window_->sceneView();
  view->viewTop();
  view->setTool(SceneView::Tool::PlaceSphere);
  test::settle(*window_, 100);
  const auto& obstacles = window_->document()->scenario().obstacles;
  int sphere = -1;
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].shape == mpc::ObstacleShape::Sphere) sphere = static_cast<int>(i);
  QVERIFY(sphere >= 0);
  const mpc::Obstacle before = obstacles[static_cast<std::size_t>(sphere)];
  const std::size_t count = obstacles.size();
  const int steps = window_->document()->undoStack()->count();
  const auto centre = view->project(before.center);
  const auto rim = view->project(before.center + mpc::Vec3(before.radius, 0.0, 0.0));
  QVERIFY(centre && rim);
  const QPointF outwards = (*rim - *centre) * 0.5;  // half a radius further out
  test::drag(view, *centre + outwards * 0.5, *centre + outwards * 1.5, 10);
  test::settle(*window_);
  QCOMPARE(window_->document()->scenario().obstacles.size(), count);  // no second sphere
  const mpc::Obstacle& after = window_->document()->scenario().obstacles[static_cast<std::size_t>(sphere)];
  QVERIFY2(std::abs(after.radius - 1.5 * before.radius) < 0.1 * before.radius,
           qPrintable(QStringLiteral("%1 -> %2").arg(before.radius).arg(after.radius)));
  QVERIFY((after.center - before.center).norm() < 1e-12);
  QCOMPARE(window_->document()->undoStack()->count(), steps + 1);
  test::saveShot(window_->grab().toImage(), "fit-resize-sphere");
  window_->document()->undoStack()->undo();
  QCOMPARE(window_->document()->scenario().obstacles[static_cast<std::size_t>(sphere)].radius, before.radius);
  // A drag on empty ground still places a new one.
  const auto empty = view->project(before.center + mpc::Vec3(0.0, before.radius * 4.0 + 1.0, 0.0));
  QVERIFY(empty);
  test::drag(view, *empty, *empty + QPointF(20, 0), 6);
  QCOMPARE(window_->document()->scenario().obstacles.size(), count + 1);
}

// Issue 25: window geometry and the speed were not restored on the next start.
void FitAndFeelTest::windowLayoutAndSpeedComeBack() {
  // The tests' settings are a temporary folder's (MPC_UI_TEST_MAIN), never the user's.
  QVERIFY2(!QSettings().fileName().startsWith(QDir::homePath() + QStringLiteral("/.config")),
           qPrintable(QSettings().fileName()));
  window_ = test::openWindow(test::paperScenario());
  window_->resize(1100, 760);
  window_->findChild<QDockWidget*>("plotsDock")->hide();
  auto* speed = window_->findChild<QComboBox*>("speed");
  speed->setCurrentIndex(speed->findData(static_cast<int>(SimSpeed::Five)));
  reopenWindow();
  QCOMPARE(window_->size(), QSize(1100, 760));
  QVERIFY(!window_->findChild<QDockWidget*>("plotsDock")->isVisible());
  QVERIFY(window_->findChild<QDockWidget*>("settingsDock")->isVisible());
  QCOMPARE(window_->findChild<QComboBox*>("speed")->currentData().toInt(), static_cast<int>(SimSpeed::Five));
}

// Issue 25: a window closed at 1400 px on a 1600 px screen came back 1400 px wide on a 1024 px one,
// its settings panel and status bar off the screen.
void FitAndFeelTest::aWindowKeptOnALargerScreenIsFittedToThisOne() {
  const QRect small(0, 0, 1024, 768);
  const QRect fitted = fittedGeometry(QRect(0, 0, 1400, 880), QSize(0, 0), small);  // the first start's size
  QVERIFY2(small.contains(fitted), qPrintable(QStringLiteral("%1x%2").arg(fitted.width()).arg(fitted.height())));
  QCOMPARE(fitted.size(), small.size());
  const QRect framed = fittedGeometry(QRect(700, 500, 1400, 880), QSize(10, 40), small);
  QVERIFY(small.contains(framed.adjusted(-5, -35, 5, 5)));  // the frame on screen too
  QCOMPARE(fittedGeometry(QRect(50, 60, 800, 600), QSize(10, 40), small), QRect(50, 60, 800, 600));

  window_ = test::openWindow(test::paperScenario());
  const QRect available = window_->screen()->availableGeometry();
  window_->resize(available.width() + 600, available.height() + 400);  // kept on a larger screen
  reopenWindow();
  QVERIFY2(available.contains(window_->frameGeometry()),
           qPrintable(QStringLiteral("%1,%2 %3x%4 on %5x%6").arg(window_->frameGeometry().x()).arg(window_->frameGeometry().y())
                          .arg(window_->frameGeometry().width()).arg(window_->frameGeometry().height())
                          .arg(available.width()).arg(available.height())));
  auto* bar = window_->statusBar();
  QVERIFY(available.contains(QRect(bar->mapToGlobal(QPoint(0, 0)), bar->size())));
}

// Issue 25: "#3 cylinder" over "end", ruler ticks on top of each other, the speed and wind labels
// over the sphere labels. In the default views of every shipped scenario, the labels drawn (their
// glyph boxes on screen, as the last frame placed them) meet nowhere, and some are drawn.
void FitAndFeelTest::noTwoVisibleLabelsOverlap() {
  const QStringList files = QDir(QStringLiteral(MPC_SOURCE_DIR "/resources/scenarios")).entryList({"*.json"});
  QVERIFY(files.size() >= 6);
  int hiddenSomewhere = 0;
  for (const QString& file : files) {
    const mpc::ScenarioLoadResult loaded =
        mpc::loadScenarioFile((QStringLiteral(MPC_SOURCE_DIR "/resources/scenarios/") + file).toStdString());
    QVERIFY2(loaded.ok, loaded.error.c_str());
    window_ = test::openWindow(loaded.scenario);
    window_->document()->selectObstacle(0);  // with its velocity knob and label
    SceneView* view = window_->sceneView();
    const std::function<void()> views[] = {[] {}, [view] { view->viewTop(); }, [view] { view->viewSide(); },
                                           [view] { view->viewIso(); }};
    for (int v = 0; v < 4; ++v) {
      views[v]();
      for (int k = 0; k < 3; ++k) test::settle(*window_, 30);  // placed, then drawn as placed
      std::vector<QRectF> shown;
      for (const LabelPlacer::Label& l : view->labels().lastFrame()) {
        if (!l.shown) {
          ++hiddenSomewhere;
          continue;
        }
        if (l.rect.isEmpty()) continue;
        for (const QRectF& other : shown)
          QVERIFY2(!other.intersects(l.rect),
                   qPrintable(QStringLiteral("%1, view %2: \"%3\" overlaps a label drawn before it")
                                  .arg(file)
                                  .arg(v)
                                  .arg(QString::fromStdString(l.text->getText().createUTF8EncodedString()))));
        shown.push_back(l.rect);
      }
      QVERIFY2(shown.size() >= 3, qPrintable(file));
    }
    if (file == QLatin1String("paper-constraints.json")) test::saveShot(window_->grab().toImage(), "fit-labels-paper-iso");
    window_.reset();
  }
  QVERIFY(hiddenSomewhere > 0);  // the placement had something to do
}

// Issue 25: Shift+drag in the Top view did nothing and said nothing; the velocity knob sat on the
// sphere's centre (grabbing it moved the sphere); the pointer's coordinates stayed after it left.
void FitAndFeelTest::topViewTrapsAndStaleText() {
  window_ = test::openWindow(test::paperScenario());
  SceneView* view = window_->sceneView();
  view->viewTop();
  test::settle(*window_, 100);
  const mpc::Vec3 start = window_->document()->scenario().reference.waypoints.front();
  QSignalSpy said(view, &SceneView::statusMessage);
  test::drag(view, *view->project(start), *view->project(start) + QPointF(0, -40), 8, Qt::ShiftModifier);
  QCOMPARE(window_->document()->scenario().reference.waypoints.front(), start);
  bool told = false;
  for (const QList<QVariant>& m : said) told = told || m.at(0).toString().contains(QLatin1String("Side or Iso"));
  QVERIFY(told);

  window_->document()->selectObstacle(0);
  test::settle(*window_, 50);
  const mpc::Obstacle& o = window_->document()->scenario().obstacles[0];
  const auto centre = view->project(o.center);
  const auto rim = view->project(o.center + mpc::Vec3(o.radius, 0.0, 0.0));
  const auto knob = view->project(MotionLayer::handle(o, view->content().drawnTop()));
  QVERIFY(centre && rim && knob);
  const double radiusPx = std::hypot(rim->x() - centre->x(), rim->y() - centre->y());
  QVERIFY2(std::hypot(knob->x() - centre->x(), knob->y() - centre->y()) > radiusPx + 3.0, "knob over the body");
  QCOMPARE(view->pickObject(*knob, false).kind, PickTarget::Kind::Velocity);

  auto* pointer = window_->statusBar()->findChild<FitLabel*>("pointerLabel");
  test::moveTo(view, *centre);
  QVERIFY(!pointer->fullText().isEmpty());
  QEvent leave(QEvent::Leave);
  QApplication::sendEvent(view, &leave);
  QVERIFY(pointer->fullText().isEmpty());
  test::settle(*window_, 20);
  QVERIFY(!pointer->isVisible());
}

// Issue 25: "-0.640131, 0.687238, 0" beside 2-decimal columns, "-0.000" read as a collision.
void FitAndFeelTest::oneFormatPerQuantity() {
  QCOMPARE(fmt::fixed(-0.0004, 3), QStringLiteral("0.000"));
  QCOMPARE(fmt::clearance(-0.0004), QStringLiteral("0.000 m"));
  QCOMPARE(fmt::clearance(std::numeric_limits<double>::infinity()), QString::fromUtf8("\xE2\x88\x9E"));
  QCOMPARE(fmt::vector(mpc::Vec3(-0.640131, 0.687238, 0.0), 2), QStringLiteral("-0.64, 0.69, 0"));
  QCOMPARE(fmt::seconds(2.9), QStringLiteral("2.90 s"));
  QCOMPARE(fmt::tickStep(-1.24, 1.28, 5), 1.0);
  QCOMPARE(fmt::tickFormat(fmt::tickStep(-1.24, 1.28, 5)), QStringLiteral("%.0f"));
  QCOMPARE(fmt::tickFormat(fmt::tickStep(0.0, 0.0157, 5)), QStringLiteral("%.3f"));
}


// Issue 22: a combination that cannot keep the vehicle clear is named when it is set, in the
// status bar, not after the collision: the 12 m/s pole seen only 2 m ahead.
void FitAndFeelTest::aSettingTooFastToAvoidIsNamedInTheStatusBar() {
  const mpc::ScenarioLoadResult pole = mpc::loadScenarioFile(MPC_SOURCE_DIR "/resources/scenarios/fast-pole-12ms.json");
  QVERIFY2(pole.ok, pole.error.c_str());
  window_ = test::openWindow(pole.scenario);
  window_->resize(1024, 768);
  test::settle(*window_, 100);
  QStatusBar* bar = window_->statusBar();
  auto* field = bar->findChild<FitLabel*>("setupWarningsLabel");
  QVERIFY(field);
  QVERIFY2(field->fullText().isEmpty() && !field->isVisible(), qPrintable(field->fullText()));  // seen from afar: nothing to say
  QVERIFY(window_->document()->setSettings({{"detection_range", 2.0}}, QStringLiteral("detection range")));
  QTRY_VERIFY_WITH_TIMEOUT(field->fullText().contains("obstacles[0]: too fast to avoid"), 2000);
  QVERIFY(field->toolTip().contains("more than detection_range 2 m"));  // the whole line, figures and all
  test::settle(*window_, 100);
  QVERIFY(field->isVisible());
  QVERIFY(bar->findChild<FitLabel*>("clearanceLabel")->isVisible());
  verifyNothingCut(bar);
  test::saveShot(window_->grab().toImage(), "setup-warning-1024");
  // Undone, the warning goes with it.
  window_->document()->undoStack()->undo();
  QTRY_VERIFY_WITH_TIMEOUT(field->fullText().isEmpty(), 2000);
  test::settle(*window_, 50);
  QVERIFY(!field->isVisible());
}

MPC_UI_TEST_MAIN(FitAndFeelTest)
#include "test_fit_and_feel.moc"

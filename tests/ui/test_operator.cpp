// The planner as an operator finds it (issue 14): the HUD and the status bar keep the collision
// note and long messages in sight, Ctrl+Z in a field undoes the scene, Open Recent tells files
// apart and drops a missing one, every file dialog starts in one remembered folder with a
// suggested name, Help > About; and the mission's length, arrival and a "not arrived" note in the
// status bar, Compare > Paper Settings vs Defaults (issue 10).
#include <QAbstractSpinBox>
#include <QChartView>
#include <QLegend>
#include <QLegendMarker>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPointer>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QUndoStack>

#include "core/control/reference.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/compare/run_library.hpp"
#include "ui/files/file_dialogs.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/status/mission_status.hpp"
#include "ui/status/number_format.hpp"
#include "ui/status/status_text.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {
// Runs `action` (which opens a file dialog) and answers the first dialog: `choose` non-empty
// accepts it with that file, else it is cancelled. Returns the folder and the file name the
// dialog started with.
struct DialogStart {
  QString folder, fileName;
};
DialogStart answerFileDialog(const std::function<void()>& action, const QString& choose = QString()) {
  DialogStart start;
  QPointer<QFileDialog> seen;
  int ticksSinceSelect = 0;
  QTimer poll;
  poll.setInterval(20);
  QObject::connect(&poll, &QTimer::timeout, [&] {
    auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
    if (!dialog || !dialog->isVisible()) return;
    if (seen != dialog) {
      seen = dialog;
      start.folder = QFileInfo(dialog->directory().absolutePath()).canonicalFilePath();
      const QStringList selected = dialog->selectedFiles();
      start.fileName = selected.isEmpty() ? QString() : QFileInfo(selected.front()).fileName();
      if (choose.isEmpty()) {
        dialog->reject();
        return;
      }
      // Into the chosen folder first; accepted once the dialog has listed it (it loads folders
      // asynchronously, and an accept before that can be taken for a folder change).
      ticksSinceSelect = 0;
      return;
    }
    // As an operator would: the whole path typed into the name field, then Enter.
    if (++ticksSinceSelect == 10) {
      auto* name = dialog->findChild<QLineEdit*>(QStringLiteral("fileNameEdit"));
      if (!name) return;
      name->setText(choose);
      QTest::keyClick(name, Qt::Key_Return);
    }
  });
  poll.start();
  action();
  poll.stop();
  return start;
}

QString canonical(const QString& folder) { return QFileInfo(folder).canonicalFilePath(); }
}  // namespace

class OperatorTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    QSettings().clear();
    window_ = test::openWindow(test::paperScenario());
  }
  void cleanup() { window_.reset(); }
  void hudKeepsTheCollisionNoteInANarrowView();
  void longStatusMessagesAreNotCutAndShowNoMarkup();
  void ctrlZInAFieldWithoutItsOwnEditUndoesTheScene();
  void recentFilesShowTheirFolderAndDropAMissingOne();
  void everyFileDialogStartsInOneRememberedFolder();
  void aboutShowsTheVersionAndTheManual();
  void missionLengthAndArrivalFollowEdits();
  void aRunEndingShortOfTheGoalSaysNotArrived();
  void paperSettingsVsDefaultsFliesBoth();
  void aKeptRunThatCollidedIsRedInsideTheObstacle();
  void shiftDragShowsADropLineAndTheCoordinates();
  void obstaclesInRangeAtTheStartAreNotUndetected();

 private:
  std::unique_ptr<MainWindow> window_;
};

// Defect 3: "· CC" was what was left of the collision note in a narrow view.
void OperatorTest::hudKeepsTheCollisionNoteInANarrowView() {
  window_->resize(760, 700);
  test::settle(*window_, 100);
  SimSnapshot s;
  s.time = 12.34;
  s.collision = true;
  s.scenario = test::paperScenario();
  s.scenario.detectionRange = 3.5;
  s.detected = {true, false};
  window_->sceneView()->setHudText(StatusText::liveHud(s, SimSpeed::AsFastAsPossible));
  test::settle(*window_, 100);
  auto* hud = window_->sceneView()->findChild<QLabel*>("hudStatus");
  QVERIFY(hud);
  const QString text = hud->text();
  QVERIFY2(text.contains(QLatin1String("COLLISION")), qPrintable(text));
  const QFontMetrics fm(hud->font());
  QVERIFY2(fm.horizontalAdvance(text) > window_->sceneView()->width(), "the view should be too narrow for one line");
  // The label lies inside the view and has the height its wrapped text needs: every word shows.
  QVERIFY(hud->geometry().right() <= window_->sceneView()->width());
  QVERIFY(hud->wordWrap());
  QVERIFY2(hud->height() >= hud->heightForWidth(hud->width()),
           qPrintable(QStringLiteral("%1 < %2").arg(hud->height()).arg(hud->heightForWidth(hud->width()))));
  // And the collision note comes first, where even a cut line keeps it.
  QVERIFY2(text.startsWith(QLatin1String("COLLISION")), qPrintable(text));
  test::saveShot(window_->grab().toImage(), "operator-narrow-hud");
}

// Defect 3: a long refusal was cut by the permanent labels; a rich-text label showed as "Piobs".
void OperatorTest::longStatusMessagesAreNotCutAndShowNoMarkup() {
  window_->resize(1100, 800);
  test::settle(*window_, 100);
  QStatusBar* bar = window_->statusBar();
  // As wide as the bar's own labels leave nothing for.
  const QString message = QStringLiteral(
      "P<sub>i</sub><sup>obs</sup> z refused: obstacles[0].constraint_p: a sphere needs P > 0 on every axis "
      "(got 0 on z), or the constraint of eq. (23) never binds");
  window_->showMessage(message, 20000);
  test::settle(*window_, 100);
  const QString shown = bar->currentMessage();
  QVERIFY2(!shown.contains(QLatin1Char('<')), qPrintable(shown));
  QVERIFY2(shown.startsWith(QLatin1String("P_i^obs z refused")), qPrintable(shown));
  int permanent = 0;
  for (QLabel* l : bar->findChildren<QLabel*>(Qt::FindDirectChildrenOnly))
    if (l->isVisible()) permanent += l->width();
  const int room = bar->width() - permanent;
  QVERIFY2(bar->fontMetrics().horizontalAdvance(shown) <= room,
           qPrintable(QStringLiteral("message %1 px, room %2 px").arg(bar->fontMetrics().horizontalAdvance(shown)).arg(room)));
  // The clearance (a collision) stays in sight.
  QVERIFY(window_->findChild<QLabel*>("clearanceLabel")->isVisible());
  test::saveShot(window_->grab().toImage(), "operator-long-message");
  // The message gone, every label is back.
  bar->clearMessage();
  test::settle(*window_, 50);
  QVERIFY(window_->findChild<QLabel*>("positionLabel")->isVisible());
}

// Defect 4: Ctrl+Z in a focused spin box used to undo the spin box's text.
void OperatorTest::ctrlZInAFieldWithoutItsOwnEditUndoesTheScene() {
  ScenarioDocument* doc = window_->document();
  const mpc::Vec3 before = doc->scenario().obstacles[0].center;
  doc->moveObstacle(0, before + mpc::Vec3(0.5, 0, 0));
  QUndoStack* history = doc->undoStack();
  const int index = history->index();
  auto* spin = window_->findChild<QAbstractSpinBox*>("placementRadius");
  QVERIFY(spin);
  spin->setFocus();
  QTRY_VERIFY(spin->hasFocus());
  QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier);
  QCOMPARE(history->index(), index - 1);
  QCOMPARE(doc->scenario().obstacles[0].center, before);
  // Redo from the field as well.
  QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  QCOMPARE(history->index(), index);

  // A field with a typed edit of its own undoes that edit first; the scene stays.
  auto* edit = spin->findChild<QLineEdit*>();
  edit->selectAll();
  QTest::keyClicks(spin, "1.5");
  QVERIFY(edit->isUndoAvailable());
  QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier);
  QCOMPARE(history->index(), index);
}

// Defect 5: two "paper.json" entries could not be told apart; a deleted one stayed and the
// Save / Discard question came before the news that it was gone.
void OperatorTest::recentFilesShowTheirFolderAndDropAMissingOne() {
  QTemporaryDir a, b;
  const QString first = QDir(a.path()).filePath("mission.json"), second = QDir(b.path()).filePath("mission.json");
  QVERIFY(window_->files()->saveFile(first));
  QVERIFY(window_->files()->saveFile(second));
  QMenu* recent = window_->files()->recentMenu();
  QCOMPARE(recent->actions().size(), 2);
  const QString t0 = recent->actions()[0]->text(), t1 = recent->actions()[1]->text();
  QVERIFY2(t0 != t1, qPrintable(t0));
  QVERIFY2(t0.contains(QFileInfo(b.path()).fileName()) && t1.contains(QFileInfo(a.path()).fileName()),
           qPrintable(t0 + " | " + t1));

  QVERIFY(QFile::remove(first));
  window_->document()->moveObstacle(0, mpc::Vec3(1, 1, 1));  // unsaved work: a question would come
  QVERIFY(window_->document()->isModified());
  const QString asked = test::captureMessageBox([&] { recent->actions()[1]->trigger(); });
  QVERIFY2(asked.isEmpty(), qPrintable(asked));
  QVERIFY(window_->document()->isModified());  // nothing opened, nothing discarded
  QCOMPARE(window_->files()->recentFiles(), QStringList{QFileInfo(second).absoluteFilePath()});
  QVERIFY2(window_->statusBar()->currentMessage().contains(QLatin1String("no longer exists")),
           qPrintable(window_->statusBar()->currentMessage()));
  QCOMPARE(recent->actions().size(), 1);
  QCOMPARE(recent->actions()[0]->text(), QStringLiteral("mission.json"));  // alone again: its name is enough
}

// Defect 6: Save As and Export Plots started in the source tree, Export Run in the working
// directory, and no name was suggested.
void OperatorTest::everyFileDialogStartsInOneRememberedFolder() {
  const QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  const QString expected = canonical(QFileInfo(documents).isDir() ? documents : QDir::homePath());
  window_->document()->setFilePath(QStringLiteral(MPC_SOURCE_DIR "/resources/scenarios/paper-constraints.json"));
  DialogStart s = answerFileDialog([&] { window_->action("saveAs")->trigger(); });
  QCOMPARE(s.folder, expected);
  QCOMPARE(s.fileName, QStringLiteral("paper-constraints.json"));
  s = answerFileDialog([&] { window_->action("exportCsv")->trigger(); });
  QCOMPARE(s.folder, expected);
  QCOMPARE(s.fileName, QStringLiteral("paper-constraints-run.csv"));

  // A file chosen in one dialog moves every other one to its folder.
  QTemporaryDir chosen;
  s = answerFileDialog([&] { window_->action("saveAs")->trigger(); }, QDir(chosen.path()).filePath("a.json"));
  QTRY_VERIFY2(QFileInfo::exists(QDir(chosen.path()).filePath("a.json")), qPrintable(window_->statusBar()->currentMessage()));
  for (const char* name : {"exportCsv", "exportPlots", "exportPng", "open", "saveAs", "importMission", "exportComparison"}) {
    s = answerFileDialog([&] { window_->action(QLatin1String(name))->trigger(); });
    QVERIFY2(s.folder == canonical(chosen.path()), qPrintable(QString::fromLatin1(name) + ": " + s.folder));
  }
  s = answerFileDialog([&] { window_->action("exportPlots")->trigger(); });
  QCOMPARE(s.fileName, QStringLiteral("a-plots.png"));  // the document is a.json now
}

void OperatorTest::aboutShowsTheVersionAndTheManual() {
  const QString text = test::captureMessageBox([&] { window_->action("about")->trigger(); });
  QVERIFY2(text.contains(QLatin1String("mpc-planner 0.")), qPrintable(text));
  QVERIFY2(text.contains(QLatin1String("README.md")), qPrintable(text));
}

// Issue 10: the mission's length and arrival time in the status bar, following edits.
void OperatorTest::missionLengthAndArrivalFollowEdits() {
  auto* label = window_->findChild<QLabel*>("missionLengthLabel");
  QVERIFY(label);
  const auto expected = [&] {
    const mpc::Scenario& s = window_->document()->scenario();
    return QStringLiteral("mission %1").arg(fmt::metres(mpc::PolylineReference(s.reference).length()));
  };
  QVERIFY2(label->text().startsWith(expected()), qPrintable(label->text()));
  const QString before = label->text();
  const int n = static_cast<int>(window_->document()->scenario().reference.waypoints.size());
  const mpc::Vec3 last = window_->document()->scenario().reference.waypoints.back();
  QVERIFY(window_->document()->moveWaypoint(n - 1, last + mpc::Vec3(3, 0, 0)));
  QVERIFY2(label->text() != before, qPrintable(label->text()));
  QVERIFY2(label->text().startsWith(expected()), qPrintable(label->text()));
  const QString arrival = fmt::time(mpc::arrivalTime(window_->document()->scenario()));
  QVERIFY2(label->text().contains(arrival + QStringLiteral(" s")), qPrintable(label->text()));
}

// Issue 10: a run cut before the vehicle reached the last waypoint says so.
void OperatorTest::aRunEndingShortOfTheGoalSaysNotArrived() {
  window_->document()->setSettings({{"duration", 4.0}}, QStringLiteral("duration"));  // the paper's path takes far longer
  auto* label = window_->findChild<QLabel*>("missionLengthLabel");
  QVERIFY(!label->text().contains(QLatin1String("NOT ARRIVED")));
  window_->worker()->setSpeed(SimSpeed::AsFastAsPossible);
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(window_->worker()->snapshot().finished, 60000);
  QTRY_VERIFY_WITH_TIMEOUT(label->text().contains(QLatin1String("NOT ARRIVED")), 5000);
  QVERIFY2(window_->statusBar()->currentMessage().contains(QLatin1String("NOT ARRIVED")),
           qPrintable(window_->statusBar()->currentMessage()));
  test::saveShot(window_->grab().toImage(), "operator-not-arrived");
  window_->action("reset")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(!label->text().contains(QLatin1String("NOT ARRIVED")), 5000);
}

// Issue 10: Compare > Paper Settings vs Defaults keeps both runs of the open scenario.
void OperatorTest::paperSettingsVsDefaultsFliesBoth() {
  mpc::Scenario s = test::paperScenario();
  s.duration = 8.0;
  window_->document()->replace(s, QString(), QStringLiteral("short"));
  window_->action("paperVsDefaults")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(window_->runLibrary()->runs().size() == 2, 120000);
  const auto& runs = window_->runLibrary()->runs();
  QCOMPARE(runs[0].label, QStringLiteral("paper settings"));
  QCOMPARE(runs[1].label, QStringLiteral("defaults"));
  const mpc::Scenario paper = mpc::withPaperSettings(s);
  QVERIFY(runs[0].run.scenario.reference.profile == paper.reference.profile);
  QVERIFY(runs[0].run.scenario.positionMpc.lagModel == paper.positionMpc.lagModel);
  const mpc::Scenario defaults;
  QVERIFY(runs[1].run.scenario.reference.profile == defaults.reference.profile);
  QVERIFY(runs[1].run.scenario.positionMpc.contractionState == defaults.positionMpc.contractionState);
  QVERIFY(runs[1].run.scenario.positionMpc.lagModel == defaults.positionMpc.lagModel);
  // The rest of the open scenario is kept.
  QCOMPARE(runs[1].run.scenario.obstacles.size(), s.obstacles.size());
  QVERIFY(!runs[0].run.records.empty() && !runs[1].run.records.empty());
  // The two settings fly differently: the paper's starts on the moving reference.
  QVERIFY(runs[0].run.records[5].state.position != runs[1].run.records[5].state.position);

  // Defect 9: the charts' legends name the kept runs in their colours, no x / y / z swatch.
  QList<QColor> colours;
  for (const KeptRun& k : runs) colours << k.colour;
  QVERIFY(window_->plotsPanel()->isVisible());  // the comparison shows the plots
  test::settle(*window_, 300);                  // the legends laid out
  const auto charts = window_->plotsPanel()->findChildren<QChartView*>();
  QVERIFY(!charts.isEmpty());
  for (QChartView* view : charts) {
    QList<QColor> shown;
    for (QLegendMarker* m : view->chart()->legend()->markers()) {
      if (!m->isVisible()) continue;
      QVERIFY2(m->label().startsWith(QLatin1Char('#')), qPrintable(view->objectName() + ": " + m->label()));
      shown << m->brush().color();
    }
    QCOMPARE(shown.size(), 2);
    QVERIFY2(shown == colours, qPrintable(view->objectName() + ": " + shown.value(0).name() + " vs " + colours[0].name()));
  }
}

// Defect 9: a kept run that went through an obstacle is red there, as the live trail is.
void OperatorTest::aKeptRunThatCollidedIsRedInsideTheObstacle() {
  mpc::Scenario s = test::paperScenario();
  s.avoidance = mpc::AvoidanceMode::None;  // straight through the sphere
  s.duration = 12.0;
  window_->document()->replace(s, QString(), QStringLiteral("collision"));
  window_->action("flyModes")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(window_->runLibrary()->runs().size() == 3, 120000);
  osg::Group* overlays = window_->sceneView()->content().overlaysNode();
  QCOMPARE(overlays->getNumChildren(), 3u);
  const KeptRun& none = window_->runLibrary()->runs()[0];
  QVERIFY(none.run.summary.collision);
  const auto* line = overlays->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
  const auto* c = static_cast<const osg::Vec4Array*>(line->getColorArray());
  QCOMPARE(c->size(), none.run.records.size());
  for (size_t i = 0; i < none.run.records.size(); ++i)
    QCOMPARE((*c)[i] == colours::trailInside(), none.run.records[i].minClearance < 0.0);
  // The constraint run stayed out: its line is one colour.
  const auto* safe = overlays->getChild(2)->asGeode()->getDrawable(0)->asGeometry();
  QCOMPARE(static_cast<const osg::Vec4Array*>(safe->getColorArray())->size(), size_t(1));
  window_->sceneView()->viewTop();
  test::settle(*window_, 100);
  test::saveShot(window_->grab().toImage(), "operator-kept-collision");
}

// Defect 10: raising a sphere with Shift+drag looked like a sideways move; a selected waypoint
// showed no coordinates.
void OperatorTest::shiftDragShowsADropLineAndTheCoordinates() {
  SceneView* view = window_->sceneView();
  test::settle(*window_, 100);
  osg::Group* drop = view->content().selectionDropNode();
  const mpc::Vec3 centre = window_->document()->scenario().obstacles[0].center;
  const auto at = view->project(centre);
  QVERIFY(at);
  test::drag(view, *at, *at - QPointF(0, 60), 8, Qt::ShiftModifier);
  const mpc::Vec3 raised = window_->document()->scenario().obstacles[0].center;
  QVERIFY2(raised.z() < centre.z() - 0.3, "Shift+drag up raises it (z down)");
  QCOMPARE(window_->document()->selectedObstacle(), 0);
  QCOMPARE(drop->getNumChildren(), 1u);
  QVERIFY2(window_->statusBar()->currentMessage().startsWith(QLatin1String("Obstacle #1 centre: x 2.00, y 2.00")),
           qPrintable(window_->statusBar()->currentMessage()));
  QVERIFY(window_->statusBar()->currentMessage().contains(
      QStringLiteral("altitude %1 m").arg(-raised.z(), 0, 'f', 2)));
  test::settle(*window_, 50);
  test::saveShot(window_->grab().toImage(), "operator-raised-sphere");
  window_->document()->selectWaypoint(1);
  QCOMPARE(drop->getNumChildren(), 0u);
  const mpc::Vec3 w = window_->document()->scenario().reference.waypoints[1];
  QVERIFY2(window_->statusBar()->currentMessage().startsWith(
               QStringLiteral("Waypoint 2: x %1, y %2 m, altitude %3 m (z %4 m, down)")
                   .arg(w.x(), 0, 'f', 2).arg(w.y(), 0, 'f', 2).arg(-w.z(), 0, 'f', 2).arg(w.z(), 0, 'f', 2)),
           qPrintable(window_->statusBar()->currentMessage()));
}

// Confusion: with a detection range, an obstacle already within it at t = 0 read "not detected yet".
void OperatorTest::obstaclesInRangeAtTheStartAreNotUndetected() {
  mpc::Scenario s = test::paperScenario();
  s.detectionRange = 3.0;  // the sphere's surface is 2.3 m from the start, the cylinder's 8 m
  window_ = test::openWindow(s);
  QTRY_COMPARE(window_->sceneView()->shownDetected(), (std::vector<bool>{true, false}));
}

MPC_UI_TEST_MAIN(OperatorTest)
#include "test_operator.moc"

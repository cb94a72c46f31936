// The mission table (issue 14) as an operator uses it: one row per waypoint and per obstacle,
// cells edited in place through the document (one undo step per edit, undo shows the old value
// again, a bad value refused by name with nothing changed), selection shared with the 3D view
// both ways, Duplicate / Delete of several rows as one undo step, the footer's length and arrival
// time, live updates that keep the operator's selection, and the dock remembered from one session
// to the next. Also: heights read as altitudes (the frame's z points down) in the table, the side
// panel's selected obstacle and the status bar.
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QTableView>
#include <QUndoStack>

#include "core/control/reference.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/range_spin_box.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/status/mission_status.hpp"
#include "ui/table/mission_table.hpp"
#include "ui/table/mission_table_model.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/status/number_format.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;
using Kind = MissionTableModel::Kind;

namespace {

// The paper's obstacles on a four-waypoint path, and a third obstacle that moves.
mpc::Scenario tableScenario() {
  mpc::Scenario s = test::paperScenario();
  s.reference.waypoints = {mpc::Vec3(0, 0, 2), mpc::Vec3(4, 0, 2), mpc::Vec3(4, 4, 1), mpc::Vec3(8, 8, 2)};
  s.reference.segmentSpeeds = {0.5, 0.8};
  mpc::Obstacle moving = mpc::Obstacle::sphere(mpc::Vec3(7, 2, 1.5), 0.4);
  moving.velocity = mpc::Vec3(0, 0.2, 0);
  s.obstacles.push_back(moving);
  return s;
}

}  // namespace

class MissionTableTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void init();
  void cleanup();
  void cleanupTestCase();
  void rowsShowTheMission();
  void editingACellIsOneUndoStep();
  void badValuesAreRefusedByName();
  void selectionIsSharedWithTheView();
  void duplicateAndDeleteSeveralRows();
  void footerShowsLengthAndArrival();
  void liveUpdatesKeepTheSelection();
  void dockIsInTheViewMenuAndRemembered();
  void heightsReadAsAltitudes();
  void screenshot();

 private:
  QTableView* waypoints() const { return window_->missionTable()->waypointTable(); }
  QTableView* obstacles() const { return window_->missionTable()->obstacleTable(); }
  ScenarioDocument* doc() const { return window_->document(); }
  static QString cell(QTableView* t, int row, int column) { return t->model()->index(row, column).data().toString(); }
  static int column(QTableView* t, Kind kind, const char* path = "") {
    return static_cast<MissionTableModel*>(t->model())->columnOf(kind, path);
  }
  // Opens the cell's editor as a double-click does, replaces its text with `text` as typed
  // keys, and presses Enter.
  void typeInto(QTableView* t, int row, int column, const QString& text);
  std::unique_ptr<MainWindow> window_;
};

void MissionTableTest::initTestCase() {
  // Settings of its own: GUI tests run in parallel, and another one's settings file is not this
  // test's to race with.
  QCoreApplication::setApplicationName(QStringLiteral("mpc-planner-test-mission-table"));
  QSettings().remove(QLatin1String(MainWindow::kTableDockKey));
}
void MissionTableTest::cleanupTestCase() { QSettings().remove(QLatin1String(MainWindow::kTableDockKey)); }

void MissionTableTest::init() {
  QSettings().remove(QLatin1String(MainWindow::kTableDockKey));  // closed, as at the first start
  window_ = test::openWindow(tableScenario());
  QVERIFY(!window_->missionTableDock()->isVisible());
  window_->missionTableDock()->toggleViewAction()->trigger();
  QVERIFY(window_->missionTableDock()->isVisible());
  test::settle(*window_, 50);
}

void MissionTableTest::cleanup() { window_.reset(); }

void MissionTableTest::typeInto(QTableView* t, int row, int column, const QString& text) {
  const QModelIndex index = t->model()->index(row, column);
  t->setFocus();
  t->setCurrentIndex(index);
  t->scrollTo(index);
  t->edit(index);  // as a double-click or F2 does (xdotool drives the real ones, see the README)
  QWidget* editor = t->indexWidget(index);
  QVERIFY(editor);
  QTest::keyClick(editor, Qt::Key_A, Qt::ControlModifier);
  QTest::keyClicks(editor, text);
  QTest::keyClick(editor, Qt::Key_Return);
  QCoreApplication::processEvents();  // a refusal is reported from the event loop
  QVERIFY(t->indexWidget(index) == nullptr);  // Enter closed the editor
}

void MissionTableTest::rowsShowTheMission() {
  const mpc::Scenario& s = doc()->scenario();
  QCOMPARE(waypoints()->model()->rowCount(), 4);
  QCOMPARE(obstacles()->model()->rowCount(), 3);
  // Waypoint 3 (z = 1): altitude 1 m up is -1.00, its z 1.00 down; the segment it starts flies 0.5 m/s
  // (reference.speed, no entry of its own); the last starts none.
  const int alt = column(waypoints(), Kind::Number, "reference.waypoints[i][2]") - 1;
  QCOMPARE(waypoints()->model()->headerData(alt, Qt::Horizontal).toString(), QStringLiteral("Altitude [m]"));
  QCOMPARE(cell(waypoints(), 2, alt), QStringLiteral("-1.00"));
  QCOMPARE(cell(waypoints(), 2, alt + 1), QStringLiteral("1.00"));
  const int speed = column(waypoints(), Kind::Speed);
  QCOMPARE(cell(waypoints(), 1, speed), QStringLiteral("0.80"));
  QCOMPARE(cell(waypoints(), 2, speed), QStringLiteral("0.50"));
  QVERIFY(!(waypoints()->model()->flags(waypoints()->model()->index(3, speed)) & Qt::ItemIsEditable));
  // Obstacles: shape, centre, radius, K, Q, P, and a velocity for the one that moves.
  QCOMPARE(cell(obstacles(), 1, column(obstacles(), Kind::Shape)), QStringLiteral("cylinder"));
  QCOMPARE(cell(obstacles(), 0, column(obstacles(), Kind::Number, "obstacles[i].radius")), QStringLiteral("0.50"));
  QCOMPARE(cell(obstacles(), 0, column(obstacles(), Kind::Number, "obstacles[i].penalty.K")), QStringLiteral("15.00"));
  QCOMPARE(cell(obstacles(), 0, column(obstacles(), Kind::Triple, "obstacles[i].penalty.Q[0]")), QStringLiteral("1, 1, 4"));
  QCOMPARE(cell(obstacles(), 1, column(obstacles(), Kind::Triple, "obstacles[i].constraint.P[0]")), QStringLiteral("1, 1, 0"));
  const int velocity = column(obstacles(), Kind::Triple, "obstacles[i].velocity[0]");
  QCOMPARE(cell(obstacles(), 0, velocity), QStringLiteral("still"));
  QCOMPARE(cell(obstacles(), 2, velocity), QStringLiteral("0, 0.2, 0"));
  QCOMPARE(s.obstacles.size(), size_t(3));
}

void MissionTableTest::editingACellIsOneUndoStep() {
  QUndoStack* history = doc()->undoStack();
  const int radius = column(obstacles(), Kind::Number, "obstacles[i].radius");
  typeInto(obstacles(), 0, radius, QStringLiteral("0.8"));
  QCOMPARE(doc()->scenario().obstacles[0].radius, 0.8);
  QCOMPARE(history->count(), 1);
  QCOMPARE(history->undoText(), QStringLiteral("Change Radius of sphere #1"));
  QCOMPARE(cell(obstacles(), 0, radius), QStringLiteral("0.80"));
  // Undo (Ctrl+Z with the table focused) shows the old value in the table again.
  QTest::keyClick(obstacles(), Qt::Key_Z, Qt::ControlModifier);
  QCOMPARE(doc()->scenario().obstacles[0].radius, 0.5);
  QCOMPARE(cell(obstacles(), 0, radius), QStringLiteral("0.50"));

  // A waypoint's altitude: typed as a height, stored as z = -altitude, with the mouse's command.
  const int alt = column(waypoints(), Kind::Number, "reference.waypoints[i][2]") - 1;
  typeInto(waypoints(), 1, alt, QStringLiteral("3.5"));
  QCOMPARE(doc()->scenario().reference.waypoints[1].z(), -3.5);
  QCOMPARE(history->undoText(), QStringLiteral("Move waypoint #2"));
  QCOMPARE(history->index(), 1);  // the radius edit was undone and replaced: one step per edit
  // A segment's speed and a vector typed as "x, y, z".
  typeInto(waypoints(), 2, column(waypoints(), Kind::Speed), QStringLiteral("1.25"));
  QCOMPARE(doc()->scenario().reference.segmentSpeed(2), 1.25);
  QCOMPARE(doc()->scenario().reference.segmentSpeed(0), 0.5);
  typeInto(obstacles(), 1, column(obstacles(), Kind::Triple, "obstacles[i].penalty.Q[0]"), QStringLiteral("2, 3, 0"));
  QCOMPARE(doc()->scenario().obstacles[1].penaltyQ, mpc::Vec3(2, 3, 0));
  QCOMPARE(history->index(), 3);
  // The shape, as its box sets it (the choice's index): the side panel's command and name.
  const int shape = column(obstacles(), Kind::Shape);
  QVERIFY(obstacles()->model()->setData(obstacles()->model()->index(0, shape), 1));
  QCOMPARE(doc()->scenario().obstacles[0].shape, mpc::ObstacleShape::Cylinder);
  QCOMPARE(history->undoText(), QStringLiteral("Change Shape of sphere #1"));
  QCOMPARE(cell(obstacles(), 0, shape), QStringLiteral("cylinder"));
  history->undo();
  QCOMPARE(cell(obstacles(), 0, shape), QStringLiteral("sphere"));
  doc()->undoStack()->undo();
  QCOMPARE(cell(obstacles(), 1, column(obstacles(), Kind::Triple, "obstacles[i].penalty.Q[0]")), QStringLiteral("1, 1, 0"));
}

void MissionTableTest::badValuesAreRefusedByName() {
  const mpc::Scenario before = doc()->scenario();
  const auto unchanged = [&] {
    QCOMPARE(doc()->undoStack()->count(), 0);
    QVERIFY(doc()->scenario().obstacles[0].radius == before.obstacles[0].radius);
    QVERIFY(doc()->scenario().reference.segmentSpeeds == before.reference.segmentSpeeds);
    QVERIFY(doc()->scenario().obstacles[1].penaltyQ == before.obstacles[1].penaltyQ);
    QVERIFY(doc()->scenario().reference.waypoints == before.reference.waypoints);
  };
  const int radius = column(obstacles(), Kind::Number, "obstacles[i].radius");
  typeInto(obstacles(), 0, radius, QStringLiteral("-1"));
  QString said = window_->statusBar()->currentMessage();
  // The side panel's refusal (RangeSpinBox), naming the field and the row.
  QVERIFY2(said.startsWith(QLatin1String("Radius of sphere #1: must be between 0.05 and")), qPrintable(said));
  QVERIFY2(said.contains(QLatin1String("(got -1); kept 0.5 m")), qPrintable(said));
  QCOMPARE(cell(obstacles(), 0, radius), QStringLiteral("0.50"));
  unchanged();
  typeInto(waypoints(), 0, column(waypoints(), Kind::Speed), QStringLiteral("0"));
  said = window_->statusBar()->currentMessage();
  QVERIFY2(said.startsWith(QLatin1String("Speed of segment #1: must be between")), qPrintable(said));
  unchanged();
  typeInto(obstacles(), 1, column(obstacles(), Kind::Triple, "obstacles[i].penalty.Q[0]"), QStringLiteral("1, x"));
  said = window_->statusBar()->currentMessage();
  QVERIFY2(said.startsWith(QStringLiteral("Q\u1D62 of cylinder #2: needs three numbers")), qPrintable(said));
  unchanged();
  typeInto(obstacles(), 1, column(obstacles(), Kind::Triple, "obstacles[i].penalty.Q[0]"), QStringLiteral("1, -1, 0"));
  said = window_->statusBar()->currentMessage();  // the document's rule, by the file's name
  QVERIFY2(said.contains(QLatin1String("refused")) && said.contains(QLatin1String("obstacles[1].penalty.Q[1]")), qPrintable(said));
  unchanged();
  // Onto its neighbour: a zero-length segment, refused by name.
  typeInto(waypoints(), 1, column(waypoints(), Kind::Number, "reference.waypoints[i][0]"), QStringLiteral("0"));
  said = window_->statusBar()->currentMessage();
  QVERIFY2(said.startsWith(QLatin1String("Waypoint x of waypoint #2: a segment would be shorter than 0.01 m; kept 4.00 m")),
           qPrintable(said));
  unchanged();
}

void MissionTableTest::selectionIsSharedWithTheView() {
  // Table to view: a click on a row selects that waypoint in the document the view draws.
  const QModelIndex row2 = waypoints()->model()->index(2, 1);
  QTest::mouseClick(waypoints()->viewport(), Qt::LeftButton, Qt::NoModifier, waypoints()->visualRect(row2).center());
  QCOMPARE(doc()->selectedWaypoint(), 2);
  QCOMPARE(doc()->selectedObstacle(), -1);
  // View to table: a click on the sphere in the 3D view selects its row, and clears the waypoint rows.
  SceneView* view = window_->sceneView();
  const auto at = view->project(doc()->scenario().obstacles[0].center);
  QVERIFY(at);
  test::click(view, *at);
  QCOMPARE(doc()->selectedObstacle(), 0);
  QCOMPARE(window_->missionTable()->selectedRows(obstacles()), std::vector<int>{0});
  QVERIFY(window_->missionTable()->selectedRows(waypoints()).empty());
  // A click on empty space in the view clears the selection, in the table too.
  test::click(view, QPointF(8, view->height() - 8));
  QCOMPARE(doc()->selectedObstacle(), -1);
  QVERIFY(window_->missionTable()->selectedRows(obstacles()).empty());
}

void MissionTableTest::duplicateAndDeleteSeveralRows() {
  QUndoStack* history = doc()->undoStack();
  const std::vector<mpc::Vec3> path = doc()->scenario().reference.waypoints;
  // Waypoints 1 and 3 (Ctrl+click), Ctrl+D: two copies halfway along the segments they start.
  QTest::mouseClick(waypoints()->viewport(), Qt::LeftButton, Qt::NoModifier,
                    waypoints()->visualRect(waypoints()->model()->index(0, 1)).center());
  QTest::mouseClick(waypoints()->viewport(), Qt::LeftButton, Qt::ControlModifier,
                    waypoints()->visualRect(waypoints()->model()->index(2, 1)).center());
  QCOMPARE(window_->missionTable()->selectedRows(waypoints()), (std::vector<int>{0, 2}));
  QTest::keyClick(waypoints(), Qt::Key_D, Qt::ControlModifier);
  const auto& w = doc()->scenario().reference.waypoints;
  QCOMPARE(w.size(), size_t(6));
  QCOMPARE(history->count(), 1);
  QCOMPARE(history->undoText(), QStringLiteral("Duplicate 2 waypoints"));
  QVERIFY((w[1] - 0.5 * (path[0] + path[1])).norm() < 1e-12);
  QVERIFY((w[4] - 0.5 * (path[2] + path[3])).norm() < 1e-12);
  QCOMPARE(waypoints()->model()->rowCount(), 6);
  QCOMPARE(window_->missionTable()->selectedRows(waypoints()), (std::vector<int>{1, 4}));  // the copies
  // The copies deleted again with the Delete key: one step, the path as it was.
  QTest::keyClick(waypoints(), Qt::Key_Delete);
  QVERIFY(doc()->scenario().reference.waypoints == path);
  QCOMPARE(history->count(), 2);
  QCOMPARE(history->undoText(), QStringLiteral("Delete 2 waypoints"));
  // Three of four waypoints: a path keeps two, refused with the view's message, nothing changed.
  waypoints()->selectAll();
  QTest::mouseClick(window_->missionTable()->deleteButton(), Qt::LeftButton);
  QCOMPARE(window_->statusBar()->currentMessage(), ScenarioDocument::tooFewWaypointsMessage());
  QVERIFY(doc()->scenario().reference.waypoints == path);
  QCOMPARE(history->count(), 2);

  // Obstacles 1 and 3 (Shift+click spans 1 to 3, Ctrl+click drops 2): Duplicate, then Delete.
  QTest::mouseClick(obstacles()->viewport(), Qt::LeftButton, Qt::NoModifier,
                    obstacles()->visualRect(obstacles()->model()->index(0, 0)).center());
  QTest::mouseClick(obstacles()->viewport(), Qt::LeftButton, Qt::ShiftModifier,
                    obstacles()->visualRect(obstacles()->model()->index(2, 0)).center());
  QTest::mouseClick(obstacles()->viewport(), Qt::LeftButton, Qt::ControlModifier,
                    obstacles()->visualRect(obstacles()->model()->index(1, 0)).center());
  QCOMPARE(window_->missionTable()->selectedRows(obstacles()), (std::vector<int>{0, 2}));
  QVERIFY(window_->missionTable()->selectedRows(waypoints()).empty());  // one kind at a time
  QTest::mouseClick(window_->missionTable()->duplicateButton(), Qt::LeftButton);
  const auto& o = doc()->scenario().obstacles;
  QCOMPARE(o.size(), size_t(5));
  QCOMPARE(history->count(), 3);
  QCOMPARE(o[3].center, o[0].center + mpc::Vec3(0, 2 * o[0].radius, 0));  // beside it, east
  QCOMPARE(o[4].velocity, o[2].velocity);
  QCOMPARE(window_->missionTable()->selectedRows(obstacles()), (std::vector<int>{3, 4}));
  QTest::mouseClick(obstacles()->viewport(), Qt::LeftButton, Qt::ControlModifier,
                    obstacles()->visualRect(obstacles()->model()->index(0, 0)).center());
  QTest::keyClick(obstacles(), Qt::Key_Delete);
  QCOMPARE(doc()->scenario().obstacles.size(), size_t(2));
  QCOMPARE(history->count(), 4);
  QCOMPARE(history->undoText(), QStringLiteral("Delete 3 obstacles"));
  QCOMPARE(obstacles()->model()->rowCount(), 2);
  history->undo();
  QCOMPARE(obstacles()->model()->rowCount(), 5);
}

void MissionTableTest::footerShowsLengthAndArrival() {
  const auto expected = [this] {
    const mpc::Scenario& s = doc()->scenario();
    return QStringLiteral("mission %1 \u00B7 arrives at %2")
        .arg(fmt::metres(mpc::PolylineReference(s.reference).length()), fmt::seconds(mpc::arrivalTime(s)));
  };
  QLabel* footer = window_->missionTable()->footer();
  QVERIFY2(footer->text().startsWith(expected()), qPrintable(footer->text() + " / " + expected()));
  QVERIFY(footer->text().contains(QLatin1String("4 waypoints")));
  // The same figures as the status bar's.
  auto* status = window_->findChild<QLabel*>(QStringLiteral("missionLengthLabel"));
  QVERIFY(status);
  QVERIFY(footer->text().startsWith(status->text()));
  // A longer last segment and a faster one: both follow.
  const QString was = footer->text();
  const int x = column(waypoints(), Kind::Number, "reference.waypoints[i][0]");
  typeInto(waypoints(), 3, x, QStringLiteral("20"));
  typeInto(waypoints(), 0, column(waypoints(), Kind::Speed), QStringLiteral("2"));
  QVERIFY(footer->text() != was);
  QVERIFY2(footer->text().startsWith(expected()), qPrintable(footer->text() + " / " + expected()));
}

void MissionTableTest::liveUpdatesKeepTheSelection() {
  // Two obstacle rows selected; a drag of one of them in the view (a gesture of moves) updates
  // the cells without losing either row.
  obstacles()->selectionModel()->select(obstacles()->model()->index(0, 0),
                                        QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  obstacles()->selectionModel()->setCurrentIndex(obstacles()->model()->index(2, 0),
                                                 QItemSelectionModel::Select | QItemSelectionModel::Rows);
  QCOMPARE(doc()->selectedObstacle(), 2);
  SceneView* view = window_->sceneView();
  const auto at = view->project(doc()->scenario().obstacles[2].center);
  QVERIFY(at);
  test::drag(view, *at, *at + QPointF(40, 0));
  QVERIFY(doc()->scenario().obstacles[2].center != tableScenario().obstacles[2].center);
  const int x = column(obstacles(), Kind::Number, "obstacles[i].center[0]");
  QCOMPARE(cell(obstacles(), 2, x), formatNumber(doc()->scenario().obstacles[2].center.x(), 2));
  QCOMPARE(window_->missionTable()->selectedRows(obstacles()), (std::vector<int>{0, 2}));
  // An obstacle placed by the mouse adds a row; the selected rows stay.
  doc()->addObstacle(mpc::Obstacle::sphere(mpc::Vec3(1, 6, 2), 0.3));
  QCOMPARE(obstacles()->model()->rowCount(), 4);
  QCOMPARE(window_->missionTable()->selectedRows(obstacles()), (std::vector<int>{0, 2}));
  // Undo of everything: the rows and values of the start.
  while (doc()->undoStack()->canUndo()) doc()->undoStack()->undo();
  QCOMPARE(obstacles()->model()->rowCount(), 3);
  QCOMPARE(cell(obstacles(), 2, x), QStringLiteral("7.00"));
  // A file opened: its rows; nothing of the old file stays selected.
  doc()->replace(test::paperScenario(), QString());
  QCOMPARE(waypoints()->model()->rowCount(), 2);
  QCOMPARE(obstacles()->model()->rowCount(), 2);
  QVERIFY(window_->missionTable()->selectedRows(obstacles()).empty());
}

void MissionTableTest::dockIsInTheViewMenuAndRemembered() {
  QAction* toggle = window_->missionTableDock()->toggleViewAction();
  QMenu* viewMenu = nullptr;
  for (QAction* a : window_->menuBar()->actions())
    if (a->text() == QLatin1String("&View")) viewMenu = a->menu();
  QVERIFY(viewMenu);
  QVERIFY(viewMenu->actions().contains(toggle));
  QVERIFY(toggle->isChecked());
  // Open when the last window left it open...
  window_.reset();
  window_ = test::openWindow(tableScenario());
  QVERIFY(window_->missionTableDock()->isVisible());
  // ...closed (its own close button) when the last one closed it.
  window_->missionTableDock()->close();
  window_.reset();
  window_ = test::openWindow(tableScenario());
  QVERIFY(!window_->missionTableDock()->isVisible());
  QVERIFY(!window_->missionTableDock()->toggleViewAction()->isChecked());
}

void MissionTableTest::heightsReadAsAltitudes() {
  // The side panel's selected obstacle shows the centre's height as its altitude ("Altitude",
  // -z), not as z beside an altitude of the opposite sign.
  doc()->selectObstacle(2);
  ParamRow* height = window_->sidePanel()->row(QStringLiteral("obstacles[i].center[2]"));
  QVERIFY(height);
  QCOMPARE(height->label()->text(), QStringLiteral("Altitude"));
  QCOMPARE(height->value(), -1.5);
  QVERIFY(height->spinBox()->suffix().contains(QLatin1String("m")));
  // Typing an altitude of 2.5 m raises it: z = -2.5.
  height->spinBox()->setFocus();
  height->spinBox()->selectAll();
  QTest::keyClicks(height->spinBox(), QStringLiteral("2.5"));
  QTest::keyClick(height->spinBox(), Qt::Key_Return);
  QCOMPARE(doc()->scenario().obstacles[2].center.z(), -2.5);
  QCOMPARE(doc()->undoStack()->undoText(), QStringLiteral("Change Altitude of sphere #3"));
  const int alt = column(obstacles(), Kind::Number, "obstacles[i].center[2]") - 1;
  QCOMPARE(cell(obstacles(), 2, alt), QStringLiteral("2.50"));
  // The status bar names the altitude first and z as the file's downward axis.
  window_->sceneView()->showSelectionPosition();
  QCOMPARE(window_->statusBar()->currentMessage(),
           QStringLiteral("Obstacle #3 centre: x 7.00, y 2.00 m, altitude 2.50 m (z -2.50 m, down)"));
}

void MissionTableTest::screenshot() {
  window_->resize(1400, 900);
  doc()->selectObstacle(2);
  test::settle(*window_, 100);
  const QString path = test::saveShot(window_->grab().toImage(), "mission-table");
  QVERIFY(!path.isEmpty());
}

MPC_UI_TEST_MAIN(MissionTableTest)
#include "test_mission_table.moc"

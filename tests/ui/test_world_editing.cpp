// The world of missions in the planner: placing a box, drawing a prism's footprint and an inclusion
// fence by clicking corners, dragging a prism's corner, the panel's rows of each shape, the fences
// shaded in the view and the mission table's rows. Driven through the real event path (mouse and
// keys on the 3D view, typing in the panel), each edit undone through the document's history.
#include <QCheckBox>
#include <QItemSelectionModel>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSignalSpy>
#include <QTableView>
#include <QUndoStack>
#include <osg/ComputeBoundsVisitor>

#include "core/plant/shapes.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/table/mission_table.hpp"
#include "ui/table/mission_table_model.hpp"
#include "ui/view/draw_polygon_mode.hpp"
#include "ui/view/estimate_layer.hpp"
#include "ui/view/fence_layer.hpp"
#include "ui/view/sketch_layer.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/setting_field.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {

constexpr double kTolerance = 0.02;  // m; clicks are sub-pixel exact, this is float slack

void typeInto(ParamRow* row, const QString& text) {
  QDoubleSpinBox* box = row->spinBox();
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Return);
}

// An L-shaped footprint (non-convex) in the paper scenario's free corner, counter-clockwise.
const std::vector<Eigen::Vector2d> kL = {{-3, -3}, {1, -3}, {1, -1}, {-1, -1}, {-1, 1}, {-3, 1}};
// A fence around the paper scenario's path, counter-clockwise.
const std::vector<Eigen::Vector2d> kSquare = {{-1, -1}, {9, -1}, {9, 9}, {-1, 9}};

QPointF at(SceneView* view, const Eigen::Vector2d& xy) {
  const std::optional<QPointF> p = view->project(mpc::Vec3(xy.x(), xy.y(), view->editPlaneZ()));
  return p.value_or(QPointF(-1, -1));
}

}  // namespace

class WorldEditingTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup() { window_.reset(); }
  void placeBoxLikeASphereAndEditItsSizeAndYaw();
  void panelShowsEachShapesOwnRowsAndNoneForAnOpenEnd();
  void drawPrismByClickingCornersAndCloseOnTheFirst();
  void drawingCancelledByEscAndSelfCrossingRefused();
  void dragPrismCornerIsOneUndoStep();
  void drawFenceClosedByEnter();
  void selectFenceByItsOutlineAndDragACornerOneUndoStep();
  void fenceCornerThatWouldCrossIsRefusedWithTheEdgesNamed();
  void fenceSelectedByItsWallOrFromTheTableAndDeleted();
  void fenceDrawnAsTranslucentWalls();
  void missionTableListsBoxesPrismsAndFences();
  void prismsAndBoxesGetMarginShells();
  void marginShellRoundsASharpCornerOnScreen();

 private:
  // The paper scenario with the fence kSquare around its path.
  void openWithSquareFence() {
    mpc::Scenario s = test::paperScenario();
    s.boundaries.push_back(mpc::Boundary{kSquare});
    doc_->replace(s, QString());
  }
  std::unique_ptr<MainWindow> window_;
  SceneView* view_ = nullptr;
  ScenarioDocument* doc_ = nullptr;
  SidePanel* panel_ = nullptr;
};

void WorldEditingTest::init() {
  window_ = test::openWindow(test::paperScenario());
  view_ = window_->sceneView();
  doc_ = window_->document();
  panel_ = window_->sidePanel();
  view_->viewTop();
  test::settle(*window_);
}

void WorldEditingTest::placeBoxLikeASphereAndEditItsSizeAndYaw() {
  view_->setTool(SceneView::Tool::PlaceBox);
  const double z = view_->editPlaneZ();
  const mpc::Vec3 target(4.0, 1.0, z);
  test::click(view_, *view_->project(target));
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));
  mpc::Obstacle o = doc_->scenario().obstacles.back();
  QCOMPARE(o.shape, mpc::ObstacleShape::Box);
  QVERIFY((o.center - target).norm() < kTolerance);
  QCOMPARE(o.size, mpc::Vec3::Constant(2.0 * view_->placementRadius()));
  QCOMPARE(doc_->selectedObstacle(), 2);

  // Press and drag outwards: the half width follows the drag, one undo step with the placement.
  const int before = doc_->undoStack()->count();
  const mpc::Vec3 c(1.0, 5.0, z);
  test::drag(view_, *view_->project(c), *view_->project(c + mpc::Vec3(0.0, 1.5, 0.0)), 12);
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(4));
  QCOMPARE(doc_->undoStack()->count(), before + 1);
  o = doc_->scenario().obstacles.back();
  QCOMPARE(o.shape, mpc::ObstacleShape::Box);
  QVERIFY2(std::abs(o.size.x() - 3.0) < 2 * kTolerance && std::abs(o.size.y() - 3.0) < 2 * kTolerance,
           qPrintable(QStringLiteral("%1 x %2").arg(o.size.x()).arg(o.size.y())));

  // Its size and yaw in the panel (the yaw in degrees), each one undo step; no radius row there.
  ParamRow* sizeX = panel_->row(QStringLiteral("obstacles[i].size[0]"));
  ParamRow* yaw = panel_->row(QStringLiteral("obstacles[i].yaw"));
  QVERIFY(sizeX && yaw);
  QVERIFY(sizeX->isVisible() && yaw->isVisible());
  QVERIFY(!panel_->row(QStringLiteral("obstacles[i].radius"))->isVisible());
  typeInto(sizeX, QStringLiteral("7.5"));
  QCOMPARE(doc_->scenario().obstacles.back().size.x(), 7.5);
  typeInto(yaw, QStringLiteral("30"));
  QVERIFY(std::abs(doc_->scenario().obstacles.back().yaw - M_PI / 6.0) < 1e-9);
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().obstacles.back().yaw, 0.0);
  doc_->undoStack()->undo();
  QVERIFY(std::abs(doc_->scenario().obstacles.back().size.x() - 3.0) < 2 * kTolerance);
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));  // the dragged box, one step
}

void WorldEditingTest::panelShowsEachShapesOwnRowsAndNoneForAnOpenEnd() {
  // A cylinder without a bottom (down forever) and with a top, as a file or an import gives it.
  mpc::Scenario s = test::paperScenario();
  s.obstacles[1].top = 6.0;
  doc_->replace(s, QString());
  doc_->selectObstacle(1);
  test::settle(*window_);
  ParamRow* bottom = panel_->row(QStringLiteral("obstacles[i].bottom"));
  ParamRow* top = panel_->row(QStringLiteral("obstacles[i].top"));
  QVERIFY(bottom && top);
  QVERIFY(bottom->isVisible() && top->isVisible());
  // The open end reads as none, not as the legal range's end (-1000000.0 m).
  SettingField* bottomField = panel_->field(QStringLiteral("obstacles[i].bottom"));
  QVERIFY(bottomField->infinite());
  QVERIFY(bottomField->infinite()->isChecked());
  QVERIFY(!bottom->spinBox()->isEnabled());
  QVERIFY2(!bottom->spinBox()->text().contains(QStringLiteral("1000000")), qPrintable(bottom->spinBox()->text()));
  QCOMPARE(top->value(), 6.0);
  QVERIFY(!panel_->field(QStringLiteral("obstacles[i].top"))->infinite()->isChecked());
  QVERIFY(!panel_->row(QStringLiteral("obstacles[i].size[0]"))->isVisible());  // a box's, not a cylinder's

  // Giving it a bottom and taking it away again: each one undo step, the open end -inf (not +inf).
  bottomField->infinite()->click();
  const double given = doc_->scenario().obstacles[1].bottom;
  QVERIFY2(std::isfinite(given) && given < 6.0, qPrintable(QString::number(given)));
  bottomField->infinite()->click();
  QCOMPARE(doc_->scenario().obstacles[1].bottom, -std::numeric_limits<double>::infinity());
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().obstacles[1].bottom, given);

  // A sphere shows neither ends nor size.
  doc_->selectObstacle(0);
  test::settle(*window_);
  QVERIFY(!bottom->isVisible() && !top->isVisible());
  QVERIFY(panel_->row(QStringLiteral("obstacles[i].radius"))->isVisible());
}

void WorldEditingTest::drawPrismByClickingCornersAndCloseOnTheFirst() {
  view_->setTool(SceneView::Tool::DrawPrism);
  auto* mode = static_cast<DrawPolygonMode*>(view_->activeMode());
  const int steps = doc_->undoStack()->count();
  for (const Eigen::Vector2d& c : kL) test::click(view_, at(view_, c));
  QCOMPARE(mode->corners().size(), kL.size());
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(2));  // nothing added before it closes
  test::moveTo(view_, at(view_, kL.front()) + QPointF(2, 1));  // hovering the first corner: the band closes
  test::settle(*window_);
  test::click(view_, at(view_, kL.front()) + QPointF(2, 1));  // a click on the first corner closes it
  QVERIFY(mode->corners().empty());
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));
  const mpc::Obstacle& o = doc_->scenario().obstacles.back();
  QCOMPARE(o.shape, mpc::ObstacleShape::Prism);
  QCOMPARE(o.vertices.size(), kL.size());
  for (size_t k = 0; k < kL.size(); ++k)
    QVERIFY2((o.vertices[k] + o.center.head<2>() - kL[k]).norm() < kTolerance, qPrintable(QString::number(k)));
  QCOMPARE(o.bottom, -std::numeric_limits<double>::infinity());  // no ground in the paper's scenario
  QCOMPARE(o.top, -view_->editPlaneZ() + DrawPolygonMode::kTopAbovePlane);
  QCOMPARE(doc_->selectedObstacle(), 2);
  QCOMPARE(doc_->undoStack()->count(), steps + 1);
  // Its ends in the panel: typed, each one undo step.
  ParamRow* top = panel_->row(QStringLiteral("obstacles[i].top"));
  QVERIFY(top->isVisible());
  typeInto(top, QStringLiteral("12"));
  QCOMPARE(doc_->scenario().obstacles.back().top, 12.0);
  doc_->undoStack()->undo();
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(2));
}

void WorldEditingTest::drawingCancelledByEscAndSelfCrossingRefused() {
  view_->setTool(SceneView::Tool::DrawPrism);
  auto* mode = static_cast<DrawPolygonMode*>(view_->activeMode());
  test::click(view_, at(view_, {-3, -3}));
  test::click(view_, at(view_, {0, -3}));
  QCOMPARE(mode->corners().size(), size_t(2));
  QTest::keyClick(view_, Qt::Key_Escape);
  QVERIFY(mode->corners().empty());
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(2));

  // A bow tie: its edges cross. Enter is refused with the problem named; the drawing stays.
  QSignalSpy messages(view_, &SceneView::statusMessage);
  for (const Eigen::Vector2d& c : std::vector<Eigen::Vector2d>{{-3, -3}, {0, 0}, {0, -3}, {-3, 0}})
    test::click(view_, at(view_, c));
  QTest::keyClick(view_, Qt::Key_Return);
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(2));
  QCOMPARE(mode->corners().size(), size_t(4));
  QVERIFY(!messages.isEmpty());
  const QString said = messages.back().at(0).toString();
  QVERIFY2(said.contains(QStringLiteral("refused")) && said.contains(QStringLiteral("cross")), qPrintable(said));
  // Backspace takes the last corner back: a triangle closes.
  QTest::keyClick(view_, Qt::Key_Backspace);
  QCOMPARE(mode->corners().size(), size_t(3));
  QTest::keyClick(view_, Qt::Key_Return);
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(3));
}

void WorldEditingTest::dragPrismCornerIsOneUndoStep() {
  mpc::Scenario s = test::paperScenario();
  s.obstacles.push_back(mpc::Obstacle::prism(kL, 0.0, 4.0));
  doc_->replace(s, QString());
  view_->viewTop();
  doc_->selectObstacle(2);
  test::settle(*window_);
  view_->setTool(SceneView::Tool::SelectMove);
  const int steps = doc_->undoStack()->count();
  // Corner 2 (1, -1): the L's outer corner of the notch, dragged out to (2, 0).
  const mpc::Vec3 grab = mpc::Vec3(1, -1, -4.0);  // handles sit at the top (altitude 4)
  const mpc::Vec3 drop = mpc::Vec3(2, 0, -4.0);
  test::drag(view_, *view_->project(grab), *view_->project(drop), 10);
  const mpc::Obstacle& o = doc_->scenario().obstacles[2];
  QVERIFY2((o.vertices[2] - Eigen::Vector2d(2, 0)).norm() < kTolerance,
           qPrintable(QStringLiteral("%1 %2").arg(o.vertices[2].x()).arg(o.vertices[2].y())));
  for (size_t k : {0, 1, 3, 4, 5}) QCOMPARE(o.vertices[k], kL[k]);  // the others stay
  QCOMPARE(o.center, mpc::Vec3::Zero());                              // the prism did not move
  QCOMPARE(doc_->undoStack()->count(), steps + 1);
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().obstacles[2].vertices, kL);
}

void WorldEditingTest::drawFenceClosedByEnter() {
  view_->setTool(SceneView::Tool::DrawFence);
  const std::vector<Eigen::Vector2d> square = {{-1, -1}, {9, -1}, {9, 9}, {-1, 9}};
  for (const Eigen::Vector2d& c : square) test::click(view_, at(view_, c));
  QTest::keyClick(view_, Qt::Key_Enter);
  QCOMPARE(doc_->scenario().boundaries.size(), size_t(1));
  QCOMPARE(doc_->scenario().obstacles.size(), size_t(2));
  for (size_t k = 0; k < square.size(); ++k)
    QVERIFY((doc_->scenario().boundaries[0].vertices[k] - square[k]).norm() < kTolerance);
  QCOMPARE(doc_->selectedBoundary(), 0);  // the new fence, its corners ready to drag
  QCOMPARE(view_->content().sketch().corners().size(), square.size());
  doc_->undoStack()->undo();
  QVERIFY(doc_->scenario().boundaries.empty());
  QCOMPARE(doc_->selectedBoundary(), -1);
  QVERIFY(view_->content().sketch().corners().empty());
}

void WorldEditingTest::selectFenceByItsOutlineAndDragACornerOneUndoStep() {
  openWithSquareFence();
  view_->viewTop();
  view_->setTool(SceneView::Tool::SelectMove);
  test::settle(*window_);
  // From above a wall is its outline: a click beside the north edge's middle (3 px off) selects it.
  QSignalSpy messages(view_, &SceneView::statusMessage);
  test::click(view_, at(view_, {4, 9}) + QPointF(0, 3));
  QCOMPARE(doc_->selectedBoundary(), 0);
  QCOMPARE(doc_->selectedObstacle(), -1);
  QVERIFY(!messages.isEmpty());
  QVERIFY2(messages.back().at(0).toString().startsWith(QStringLiteral("Fence #1: 4 corners")),
           qPrintable(messages.back().at(0).toString()));
  QCOMPARE(view_->content().sketch().corners().size(), kSquare.size());
  const QLabel* title = panel_->findChild<QLabel*>(QStringLiteral("obstacleTitle"));
  QVERIFY(title);
  QVERIFY2(title->text().startsWith(QStringLiteral("Fence #1 selected")), qPrintable(title->text()));  // not "None selected"
  // A click on empty ground inside it clears the selection (a fence is not a solid).
  test::click(view_, at(view_, {4, 0}));
  QCOMPARE(doc_->selectedBoundary(), -1);
  test::click(view_, at(view_, {9, 4}));
  QCOMPARE(doc_->selectedBoundary(), 0);

  // Corner 3 (9, 9) dragged out to (11, 10): one undo step, the others stay.
  const int steps = doc_->undoStack()->count();
  test::drag(view_, at(view_, kSquare[2]), at(view_, {11, 10}), 10);
  const mpc::Boundary& b = doc_->scenario().boundaries[0];
  QVERIFY2((b.vertices[2] - Eigen::Vector2d(11, 10)).norm() < kTolerance,
           qPrintable(QStringLiteral("%1 %2").arg(b.vertices[2].x()).arg(b.vertices[2].y())));
  for (size_t k : {0, 1, 3}) QCOMPARE(b.vertices[k], kSquare[k]);
  QCOMPARE(doc_->undoStack()->count(), steps + 1);
  QCOMPARE(doc_->undoStack()->undoText(), QStringLiteral("Change corner 3 of fence #1"));
  QCOMPARE(doc_->selectedBoundary(), 0);  // still selected: the next corner can follow
  QVERIFY(messages.back().at(0).toString().startsWith(QStringLiteral("Fence #1: 4 corners")));
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().boundaries[0].vertices, kSquare);
}

void WorldEditingTest::fenceCornerThatWouldCrossIsRefusedWithTheEdgesNamed() {
  openWithSquareFence();
  view_->viewTop();
  doc_->selectBoundary(0);
  test::settle(*window_);
  // In the fence tool too (nothing being drawn, a press on a corner drags it): corner 1 (-1, -1)
  // pulled across the north edge to (5, 12) would make edge 0 cross edge 2.
  view_->setTool(SceneView::Tool::DrawFence);
  QSignalSpy refusals(doc_, &ScenarioDocument::editRefused);
  const int steps = doc_->undoStack()->count();
  test::drag(view_, at(view_, kSquare[0]), at(view_, {5, 12}), 12);
  QVERIFY(!refusals.isEmpty());
  const QString said = refusals.back().at(0).toString();
  QVERIFY2(said.contains(QStringLiteral("corner 1 of fence #1 refused")) && said.contains(QStringLiteral("edges 0 and 2 cross")),
           qPrintable(said));
  // The corner waits where it last was legal, short of the north edge; the fence never crossed.
  const mpc::Boundary& b = doc_->scenario().boundaries[0];
  QVERIFY(b.vertices[0] != kSquare[0]);
  QVERIFY2(b.vertices[0].y() < 9.0, qPrintable(QString::number(b.vertices[0].y())));
  QVERIFY(mpc::polygonProblem(b.vertices).empty());
  QCOMPARE(doc_->undoStack()->count(), steps + 1);
  QVERIFY(view_->activeMode() && static_cast<DrawPolygonMode*>(view_->activeMode())->corners().empty());
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().boundaries[0].vertices, kSquare);
}

void WorldEditingTest::fenceSelectedByItsWallOrFromTheTableAndDeleted() {
  openWithSquareFence();
  view_->viewIso();
  view_->setTool(SceneView::Tool::SelectMove);
  test::settle(*window_);
  // The south wall's middle, 2 m above the edit plane: the ray meets the wall itself.
  const std::optional<QPointF> wall = view_->project(mpc::Vec3(4.0, -1.0, view_->editPlaneZ() - 2.0));
  QVERIFY(wall);
  QCOMPARE(view_->pickObject(*wall, false).kind, PickTarget::Kind::Fence);
  test::click(view_, *wall);
  QCOMPARE(doc_->selectedBoundary(), 0);
  test::settle(*window_);
  test::saveShot(view_->grabFramebuffer(), QStringLiteral("fence_selected"));
  // A sphere in front of or behind a wall is still the sphere's: the walls are picked last.
  const std::optional<QPointF> sphere = view_->project(doc_->scenario().obstacles[0].center);
  QCOMPARE(view_->pickObject(*sphere, false).kind, PickTarget::Kind::Obstacle);

  // From the mission table's fence list: the row selects the fence, the view shows its corners.
  doc_->clearSelection();
  MissionTable* table = window_->missionTable();
  table->fenceTable()->selectRow(0);
  QCOMPARE(doc_->selectedBoundary(), 0);
  QCOMPARE(view_->content().sketch().corners().size(), kSquare.size());
  // Selecting in the view selects the row; another kind clears it.
  doc_->selectObstacle(1);
  QVERIFY(!table->fenceTable()->selectionModel()->hasSelection());
  doc_->selectBoundary(0);
  QVERIFY(table->fenceTable()->selectionModel()->isRowSelected(0, QModelIndex()));
  // Delete in the view removes the selected fence, one undo step.
  view_->setFocus();
  QTest::keyClick(view_, Qt::Key_Delete);
  QVERIFY(doc_->scenario().boundaries.empty());
  QCOMPARE(doc_->selectedBoundary(), -1);
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().boundaries.size(), size_t(1));
}

void WorldEditingTest::fenceDrawnAsTranslucentWalls() {
  // A wall's middle, seen from the side at an angle: greener with the fence than without it. The
  // view fits the fences too: "without" is the same fence under a ceiling 1 m above the edit
  // plane, its walls below the point looked at, in the same view.
  mpc::Scenario low = doc_->scenario();
  low.boundaries.push_back(mpc::Boundary{kSquare});
  low.environment.ceiling = -view_->editPlaneZ() + 1.0;
  doc_->replace(low, QString());
  view_->viewIso();
  test::settle(*window_);
  const mpc::Vec3 wallMiddle(4.0, -1.0, view_->editPlaneZ() - 2.0);  // 2 m above the plane, on the south edge
  const std::optional<QPointF> p = view_->project(wallMiddle);
  QVERIFY(p);
  const double dpr = view_->devicePixelRatioF();
  const auto greenness = [&] {
    const QImage image = view_->grabFramebuffer();
    double sum = 0.0;
    int n = 0;
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const QColor c = image.pixelColor(QPoint(static_cast<int>(p->x() * dpr) + dx, static_cast<int>(p->y() * dpr) + dy));
        sum += c.greenF() - 0.5 * (c.redF() + c.blueF());
        ++n;
      }
    return sum / n;
  };
  const double without = greenness();
  test::saveShot(view_->grabFramebuffer(), QStringLiteral("fence_walls_without"));
  openWithSquareFence();
  view_->viewIso();
  test::settle(*window_);
  QCOMPARE(view_->project(wallMiddle).value_or(QPointF()), *p);  // the same view
  const double with = greenness();
  test::saveShot(view_->grabFramebuffer(), QStringLiteral("fence_walls"));
  QVERIFY2(with > without + 0.04, qPrintable(QStringLiteral("greenness %1 -> %2").arg(without).arg(with)));
}

void WorldEditingTest::missionTableListsBoxesPrismsAndFences() {
  mpc::Scenario s = test::paperScenario();
  s.obstacles.push_back(mpc::Obstacle::box(mpc::Vec3(5, 1, 2), mpc::Vec3(4, 6, 10), M_PI / 6));
  s.obstacles.push_back(mpc::Obstacle::prism(kL, 0.0, 4.0));
  s.boundaries.push_back(mpc::Boundary{{{-1, -1}, {9, -1}, {9, 9}, {-1, 9}}});
  doc_->replace(s, QString());
  MissionTable* table = window_->missionTable();
  MissionTableModel* obstacles = table->obstacleModel();
  const int extent = obstacles->columnOf(MissionTableModel::Kind::Extent);
  QVERIFY(extent >= 0);
  const auto cell = [&](int row, int column) { return obstacles->data(obstacles->index(row, column)).toString(); };
  const int shape = obstacles->columnOf(MissionTableModel::Kind::Shape);
  QCOMPARE(cell(2, shape), QStringLiteral("box"));
  QCOMPARE(cell(2, extent), QStringLiteral("4.00 \u00D7 6.00 \u00D7 10.00 m, yaw 30.0\u00B0"));
  QCOMPARE(cell(3, shape), QStringLiteral("prism"));
  QCOMPARE(cell(3, extent), QStringLiteral("6 corners, 4.00 \u00D7 4.00 m around -1.00, -1.00, altitude 0.00 to 4.00 m"));
  QCOMPARE(cell(1, extent), QStringLiteral("radius 0.50 m, infinite"));
  QCOMPARE(obstacles->rowName(3), QStringLiteral("prism #4"));
  MissionTableModel* fences = table->fenceModel();
  QCOMPARE(fences->rowCount(), 1);
  QCOMPARE(fences->data(fences->index(0, 1)).toString(), QStringLiteral("4 corners, 10.00 \u00D7 10.00 m around 4.00, 4.00"));
  QVERIFY(table->footer()->text().contains(QStringLiteral("1 fences")));
  // A fence's row deleted from the table: one undo step.
  table->fenceTable()->selectRow(0);
  table->deleteSelected();
  QVERIFY(doc_->scenario().boundaries.empty());
  doc_->undoStack()->undo();
  QCOMPARE(doc_->scenario().boundaries.size(), size_t(1));
}

void WorldEditingTest::prismsAndBoxesGetMarginShells() {
  // The shell is the footprint's Minkowski sum with a disc of the margin, what the controller keeps
  // clear: every point of its outline (each edge walked in 50 steps) is at least the margin from
  // the footprint, never inside it, and at most 0.9 % beyond (the arcs' tangent segments). An L
  // (five 90-degree corners, mitred before: 1.41 margins out) and a 20-degree spike (bevelled
  // before: the bevel's middle 0.17 margins from the corner, 0.83 margins inside the true offset).
  const double m = 0.2;
  const std::vector<Eigen::Vector2d> spike = {{0, 0}, {6, 1}, {0, 2.1}};
  for (const std::vector<Eigen::Vector2d>& footprint : {kL, std::vector<Eigen::Vector2d>(kL.rbegin(), kL.rend()), spike}) {
    const std::vector<Eigen::Vector2d> grown = EstimateLayer::grownFootprint(footprint, m);
    double least = std::numeric_limits<double>::infinity(), most = 0.0;
    for (size_t k = 0; k < grown.size(); ++k)
      for (int j = 0; j < 50; ++j) {
        const Eigen::Vector2d q = grown[k] + (grown[(k + 1) % grown.size()] - grown[k]) * (j / 50.0);
        const double d = mpc::polygonSignedDistance(footprint, q, nullptr);
        least = std::min(least, d);
        most = std::max(most, d);
      }
    QVERIFY2(least >= m - 1e-9 && most <= m / std::cos(0.5 * EstimateLayer::kMaxArcStep) + 1e-9,
             qPrintable(QStringLiteral("%1 corners: outline %2 to %3 m from the footprint").arg(footprint.size()).arg(least).arg(most)));
  }
  // The L's reflex corner: the moved edges meet on the bisector, inside the notch (exact there).
  const std::vector<Eigen::Vector2d> grownL = EstimateLayer::grownFootprint(kL, m);
  QVERIFY(std::any_of(grownL.begin(), grownL.end(), [](const Eigen::Vector2d& v) { return (v - Eigen::Vector2d(-0.8, -0.8)).norm() < 1e-12; }));

  // A prism and a box beside a sphere: a shell each, the prism's between its ends grown by the margin.
  osg::ref_ptr<osg::Group> model = new osg::Group;
  EstimateLayer layer(model.get());
  const std::vector<mpc::Obstacle> obstacles = {mpc::Obstacle::sphere(mpc::Vec3(5, 5, 2), 0.5),
                                                mpc::Obstacle::prism(kL, 0.0, 4.0),
                                                mpc::Obstacle::box(mpc::Vec3(5, -4, -1), mpc::Vec3(2, 3, 4), 0.0)};
  layer.setObstacles(obstacles, -10.0, 10.0);
  layer.setMargin(0.2, mpc::Vec3::Zero());
  QCOMPARE(layer.shellCount(), size_t(3));
  osg::ComputeBoundsVisitor bounds;
  for (unsigned k = 0; k < layer.shells()->getNumChildren(); ++k) {
    const auto* node = static_cast<const osg::MatrixTransform*>(layer.shells()->getChild(k));
    if (node->getNumChildren() == 1 && node->getChild(0)->asGeode() && node->getMatrix().isIdentity())
      const_cast<osg::Node*>(node->getChild(0))->accept(bounds);
  }
  const osg::BoundingBox& b = bounds.getBoundingBox();
  QVERIFY(b.valid());
  // Display frame: x, -y, altitude.
  QVERIFY(std::abs(b.xMin() - -3.2) < 1e-5 && std::abs(b.xMax() - 1.2) < 1e-5);
  QVERIFY(std::abs(b.yMin() - -1.2) < 1e-5 && std::abs(b.yMax() - 3.2) < 1e-5);
  QVERIFY(std::abs(b.zMin() - -0.2) < 1e-5 && std::abs(b.zMax() - 4.2) < 1e-5);
}

void WorldEditingTest::marginShellRoundsASharpCornerOnScreen() {
  // A 20-degree spike with a 1 m margin, seen from above: the shell reaches 1 m beyond its tip (its
  // Minkowski sum's arc), not the 0.17 m a bevel did. The shell is faint (10 % opaque): brightness
  // with it against without, at 0.85 m beyond the tip on the bisector and at 1.25 m (outside),
  // both between the grid's lines.
  mpc::Scenario s = test::paperScenario();
  s.obstacles = {mpc::Obstacle::prism({{0, 0.2}, {6, 1.25}, {0, 2.3}}, 0.0, 4.0)};
  doc_->replace(s, QString());
  view_->viewTop();
  test::settle(*window_);
  const Eigen::Vector2d tip(6, 1.25), bisector(1, 0);
  const double dpr = view_->devicePixelRatioF();
  const auto brightness = [&](const QImage& image, double beyond) {
    const QPointF p = at(view_, tip + beyond * bisector) * dpr;
    double sum = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) sum += image.pixelColor(QPoint(int(p.x()) + dx, int(p.y()) + dy)).valueF();
    return sum / 9.0;
  };
  const QImage without = view_->grabFramebuffer();
  view_->content().estimate().setMargin(1.0, mpc::Vec3(8, 1, view_->editPlaneZ()));
  view_->update();
  test::settle(*window_);
  const QImage with = view_->grabFramebuffer();
  test::saveShot(with, QStringLiteral("margin_shell_spike"));
  const double inside = brightness(with, 0.85) - brightness(without, 0.85);
  const double outside = brightness(with, 1.25) - brightness(without, 1.25);
  QVERIFY2(inside > 0.015 && std::abs(outside) < 0.005,
           qPrintable(QStringLiteral("brighter by %1 at 0.85 m, by %2 at 1.25 m").arg(inside).arg(outside)));
}

MPC_UI_TEST_MAIN(WorldEditingTest)
#include "test_world_editing.moc"

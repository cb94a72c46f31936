// Many obstacles (more than ObstacleLayer::kBatchAbove: the merged chunks) as the operator sees
// them: each still drawn in its own colour and picked by a click, seen whole (a few pixels
// each: the chunks' marks) and seen close (meshes), and a much larger one among them drawn
// whole and selectable.
#include <QApplication>
#include <QWheelEvent>

#include "ui/model/scenario_document.hpp"
#include "ui/view/obstacle_layer.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {

// The paper's scenario with a 21 x 21 grid of small obstacles, spheres and cylinders in turn,
// 6 m apart around its path (441 of them, above kBatchAbove).
mpc::Scenario manyObstacles() {
  mpc::Scenario s = test::paperScenario();
  s.obstacles.clear();
  const mpc::Obstacle sphere = test::paperScenario().obstacles[0];
  const mpc::Obstacle cylinder = test::paperScenario().obstacles[1];
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j) {
      mpc::Obstacle o = (i + j) % 2 == 0 ? sphere : cylinder;
      o.center = mpc::Vec3(-56.0 + 6.0 * i, -56.0 + 6.0 * j, 2.0);
      o.radius = 0.4;
      s.obstacles.push_back(o);
    }
  static_assert(21 * 21 > ObstacleLayer::kBatchAbove, "the grid must be drawn batched");
  return s;
}

}  // namespace

class ObstacleLayerTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { window_ = test::openWindow(manyObstacles()); }
  void cleanup() { window_.reset(); }
  void seenWholeEachIsADotOfItsColourAndIsPicked();
  void seenCloseEachIsAMeshOfItsColourAndIsPicked();
  void aLargeObstacleAmongManyIsDrawnWholeAndSelected();
  void aBoxAndAnLShapedPrismAreDrawnAndPickedWhereTheyStand();

 private:
  // Where obstacle i's centre (a cylinder's axis at the edit plane) is on screen, logical px.
  QPointF centreOf(int i) const;
  // Its radius on screen, device pixels.
  double radiusPx(int i) const;
  // Checks that obstacle i's colour covers at least `fraction` of the pixels within `within`
  // device pixels of its centre and that a click there picks it.
  void checkDrawnAndPicked(const QImage& image, int i, double within, double fraction) const;

  std::unique_ptr<MainWindow> window_;
};

QPointF ObstacleLayerTest::centreOf(int i) const {
  const mpc::Obstacle& o = window_->document()->scenario().obstacles[static_cast<size_t>(i)];
  mpc::Vec3 c = o.center;
  if (o.shape == mpc::ObstacleShape::Cylinder) c.z() = window_->sceneView()->editPlaneZ();
  const auto p = window_->sceneView()->project(c);
  return p ? *p : QPointF(-1e9, -1e9);
}

double ObstacleLayerTest::radiusPx(int i) const {
  SceneView* view = window_->sceneView();
  const mpc::Obstacle& o = window_->document()->scenario().obstacles[static_cast<size_t>(i)];
  mpc::Vec3 c = o.center;
  if (o.shape == mpc::ObstacleShape::Cylinder) c.z() = view->editPlaneZ();
  const auto a = view->project(c);
  double r = 0.0;  // the least foreshortened of three offsets by one radius
  for (int axis = 0; axis < 3; ++axis) {
    const auto b = view->project(c + o.radius * mpc::Vec3::Unit(axis));
    if (a && b) r = std::max(r, std::hypot(b->x() - a->x(), b->y() - a->y()));
  }
  return r * view->devicePixelRatioF();
}

void ObstacleLayerTest::checkDrawnAndPicked(const QImage& image, int i, double within, double fraction) const {
  SceneView* view = window_->sceneView();
  const QPointF at = centreOf(i);
  const double f = test::hueFraction(image, at * view->devicePixelRatioF(), within, colours::obstacle(i), 22.0, 0.3);
  QVERIFY2(f >= fraction, qPrintable(QStringLiteral("obstacle %1 (%2 px across): %3 of the pixels around it in its "
                                                    "colour, expected at least %4")
                                         .arg(i + 1)
                                         .arg(2.0 * radiusPx(i), 0, 'f', 1)
                                         .arg(f)
                                         .arg(fraction)));
  const PickTarget hit = view->pickObject(at, false);
  QCOMPARE(hit.kind, PickTarget::Kind::Obstacle);
  QCOMPARE(hit.index, i);
}

void ObstacleLayerTest::seenWholeEachIsADotOfItsColourAndIsPicked() {
  SceneView* view = window_->sceneView();
  view->fitAll();
  test::settle(*window_);
  const QImage image = view->grabFramebuffer();
  test::saveShot(image, "obstacles-many-whole");
  // A sphere and a cylinder in a corner, in the middle and at the far end.
  for (int i : {0, 1, 219, 220, 439, 440}) {
    // Under the chunks' marks threshold: this is the far level being checked.
    QVERIFY2(2.0 * radiusPx(i) < 5.0, qPrintable(QStringLiteral("obstacle %1 is %2 px across").arg(i + 1).arg(2.0 * radiusPx(i))));
    // Within 1.5 px of its centre (seven pixels; its neighbours are 5 px away or more): a
    // pixel or more in its colour.
    checkDrawnAndPicked(image, i, 1.5 * view->devicePixelRatioF(), 0.14);
  }
}

void ObstacleLayerTest::seenCloseEachIsAMeshOfItsColourAndIsPicked() {
  SceneView* view = window_->sceneView();
  view->fitAll();
  for (int k = 0; k < 14; ++k) {  // the wheel, towards the scene
    const QPointF at(view->width() / 2.0, view->height() / 2.0);
    QWheelEvent e(at, view->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase,
                  false);
    QApplication::sendEvent(view, &e);
    test::settle(*window_, 20);
  }
  test::settle(*window_);
  const QImage image = view->grabFramebuffer();
  test::saveShot(image, "obstacles-many-close");
  // The sphere and the cylinder nearest the view's centre.
  const QPointF middle(view->width() / 2.0, view->height() / 2.0);
  for (mpc::ObstacleShape shape : {mpc::ObstacleShape::Sphere, mpc::ObstacleShape::Cylinder}) {
    int best = -1;
    double bestDistance = 1e18;
    for (int i = 0; i < 441; ++i) {
      if (window_->document()->scenario().obstacles[static_cast<size_t>(i)].shape != shape) continue;
      const QPointF d = centreOf(i) - middle;
      if (std::hypot(d.x(), d.y()) < bestDistance) bestDistance = std::hypot(d.x(), d.y()), best = i;
    }
    QVERIFY2(2.0 * radiusPx(best) > 12.0, "not zoomed in enough to see meshes");
    checkDrawnAndPicked(image, best, 0.5 * radiusPx(best), 0.6);
  }
}

void ObstacleLayerTest::aLargeObstacleAmongManyIsDrawnWholeAndSelected() {
  // A 20 m sphere beside the grid: 50 times the others, drawn on its own node.
  mpc::Scenario s = manyObstacles();
  mpc::Obstacle big = s.obstacles[0];
  big.center = mpc::Vec3(100.0, 0.0, 2.0);
  big.radius = 20.0;
  s.obstacles.push_back(big);
  window_ = test::openWindow(s);
  SceneView* view = window_->sceneView();
  view->fitAll();
  test::settle(*window_);
  const int i = 441;
  QVERIFY(radiusPx(i) > 20.0);
  const QImage unselected = view->grabFramebuffer();
  checkDrawnAndPicked(unselected, i, 0.5 * radiusPx(i), 0.6);
  const double before =
      test::hueFraction(unselected, centreOf(i) * view->devicePixelRatioF(), radiusPx(i), colours::selection());
  test::click(view, centreOf(i));
  test::settle(*window_);
  QCOMPARE(window_->document()->selectedObstacle(), i);
  // The selection's cage: lines of its colour over the disc, which had none.
  const QImage selected = view->grabFramebuffer();
  test::saveShot(selected, "obstacles-many-large-selected");
  const double f = test::hueFraction(selected, centreOf(i) * view->devicePixelRatioF(), radiusPx(i), colours::selection());
  QVERIFY2(f > 0.01 && before < 0.002,
           qPrintable(QStringLiteral("selection colour on %1 of the large obstacle's disc (%2 before)").arg(f).arg(before)));
}

MPC_UI_TEST_MAIN(ObstacleLayerTest)
#include "test_obstacle_layer.moc"

// A building and an L-shaped footprint seen from above: each is hit where it stands (the view
// once drew every non-round shape as a post of its radius at its centre: a prism's centre is
// the origin), and the L's notch, inside its hull but outside the footprint, is empty.
void ObstacleLayerTest::aBoxAndAnLShapedPrismAreDrawnAndPickedWhereTheyStand() {
  mpc::Scenario s = test::paperScenario();
  s.obstacles.clear();
  s.obstacles.push_back(mpc::Obstacle::box(mpc::Vec3(4.0, -4.0, -1.0), mpc::Vec3(3.0, 1.0, 2.0), 0.5));
  const std::vector<Eigen::Vector2d> l{{10, 10}, {14, 10}, {14, 11}, {11, 11}, {11, 15}, {10, 15}};
  s.obstacles.push_back(mpc::Obstacle::prism(l, 0.0, 4.0));
  window_ = test::openWindow(s);
  SceneView* view = window_->sceneView();
  view->viewTop();
  view->fitAll();
  test::settle(*window_);
  test::saveShot(view->grabFramebuffer(), "obstacles-box-and-prism-top");
  auto pickAt = [&](const mpc::Vec3& p) {
    const auto at = view->project(p);
    return at ? view->pickObject(*at, false) : PickTarget{};
  };
  // Along the box's own x edge (turned by its yaw), 1.2 m from its centre: beyond its 0.5 m
  // radius, within its 1.5 m half length.
  const mpc::Vec3 alongBox = mpc::Vec3(4.0, -4.0, -1.0) + 1.2 * mpc::Vec3(std::cos(0.5), std::sin(0.5), 0.0);
  PickTarget hit = pickAt(alongBox);
  QCOMPARE(hit.kind, PickTarget::Kind::Obstacle);
  QCOMPARE(hit.index, 0);
  // Each arm of the L, far from the origin.
  for (const mpc::Vec3& inArm : {mpc::Vec3(13.5, 10.5, -2.0), mpc::Vec3(10.5, 14.5, -2.0)}) {
    hit = pickAt(inArm);
    QCOMPARE(hit.kind, PickTarget::Kind::Obstacle);
    QCOMPARE(hit.index, 1);
  }
  QVERIFY2(pickAt(mpc::Vec3(13.0, 14.0, -2.0)).kind != PickTarget::Kind::Obstacle, "the L's notch is picked");
  // Drawn where it stands, in its colour: the L's two arms (the fitted view holds the whole L)
  // and the box's long end; not in the notch.
  const QImage image = view->grabFramebuffer();
  const double dpr = view->devicePixelRatioF();
  auto colourAt = [&](const mpc::Vec3& p, int index) {
    const auto at = view->project(p);
    return at ? test::hueFraction(image, *at * dpr, 3.0 * dpr, colours::obstacle(index), 22.0, 0.3) : 0.0;
  };
  QVERIFY2(colourAt(alongBox, 0) > 0.6, "the box is not drawn along its own x edge");
  QVERIFY2(colourAt(mpc::Vec3(13.5, 10.5, 0.0), 1) > 0.6, "the L's x arm is not drawn");
  QVERIFY2(colourAt(mpc::Vec3(10.5, 14.5, 0.0), 1) > 0.6, "the L's y arm is not drawn");
  QVERIFY2(colourAt(mpc::Vec3(13.0, 14.0, 0.0), 1) < 0.1, "the L's notch is drawn filled");
}

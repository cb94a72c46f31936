// The window opens on the paper's scenario and the rendered view really shows it.
#include <QAction>
#include <QApplication>

#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class MainWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void opensOnPaperScenarioAndShowsIt();
  void displayFrameDrawsDownAsDown();
  void screenshotsOfEveryTool();
  void theVehicleStaysVisibleWhenTheViewIsZoomedOut();
};

void MainWindowTest::opensOnPaperScenarioAndShowsIt() {
  auto w = test::openWindow(test::paperScenario());
  const mpc::Scenario& s = w->document()->scenario();
  QCOMPARE(s.obstacles.size(), size_t(2));
  SceneView* view = w->sceneView();
  const QImage image = view->grabFramebuffer();
  test::saveShot(image, "view_paper_iso");
  const double dpr = image.devicePixelRatio();
  QVERIFY(!image.isNull());
  QCOMPARE(image.width(), static_cast<int>(std::lround(view->width() * dpr)));

  // Each obstacle: most pixels around its projected centre carry its own hue.
  for (int i = 0; i < 2; ++i) {
    const mpc::Obstacle& o = s.obstacles[static_cast<size_t>(i)];
    mpc::Vec3 c = o.center;
    if (o.shape == mpc::ObstacleShape::Cylinder) c.z() = view->editPlaneZ();
    const auto centre = view->project(c);
    const auto rim = view->project(c - mpc::Vec3(0, 0, o.radius));  // straight up by one radius
    QVERIFY(centre && rim);
    const double radiusPx = std::hypot(rim->x() - centre->x(), rim->y() - centre->y()) * dpr;
    QVERIFY2(radiusPx > 8, "obstacle too small on screen to check");
    const double f = test::hueFraction(image, *centre * dpr, radiusPx * 0.5, colours::obstacle(i));
    QVERIFY2(f > 0.6, qPrintable(QStringLiteral("obstacle %1: only %2 of its pixels have its colour").arg(i).arg(f)));
    // ...and it is not the path's colour there (the colours are distinguishable).
    QVERIFY(test::hueFraction(image, *centre * dpr, radiusPx * 0.5, colours::path()) < 0.2);
  }

  // The path: orange pixels close to reference points away from both obstacles.
  const mpc::Vec3 a = s.reference.waypoints.front(), b = s.reference.waypoints.back();
  for (double t : {0.1, 0.5, 0.95}) {
    const auto p = view->project(a + t * (b - a));
    QVERIFY(p);
    const double f = test::hueFraction(image, *p * dpr, 3.0 * dpr, colours::path(), 15.0, 0.6);
    QVERIFY2(f > 0.05, qPrintable(QStringLiteral("no path pixels near t = %1 (%2)").arg(t).arg(f)));
  }

  // Far from everything: the background.
  const QColor corner = image.pixelColor(image.width() - 5, image.height() / 2);
  const osg::Vec4 bg = colours::background();
  QVERIFY(std::abs(corner.redF() - bg.r()) < 0.05 && std::abs(corner.blueF() - bg.b()) < 0.05);
}

void MainWindowTest::displayFrameDrawsDownAsDown() {
  // Paper z = +2 is 2 m below the origin: on screen, in the side view, it is drawn lower.
  auto w = test::openWindow(test::paperScenario());
  SceneView* view = w->sceneView();
  view->viewSide();
  test::settle(*w);
  const auto origin = view->project(mpc::Vec3(4, 4, 0));
  const auto below = view->project(mpc::Vec3(4, 4, 2));
  const auto east = view->project(mpc::Vec3(5, 4, 0));
  QVERIFY(origin && below && east);
  QVERIFY2(below->y() > origin->y() + 5, "z (down) must be drawn below on the screen");
  QVERIFY2(east->x() > origin->x() + 5, "x must point right in the side view");
  // Top view, as on a map (issue 14 changed it from x right, y down): x (north) up the screen, y
  // (east) to the right, which is a z-down frame seen from above.
  view->viewTop();
  test::settle(*w);
  const auto o2 = view->project(mpc::Vec3(4, 4, 2));
  const auto xDir = view->project(mpc::Vec3(5, 4, 2));
  const auto yDir = view->project(mpc::Vec3(4, 5, 2));
  QVERIFY(o2 && xDir && yDir);
  QVERIFY(xDir->y() < o2->y() - 5 && std::abs(xDir->x() - o2->x()) < 1);
  QVERIFY(yDir->x() > o2->x() + 5 && std::abs(yDir->y() - o2->y()) < 1);
  // The mapping round-trips and keeps handedness.
  const mpc::Vec3 p(1.5, -2.0, 3.25);
  QVERIFY((fromDisplay(toDisplay(p)) - p).norm() < 1e-12);
  const mpc::Mat3 R = mpc::rotationFromEuler(0.2, -0.3, 1.1);
  mpc::Mat3 R2;
  mpc::Vec3 xi;
  displayToBodyPose(bodyPoseToDisplay(R, p), &R2, &xi);
  QVERIFY((R2 - R).norm() < 1e-12 && (xi - p).norm() < 1e-12);
  QVERIFY(bodyPoseToDisplay(R, p).getRotate().length() > 0.99);
}

void MainWindowTest::screenshotsOfEveryTool() {
  auto w = test::openWindow(test::paperScenario());
  const struct {
    const char* action;
    const char* shot;
  } tools[] = {{"toolSelect", "window_select"},
               {"toolPath", "window_edit_path"},
               {"toolSphere", "window_place_sphere"},
               {"toolCylinder", "window_place_cylinder"}};
  int index = 0;
  for (const auto& t : tools) {
    QAction* a = w->action(QLatin1String(t.action));
    QVERIFY(a);
    a->trigger();
    QCOMPARE(static_cast<int>(w->sceneView()->tool()), index++);
    if (index == 2) w->document()->selectWaypoint(1);
    if (index == 1) w->document()->selectObstacle(0);
    test::settle(*w);
    const QImage shot = w->grab().toImage();
    QVERIFY(!shot.isNull());
    test::saveShot(shot, QLatin1String(t.shot));
  }
  w->action("viewTop")->trigger();
  test::settle(*w);
  test::saveShot(w->grab().toImage(), "window_top_view");
  w->action("viewSide")->trigger();
  test::settle(*w);
  test::saveShot(w->grab().toImage(), "window_side_view");
}

MPC_UI_TEST_MAIN(MainWindowTest)
// At its true 0.8 m the vehicle was a few pixels in a large scene and hid under the start
// handle at t = 0: it is drawn at least five handle radii (35 px) across.
void MainWindowTest::theVehicleStaysVisibleWhenTheViewIsZoomedOut() {
  mpc::Scenario s = test::paperScenario();
  s.obstacles.push_back(mpc::Obstacle::sphere(mpc::Vec3(300, 300, 2), 1.0));  // fit all: ~300 m across
  auto w = test::openWindow(s);
  SceneView* view = w->sceneView();
  view->viewTop();
  test::settle(*w, 300);
  const osg::BoundingSphere bound = view->content().vehicleNode()->getBound();
  const mpc::Vec3 at = s.reference.waypoints.front();
  const auto centre = view->project(at);
  const auto side = view->project(at + mpc::Vec3(0, bound.radius(), 0));  // east: across the Top view
  QVERIFY(centre && side);
  const double acrossPx = 2 * std::hypot(side->x() - centre->x(), side->y() - centre->y());
  QVERIFY2(acrossPx >= 34.0, qPrintable(QStringLiteral("vehicle %1 px across").arg(acrossPx)));
  QVERIFY2(acrossPx < 120.0, qPrintable(QStringLiteral("vehicle %1 px across").arg(acrossPx)));
}

#include "test_main_window.moc"

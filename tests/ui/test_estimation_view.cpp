// The estimator in the planner (docs/operator-estimation.md): the estimate's ghost and 95 %
// ellipsoid, the obstacles' margin shells, the Estimator group of the side panel and the plots of
// the estimation error and the disturbance estimate; and one tool drawn active at a time.
#include <Eigen/Eigenvalues>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QGroupBox>
#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QPushButton>
#include <QSlider>
#include <QToolBar>
#include <QToolButton>
#include <QValueAxis>

#include "core/plant/environment.hpp"
#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/setting_field.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/estimate_layer.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/timeline_bar.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {

// The paper's scenario with a GNSS autopilot's sensors and a 1 % collision risk: an estimate
// visibly off the truth, a covariance and a chance margin.
mpc::Scenario gnssScenario() {
  mpc::Scenario s = test::paperScenario();
  mpc::applySensorPreset(s.sensors, mpc::SensorPreset::Gnss);
  s.sensors.preset = mpc::SensorPreset::Gnss;
  s.positionMpc.collisionRisk = 0.01;
  s.duration = 6.0;
  return s;
}

// The paper-frame linear part of a scene-graph matrix (bodyPoseToDisplay's inverse).
mpc::Mat3 linearPart(const osg::Matrixd& m) {
  mpc::Mat3 display;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) display(r, c) = m(c, r);
  const mpc::Mat3 flip = mpc::Vec3(1, -1, -1).asDiagonal();
  return flip * display;
}

mpc::Vec3 translation(const osg::Matrixd& m) { return fromDisplay(m.getTrans()); }

}  // namespace

class EstimationViewTest : public QObject {
  Q_OBJECT

 private slots:
  void ellipsoidAxesSpanTheChiSquareQuantile();
  void ghostEllipsoidAndShellsFollowTheRunAndTheReplay();
  void idealSensorsDrawNoGhost();
  void estimatorGroupAppliesLiveOrRestarts();
  void plotsShowTheEstimationErrorAndTheDisturbance();
  void onlyTheCheckedToolLooksActive();

 private:
  void fly(MainWindow& w, size_t samples);
};

void EstimationViewTest::fly(MainWindow& w, size_t samples) {
  w.worker()->setSpeed(SimSpeed::AsFastAsPossible);
  w.worker()->start();
  QTRY_VERIFY_WITH_TIMEOUT(w.feed()->records().size() >= samples, 30000);
  w.worker()->pause();
  w.worker()->waitUntilIdle(5000);
  QTRY_COMPARE_WITH_TIMEOUT(w.feed()->records().size(), w.worker()->allRecords().size(), 5000);
  test::settle(w, 50);
}

void EstimationViewTest::ellipsoidAxesSpanTheChiSquareQuantile() {
  // A covariance with distinct, rotated axes: A Aᵀ = χ²₃(95 %) Σ, each column an eigenvector.
  const mpc::Mat3 R = Eigen::AngleAxisd(0.7, mpc::Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const mpc::Mat3 sigma = R * mpc::Vec3(0.25, 0.04, 0.01).asDiagonal() * R.transpose();
  const mpc::Mat3 A = EstimateLayer::ellipsoidAxes(sigma);
  QVERIFY((A * A.transpose() - 7.815 * sigma).norm() < 1e-12);
  // The longest semi-axis: sqrt(7.815) * 0.5 m along R's first column.
  Eigen::Index longest = 0;
  A.colwise().norm().maxCoeff(&longest);
  QVERIFY(std::abs(A.col(longest).norm() - std::sqrt(7.815) * 0.5) < 1e-12);
  QVERIFY(std::abs(std::abs(A.col(longest).normalized().dot(R.col(0))) - 1.0) < 1e-12);
  // A semi-definite covariance (no vertical uncertainty) is a flat disc, not NaN.
  const mpc::Mat3 flat = EstimateLayer::ellipsoidAxes(mpc::Vec3(0.01, 0.01, 0.0).asDiagonal());
  QVERIFY(flat.allFinite());
  QVERIFY(std::abs(flat.colwise().norm().minCoeff()) < 1e-12);
}

void EstimationViewTest::ghostEllipsoidAndShellsFollowTheRunAndTheReplay() {
  auto w = test::openWindow(gnssScenario());
  const EstimateLayer& layer = w->sceneView()->content().estimate();
  QCOMPARE(layer.ghost()->getNodeMask(), 0u);  // nothing flown: no estimate
  fly(*w, 40);
  const mpc::SampleRecord live = w->feed()->snapshot().last;
  QVERIFY((live.estimated.position - live.state.position).norm() > 1e-3);  // GNSS: the estimate is off
  QVERIFY(live.margin > 0.0);
  // The ghost sits at the estimate, in the estimate's attitude, not at the truth.
  QVERIFY(layer.ghost()->getNodeMask() != 0u);
  QVERIFY((translation(layer.ghost()->getMatrix()) - live.estimated.position).norm() < 1e-9);
  QVERIFY((linearPart(layer.ghost()->getMatrix()) - live.estimated.attitude).norm() < 1e-9);
  // The ellipsoid is the unit sphere mapped by the 95 % axes of the position covariance.
  QVERIFY(layer.ellipsoid()->getNodeMask() != 0u);
  const mpc::Mat3 A = linearPart(layer.ellipsoid()->getMatrix());
  const mpc::Mat3 sigma = live.estimateCovariance.topLeftCorner<3, 3>();
  QVERIFY((A * A.transpose() - 7.815 * sigma).norm() < 1e-9 * std::max(1.0, sigma.norm()));
  QVERIFY((translation(layer.ellipsoid()->getMatrix()) - live.estimated.position).norm() < 1e-9);
  // A shell per obstacle: the sphere's radius grown by the safety and the chance margin.
  const mpc::Scenario& sc = w->document()->scenario();
  QCOMPARE(layer.shellCount(), sc.obstacles.size());
  const double margin = sc.positionMpc.safetyMargin + live.margin;
  QCOMPARE(layer.margin(), margin);
  const auto* sphereShell = static_cast<const osg::MatrixTransform*>(layer.shells()->getChild(0));
  const mpc::Mat3 S = linearPart(sphereShell->getMatrix());
  QVERIFY((S - (sc.obstacles[0].radius + margin) * mpc::Mat3::Identity()).norm() < 1e-9);
  test::saveShot(w->sceneView()->renderImage(), "estimate-ghost");

  // Replay: an earlier sample's estimate and margin.
  const std::vector<mpc::SampleRecord> records = w->worker()->allRecords();
  const int k = 10;
  w->timeline()->slider()->setValue(k);
  QVERIFY(w->timeline()->replaying());
  QVERIFY((translation(layer.ghost()->getMatrix()) - records[k].estimated.position).norm() < 1e-9);
  QCOMPARE(layer.margin(), sc.positionMpc.safetyMargin + records[k].margin);
  QVERIFY(records[k].margin != live.margin);
}

void EstimationViewTest::idealSensorsDrawNoGhost() {
  // The paper's own world: the estimate is the truth, its covariance zero, no chance margin: no
  // ghost, no ellipsoid, no shells (the safety margin alone draws none).
  auto w = test::openWindow(test::paperScenario());
  fly(*w, 10);
  const EstimateLayer& layer = w->sceneView()->content().estimate();
  QCOMPARE(layer.ghost()->getNodeMask(), 0u);
  QCOMPARE(layer.ellipsoid()->getNodeMask(), 0u);
  QCOMPARE(w->feed()->snapshot().last.margin, 0.0);
  QCOMPARE(layer.margin(), 0.0);
  QCOMPARE(layer.shells()->getNodeMask(), 0u);
}

void EstimationViewTest::estimatorGroupAppliesLiveOrRestarts() {
  auto w = test::openWindow(test::paperScenario());
  SidePanel* panel = w->sidePanel();
  auto* group = panel->findChild<QGroupBox*>(QStringLiteral("group.estimator"));
  QVERIFY(group);
  QCOMPARE(group->title(), QStringLiteral("Estimator"));
  // Every estimator and sensor setting of the table is a field of the group (Advanced included).
  for (const mpc::Setting& s : mpc::settings()) {
    if (s.group != mpc::SettingGroup::Estimator) continue;
    const SettingField* f = panel->field(QString::fromStdString(s.path));
    QVERIFY2(f && group->isAncestorOf(f->widget()), s.path.c_str());
    QCOMPARE(f->setting().advanced, s.advanced);
  }
  for (const char* shown : {"estimator.kind", "sensors.preset", "estimator.disturbance", "position_mpc.collision_risk"})
    QVERIFY2(!panel->field(QLatin1String(shown))->setting().advanced, shown);
  QCOMPARE(panel->findChild<QCheckBox*>(QStringLiteral("position_mpc.collision_risk.infinite"))->text(),
           QStringLiteral("off"));

  fly(*w, 20);
  const double t = w->worker()->snapshot().time;
  // Live: a sensor's noise changes the running flight, which goes on from where it was.
  panel->row(QStringLiteral("sensors.position_sigma"))->spinBox()->setValue(0.1);
  QCOMPARE(w->document()->scenario().sensors.positionSigma, 0.1);
  QTRY_COMPARE_WITH_TIMEOUT(w->worker()->snapshot().scenario.sensors.positionSigma, 0.1, 5000);
  QVERIFY(w->worker()->snapshot().time >= t);
  // Restart: the preset waits under Apply and restart, then the run starts again at t = 0.
  QComboBox* preset = panel->choiceBox(QStringLiteral("sensors.preset"));
  preset->setCurrentIndex(preset->findText(QStringLiteral("gnss")));
  QCOMPARE(w->document()->scenario().sensors.preset, mpc::SensorPreset::Custom);
  QVERIFY(panel->pendingNote()->text().contains(QStringLiteral("Sensor preset")));
  panel->findChild<QPushButton*>(QStringLiteral("applyRestart"))->click();
  QCOMPARE(w->document()->scenario().sensors.preset, mpc::SensorPreset::Gnss);
  QCOMPARE(w->document()->scenario().sensors.positionSigma, 0.5);
  QTRY_COMPARE_WITH_TIMEOUT(w->worker()->snapshot().scenario.sensors.positionSigma, 0.5, 5000);
  QTRY_VERIFY_WITH_TIMEOUT(w->worker()->snapshot().time < t, 5000);
  // The panel shows the figures the preset set.
  QCOMPARE(panel->row(QStringLiteral("sensors.position_sigma"))->value(), 0.5);
}

void EstimationViewTest::plotsShowTheEstimationErrorAndTheDisturbance() {
  PlotsPanel plots;
  std::vector<mpc::SampleRecord> records(3);
  for (int i = 0; i < 3; ++i) {
    mpc::SampleRecord& r = records[static_cast<size_t>(i)];
    r.t = 0.1 * i;
    r.state.position = mpc::Vec3(1, 2, 3);
    r.estimated.position = r.state.position + mpc::Vec3(0.3, 0.4 * i, 0.0);
    r.disturbanceEstimate = mpc::Vec3(0.1 * i, -0.2, 0.05);
  }
  plots.appendRecords(records);
  QVERIFY(plots.chartView(QStringLiteral("estimate")));
  QVERIFY(plots.chartView(QStringLiteral("disturbance")));
  const QLineSeries* error = plots.series(QStringLiteral("est_error"));
  QCOMPARE(error->count(), 3);
  QCOMPARE(error->at(0).y(), 0.3);
  QCOMPARE(error->at(1).y(), 0.5);  // |(0.3, 0.4, 0)|
  QCOMPARE(plots.series(QStringLiteral("dx_est"))->at(2).y(), 0.2);
  QCOMPARE(plots.series(QStringLiteral("dy_est"))->at(1).y(), -0.2);
  QCOMPARE(plots.series(QStringLiteral("dz_est"))->at(0).y(), 0.05);

  // Centimetres (RTK) fill their chart: the empty chart's placeholder range gives way to the data.
  PlotsPanel rtk;
  std::vector<mpc::SampleRecord> small(records);
  for (size_t i = 0; i < small.size(); ++i)
    small[i].estimated.position = small[i].state.position + mpc::Vec3(0.01 + 0.005 * static_cast<double>(i), 0, 0);
  rtk.appendRecords(small);
  auto* y = qobject_cast<QValueAxis*>(rtk.chartView(QStringLiteral("estimate"))->chart()->axes(Qt::Vertical).first());
  QVERIFY(y);
  QVERIFY2(y->max() <= 0.05 && y->min() >= -0.01, qPrintable(QStringLiteral("%1 .. %2").arg(y->min()).arg(y->max())));
}

void EstimationViewTest::onlyTheCheckedToolLooksActive() {
  // Issue #25, 8: "Place sphere" kept a raised frame while Select / move was checked. Its button,
  // once the pointer has left it, must look as it did before it was ever clicked.
  auto w = test::openWindow(test::paperScenario());
  auto* bar = w->findChild<QToolBar*>(QStringLiteral("toolsBar"));
  auto* sphere = qobject_cast<QToolButton*>(bar->widgetForAction(w->action(QStringLiteral("toolSphere"))));
  auto* select = qobject_cast<QToolButton*>(bar->widgetForAction(w->action(QStringLiteral("toolSelect"))));
  QVERIFY(sphere && select);
  QTest::mouseMove(w->sceneView(), QPoint(50, 50));
  test::settle(*w, 50);
  const QImage pristine = sphere->grab().toImage();
  QTest::mouseMove(sphere);
  QTest::mouseClick(sphere, Qt::LeftButton);
  QCOMPARE(w->sceneView()->tool(), SceneView::Tool::PlaceSphere);
  QTest::mouseMove(select);
  QTest::mouseClick(select, Qt::LeftButton);
  QCOMPARE(w->sceneView()->tool(), SceneView::Tool::SelectMove);
  QTest::mouseMove(w->sceneView(), QPoint(60, 60));  // hovering the view
  test::settle(*w, 50);
  QVERIFY(select->isChecked());
  QVERIFY(!sphere->isChecked());
  QVERIFY(!sphere->isDown());
  QVERIFY(!sphere->underMouse());
  QVERIFY(!sphere->hasFocus());
  QCOMPARE(sphere->grab().toImage(), pristine);
  test::saveShot(bar->grab().toImage(), "tools-one-active");
}

MPC_UI_TEST_MAIN(EstimationViewTest)
#include "test_estimation_view.moc"

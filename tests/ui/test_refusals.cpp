// The GUI refuses impossible edits with a message naming the field, and the refused value never
// reaches the scenario, its undo history or the simulation: numbers typed outside a field's range
// (a negative radius, alpha >= 1, a weight past its maximum...), and edits that each field allows
// but the file format does not (every entry of an obstacle's P at zero).
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QUndoStack>

#include "core/io/scenario_io.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class RefusalsTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup();
  void typedValueInRangeIsApplied();
  void typedValuesOutOfRangeAreRefused_data();
  void typedValuesOutOfRangeAreRefused();
  void structureAndToolbarFieldsRefuseToo();
  void editsTheFileFormatForbidsAreRefused();

 private:
  // Types `text` into `box` as an operator would (select all, type, Enter).
  static void type(QDoubleSpinBox* box, const QString& text);
  std::unique_ptr<MainWindow> window_;
};

void RefusalsTest::init() {
  window_ = test::openWindow(test::paperScenario());
  window_->document()->selectObstacle(0);  // the sphere: r = 0.5, P = (1, 1, 1)
}

void RefusalsTest::cleanup() { window_.reset(); }

void RefusalsTest::type(QDoubleSpinBox* box, const QString& text) {
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Return);
  QTest::qWait(20);  // the refusal is reported from the event loop
}

void RefusalsTest::typedValueInRangeIsApplied() {
  // The control for the refusals below: typing reaches the scenario when the value is valid.
  QSignalSpy messages(window_->sidePanel(), &SidePanel::message);
  type(window_->sidePanel()->row("obstacles[i].radius")->spinBox(), QStringLiteral("0.8"));
  QCOMPARE(window_->document()->scenario().obstacles[0].radius, 0.8);
  type(window_->sidePanel()->row("position_mpc.alpha")->spinBox(), QStringLiteral("0.3"));
  QCOMPARE(window_->document()->scenario().positionMpc.alpha, 0.3);
  QCOMPARE(messages.count(), 0);
}

void RefusalsTest::typedValuesOutOfRangeAreRefused_data() {
  QTest::addColumn<QString>("row");
  QTest::addColumn<QString>("typed");
  QTest::addColumn<QString>("field");
  QTest::newRow("negative radius") << "obstacles[i].radius" << "-0.7" << "Radius";
  QTest::newRow("alpha1 = 1") << "position_mpc.alpha" << "1" << QString::fromUtf8("\xCE\xB1\xE2\x82\x81");  // α₁
  QTest::newRow("alpha2 > 1") << "attitude_mpc.alpha" << "1.5" << QString::fromUtf8("\xCE\xB1\xE2\x82\x82");  // α₂
  // Q >= 0 is the file's rule (Q = 500 is legal and accepted since the panel uses it).
  QTest::newRow("negative weight") << "position_mpc.Q[0]" << "-1" << QString::fromUtf8("Q\xE2\x82\x81 \xCE\xB5x");
  QTest::newRow("negative penalty gain") << "obstacles[i].penalty.K" << "-3" << QString::fromUtf8("K\xE1\xB5\xA2");  // Kᵢ
  QTest::newRow("zero speed") << "reference.speed" << "0" << "Speed";
  QTest::newRow("centre off the map") << "obstacles[i].center[0]" << "2000000" << "Centre x";
  QTest::newRow("negative detection range") << "detection_range" << "-2" << "Detection range";
}

void RefusalsTest::typedValuesOutOfRangeAreRefused() {
  QFETCH(QString, row);
  QFETCH(QString, typed);
  QFETCH(QString, field);
  ScenarioDocument* doc = window_->document();
  if (row == "detection_range") {
    // The field is enabled only for a finite range.
    window_->sidePanel()->findChild<QCheckBox*>("detection_range.infinite")->setChecked(false);
    QVERIFY(window_->sidePanel()->row(row)->isEnabled());
  }
  const std::string before = mpc::scenarioToJson(doc->scenario());
  const int history = doc->undoStack()->count();
  QDoubleSpinBox* box = window_->sidePanel()->row(row)->spinBox();
  const double shown = box->value();
  QSignalSpy messages(window_->sidePanel(), &SidePanel::message);

  type(box, typed);

  QTRY_COMPARE(messages.count(), 1);
  const QString message = messages.front().front().toString();
  QVERIFY2(message.startsWith(field + ": must be between"), qPrintable(message));
  QVERIFY2(message.contains("(got " + typed + ")"), qPrintable(message));
  QVERIFY2(window_->statusBar()->currentMessage() == message, qPrintable(window_->statusBar()->currentMessage()));
  QCOMPARE(mpc::scenarioToJson(doc->scenario()), before);
  QCOMPARE(doc->undoStack()->count(), history);
  QCOMPARE(box->value(), shown);
  QVERIFY(window_->worker()->waitUntilIdle(5000));
  QCOMPARE(mpc::scenarioToJson(window_->worker()->snapshot().scenario), before);
  if (row == "obstacle_radius") test::saveShot(window_->grab().toImage(), "refused-negative-radius");
}

void RefusalsTest::structureAndToolbarFieldsRefuseToo() {
  ScenarioDocument* doc = window_->document();
  QSignalSpy panelMessages(window_->sidePanel(), &SidePanel::message);
  QDoubleSpinBox* sampleTime = window_->sidePanel()->row("sample_time")->spinBox();
  QVERIFY(sampleTime);
  type(sampleTime, QStringLiteral("0"));
  QTRY_COMPARE(panelMessages.count(), 1);
  QVERIFY2(panelMessages.front().front().toString().startsWith("Sample time Ts: must be between"),
           qPrintable(panelMessages.front().front().toString()));
  QCOMPARE(sampleTime->value(), doc->scenario().sampleTime);
  QVERIFY(!window_->sidePanel()->applyStructureButton()->isEnabled());  // nothing pending to apply

  // Each field in range, the combination not: an attitude horizon shorter than the sample time.
  QDoubleSpinBox* attitudeHorizon = window_->sidePanel()->row("attitude_mpc.horizon")->spinBox();
  QVERIFY(attitudeHorizon);
  const std::string before = mpc::scenarioToJson(doc->scenario());
  type(sampleTime, QStringLiteral("0.5"));
  type(attitudeHorizon, QStringLiteral("0.2"));
  QVERIFY(window_->sidePanel()->applyStructureButton()->isEnabled());
  window_->sidePanel()->applyStructureButton()->click();
  QVERIFY2(window_->statusBar()->currentMessage().contains("attitude_mpc.horizon: must be >= sample_time"),
           qPrintable(window_->statusBar()->currentMessage()));
  QCOMPARE(mpc::scenarioToJson(doc->scenario()), before);
  QCOMPARE(sampleTime->value(), doc->scenario().sampleTime);  // the fields show what is in force

  auto* radius = window_->findChild<QDoubleSpinBox*>("placementRadius");
  QVERIFY(radius);
  const double placement = window_->sceneView()->placementRadius();
  type(radius, QStringLiteral("-1"));
  QTRY_VERIFY(window_->statusBar()->currentMessage().startsWith("Placement radius: must be between"));
  QVERIFY2(window_->statusBar()->currentMessage().contains("(got -1)"), qPrintable(window_->statusBar()->currentMessage()));
  QCOMPARE(window_->sceneView()->placementRadius(), placement);
}

void RefusalsTest::editsTheFileFormatForbidsAreRefused() {
  ScenarioDocument* doc = window_->document();
  QSignalSpy refused(doc, &ScenarioDocument::editRefused);
  // Each field allows 0, but with P = 0 the constraint can never hold: the last one is refused.
  type(window_->sidePanel()->row("obstacles[i].constraint.P[0]")->spinBox(), QStringLiteral("0"));
  type(window_->sidePanel()->row("obstacles[i].constraint.P[1]")->spinBox(), QStringLiteral("0"));
  QCOMPARE(refused.count(), 0);
  const std::string before = mpc::scenarioToJson(doc->scenario());
  const int history = doc->undoStack()->count();
  type(window_->sidePanel()->row("obstacles[i].constraint.P[2]")->spinBox(), QStringLiteral("0"));
  QCOMPARE(refused.count(), 1);
  const QString message = refused.front().front().toString();
  QVERIFY2(message.contains("obstacles[0].constraint.P: needs an entry > 0"), qPrintable(message));
  // The bar shows it elided to its share when it is long; the whole text is the bar's tooltip.
  QCOMPARE(window_->statusBar()->toolTip(), message);
  QVERIFY(message.startsWith(window_->statusBar()->currentMessage().chopped(1)));
  QCOMPARE(mpc::scenarioToJson(doc->scenario()), before);
  QCOMPARE(doc->undoStack()->count(), history);
  QCOMPARE(window_->sidePanel()->row("obstacles[i].constraint.P[2]")->value(), 1.0);  // the field shows the kept value

  // The same backstop holds for every caller of the document, not only the panel's fields.
  mpc::Obstacle o = doc->scenario().obstacles[0];
  o.radius = -1.0;
  doc->setObstacle(0, o);
  QVERIFY2(refused.back().front().toString().contains("obstacles[0].radius: must be in [0.05, 1e+05]"),
           qPrintable(refused.back().front().toString()));
  QVERIFY(!doc->setSettings({{"position_mpc.alpha", 1.0}}, QStringLiteral("alpha1")));
  QVERIFY2(refused.back().front().toString().contains("position_mpc.alpha"), qPrintable(refused.back().front().toString()));
  QVERIFY(!doc->setSettings({{"reference.speed", -0.5}}, QStringLiteral("speed")));
  QVERIFY2(refused.back().front().toString().contains("reference.speed"), qPrintable(refused.back().front().toString()));
  QCOMPARE(refused.count(), 4);
  QCOMPARE(mpc::scenarioToJson(doc->scenario()), before);
  QCOMPARE(doc->undoStack()->count(), history);
  QVERIFY(window_->worker()->waitUntilIdle(5000));
  QCOMPARE(mpc::scenarioToJson(window_->worker()->snapshot().scenario), before);
}

MPC_UI_TEST_MAIN(RefusalsTest)
#include "test_refusals.moc"

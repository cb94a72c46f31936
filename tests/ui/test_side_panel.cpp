// The side panel is built from the settings description: every setting of the file is a row,
// any legal value (Q = 0, the edges of each legal range, "auto", infinity) is shown as it is and
// saved back unchanged, the wheel scrolls the panel instead of changing what is under the pointer,
// and "Apply and restart" stays put and leaves the restarted run playing.
#include <cmath>
#include <limits>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSignalSpy>
#include <QSlider>
#include <QStyle>
#include <QMouseEvent>
#include <QToolButton>
#include <QUndoStack>
#include <QWheelEvent>
#include <QtTest/qtestspontaneevent.h>

#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/gust_editor.hpp"
#include "ui/panels/param_row.hpp"
#include "ui/panels/setting_field.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class SidePanelTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup();
  void everySettingOfTheFileHasARow();
  void advancedPartsStartCollapsed();
  void zeroWeightsShowZeroAndSaveBack();
  void legalEdgesShowAndSaveBack();
  void autoDurationAndInfinity();
  void liveAndRestartSettings();
  void wheelScrollsThePanelNotTheFields();
  void applyAndRestartStaysPutAndPlays();
  void gustsAreEditedOneUndoStepAtATime();
  void slidersHaveAFeelForTheValue();

 private:
  // Wheel notches (positive: away from the operator, the panel scrolls up) at `w`'s centre, as
  // QApplication delivers a mouse's: spontaneous, to the widget under the pointer, then to its
  // parents while none accepts it (QApplication::sendEvent would deliver to the target only).
  static void wheel(QWidget* w, int notches);
  std::unique_ptr<ScenarioDocument> doc_;
  std::unique_ptr<SidePanel> panel_;
};

void SidePanelTest::init() {
  doc_ = std::make_unique<ScenarioDocument>();
  doc_->replace(test::paperScenario(), QString());
  panel_ = std::make_unique<SidePanel>(doc_.get());
  panel_->resize(420, 520);  // shorter than its content: it scrolls
  panel_->show();
  QVERIFY(QTest::qWaitForWindowExposed(panel_.get()));
}

void SidePanelTest::cleanup() {
  panel_.reset();
  doc_.reset();
}

void SidePanelTest::wheel(QWidget* w, int notches) {
  const QPoint local = w->rect().center();
  QWidget* target = w->childAt(local);
  if (target == nullptr) target = w;
  const QPointF at = target->mapFrom(w, QPointF(local));
  const QPointF global = w->mapToGlobal(QPointF(local));
  for (int k = 0; k < std::abs(notches); ++k) {
    QWheelEvent e(at, global, QPoint(), QPoint(0, notches > 0 ? 120 : -120), Qt::NoButton, Qt::NoModifier,
                  Qt::NoScrollPhase, false);
    QSpontaneKeyEvent::setSpontaneous(&e);
    qApp->notify(target, &e);
  }
  QApplication::processEvents();
}

void SidePanelTest::everySettingOfTheFileHasARow() {
  int rows = 0;
  for (const mpc::Setting& s : mpc::settings()) {
    const QString path = QString::fromStdString(s.path);
    SettingField* f = panel_->field(path);
    if (s.list == mpc::SettingList::Waypoints || s.list == mpc::SettingList::Gusts) {
      QVERIFY2(f == nullptr, qPrintable(path));  // list items: not rows of a settings panel
      continue;
    }
    QVERIFY2(f != nullptr, qPrintable(path + " has no row"));
    QWidget* w = s.kind == mpc::SettingKind::Choice ? static_cast<QWidget*>(f->combo()) : f->row();
    QVERIFY2(w != nullptr, qPrintable(path + ": wrong kind of widget"));
    QCOMPARE(w->objectName(), path);  // the naming rule: objectName = path
    QCOMPARE(panel_->findChild<QWidget*>(path), w);
    if (s.kind == mpc::SettingKind::Choice) QCOMPARE(f->combo()->count(), static_cast<int>(s.choices.size()));
    QCOMPARE(f->infinite() != nullptr, s.legal.infinityAllowed || s.optional);  // "∞" or an optional end's "none"
    ++rows;
  }
  QVERIFY(rows >= 90);  // the description holds about a hundred
}

void SidePanelTest::advancedPartsStartCollapsed() {
  for (const mpc::Setting& s : mpc::settings()) {
    if (s.list != mpc::SettingList::None) continue;
    QWidget* w = panel_->field(QString::fromStdString(s.path))->widget();
    QCOMPARE(w->isVisible(), !s.advanced);
  }
  auto* toggle = panel_->findChild<QToolButton*>("advanced.position_mpc");
  QVERIFY(toggle);
  toggle->click();
  QVERIFY(panel_->row("position_mpc.u_min[0]")->isVisible());
  QVERIFY(panel_->choiceBox("position_mpc.contraction_state")->isVisible());
  QVERIFY(!panel_->row("attitude_mpc.gamma_min[0]")->isVisible());  // another group's stays closed
  test::saveShot(panel_->grab().toImage(), "side-panel-position-advanced");
}

void SidePanelTest::zeroWeightsShowZeroAndSaveBack() {
  mpc::Scenario s = test::paperScenario();
  s.positionMpc.Q.setZero();
  s.attitudeMpc.Q.setZero();
  QVERIFY(mpc::validateScenario(s).empty());
  const mpc::ScenarioLoadResult loaded = mpc::parseScenarioJson(mpc::scenarioToJson(s));
  QVERIFY2(loaded.ok, loaded.error.c_str());
  doc_->replace(loaded.scenario, QString());
  for (int k = 0; k < 6; ++k) {
    ParamRow* r = panel_->row(QStringLiteral("position_mpc.Q[%1]").arg(k));
    QCOMPARE(r->value(), 0.0);  // not the slider's 0.01
    QCOMPARE(r->spinBox()->text(), QStringLiteral("0.00"));
  }
  QCOMPARE(panel_->row("attitude_mpc.Q[2]")->value(), 0.0);
  QVERIFY(!doc_->isModified());
  QCOMPARE(doc_->undoStack()->count(), 0);
  QCOMPARE(mpc::scenarioToJson(doc_->scenario()), mpc::scenarioToJson(s));
}

void SidePanelTest::legalEdgesShowAndSaveBack() {
  // Each setting at each end of what its field can show: the end of the legal range itself when it
  // is closed, the last value at the row's decimals inside it when it is open (alpha < 1 at two
  // decimals: 0.99), the field's limit when the side is unbounded.
  int shown = 0;
  for (const mpc::Setting& s : mpc::settings()) {
    if (s.list != mpc::SettingList::None || s.kind != mpc::SettingKind::Number) continue;
    ParamRow* r = panel_->row(QString::fromStdString(s.path));
    const double step = std::pow(10.0, -s.decimals);
    for (const bool low : {true, false}) {
      const double field = (low ? r->spinBox()->minimum() : r->spinBox()->maximum());
      const double legalEnd = (low ? s.legal.lowestLegal() : s.legal.highestLegal()) * s.displayFactor;
      if (std::isfinite(legalEnd) && std::abs(legalEnd) < SettingField::kUnboundedField) {
        if (!(s.path == "duration" && low))  // duration's lowest is 0: kAutoDuration, "auto"
          QVERIFY2(std::abs(field - legalEnd) < step + 1e-9,
                   qPrintable(QStringLiteral("%1: field ends at %2, the legal range at %3")
                                  .arg(QString::fromStdString(s.path)).arg(field).arg(legalEnd)));
      } else {
        QCOMPARE(std::abs(field), SettingField::kUnboundedField);
      }
      mpc::Scenario edge = test::paperScenario();
      const double stored = field / s.displayFactor;
      s.set(edge, 0, stored);
      QVERIFY2(s.path == "duration" || s.legal.contains(stored), qPrintable(QString::fromStdString(s.path)));
      // Rules that tie settings together (u_min < u_max, horizon >= sample time) refuse some ends
      // with the paper's other values: those are the loader's to refuse, not the panel's to show.
      if (!mpc::validateScenario(edge).empty()) continue;
      const std::string json = mpc::scenarioToJson(edge);
      const mpc::ScenarioLoadResult loaded = mpc::parseScenarioJson(json);
      QVERIFY2(loaded.ok, (s.path + ": " + loaded.error).c_str());
      doc_->replace(loaded.scenario, QString());
      QVERIFY2(std::abs(r->value() - field) <= 1e-9 * std::max(1.0, std::abs(field)),
               qPrintable(QStringLiteral("%1 shows %2, not %3").arg(QString::fromStdString(s.path)).arg(r->value()).arg(field)));
      QVERIFY(!doc_->isModified());
      QCOMPARE(doc_->undoStack()->count(), 0);
      QCOMPARE(mpc::scenarioToJson(doc_->scenario()), json);  // saved back unchanged
      ++shown;
    }
  }
  QVERIFY2(shown >= 120, qPrintable(QString::number(shown)));  // most ends of about 90 numbers
  QCOMPARE(panel_->row("position_mpc.alpha")->spinBox()->maximum(), 0.99);
  QCOMPARE(panel_->row("position_mpc.Q[0]")->spinBox()->minimum(), 0.0);
  QCOMPARE(panel_->row("position_mpc.k1")->spinBox()->minimum(), 0.01);
  QCOMPARE(panel_->row("position_mpc.epsilon")->spinBox()->minimum(), 0.0001);
}

void SidePanelTest::autoDurationAndInfinity() {
  mpc::Scenario s = test::paperScenario();
  s.duration = mpc::kAutoDuration;
  s.vehicle.thrustMax = std::numeric_limits<double>::infinity();
  doc_->replace(s, QString());
  QDoubleSpinBox* duration = panel_->row("duration")->spinBox();
  QCOMPARE(duration->text(), QStringLiteral("auto"));
  // Typed: 12 s, then auto again.
  duration->setFocus();
  duration->selectAll();
  QTest::keyClicks(duration, QStringLiteral("12"));
  QTest::keyClick(duration, Qt::Key_Return);
  QCOMPARE(doc_->scenario().duration, 12.0);
  QCOMPARE(doc_->undoStack()->undoText(), QStringLiteral("Change Duration"));
  duration->selectAll();
  QTest::keyClicks(duration, QStringLiteral("auto"));
  QTest::keyClick(duration, Qt::Key_Return);
  QCOMPARE(doc_->scenario().duration, mpc::kAutoDuration);
  QCOMPARE(duration->text(), QStringLiteral("auto"));
  QCOMPARE(mpc::parseScenarioJson(mpc::scenarioToJson(doc_->scenario())).scenario.duration, mpc::kAutoDuration);

  auto* unlimited = panel_->findChild<QCheckBox*>("vehicle.thrust_max.infinite");
  QVERIFY(unlimited);
  QVERIFY(unlimited->isChecked());
  QVERIFY(!panel_->row("vehicle.thrust_max")->spinBox()->isEnabled());
  auto* range = panel_->findChild<QCheckBox*>("detection_range.infinite");
  QVERIFY(range->isChecked());  // the paper: every obstacle known
  range->setChecked(false);
  QVERIFY(std::isfinite(doc_->scenario().detectionRange));
  QCOMPARE(doc_->scenario().detectionRange, panel_->row("detection_range")->value());
  doc_->undoStack()->undo();
  QVERIFY(range->isChecked());
  QVERIFY(std::isinf(doc_->scenario().detectionRange));
}

void SidePanelTest::liveAndRestartSettings() {
  // Live: one undo step per edit, named after the description's label.
  panel_->row("sensors.position_sigma")->spinBox()->setValue(0.05);
  QCOMPARE(doc_->scenario().sensors.positionSigma, 0.05);
  QCOMPARE(doc_->undoStack()->count(), 1);
  QCOMPARE(doc_->undoStack()->undoText(), QString::fromUtf8("Change Position noise \xCF\x83"));
  QComboBox* lag = panel_->choiceBox("position_mpc.lag_model");
  lag->setCurrentIndex(lag->findText("held"));
  QCOMPARE(doc_->scenario().positionMpc.lagModel, mpc::LagModel::Held);
  QCOMPARE(doc_->undoStack()->count(), 2);
  // Restart: held until applied, then one step for all of them.
  panel_->row("vehicle.mass")->spinBox()->setValue(1.5);
  panel_->row("environment.wind.mean[0]")->spinBox()->setValue(2.0);
  QCOMPARE(doc_->scenario().vehicle.mass, test::paperScenario().vehicle.mass);
  QCOMPARE(panel_->pending().size(), std::size_t{2});
  QVERIFY(panel_->pendingNote()->text().contains("Not applied yet"));
  QVERIFY(panel_->pendingNote()->text().contains("Mass"));
  QVERIFY(panel_->applyStructureButton()->isEnabled());
  QSignalSpy restarted(panel_.get(), &SidePanel::restartApplied);
  panel_->applyStructureButton()->click();
  QCOMPARE(restarted.count(), 1);
  QCOMPARE(doc_->scenario().vehicle.mass, 1.5);
  QCOMPARE(doc_->scenario().environment.wind.mean.x(), 2.0);
  QCOMPARE(doc_->undoStack()->count(), 3);
  QCOMPARE(doc_->undoStack()->undoText(), QStringLiteral("Change Mass, Wind x"));
  QVERIFY(!panel_->applyStructureButton()->isEnabled());
  QVERIFY(!panel_->pendingNote()->text().contains("Not applied yet"));
  doc_->undoStack()->undo();
  QCOMPARE(panel_->row("vehicle.mass")->value(), test::paperScenario().vehicle.mass);
  // A refused value (a legal field, an illegal scenario) leaves the document and the history.
  const int history = doc_->undoStack()->count();
  panel_->row("position_mpc.u_min[0]")->spinBox()->setValue(15.0);  // above u_max x
  QCOMPARE(doc_->undoStack()->count(), history);
  QCOMPARE(panel_->row("position_mpc.u_min[0]")->value(), doc_->scenario().positionMpc.uMin.x());
}

void SidePanelTest::wheelScrollsThePanelNotTheFields() {
  QScrollBar* bar = panel_->scrollArea()->verticalScrollBar();
  QVERIFY(bar->maximum() > 0);
  const std::string before = mpc::scenarioToJson(doc_->scenario());
  // A slider, a field and a combo box, none of them focused: the wheel scrolls the panel.
  ParamRow* alpha = panel_->row("position_mpc.alpha");
  ParamRow* s1 = panel_->row("position_mpc.S[0]");
  QComboBox* avoidance = panel_->avoidanceBox();
  panel_->scrollArea()->ensureWidgetVisible(avoidance);
  const int at = bar->value();
  wheel(avoidance, -2);

  QVERIFY2(bar->value() > at, "the panel did not scroll down");
  for (QWidget* w : {static_cast<QWidget*>(alpha->slider()), static_cast<QWidget*>(s1->spinBox())}) {
    panel_->scrollArea()->ensureWidgetVisible(w);
    QVERIFY(!w->hasFocus());
    const int from = bar->value();
    wheel(w, from > bar->minimum() ? 1 : -1);
    QVERIFY2(bar->value() != from, qPrintable(w->objectName() + ": the panel did not scroll"));
  }
  QCOMPARE(alpha->value(), test::paperScenario().positionMpc.alpha);
  QCOMPARE(s1->value(), test::paperScenario().positionMpc.S(0));
  QCOMPARE(mpc::scenarioToJson(doc_->scenario()), before);
  QCOMPARE(doc_->undoStack()->count(), 0);
  QVERIFY(!doc_->isModified());
  // The control: focused (clicked or tabbed into), the field takes the wheel.
  panel_->scrollArea()->ensureWidgetVisible(s1->spinBox());
  panel_->activateWindow();
  s1->spinBox()->setFocus(Qt::TabFocusReason);
  QTRY_VERIFY(s1->spinBox()->hasFocus());
  wheel(s1->spinBox(), 1);
  QVERIFY(doc_->scenario().positionMpc.S(0) > test::paperScenario().positionMpc.S(0));
  QCOMPARE(doc_->undoStack()->count(), 1);
}

void SidePanelTest::applyAndRestartStaysPutAndPlays() {
  panel_.reset();
  auto window = test::openWindow(test::paperScenario());
  SidePanel* panel = window->sidePanel();
  SimulationWorker* worker = window->worker();
  window->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(worker->snapshot().time > 0.3, 20000);
  QPushButton* apply = panel->applyStructureButton();
  const QPoint where = apply->mapTo(window.get(), QPoint(0, 0));
  QVERIFY(!apply->isEnabled());
  panel->row("sample_time")->spinBox()->setValue(0.05);
  panel->row("position_mpc.horizon")->spinBox()->setValue(2.5);
  QApplication::processEvents();
  QVERIFY(panel->pendingNote()->text().contains("Not applied yet"));
  QCOMPARE(apply->mapTo(window.get(), QPoint(0, 0)), where);  // the note did not push it
  QVERIFY(apply->isEnabled());
  test::saveShot(window->grab().toImage(), "side-panel-pending-restart");
  QTest::mouseClick(apply, Qt::LeftButton);
  QCOMPARE(window->document()->scenario().sampleTime, 0.05);
  QCOMPARE(window->document()->undoStack()->undoText(),
           QString::fromUtf8("Change Sample time Ts, Position horizon Pp\xC2\xB7Ts"));
  // Restarted from t = 0, and playing.
  QVERIFY(worker->waitUntilIdle(5000));
  QTRY_VERIFY_WITH_TIMEOUT(worker->snapshot().scenario.sampleTime == 0.05, 5000);
  QTRY_VERIFY_WITH_TIMEOUT(worker->snapshot().running && worker->snapshot().recordCount > 3, 20000);
  QVERIFY(worker->snapshot().time < 5.0);
  window->action("startPause")->trigger();
}

void SidePanelTest::gustsAreEditedOneUndoStepAtATime() {
  GustEditor* gusts = panel_->gusts();
  QVERIFY(gusts);
  QCOMPARE(panel_->findChild<QGroupBox*>(QStringLiteral("group.environment")), gusts->parentWidget());
  QVERIFY(doc_->scenario().environment.wind.gusts.empty());
  QCOMPARE(gusts->list()->count(), 0);
  QVERIFY(!gusts->removeButton()->isEnabled());
  QSignalSpy restarted(panel_.get(), &SidePanel::restartApplied);

  // Add: one undo step, the scenario has the gust (and writes it to the file), the run restarts.
  gusts->addButton()->click();
  const auto& list = doc_->scenario().environment.wind.gusts;
  QCOMPARE(list.size(), size_t(1));
  QCOMPARE(list[0].start, GustEditor::kNewFirstStart);
  QCOMPARE(list[0].duration, GustEditor::kNewDuration);
  QCOMPARE(list[0].amplitude, mpc::Vec3(0, GustEditor::kNewAmplitudeY, 0));
  QCOMPARE(doc_->undoStack()->count(), 1);
  QCOMPARE(doc_->undoStack()->undoText(), QStringLiteral("Add gust #1"));
  QCOMPARE(restarted.count(), 1);
  const mpc::ScenarioLoadResult parsed = mpc::parseScenarioJson(mpc::scenarioToJson(doc_->scenario()));
  QVERIFY2(parsed.ok, parsed.error.c_str());
  QCOMPARE(parsed.scenario.environment.wind.gusts.size(), size_t(1));
  QCOMPARE(gusts->list()->count(), 1);
  QCOMPARE(gusts->selected(), 0);
  QVERIFY(gusts->removeButton()->isEnabled());

  // A field of the selected gust: one undo step named after the setting and the gust.
  SettingField* duration = gusts->field(QStringLiteral("environment.wind.gusts[i].duration"));
  SettingField* y = gusts->field(QStringLiteral("environment.wind.gusts[i].amplitude[1]"));
  QVERIFY(duration && duration->row() && y && y->row());
  QVERIFY(duration->row()->isVisibleTo(panel_.get()));
  QCOMPARE(y->value(), GustEditor::kNewAmplitudeY);
  duration->row()->spinBox()->setValue(3.0);
  QCOMPARE(list[0].duration, 3.0);
  QCOMPARE(doc_->undoStack()->count(), 2);
  QCOMPARE(doc_->undoStack()->undoText(), QStringLiteral("Change Gust duration of gust #1"));
  QCOMPARE(restarted.count(), 2);
  // A second gust goes after the first.
  gusts->addButton()->click();
  QCOMPARE(list.size(), size_t(2));
  QCOMPARE(list[1].start, list[0].start + list[0].duration + 1.0);
  QCOMPARE(gusts->selected(), 1);
  test::saveShot(gusts->grab().toImage(), QStringLiteral("gust-editor"));

  // Remove the first, then undo back step by step to no gust at all.
  gusts->list()->setCurrentRow(0);
  gusts->removeButton()->click();
  QCOMPARE(list.size(), size_t(1));
  QCOMPARE(list[0].start, GustEditor::kNewFirstStart + 3.0 + 1.0);
  QCOMPARE(doc_->undoStack()->undoText(), QStringLiteral("Remove gust #1"));
  QCOMPARE(gusts->list()->count(), 1);
  doc_->undoStack()->undo();  // the removal
  QCOMPARE(list.size(), size_t(2));
  QCOMPARE(list[0].duration, 3.0);
  QCOMPARE(gusts->list()->count(), 2);
  doc_->undoStack()->undo();  // the second gust
  doc_->undoStack()->undo();  // the duration
  QCOMPARE(list.size(), size_t(1));
  QCOMPARE(list[0].duration, GustEditor::kNewDuration);
  gusts->list()->setCurrentRow(0);
  QCOMPARE(duration->value(), GustEditor::kNewDuration);
  doc_->undoStack()->undo();  // the first gust
  QVERIFY(list.empty());
  QCOMPARE(gusts->list()->count(), 0);
  QVERIFY(!gusts->removeButton()->isEnabled());
  QCOMPARE(doc_->undoStack()->index(), 0);
}

MPC_UI_TEST_MAIN(SidePanelTest)
#include "test_side_panel.moc"

namespace {
// A left-button drag of the slider of `row` by `dx` px from its handle, in small moves as a hand
// makes them, `mods` held throughout.
void dragSlider(ParamRow* row, int dx, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QSlider* s = row->slider();
  const QPointF from(QStyle::sliderPositionFromValue(s->minimum(), s->maximum(), s->value(), s->width()),
                     s->height() / 2.0);
  auto send = [&](QEvent::Type type, const QPointF& at, Qt::MouseButtons buttons) {
    QMouseEvent e(type, at, s->mapToGlobal(at), Qt::LeftButton, buttons, mods);
    QApplication::sendEvent(s, &e);
  };
  send(QEvent::MouseButtonPress, from, Qt::LeftButton);
  for (int k = 1; k <= std::abs(dx); ++k) send(QEvent::MouseMove, from + QPointF(dx > 0 ? k : -k, 0), Qt::LeftButton);
  send(QEvent::MouseButtonRelease, from + QPointF(dx, 0), Qt::NoButton);
}
}  // namespace

// Issue 25: a 25 px drag on Q1 went from 4.00 to 27.04. Every number's slider now has a drag gain
// from the settings table; a weight moves by at most a factor 1.5 over 25 px (Shift: finer), a
// click alone changes nothing, and the drag is one undo step.
void SidePanelTest::slidersHaveAFeelForTheValue() {
  for (const mpc::Setting& s : mpc::settings())
    if (s.kind == mpc::SettingKind::Number)
      QVERIFY2(s.scale == mpc::SettingScale::Log ? s.sliderGain > 1.0 : s.sliderGain > 0.0, s.path.c_str());
  ParamRow* row = panel_->row(QStringLiteral("position_mpc.Q[0]"));
  QVERIFY(row);
  row->window()->activateWindow();
  const double before = doc_->scenario().positionMpc.Q[0];
  QVERIFY(before > 0.0);
  const int steps = doc_->undoStack()->count();

  dragSlider(row, 0);  // a click on the handle
  QCOMPARE(doc_->scenario().positionMpc.Q[0], before);

  dragSlider(row, 25);
  const double up = doc_->scenario().positionMpc.Q[0];
  QVERIFY2(up > before && up <= 1.5 * before, qPrintable(QStringLiteral("%1 -> %2").arg(before).arg(up)));
  QCOMPARE(doc_->undoStack()->count(), steps + 1);  // the release closed one step

  dragSlider(row, -25);
  const double down = doc_->scenario().positionMpc.Q[0];
  QVERIFY(down < up && down >= up / 1.5);
  QCOMPARE(doc_->undoStack()->count(), steps + 2);

  dragSlider(row, 25, Qt::ShiftModifier);  // fine
  const double fine = doc_->scenario().positionMpc.Q[0];
  QVERIFY2(fine > down && fine <= 1.05 * down, qPrintable(QStringLiteral("%1 -> %2").arg(down).arg(fine)));

  // A radius (Log, metres): 24 px moved 0.50 m to 1.43 m.
  doc_->selectObstacle(0);
  auto* radius = panel_->row(QStringLiteral("obstacles[i].radius"));
  QVERIFY(radius && radius->isVisible());
  const double r0 = radius->value();
  dragSlider(radius, 24);
  QVERIFY(radius->value() > r0 && radius->value() <= 1.5 * r0);

  doc_->undoStack()->undo();
  QCOMPARE(radius->value(), r0);
}

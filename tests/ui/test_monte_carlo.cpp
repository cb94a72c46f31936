// Compare > Monte Carlo...: the dialog opens from the menu, flies a study off the GUI thread and
// shows its collision odds and histogram; Cancel stops a long study and reports nothing partial.
#include <QAction>
#include <QCheckBox>
#include <QLabel>
#include <QMenuBar>
#include <QProgressBar>
#include <QPushButton>

#include "core/sim/monte_carlo.hpp"
#include "ui/compare/monte_carlo_dialog.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

namespace {

// The paper's scenario, short, in light turbulence with drag: runs that differ, quickly.
mpc::Scenario turbulentPaper(double duration) {
  mpc::Scenario s = test::paperScenario();
  s.duration = duration;
  s.vehicle.drag = mpc::Vec3(0.3, 0.3, 0.5);
  s.environment.wind.mean = mpc::Vec3(2, 0, 0);
  s.environment.wind.turbulence = mpc::TurbulenceLevel::Light;
  return s;
}

QAction* menuAction(MainWindow& w, const QString& text) {
  for (QAction* menu : w.menuBar()->actions())
    for (QAction* a : menu->menu() ? menu->menu()->actions() : QList<QAction*>{})
      if (a->text().remove(QLatin1Char('&')) == text) return a;
  return nullptr;
}

}  // namespace

class MonteCarloTest : public QObject {
  Q_OBJECT

 private slots:
  void runsFromTheMenuAndShowsTheOdds();
  void cancelStopsTheStudy();
  void envelopeDrawsEveryRunUntilAnEdit();
};

void MonteCarloTest::runsFromTheMenuAndShowsTheOdds() {
  auto window = test::openWindow(turbulentPaper(6.0));
  QAction* open = menuAction(*window, QString::fromUtf8("Monte Carlo\xE2\x80\xA6"));
  QVERIFY(open);
  open->trigger();
  auto* dialog = window->findChild<MonteCarloDialog*>(QStringLiteral("monteCarloDialog"));
  QVERIFY(dialog);
  QVERIFY(dialog->isVisible());
  dialog->setRealisations(6);
  dialog->setSeed(11);
  QSignalSpy finished(dialog, &MonteCarloDialog::studyFinished);
  dialog->findChild<QPushButton*>(QStringLiteral("monteCarloRun"))->click();
  QVERIFY(dialog->running());
  // The GUI thread keeps turning while the study flies: the progress bar is fed by its timer.
  QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);
  QVERIFY(!dialog->running());
  QCOMPARE(dialog->findChild<QProgressBar*>(QStringLiteral("monteCarloProgress"))->value(), 6);
  // The same figures as the core's statistics of the same seeds (what mpc-sim --monte-carlo prints).
  std::vector<mpc::RunRequest> requests;
  for (const mpc::StudyRun& r : mpc::monteCarloRuns({mpc::StudyPoint{{}, window->document()->scenario()}}, 6, 11))
    requests.push_back(r.request);
  std::vector<mpc::RunSummary> summaries;
  for (const mpc::FinishedRun& r : mpc::runBatch(requests, 0, nullptr, false)) summaries.push_back(r.summary);
  const mpc::MonteCarloStats expected = mpc::monteCarloStats(summaries);
  QCOMPARE(dialog->stats().collision.successes, expected.collision.successes);
  QCOMPARE(dialog->stats().clearanceP50, expected.clearanceP50);
  QCOMPARE(dialog->clearances().size(), size_t(6));
  const QString text = dialog->findChild<QLabel*>(QStringLiteral("monteCarloResult"))->text();
  QVERIFY2(text.contains(QStringLiteral("P(collision)")) && text.contains(QStringLiteral("Wilson")), qPrintable(text));
  QVERIFY2(!text.contains(QStringLiteral("draws nothing at random")), qPrintable(text));
  test::saveShot(dialog->grab().toImage(), QStringLiteral("monte-carlo-dialog"));
}

void MonteCarloTest::cancelStopsTheStudy() {
  ScenarioDocument document;
  document.replace(turbulentPaper(30.0), QString());
  MonteCarloDialog dialog(&document);
  dialog.show();
  dialog.setRealisations(2000);  // far more than the test's timeout could fly
  QSignalSpy cancelled(&dialog, &MonteCarloDialog::studyCancelled);
  QSignalSpy finished(&dialog, &MonteCarloDialog::studyFinished);
  dialog.run();
  QTRY_VERIFY_WITH_TIMEOUT(dialog.finishedRuns() >= 1, 60000);
  dialog.findChild<QPushButton*>(QStringLiteral("monteCarloCancel"))->click();
  // Stops between two control periods; the timeout is slack for a loaded machine, not a measure.
  QTRY_VERIFY_WITH_TIMEOUT(cancelled.count() == 1, 10000);
  QVERIFY(!dialog.running());
  QCOMPARE(finished.count(), 0);
  QVERIFY(dialog.finishedRuns() < 2000);
  QVERIFY(dialog.findChild<QLabel*>(QStringLiteral("monteCarloResult"))->text().startsWith(QStringLiteral("Cancelled")));
  // A second study after a cancel runs normally, and destroying the dialog mid-study joins it.
  dialog.run();
  QVERIFY(dialog.running());
}

void MonteCarloTest::envelopeDrawsEveryRunUntilAnEdit() {
  mpc::Scenario scenario = turbulentPaper(mpc::kAutoDuration);  // the whole flight, to the end
  scenario.environment.wind.turbulence = mpc::TurbulenceLevel::Moderate;  // runs that spread visibly
  auto window = test::openWindow(scenario);
  SceneView* view = window->sceneView();
  const EnvelopeLayer& envelope = view->content().envelope();
  QCOMPARE(envelope.lines(), size_t(0));
  MonteCarloDialog* dialog = window->findChild<MonteCarloDialog*>(QStringLiteral("monteCarloDialog"));
  if (!dialog) {
    menuAction(*window, QString::fromUtf8("Monte Carlo\xE2\x80\xA6"))->trigger();
    dialog = window->findChild<MonteCarloDialog*>(QStringLiteral("monteCarloDialog"));
  }
  QVERIFY(dialog);
  auto* showPaths = dialog->findChild<QCheckBox*>(QStringLiteral("monteCarloShowPaths"));
  QVERIFY(showPaths && showPaths->isChecked() && showPaths->isEnabled());
  dialog->setRealisations(6);
  dialog->setSeed(3);
  QSignalSpy finished(dialog, &MonteCarloDialog::studyFinished);
  dialog->run();
  QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 1, 120000);

  // One line per realisation, red as many as the study counted collisions.
  QCOMPARE(envelope.lines(), size_t(6));
  QCOMPARE(static_cast<int>(envelope.collidedLines()), dialog->stats().collision.successes);
  QCOMPARE(dialog->paths().size(), size_t(6));
  // Decimated true positions: fewer points than the run's samples, all from the same start (the
  // initial state is not drawn at random), and not six copies of one flight.
  const size_t samples = static_cast<size_t>(std::lround(mpc::runDuration(scenario) / scenario.sampleTime)) + 1;
  size_t points = 0;
  for (const EnvelopePath& p : dialog->paths()) {
    qInfo("envelope path: %zu of %zu samples kept", p.points.size(), samples);
    QVERIFY(p.points.size() >= 2);
    QVERIFY2(p.points.size() < samples, qPrintable(QString::number(p.points.size())));
    QVERIFY((p.points.front() - dialog->paths()[0].points.front()).norm() < 1e-12);
    points += p.points.size();
  }
  QCOMPARE(envelope.vertices(), points);
  QVERIFY((dialog->paths()[0].points.back() - dialog->paths()[1].points.back()).norm() > 1e-6);
  test::saveShot(view->renderImage(), QStringLiteral("monte-carlo-envelope"));

  // The checkbox hides and shows the envelope without flying again.
  showPaths->setChecked(false);
  QCOMPARE(envelope.lines(), size_t(0));
  showPaths->setChecked(true);
  QCOMPARE(envelope.lines(), size_t(6));

  // An edit clears it: the runs flew the scenario as it was. Undo does not bring it back.
  QVERIFY(window->document()->setSettings({{"environment.wind.mean[0]", 1.0}}, QStringLiteral("Wind x")));
  QCOMPARE(envelope.lines(), size_t(0));
  QVERIFY(dialog->paths().empty());
  showPaths->setChecked(false);
  showPaths->setChecked(true);
  QCOMPARE(envelope.lines(), size_t(0));

  // A new study replaces it (cleared at its start, drawn at its end).
  dialog->setRealisations(2);
  dialog->run();
  QCOMPARE(envelope.lines(), size_t(0));
  QTRY_VERIFY_WITH_TIMEOUT(finished.count() == 2, 120000);
  QCOMPARE(envelope.lines(), size_t(2));
}

MPC_UI_TEST_MAIN(MonteCarloTest)
#include "test_monte_carlo.moc"

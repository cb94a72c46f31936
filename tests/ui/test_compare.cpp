// Run comparison: the paper's figures in one click, every mode of a scenario, keeping the current
// run; the table's figures are the runs' summaries, and each kept run is drawn in 3D and in the
// plots from its own records; runs of a scenario since replaced are not compared with the new one.
#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QLineSeries>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <osg/Geode>
#include <osg/Geometry>

#include "core/sim/run_summary.hpp"
#include "core/io/comparison_io.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/compare/batch_runner.hpp"
#include "ui/compare/compare_controller.hpp"
#include "ui/compare/compare_panel.hpp"
#include "ui/compare/run_library.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/scene_view.hpp"
#include "ui_test_support.hpp"

using namespace mpcui;

class CompareTest : public QObject {
  Q_OBJECT

 private slots:
  void cleanup() { window_.reset(); }
  void figure3FliesTheSphereOnlyThenBothCollisionFree();
  void figure2OnAnotherScenarioOpensThePapersFirst();
  void everyModeAndKeptRunShowTheirSummaries();
  void hidingRemovingAndReplacingTheScenario();
  void aSavedComparisonOpensAsItWasSaved();

 private:
  void waitForBatches();
  // Row `row`'s text in `column`.
  QString cell(int row, int column) const {
    return window_->comparePanel()->table()->item(row, column)->text();
  }
  // Vertices of the line of overlay `i` in the 3D view.
  int overlayVertices(unsigned i) const;
  std::unique_ptr<MainWindow> window_;
};

void CompareTest::waitForBatches() {
  BatchRunner* runner = window_->batchRunner();
  // A paper run flies in well under a second here; the timeout is for a loaded CI machine.
  QTRY_VERIFY_WITH_TIMEOUT(!runner->busy(), 120000);
  QCoreApplication::processEvents();
}

int CompareTest::overlayVertices(unsigned i) const {
  osg::Group* overlays = window_->sceneView()->content().overlaysNode();
  if (i >= overlays->getNumChildren()) return -1;
  auto* geode = overlays->getChild(i)->asGeode();
  return static_cast<int>(geode->getDrawable(0)->asGeometry()->getVertexArray()->getNumElements());
}

void CompareTest::figure3FliesTheSphereOnlyThenBothCollisionFree() {
  window_ = test::openWindow(test::paperScenario());
  auto* dock = window_->findChild<QDockWidget*>("compareDock");
  QVERIFY(dock && !dock->isVisible());
  window_->action("figure3")->trigger();
  QVERIFY(dock->isVisible());
  waitForBatches();
  const auto& runs = window_->runLibrary()->runs();
  QCOMPARE(runs.size(), size_t(2));
  QCOMPARE(window_->comparePanel()->table()->rowCount(), 2);
  for (int i = 0; i < 2; ++i) {
    const KeptRun& k = runs[static_cast<size_t>(i)];
    QCOMPARE(k.run.scenario.avoidance, mpc::AvoidanceMode::Constraints);
    QCOMPARE(k.run.scenario.obstacles.size(), size_t(i + 1));
    // Flown to the end of the paper's 28 s.
    QVERIFY(k.run.records.back().t >= k.run.scenario.duration - 2 * k.run.scenario.sampleTime);
    // The table shows the summary of the run's own records.
    const mpc::RunSummary s = mpc::summarizeRun(k.run.scenario, k.run.records, 0.0);
    QCOMPARE(cell(i, ComparePanel::Run), k.label);
    QCOMPARE(cell(i, ComparePanel::Collision), QStringLiteral("no"));  // figure 3: collision-free
    QCOMPARE(cell(i, ComparePanel::MinClearance), QString::number(s.minClearance(), 'f', 3));
    QCOMPARE(cell(i, ComparePanel::MaxDeviation), QString::number(s.maxTrackingError, 'f', 3));
    QCOMPARE(cell(i, ComparePanel::FinalError), QString::number(s.finalTrackingError, 'f', 3));
    QVERIFY(s.minClearance() > 0.0);
    // Its curves in the plots are its records, in its colour.
    const QLineSeries* error = window_->plotsPanel()->overlaySeries("error", static_cast<size_t>(i));
    QVERIFY(error);
    QCOMPARE(static_cast<size_t>(error->count()), k.run.records.size());
    QCOMPARE(error->pen().color(), k.colour);
    for (int j : {0, error->count() / 2, error->count() - 1}) {
      const mpc::SampleRecord& r = k.run.records[static_cast<size_t>(j)];
      QCOMPARE(error->at(j).x(), r.t);
      QCOMPARE(error->at(j).y(), (r.state.position - r.referencePosition).norm());
    }
    const QLineSeries* clearance = window_->plotsPanel()->overlaySeries("clearance", static_cast<size_t>(i));
    QCOMPARE(clearance->at(clearance->count() / 2).y(), k.run.records[k.run.records.size() / 2].minClearance);
    // And its path in 3D.
    QCOMPARE(overlayVertices(static_cast<unsigned>(i)), static_cast<int>(k.run.records.size()));
  }
  QVERIFY(runs[0].colour != runs[1].colour);
  // The table as CSV: one row per kept run, the summary's figures, the labels quoted.
  const QString csvPath = QDir::temp().filePath(QStringLiteral("mpc-compare-test.csv"));
  QVERIFY(window_->compare()->exportComparisonCsv(csvPath));
  QFile csv(csvPath);
  QVERIFY(csv.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(csv.readAll()).split('\n', Qt::SkipEmptyParts);
  QCOMPARE(lines.size(), 3);
  QVERIFY(lines[0].startsWith("run,collision,min_clearance,max_error,final_error,"));
  for (int i = 0; i < 2; ++i) {
    const QString quoted = QStringLiteral("\"%1\",").arg(runs[static_cast<size_t>(i)].label);
    QVERIFY2(lines[i + 1].startsWith(quoted + "0,"), qPrintable(lines[i + 1]));
    const double clearance = lines[i + 1].mid(quoted.size()).split(',').at(1).toDouble();
    QVERIFY(std::abs(clearance - runs[static_cast<size_t>(i)].run.summary.minClearance()) < 1e-5);
  }
  csv.close();
  QFile::remove(csvPath);
  test::settle(*window_, 200);
  test::saveShot(window_->grab().toImage(), "compare-figure3");
  test::saveShot(window_->plotsPanel()->render(), "compare-figure3-plots");
}

void CompareTest::figure2OnAnotherScenarioOpensThePapersFirst() {
  mpc::Scenario other = test::paperScenario();
  other.obstacles.resize(1);
  other.obstacles[0].center = mpc::Vec3(4, 4, 2);
  window_ = test::openWindow(other);
  window_->action("figure2")->trigger();
  // The figure is the paper's: its scenario is opened, unmodified documents without asking.
  QCOMPARE(window_->document()->scenario().obstacles.size(), size_t(2));
  QCOMPARE(window_->document()->scenario().obstacles[0].center, mpc::paperScenario().obstacles[0].center);
  waitForBatches();
  const auto& runs = window_->runLibrary()->runs();
  QCOMPARE(runs.size(), size_t(2));
  for (const KeptRun& k : runs) QCOMPARE(k.run.scenario.avoidance, mpc::AvoidanceMode::Penalty);
  QVERIFY(runs[0].label.contains("2"));
  test::saveShot(window_->grab().toImage(), "compare-figure2");
}

void CompareTest::everyModeAndKeptRunShowTheirSummaries() {
  mpc::Scenario s = test::paperScenario();
  s.duration = 8.0;  // past the sphere: enough to tell the modes apart
  window_ = test::openWindow(s);
  window_->action("flyModes")->trigger();
  waitForBatches();
  const auto& runs = window_->runLibrary()->runs();
  QCOMPARE(runs.size(), size_t(3));
  QCOMPARE(runs[0].run.scenario.avoidance, mpc::AvoidanceMode::None);
  QCOMPARE(runs[1].run.scenario.avoidance, mpc::AvoidanceMode::Penalty);
  QCOMPARE(runs[2].run.scenario.avoidance, mpc::AvoidanceMode::Constraints);
  // Without avoidance the reference through the sphere's centre takes the vehicle inside it.
  QCOMPARE(cell(0, ComparePanel::Collision), QStringLiteral("YES"));
  QCOMPARE(cell(2, ComparePanel::Collision), QStringLiteral("no"));

  // Keep the live run after two seconds: its row is the summary of the worker's records.
  SimulationWorker* worker = window_->worker();
  auto* speed = window_->findChild<QComboBox*>("speed");
  // 5x, not as fast as it goes: the whole run takes a tenth of a second then, too fast to pause
  // at a chosen time.
  speed->setCurrentIndex(speed->findData(static_cast<int>(SimSpeed::Five)));
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(worker->snapshot().time >= 2.0, 30000);
  window_->action("startPause")->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(!worker->snapshot().running, 5000);
  worker->waitUntilIdle(5000);
  const std::vector<mpc::SampleRecord> records = worker->allRecords();
  window_->action("keepRun")->trigger();
  QCOMPARE(runs.size(), size_t(4));
  const KeptRun& kept = runs.back();
  QCOMPARE(kept.run.records.size(), records.size());
  QVERIFY(kept.label.contains("run 1"));
  QVERIFY(kept.label.contains("to t ="));  // not finished: the label says how far it went
  const mpc::RunSummary summary = mpc::summarizeRun(worker->snapshot().scenario, records, 0.0);
  QCOMPARE(cell(3, ComparePanel::MaxDeviation), QString::number(summary.maxTrackingError, 'f', 3));
  QCOMPARE(cell(3, ComparePanel::ContractionLost),
           QStringLiteral("%1 / %2").arg(summary.contractionViolations).arg(summary.samples));
  QCOMPARE(window_->plotsPanel()->overlayCount(), size_t(4));
  test::settle(*window_, 200);
  test::saveShot(window_->grab().toImage(), "compare-modes");
}

void CompareTest::hidingRemovingAndReplacingTheScenario() {
  window_ = test::openWindow(test::paperScenario());
  window_->action("figure3")->trigger();
  waitForBatches();
  RunLibrary* library = window_->runLibrary();
  QCOMPARE(library->runs().size(), size_t(2));
  QTableWidget* table = window_->comparePanel()->table();

  // Unticking a row hides that run in the view and the plots; ticking shows it again.
  table->item(0, ComparePanel::Run)->setCheckState(Qt::Unchecked);
  QVERIFY(!library->runs()[0].visible);
  QCOMPARE(window_->plotsPanel()->overlayCount(), size_t(1));
  QCOMPARE(window_->sceneView()->content().overlaysNode()->getNumChildren(), 1u);
  table->item(0, ComparePanel::Run)->setCheckState(Qt::Checked);
  QCOMPARE(window_->plotsPanel()->overlayCount(), size_t(2));

  // Renaming in the table renames the run; an empty name is refused.
  table->item(1, ComparePanel::Run)->setText("both, tuned");
  QCOMPARE(library->runs()[1].label, QStringLiteral("both, tuned"));
  table->item(1, ComparePanel::Run)->setText("   ");
  QCOMPARE(library->runs()[1].label, QStringLiteral("both, tuned"));
  QCOMPARE(table->item(1, ComparePanel::Run)->text(), QStringLiteral("both, tuned"));

  // Remove the selected row.
  table->selectRow(0);
  window_->comparePanel()->findChild<QPushButton*>("removeRun")->click();
  QCOMPARE(library->runs().size(), size_t(1));
  QCOMPARE(library->runs()[0].label, QStringLiteral("both, tuned"));

  // File > New asks first (issue 25): Cancel keeps everything, Discard empties the comparison, and
  // a batch still flying for the old scenario is left out.
  window_->action("figure3")->trigger();
  QVERIFY(window_->batchRunner()->busy());
  const QString asked = test::answerMessageBox([&] { window_->action("new")->trigger(); }, QStringLiteral("Cancel"));
  QVERIFY2(asked.contains("1 kept run"), qPrintable(asked));
  QCOMPARE(library->runs().size(), size_t(1));
  test::answerMessageBox([&] { window_->action("new")->trigger(); }, QStringLiteral("Discard"));
  QCOMPARE(window_->document()->scenario().obstacles.size(), size_t(0));  // the new, empty scenario
  QCOMPARE(library->runs().size(), size_t(0));
  waitForBatches();
  QCOMPARE(library->runs().size(), size_t(0));
  QCOMPARE(window_->plotsPanel()->overlayCount(), size_t(0));
  QCOMPARE(window_->sceneView()->content().overlaysNode()->getNumChildren(), 0u);
}

// Save Comparison writes every kept run's name, visibility and settings; Open Comparison flies
// them again, to the same summaries (the closed loop is deterministic), shown as they were.
void CompareTest::aSavedComparisonOpensAsItWasSaved() {
  mpc::Scenario s = test::paperScenario();
  s.duration = 6.0;
  window_ = test::openWindow(s);
  window_->action("flyModes")->trigger();
  waitForBatches();
  RunLibrary* library = window_->runLibrary();
  QCOMPARE(library->runs().size(), size_t(3));
  library->rename(library->runs()[1].id, QStringLiteral("penalty, as the paper"));
  library->setVisible(library->runs()[0].id, false);
  const std::vector<KeptRun> before = library->runs();

  QTemporaryDir dir;
  const QString path = dir.filePath("study.json");
  QVERIFY(window_->compare()->saveComparison(path));
  const mpc::ComparisonLoadResult file = mpc::loadComparisonFile(path.toStdString());
  QVERIFY2(file.ok, file.error.c_str());
  QCOMPARE(file.runs.size(), size_t(3));

  library->clear();
  QVERIFY(window_->compare()->openComparison(path));
  waitForBatches();
  const std::vector<KeptRun>& after = library->runs();
  QCOMPARE(after.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    QCOMPARE(after[i].label, before[i].label);
    QCOMPARE(after[i].visible, before[i].visible);
    QCOMPARE(mpc::scenarioToJson(after[i].run.scenario), mpc::scenarioToJson(before[i].run.scenario));
    QCOMPARE(after[i].run.summary.maxTrackingError, before[i].run.summary.maxTrackingError);
    QCOMPARE(after[i].run.summary.collision, before[i].run.summary.collision);
  }
  QCOMPARE(window_->plotsPanel()->overlayCount(), size_t(2));  // the hidden one stays hidden

  // A scenario file is not a comparison: refused with the loader's words, nothing kept.
  const QString scenarioPath = dir.filePath("scenario.json");
  std::string error;
  QVERIFY(mpc::saveScenarioFile(s, scenarioPath.toStdString(), &error));
  library->clear();
  bool opened = true;
  const QString shown = test::captureMessageBox([&] { opened = window_->compare()->openComparison(scenarioPath); });
  QVERIFY(!opened);
  QVERIFY2(shown.contains("format: expected \"mpc-planner-comparison\""), qPrintable(shown));
  waitForBatches();
  QCOMPARE(library->runs().size(), size_t(0));
}

MPC_UI_TEST_MAIN(CompareTest)
#include "test_compare.moc"

#include "compare_controller.hpp"

#include <QMessageBox>
#include <QPushButton>

#include <QDir>

#include "core/io/comparison_io.hpp"
#include "core/sim/run_summary.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/compare/batch_runner.hpp"
#include "ui/compare/compare_panel.hpp"
#include "ui/compare/monte_carlo_dialog.hpp"
#include "ui/compare/run_library.hpp"
#include "ui/compare/sweep_dialog.hpp"
#include "ui/model/document_files.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/record_feed.hpp"

namespace mpcui {

namespace {
// The same obstacles where the same path goes: runs of one are comparable with runs of the other.
bool sameLayout(const mpc::Scenario& a, const mpc::Scenario& b) {
  if (a.obstacles.size() != b.obstacles.size() || a.reference.waypoints != b.reference.waypoints) return false;
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    const mpc::Obstacle &p = a.obstacles[i], &q = b.obstacles[i];
    if (p.shape != q.shape || p.center != q.center || p.radius != q.radius) return false;
  }
  return true;
}
}  // namespace

CompareController::CompareController(ScenarioDocument* document, DocumentFiles* files, RecordFeed* feed,
                                     RunLibrary* library, BatchRunner* runner, ComparePanel* panel, PlotsPanel* plots,
                                     SceneView* view, QWidget* dialogParent)
    : QObject(dialogParent),
      document_(document),
      files_(files),
      feed_(feed),
      library_(library),
      runner_(runner),
      panel_(panel),
      plots_(plots),
      view_(view),
      parent_(dialogParent) {
  connect(panel_, &ComparePanel::keepCurrentRequested, this, &CompareController::keepCurrentRun);
  connect(panel_, &ComparePanel::modesRequested, this, &CompareController::flyEveryMode);
  connect(panel_, &ComparePanel::figureRequested, this, &CompareController::flyPaperFigure);
  connect(panel_, &ComparePanel::exportRequested, this, &CompareController::exportComparisonCsvDialog);
  connect(library_, &RunLibrary::changed, this, &CompareController::refreshPlotOverlays);
  connect(runner_, &BatchRunner::batchStarted, this,
          [this](int runs) { panel_->setProgress(tr("Flying %n run(s) to the end", nullptr, runs) + QChar(0x2026)); });
  connect(runner_, &BatchRunner::batchFinished, this, &CompareController::acceptBatch);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, [this] {
    ++scenarioGeneration_;
    if (discardOnReplace_) library_->clear();
    discardOnReplace_ = false;
  });
  files_->setReplaceGuard([this] { return askBeforeReplacing(); });
}

bool CompareController::askBeforeReplacing() {
  discardOnReplace_ = false;
  const int runs = static_cast<int>(library_->runs().size());
  const int paths = monteCarlo_ ? static_cast<int>(monteCarlo_->paths().size()) : 0;
  if (!ask_ || (runs == 0 && paths == 0)) return true;
  QMessageBox box(QMessageBox::Question, tr("Kept runs"), QString(), QMessageBox::NoButton, parent_);
  box.setObjectName(QStringLiteral("keepRunsQuestion"));
  QStringList what;
  if (runs > 0) what << tr("%n kept run(s)", nullptr, runs);
  if (paths > 0) what << tr("%n Monte Carlo path(s)", nullptr, paths);
  box.setText(tr("The comparison holds %1.").arg(what.join(tr(" and "))));
  box.setInformativeText(tr("Keep the kept runs beside the next scenario (each keeps its own settings), or discard "
                            "them? Monte Carlo paths belong to the open scenario and close with it."));
  QPushButton* keep = box.addButton(tr("Keep"), QMessageBox::AcceptRole);
  QPushButton* discard = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
  QPushButton* cancel = box.addButton(QMessageBox::Cancel);
  box.setDefaultButton(keep);
  box.setEscapeButton(cancel);
  box.exec();
  if (box.clickedButton() == discard) {
    discardOnReplace_ = true;
    return true;
  }
  return box.clickedButton() == keep;
}

void CompareController::keepCurrentRun() {
  feed_->poll();  // everything published so far, not only what the last display
                  // tick saw
  std::vector<mpc::SampleRecord> records = feed_->records();
  if (records.empty()) {
    emit message(tr("Nothing to keep yet: start or step the simulation first."), 8000);
    return;
  }
  const SimSnapshot& s = feed_->snapshot();
  mpc::RunSummary summary = mpc::summarizeRun(s.scenario, records, 0.0);
  const double end = records.back().t;
  QString label = tr("run %1: %2").arg(++keptRuns_).arg(QLatin1String(mpc::toString(s.scenario.avoidance)));
  if (!s.finished) label += tr(" (to t = %1 s)").arg(end, 0, 'f', 1);
  library_->add(mpc::FinishedRun{label.toStdString(), s.scenario, std::move(records), std::move(summary)}, label);
  emit showRequested();
  emit message(tr("Kept %1 for comparison").arg(label), 8000);
}

bool CompareController::flyable(const mpc::Scenario& scenario) const {
  const std::string invalid = mpc::validateScenario(scenario);
  if (invalid.empty()) return true;
  showError(parent_, tr("Cannot fly the scenario"), tr("The scenario is not valid: %1").arg(QString::fromStdString(invalid)));
  return false;
}

void CompareController::flyEveryMode() {
  const mpc::Scenario& scenario = document_->scenario();
  if (!flyable(scenario)) return;
  std::vector<mpc::RunRequest> requests;
  for (mpc::AvoidanceMode mode :
       {mpc::AvoidanceMode::None, mpc::AvoidanceMode::Penalty, mpc::AvoidanceMode::Constraints}) {
    mpc::RunRequest r{std::string("mode: ") + mpc::toString(mode), scenario};
    r.scenario.avoidance = mode;
    requests.push_back(std::move(r));
  }
  startBatch(std::move(requests));
}

void CompareController::flyPaperSettingsVsDefaults() {
  const mpc::Scenario& scenario = document_->scenario();
  if (!flyable(scenario)) return;
  std::vector<mpc::RunRequest> requests;
  requests.push_back({"paper settings", mpc::withPaperSettings(scenario)});
  requests.push_back({"defaults", mpc::withDefaultFlightSettings(scenario)});
  startBatch(std::move(requests));
}

void CompareController::flyPaperFigure(int figure) {
  const mpc::Scenario paper = mpc::paperScenario();
  if (!sameLayout(document_->scenario(), paper)) {
    // The figure is the paper's: its runs are compared on its scenario, which opens first.
    if (!files_->maybeDiscardChanges()) return;
    document_->replace(paper, QString(), tr("paper scenario"));
    emit message(tr("Opened the paper's scenario for figure %1").arg(figure), 8000);
  }
  startBatch(mpc::paperFigureRuns(figure, paper));
}

void CompareController::startBatch(std::vector<mpc::RunRequest> requests, std::vector<bool> shown) {
  if (requests.empty()) return;
  pendingBatches_.push_back({scenarioGeneration_, std::move(shown)});
  emit showRequested();
  runner_->start(std::move(requests));
}

void CompareController::acceptBatch(const std::vector<mpc::FinishedRun>& runs) {
  PendingBatch batch{0, {}};
  if (!pendingBatches_.empty()) {
    batch = std::move(pendingBatches_.front());
    pendingBatches_.pop_front();
  }
  const std::uint64_t generation = batch.generation;
  if (runner_->pendingRuns() == 0) panel_->setProgress(QString());
  if (generation != scenarioGeneration_) {
    emit message(
        tr("%n run(s) of the previous scenario left out of the comparison", nullptr, static_cast<int>(runs.size())),
        8000);
    return;
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const int id = library_->add(runs[i], QString::fromStdString(runs[i].label));
    if (i < batch.shown.size() && !batch.shown[i]) library_->setVisible(id, false);
  }
}

bool CompareController::saveComparison(const QString& path) {
  if (library_->empty()) {
    showError(parent_, tr("Nothing to save"), tr("No run is kept for comparison yet."));
    return false;
  }
  std::vector<mpc::ComparisonRun> runs;
  for (const KeptRun& k : library_->runs()) {
    mpc::ComparisonRun r{k.label.toStdString(), k.visible, k.run.scenario};
    const double flown = static_cast<double>(k.run.records.size()) * r.scenario.sampleTime;
    if (flown < mpc::runDuration(r.scenario) - 0.5 * r.scenario.sampleTime) r.scenario.duration = flown;
    runs.push_back(std::move(r));
  }
  std::string error;
  if (!mpc::saveComparisonFile(runs, path.toStdString(), &error)) {
    showError(parent_, tr("Cannot save the comparison"), QString::fromStdString(error));
    return false;
  }
  emit message(tr("Saved %n run(s) to %1", nullptr, static_cast<int>(runs.size())).arg(QDir::toNativeSeparators(path)), 8000);
  return true;
}

void CompareController::saveComparisonDialog() {
  const QString path = askSavePath(parent_, tr("Save comparison"),
                                   suggestedSavePath(parent_, QStringLiteral("comparison"), QStringLiteral("json")),
                                   tr("Comparison (*.json)"));
  if (!path.isEmpty()) saveComparison(path);
}

bool CompareController::openComparison(const QString& path) {
  const mpc::ComparisonLoadResult loaded = mpc::loadComparisonFile(path.toStdString());
  if (!loaded.ok) {
    showError(parent_, tr("Cannot open the comparison"), QString::fromStdString(loaded.error));
    return false;
  }
  std::vector<mpc::RunRequest> requests;
  std::vector<bool> shown;
  for (const mpc::ComparisonRun& r : loaded.runs) {
    requests.push_back({r.label, r.scenario});
    shown.push_back(r.visible);
  }
  startBatch(std::move(requests), std::move(shown));
  emit message(tr("Flying the %n run(s) of %1 again", nullptr, static_cast<int>(loaded.runs.size()))
                   .arg(QDir::toNativeSeparators(path)),
               8000);
  return true;
}

void CompareController::openComparisonDialog() {
  const QString path = askOpenPath(parent_, tr("Open comparison"), tr("Comparison (*.json);;All files (*)"));
  if (!path.isEmpty()) openComparison(path);
}

void CompareController::exportComparisonCsvDialog() {
  const QString path = askSavePath(parent_, tr("Export comparison"),
                                   suggestedSavePath(parent_, QStringLiteral("comparison"), QStringLiteral("csv")), tr("CSV (*.csv)"));
  if (!path.isEmpty()) exportComparisonCsv(path);
}

bool CompareController::exportComparisonCsv(const QString& path) {
  if (library_->empty()) {
    showError(parent_, tr("Nothing to export"), tr("No run is kept for comparison yet."));
    return false;
  }
  std::vector<mpc::SummaryRow> rows;
  for (const KeptRun& k : library_->runs()) rows.push_back({{k.label.toStdString()}, k.run.summary});
  std::string error;
  if (!mpc::writeSummaryCsv({"run"}, rows, path.toStdString(), &error)) {
    showError(parent_, tr("Cannot export the comparison"), QString::fromStdString(error));
    return false;
  }
  emit message(tr("Wrote %n run(s) to %1", nullptr, static_cast<int>(rows.size())).arg(QDir::toNativeSeparators(path)),
               8000);
  return true;
}

void CompareController::refreshPlotOverlays() {
  std::vector<PlotsPanel::Overlay> overlays;
  for (const KeptRun& k : library_->runs())
    if (k.visible) overlays.push_back({k.label, k.colour, k.run.records});
  plots_->setOverlays(overlays);
}

MonteCarloDialog* CompareController::openMonteCarlo() {
  // Not modal: the operator keeps editing and watching the live run while a study flies; a study
  // flies the scenario as it was when Run was pressed.
  if (!monteCarlo_) monteCarlo_ = new MonteCarloDialog(document_, parent_, view_);
  monteCarlo_->show();
  monteCarlo_->raise();
  monteCarlo_->activateWindow();
  return monteCarlo_;
}

SweepDialog* CompareController::openSweep() {
  // Not modal, like the Monte Carlo study: a sweep flies the scenario as it was when Run was pressed.
  if (!sweep_) sweep_ = new SweepDialog(document_, parent_);
  sweep_->show();
  sweep_->raise();
  sweep_->activateWindow();
  return sweep_;
}

}  // namespace mpcui

#pragma once
// The comparison's behaviour: keeping the current run, flying every avoidance
// mode or one of the paper's figures in the background (BatchRunner), accepting
// the finished runs into the RunLibrary only while the scenario they belong to
// is still the open one, drawing the kept runs over the plots, and exporting the table as CSV.
#include <QObject>
#include <cstdint>
#include <deque>
#include <vector>

#include "core/sim/run_batch.hpp"

class QWidget;

namespace mpcui {

class BatchRunner;
class ComparePanel;
class DocumentFiles;
class MonteCarloDialog;
class PlotsPanel;
class RecordFeed;
class RunLibrary;
class ScenarioDocument;
class SceneView;
class SweepDialog;

class CompareController : public QObject {
  Q_OBJECT

 public:
  CompareController(ScenarioDocument* document, DocumentFiles* files, RecordFeed* feed, RunLibrary* library,
                    BatchRunner* runner, ComparePanel* panel, PlotsPanel* plots, SceneView* view,
                    QWidget* dialogParent);

  // Keep the run in the view; fly every avoidance mode of the scenario; fly the
  // paper's figure 2 or 3 (opening the paper's scenario first if another one is open).
  void keepCurrentRun();
  void flyEveryMode();
  void flyPaperFigure(int figure);
  // The open scenario twice: with the paper's literal settings (mpc::withPaperSettings) and with
  // this program's defaults for the same settings (mpc::withDefaultFlightSettings).
  void flyPaperSettingsVsDefaults();
  // The comparison table as CSV (the columns of mpc-sim --compare --out), atomically.
  bool exportComparisonCsv(const QString& path);
  void exportComparisonCsvDialog();
  // Compare > Save / Open Comparison: the kept runs as a comparison file (labels, visibility and
  // every setting, core/io/comparison_io.hpp). Opening flies them again (the closed loop is
  // deterministic) and they join the kept runs, shown as they were saved. A run kept before its
  // end is saved with its duration cut to what it had flown.
  bool saveComparison(const QString& path);
  void saveComparisonDialog();
  bool openComparison(const QString& path);
  void openComparisonDialog();
  // Compare > Monte Carlo...: the study dialog (made on first use, kept with its last result).
  MonteCarloDialog* openMonteCarlo();
  // Before the document is replaced (DocumentFiles' replace guard): with kept runs or Monte Carlo
  // paths, asks Keep / Discard / Cancel; false: Cancel. Kept runs survive a replacement unless
  // Discard was chosen (they carry their own scenario). Off while the window closes.
  bool askBeforeReplacing();
  void setAskBeforeReplacing(bool on) { ask_ = on; }
  // Compare > Sweep...: the sweep dialog (made on first use, kept with its last table).
  SweepDialog* openSweep();

 signals:
  void message(const QString& text, int timeoutMs);
  // Something to compare is coming: the window shows the comparison and the plots.
  void showRequested();

 private:
  // True when the scenario validates; otherwise says why in a dialog.
  bool flyable(const mpc::Scenario& scenario) const;
  // `shown`: each run's visibility once kept (empty: all shown).
  void startBatch(std::vector<mpc::RunRequest> requests, std::vector<bool> shown = {});
  void acceptBatch(const std::vector<mpc::FinishedRun>& runs);
  void refreshPlotOverlays();

  ScenarioDocument* document_;
  DocumentFiles* files_;
  RecordFeed* feed_;
  RunLibrary* library_;
  BatchRunner* runner_;
  ComparePanel* panel_;
  PlotsPanel* plots_;
  SceneView* view_;  // shows the Monte Carlo envelope
  QWidget* parent_;
  MonteCarloDialog* monteCarlo_ = nullptr;
  SweepDialog* sweep_ = nullptr;
  int keptRuns_ = 0;  // numbers the kept runs' labels
  bool ask_ = true;
  bool discardOnReplace_ = false;  // the last question's answer, for the replacement that follows
  // Batches fly in order; each remembers the scenario it belongs to, so that
  // the runs of a scenario since replaced (New, Open) are not compared with the new one.
  std::uint64_t scenarioGeneration_ = 0;
  struct PendingBatch {
    std::uint64_t generation;
    std::vector<bool> shown;
  };
  std::deque<PendingBatch> pendingBatches_;
};

}  // namespace mpcui

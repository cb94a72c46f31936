#pragma once
// The planner's main window: the 3D view in the middle, the side panel on the right, run
// controls and tools in the toolbar, solver health in the status bar, files in the menu.
#include <deque>
#include <memory>
#include <vector>

#include <QMainWindow>

#include "core/run_batch.hpp"
#include "core/sample_record.hpp"
#include "core/scenario.hpp"

class QAction;
class QActionGroup;
class QComboBox;
class QDockWidget;
class QDoubleSpinBox;
class QLabel;
class QMenu;
class QTimer;

namespace mpcui {

class Autosave;
class BatchRunner;
class ComparePanel;
class PlotsPanel;
class RunLibrary;
class ScenarioDocument;
class TimelineBar;
class SceneView;
class SidePanel;
class SimulationWorker;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // `filePath` is where Save writes; `displayName` titles a scenario without one.
  explicit MainWindow(const mpc::Scenario& scenario, const QString& filePath = QString(),
                      const QString& displayName = QString(), QWidget* parent = nullptr);
  ~MainWindow() override;

  // The GL context OSG needs (compatibility profile, depth, stencil): call before QApplication.
  static void configureSurfaceFormat();

  ScenarioDocument* document() const { return document_; }
  SimulationWorker* worker() const { return worker_.get(); }
  SceneView* sceneView() const { return view_; }
  SidePanel* sidePanel() const { return panel_; }
  PlotsPanel* plotsPanel() const { return plots_; }
  RunLibrary* runLibrary() const { return library_; }
  ComparePanel* comparePanel() const { return compare_; }
  BatchRunner* batchRunner() const { return runner_; }
  TimelineBar* timeline() const { return timeline_; }
  QAction* action(const QString& objectName) const;

  // Comparison: keep the run in the view; fly every avoidance mode of the scenario; fly the
  // paper's figure 2 or 3 (opening the paper's scenario first if another one is open).
  void keepCurrentRun();
  void flyEveryMode();
  void flyPaperFigure(int figure);
  // The comparison table as CSV (the columns of mpc-sim --compare --out), atomically.
  bool exportComparisonCsv(const QString& path);
  // Replay of the current run: show recorded sample `sample`; back to the live state.
  void scrubTo(int sample);
  void goLive();
  // Records of the current run as the window has shown them.
  const std::vector<mpc::SampleRecord>& shownRecords() const { return runRecords_; }

  // File operations without dialogs for paths (errors still show a message box).
  bool openScenarioFile(const QString& path);
  bool saveScenarioFile(const QString& path);
  bool exportRunCsv(const QString& path);
  bool exportViewPng(const QString& path);
  bool exportPlotsPng(const QString& path);
  bool exportPlots(const QString& path);  // PNG or SVG, by the suffix
  QStringList recentFiles() const;

  // Keeps a copy of unsaved edits in `directory` (Autosave::defaultDirectory() in the planner) and,
  // when the last session there did not end cleanly, first offers to restore its copy. Off unless
  // called, so that a test's window never finds another test's copy.
  void startAutosave(const QString& directory, int delayMs = 3000);
  Autosave* autosave() const { return autosave_; }

  // Applies the newest simulation snapshot to the view and the status bar (the display tick).
  void pollSimulation();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildActions();
  void buildMenus();
  void buildToolBars();
  void buildStatusBar();
  void connectDocumentToWorker();
  // Save / Discard / Cancel over unsaved changes; true when the caller may go on.
  bool maybeDiscardChanges();
  QString documentName() const;
  void addRecentFile(const QString& path);
  void refreshRecentMenu();
  void refreshTitle();
  void showError(const QString& title, const QString& text);
  void newScenario();
  void openScenarioDialog();
  bool saveScenario();
  bool saveScenarioAs();
  void exportRunCsvDialog();
  void exportViewPngDialog();
  void exportPlotsDialog();
  // A save dialog; without a typed suffix the chosen filter's is added. Empty when cancelled.
  QString askSavePath(const QString& title, const QString& start, const QString& filters);
  // The message box or the status message after writing an export ("plots", "view").
  bool reportImageWrite(bool written, const QString& path, const QString& what);
  void toggleRun();
  void showComparison();
  void exportComparisonCsvDialog();
  void startBatch(std::vector<mpc::RunRequest> requests);
  void acceptBatch(const std::vector<mpc::FinishedRun>& runs);
  void refreshOverlays();
  void refreshPlotOverlays();
  void showReplayHud(const mpc::SampleRecord& record);
  // Sample `sample` of the timeline: the current run's, or past its end a shown kept run's.
  const mpc::SampleRecord* timelineSample(int sample) const;
  void refreshTimeline();

  ScenarioDocument* document_ = nullptr;
  Autosave* autosave_ = nullptr;
  std::unique_ptr<SimulationWorker> worker_;
  SceneView* view_ = nullptr;
  SidePanel* panel_ = nullptr;
  PlotsPanel* plots_ = nullptr;
  QDockWidget* plotsDock_ = nullptr;
  RunLibrary* library_ = nullptr;
  BatchRunner* runner_ = nullptr;
  ComparePanel* compare_ = nullptr;
  QDockWidget* compareDock_ = nullptr;
  TimelineBar* timeline_ = nullptr;
  QTimer* displayTimer_ = nullptr;

  QAction* startPause_ = nullptr;
  QActionGroup* tools_ = nullptr;
  QComboBox* speed_ = nullptr;
  QDoubleSpinBox* planeAltitude_ = nullptr;
  QDoubleSpinBox* placementRadius_ = nullptr;
  QMenu* recentMenu_ = nullptr;

  QLabel* timeLabel_ = nullptr;
  QLabel* positionLabel_ = nullptr;
  QLabel* attitudeLabel_ = nullptr;
  QLabel* contractionLabel_ = nullptr;
  QLabel* clearanceLabel_ = nullptr;
  QLabel* rateLabel_ = nullptr;

  std::vector<mpc::SampleRecord> runRecords_;  // of run shownRunId_, as far as shown
  int keptRuns_ = 0;                            // numbers the kept runs' labels
  // Batches fly in order; each remembers the scenario it belongs to, so that the runs of a
  // scenario since replaced (New, Open) are not compared with the new one.
  std::uint64_t scenarioGeneration_ = 0;
  std::deque<std::uint64_t> batchGenerations_;
  double detectionRange_ = 0.0;  // of the last snapshot, for the replayed detection sphere

  std::uint64_t snapshotVersion_ = 0;
  std::uint64_t shownRunId_ = 0;
  size_t shownRecords_ = 0;
  bool running_ = false;
  bool finished_ = false;
  double realTimeFactor_ = 0.0;
};

}  // namespace mpcui

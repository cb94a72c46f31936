#pragma once
// The planner's main window: builds the widgets (the 3D view with the replay
// timeline, the settings, plots and comparison docks, menus, toolbars, status
// bar) and the actions, and wires them to the objects that do the work:
// DocumentFiles (files), RecordFeed (the worker's output), ReplayController, CompareController, Exports and StatusText.
#include <QMainWindow>
#include <memory>
#include <vector>

#include "core/sim/sample_record.hpp"
#include "core/io/scenario.hpp"

class QAction;
class QActionGroup;
class QComboBox;
class QDockWidget;

namespace mpcui {

class BatchRunner;
class ComparePanel;
class CompareController;
class DocumentFiles;
class Exports;
class PlotsPanel;
class RecordFeed;
class ReplayController;
class RunLibrary;
class ScenarioDocument;
class MissionControls;
class MissionTable;
class SceneView;
class SidePanel;
class SimulationWorker;
class StatusLabels;
class TimelineBar;
struct SimSnapshot;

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
  RecordFeed* feed() const { return feed_; }
  DocumentFiles* files() const { return files_; }
  Exports* exports() const { return exports_; }
  ReplayController* replay() const { return replay_; }
  CompareController* compare() const { return compareController_; }
  MissionControls* missionControls() const { return missions_; }
  SceneView* sceneView() const { return view_; }
  SidePanel* sidePanel() const { return panel_; }
  PlotsPanel* plotsPanel() const { return plots_; }
  RunLibrary* runLibrary() const { return library_; }
  ComparePanel* comparePanel() const { return compare_; }
  BatchRunner* batchRunner() const { return runner_; }
  TimelineBar* timeline() const { return timeline_; }
  MissionTable* missionTable() const { return table_; }
  QDockWidget* missionTableDock() const { return tableDock_; }
  // Where the mission table's open / closed state is kept (QSettings).
  static constexpr const char* kTableDockKey = "docks/missionTable";
  // A message in the status bar for `timeoutMs`, rich text (a label's indices) made plain.
  void showMessage(const QString& text, int timeoutMs);
  QAction* action(const QString& objectName) const;

  // The display tick: applies the newest simulation snapshot to the view and the status bar.
  void pollSimulation();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildDocks(const mpc::Scenario& scenario);
  void buildActions();
  void buildMenus();
  void buildToolBars();
  void showSnapshot(const SimSnapshot& s, const std::vector<mpc::SampleRecord>& fresh);
  void showComparison();
  void refreshTitle();

  ScenarioDocument* document_ = nullptr;
  std::unique_ptr<SimulationWorker> worker_;
  RecordFeed* feed_ = nullptr;
  DocumentFiles* files_ = nullptr;
  Exports* exports_ = nullptr;
  ReplayController* replay_ = nullptr;
  CompareController* compareController_ = nullptr;
  SceneView* view_ = nullptr;
  MissionControls* missions_ = nullptr;
  SidePanel* panel_ = nullptr;
  PlotsPanel* plots_ = nullptr;
  QDockWidget* plotsDock_ = nullptr;
  RunLibrary* library_ = nullptr;
  BatchRunner* runner_ = nullptr;
  ComparePanel* compare_ = nullptr;
  QDockWidget* compareDock_ = nullptr;
  TimelineBar* timeline_ = nullptr;
  MissionTable* table_ = nullptr;
  QDockWidget* tableDock_ = nullptr;
  StatusLabels* status_ = nullptr;

  QAction* startPause_ = nullptr;
  QActionGroup* tools_ = nullptr;
  QComboBox* speed_ = nullptr;

  bool running_ = false;
  bool finished_ = false;
  double realTimeFactor_ = 0.0;
};

}  // namespace mpcui

#pragma once
// The planner's main window: the 3D view in the middle, the side panel on the right, run
// controls and tools in the toolbar, solver health in the status bar, files in the menu.
#include <memory>

#include <QMainWindow>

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
class PlotsPanel;
class ScenarioDocument;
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
  QAction* action(const QString& objectName) const;

  // File operations without dialogs for paths (errors still show a message box).
  bool openScenarioFile(const QString& path);
  bool saveScenarioFile(const QString& path);
  bool exportRunCsv(const QString& path);
  bool exportViewPng(const QString& path);
  bool exportPlotsPng(const QString& path);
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
  void exportPlotsPngDialog();
  void toggleRun();

  ScenarioDocument* document_ = nullptr;
  Autosave* autosave_ = nullptr;
  std::unique_ptr<SimulationWorker> worker_;
  SceneView* view_ = nullptr;
  SidePanel* panel_ = nullptr;
  PlotsPanel* plots_ = nullptr;
  QDockWidget* plotsDock_ = nullptr;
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

  std::uint64_t snapshotVersion_ = 0;
  std::uint64_t shownRunId_ = 0;
  size_t shownRecords_ = 0;
  bool running_ = false;
  bool finished_ = false;
  double realTimeFactor_ = 0.0;
};

}  // namespace mpcui

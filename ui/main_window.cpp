#include "main_window.hpp"

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSettings>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QStyle>
#include <QSurfaceFormat>
#include <QToolBar>
#include <QVBoxLayout>

#include "ui/compare/batch_runner.hpp"
#include "ui/compare/compare_controller.hpp"
#include "ui/compare/compare_panel.hpp"
#include "ui/compare/run_library.hpp"
#include "ui/export/exports.hpp"
#include "ui/help/about.hpp"
#include "ui/icons.hpp"
#include "ui/mission/mission_controls.hpp"
#include "ui/model/document_files.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/model/undo_key_filter.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/replay/replay_controller.hpp"
#include "ui/sim/record_feed.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/status/fit_label.hpp"
#include "ui/status/mission_status.hpp"
#include "ui/status/setup_warnings.hpp"
#include "ui/status/status_labels.hpp"
#include "ui/status/status_text.hpp"
#include "ui/table/mission_table.hpp"
#include "ui/view/edit_mode.hpp"
#include "ui/view/placement_controls.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/timeline_bar.hpp"
#include "ui/window_layout.hpp"

namespace mpcui {

namespace {
// A dock around `content`, scrolled when `scrolled`.
QDockWidget* makeDock(QMainWindow* window, const QString& title, const char* name, QWidget* content, bool scrolled,
                      int minimumWidth) {
  if (scrolled) {
    auto* scroll = new QScrollArea(window);
    scroll->setWidget(content);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setMinimumWidth(minimumWidth);
    content = scroll;
  }
  auto* dock = new QDockWidget(title, window);
  dock->setObjectName(QLatin1String(name));
  dock->setWidget(content);
  return dock;
}
}  // namespace

MainWindow::MainWindow(const mpc::Scenario& scenario, const QString& filePath, const QString& displayName,
                       QWidget* parent)
    : QMainWindow(parent) {
  document_ = new ScenarioDocument(this);
  document_->replace(scenario, filePath, displayName);
  worker_ = std::make_unique<SimulationWorker>(scenario);
  feed_ = new RecordFeed(worker_.get(), this);
  files_ = new DocumentFiles(document_, this);
  setDialogDocument(this, files_);  // the save dialogs suggest its name

  // The view with the replay timeline under it.
  auto* centre = new QWidget(this);
  auto* centreLayout = new QVBoxLayout(centre);
  centreLayout->setContentsMargins(0, 0, 0, 0);
  centreLayout->setSpacing(0);
  view_ = new SceneView(document_, centre);
  timeline_ = new TimelineBar(centre);
  centreLayout->addWidget(view_, 1);
  centreLayout->addWidget(timeline_);
  setCentralWidget(centre);

  buildDocks(scenario);
  exports_ = new Exports(feed_, view_, plots_, this);
  replay_ = new ReplayController(feed_, document_, timeline_, view_, plots_, library_, this);
  compareController_ = new CompareController(document_, files_, feed_, library_, runner_, compare_, plots_, view_, this);
  connect(files_, &DocumentFiles::message, this, &MainWindow::showMessage);
  connect(exports_, &Exports::message, this, &MainWindow::showMessage);
  connect(compareController_, &CompareController::message, this, &MainWindow::showMessage);
  connect(compareController_, &CompareController::showRequested, this, &MainWindow::showComparison);
  missions_ = new MissionControls(document_, files_, view_, statusBar(), [this] { return worker_->allRecords(); }, this);
  connect(missions_, &MissionControls::message, this, &MainWindow::showMessage);

  buildActions();
  buildMenus();
  buildToolBars();
  auto* fit = new StatusFit(statusBar());
  status_ = new StatusLabels(statusBar());
  new MissionStatus(document_, feed_, statusBar());
  new SetupWarnings(document_, statusBar());
  // After the alarms, in this order (issue 25): what the operator must see first stays longest; a
  // warning about the setting right after the flight's clearance and time (its long line elides).
  for (const char* name : {"clearanceLabel", "timeLabel", "setupWarningsLabel", "missionLengthLabel", "missionLabel", "pointerLabel", "contractionLabel",
                           "positionLabel", "attitudeLabel", "geoOriginLabel", "rateLabel"})
    fit->add(statusBar()->findChild<FitLabel*>(QLatin1String(name)));
  // The one path from the document to the simulation.
  connect(document_, &ScenarioDocument::changed, this,
          [this](const ChangeSet& changes) { worker_->applyScenario(document_->scenario(), changes); });
  // A finished run flew the old path: after a path edit its trail would belong to no path on screen.
  connect(document_, &ScenarioDocument::referenceChanged, this, [this] { if (feed_->snapshot().finished) worker_->reset(); });

  connect(view_, &SceneView::interactionChanged, plots_, &PlotsPanel::setHeld);
  connect(view_, &SceneView::statusMessage, this, [this](const QString& m) { showMessage(m, 8000); });
  connect(panel_, &SidePanel::message, this, [this](const QString& m) { showMessage(m, 8000); });
  connect(panel_, &SidePanel::restartApplied, this, [this] { worker_->start(); });  // a restarted run plays
  connect(document_, &ScenarioDocument::editRefused, this, [this](const QString& m) { showMessage(m, 12000); });
  connect(document_, &ScenarioDocument::modifiedChanged, this, &MainWindow::refreshTitle);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, &MainWindow::refreshTitle);
  connect(files_, &DocumentFiles::titleChanged, this, &MainWindow::refreshTitle);

  // The display tick: the feed reads the newest published state at the display rate.
  connect(feed_, &RecordFeed::updated, this, &MainWindow::showSnapshot);
  connect(feed_, &RecordFeed::ticked, this,
          [this] { status_->showRate(StatusText::rate(realTimeFactor_, view_->framesPerSecond())); });
  feed_->start(16);

  refreshTitle();
  if (!restoreWindowLayout(this, speed_)) resize(1400, 880);
  fitWindowToScreen(this);
  showMessage(view_->activeMode()->hint(), 10000);
}

void MainWindow::buildDocks(const mpc::Scenario& scenario) {
  panel_ = new SidePanel(document_, this);
  QDockWidget* settings = makeDock(this, tr("Settings"), "settingsDock", panel_, false, 0);  // it scrolls itself
  settings->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::RightDockWidgetArea, settings);

  // The plots sit on the other side of the view, so that the settings and the curves they change are both in sight.
  plots_ = new PlotsPanel(this);
  plotsDock_ = makeDock(this, tr("Plots"), "plotsDock", plots_, true, 236);
  addDockWidget(Qt::LeftDockWidgetArea, plotsDock_);
  // Open from the start: every chart repaint makes Qt compose the whole window again with the GL
  // view, and with the dock open the view still orbits at 60 fps or more flying at 5x on a
  // software renderer (docs/measurements.md, frame rate). Its charts hold still while a mouse
  // button is held in the view.
  plots_->setScenario(scenario);
  plots_->start(feed_);

  // Kept runs to compare, under the view: a table wants width more than height.
  library_ = new RunLibrary(this);
  runner_ = new BatchRunner(this);
  compare_ = new ComparePanel(library_, this);
  compareDock_ = makeDock(this, tr("Compare runs"), "compareDock", compare_, false, 0);
  addDockWidget(Qt::BottomDockWidgetArea, compareDock_);
  compareDock_->hide();

  // The waypoints and obstacles as rows, under the view (the rows want width). Closed at first,
  // so the view keeps its size; then as the operator left it (the dock's toggle, its close button).
  table_ = new MissionTable(document_, this);
  tableDock_ = makeDock(this, tr("Mission table"), "missionTableDock", table_, false, 0);
  addDockWidget(Qt::BottomDockWidgetArea, tableDock_);
  // One bottom area, two tabs: each table gets the area's whole height (issue 25: with both open
  // side by side the mission table showed three rows).
  tabifyDockWidget(compareDock_, tableDock_);
  tableDock_->setVisible(QSettings().value(QLatin1String(kTableDockKey), false).toBool());
  // Only what the operator does in a shown window: closing or destroying the window hides the dock too.
  connect(tableDock_->toggleViewAction(), &QAction::toggled, this, [this](bool open) {
    if (isVisible()) QSettings().setValue(QLatin1String(kTableDockKey), open);
  });
  connect(table_, &MissionTable::message, this, [this](const QString& m) { showMessage(m, 8000); });
}

void MainWindow::configureSurfaceFormat() {
  // OSG draws with fixed-function GL: a core profile renders nothing.
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setProfile(QSurfaceFormat::CompatibilityProfile);
  format.setVersion(2, 1);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  QSurfaceFormat::setDefaultFormat(format);
}

MainWindow::~MainWindow() {
  // The docks are hidden as they go: that is no operator closing the mission table.
  disconnect(tableDock_->toggleViewAction(), nullptr, this, nullptr);
  feed_->stop();
  worker_.reset();  // joins the simulation thread before the widgets go
}

QAction* MainWindow::action(const QString& objectName) const { return findChild<QAction*>(objectName); }

void MainWindow::showMessage(const QString& rich, int timeoutMs) {
  StatusFit::of(statusBar())->showMessage(StatusText::plainText(rich), timeoutMs);  // elided to fit, whole in the tooltip
}

void MainWindow::pollSimulation() { feed_->poll(); }

void MainWindow::showSnapshot(const SimSnapshot& s, const std::vector<mpc::SampleRecord>& fresh) {
  realTimeFactor_ = s.running ? s.realTimeFactor : 0.0;
  if (s.finished && !finished_)
    showMessage(StatusText::finished(s.time, MissionStatus::distanceToGoal(s.scenario, s.state.position)), 15000);
  finished_ = s.finished;
  view_->applySnapshot(s, fresh);
  if (s.running != running_) {
    running_ = s.running;
    startPause_->setText(running_ ? tr("Pause") : tr("Start"));
    startPause_->setIcon(style()->standardIcon(running_ ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  }
  status_->show(StatusText::badges(s));
  if (!s.error.empty()) StatusFit::of(statusBar())->showMessage(StatusText::stopped(s.error), 0);
  view_->setHudText(StatusText::liveHud(s, static_cast<SimSpeed>(speed_->currentData().toInt())));
  // An edit while replaying republished the live state: the replayed sample stays in view.
  if (replay_->replaying()) replay_->scrubTo(timeline_->cursor());
}

void MainWindow::showComparison() {
  const bool first = !compareDock_->isVisible();
  compareDock_->show();
  compareDock_->raise();  // its tab in front of the mission table's
  plotsDock_->show();
  // A few rows are what a comparison holds: the 3D view keeps the height.
  if (first) resizeDocks({compareDock_}, {170}, Qt::Vertical);
}

void MainWindow::refreshTitle() {
  setWindowTitle(files_->windowTitle());
  setWindowModified(document_->isModified());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  compareController_->setAskBeforeReplacing(false);  // closing is no replacement; the runs go with the window
  const bool go = files_->maybeDiscardChanges();
  compareController_->setAskBeforeReplacing(true);
  if (!go) {
    event->ignore();
    return;
  }
  files_->finish();  // a clean exit: nothing left to restore
  saveWindowLayout(this, speed_);
  event->accept();
}

}  // namespace mpcui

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
#include "ui/status/mission_status.hpp"
#include "ui/status/status_labels.hpp"
#include "ui/status/status_text.hpp"
#include "ui/table/mission_table.hpp"
#include "ui/view/edit_mode.hpp"
#include "ui/view/placement_controls.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/timeline_bar.hpp"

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
  status_ = new StatusLabels(statusBar());
  new MissionStatus(document_, feed_, statusBar());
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
  resize(1400, 880);
  showMessage(view_->activeMode()->hint(), 10000);
}

void MainWindow::buildDocks(const mpc::Scenario& scenario) {
  panel_ = new SidePanel(document_, this);
  QDockWidget* settings = makeDock(this, tr("Settings"), "settingsDock", panel_, false, 0);  // it scrolls itself
  settings->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::RightDockWidgetArea, settings);

  // The plots sit on the other side of the view, so that the settings and the curves they change are both in sight.
  plots_ = new PlotsPanel(this);
  plotsDock_ = makeDock(this, tr("Plots"), "plotsDock", plots_, true, 340);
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
  const QString text = StatusText::plainText(rich);
  statusBar()->showMessage(text, timeoutMs);
  statusBar()->setToolTip(text);  // whole, where a long message is cut off by the window's width
}

void MainWindow::buildActions() {
  auto make = [this](const QString& name, const QString& text, const QKeySequence& key, const QString& tip, auto slot) {
    auto* a = new QAction(text, this);
    a->setObjectName(name);
    if (!key.isEmpty()) a->setShortcut(key);
    a->setToolTip(key.isEmpty() ? tip : QStringLiteral("%1 (%2)").arg(tip, key.toString(QKeySequence::NativeText)));
    a->setStatusTip(tip);
    connect(a, &QAction::triggered, this, slot);
    addAction(a);  // shortcuts work while the focus is anywhere in the window
    return a;
  };
  make("new", tr("&New"), QKeySequence::New, tr("Start from an empty scenario (straight path, no obstacles)"),
       [this] { files_->newScenario(); });
  make("open", tr("&Open\xE2\x80\xA6"), QKeySequence::Open, tr("Open a scenario file (JSON)"),
       [this] { files_->openDialog(); });
  make("save", tr("&Save"), QKeySequence::Save, tr("Save the scenario"), [this] { files_->save(); });
  make("saveAs", tr("Save &As\xE2\x80\xA6"), QKeySequence::SaveAs, tr("Save the scenario under a new name"),
       [this] { files_->saveAs(); });
  make("exportCsv", tr("Export Run as &CSV\xE2\x80\xA6"), QKeySequence(), tr("Write every sample of the current run"),
       [this] { exports_->exportRunCsvDialog(); });
  make("exportPlots", tr("Export P&lots\xE2\x80\xA6"), QKeySequence(),
       tr("Save every plot of the run as a PNG image or an SVG drawing"), [this] { exports_->exportPlotsDialog(); });
  make("exportPng", tr("Export View as &PNG\xE2\x80\xA6"), QKeySequence(), tr("Save an image of the 3D view"),
       [this] { exports_->exportViewPngDialog(); });
  make("keepRun", tr("&Keep Current Run"), QKeySequence(Qt::CTRL | Qt::Key_K),
       tr("Add the run in the view to the comparison"), [this] { compareController_->keepCurrentRun(); });
  make("flyModes", tr("Fly Every &Mode"), QKeySequence(Qt::CTRL | Qt::Key_M),
       tr("Fly the scenario without avoidance, with penalty terms and with constraints, and compare"),
       [this] { compareController_->flyEveryMode(); });
  make("figure2", tr("Paper Figure &2"), QKeySequence(),
       tr("The paper's figure 2: penalty terms, the sphere only, then both obstacles"),
       [this] { compareController_->flyPaperFigure(2); });
  make("figure3", tr("Paper Figure &3"), QKeySequence(),
       tr("The paper's figure 3: state constraints, the sphere only, then both obstacles"),
       [this] { compareController_->flyPaperFigure(3); });
  make("paperVsDefaults", tr("Paper Settings vs &Defaults"), QKeySequence(),
       tr("Fly the open scenario with the paper's literal settings and with the defaults, and compare"),
       [this] { compareController_->flyPaperSettingsVsDefaults(); });
  make("exportComparison", tr("&Export Comparison as CSV\xE2\x80\xA6"), QKeySequence(),
       tr("Write the comparison table, one row per kept run"),
       [this] { compareController_->exportComparisonCsvDialog(); });
  make("sweep", tr("S&weep\xE2\x80\xA6"), QKeySequence(),
       tr("Fly a grid over one or two settings of the open scenario and tabulate the outcomes (as mpc-sim --sweep)"),
       [this] { compareController_->openSweep(); });
  make("saveComparison", tr("&Save Comparison\xE2\x80\xA6"), QKeySequence(),
       tr("Keep the kept runs in a file: their names and every setting (opening flies them again)"),
       [this] { compareController_->saveComparisonDialog(); });
  make("openComparison", tr("&Open Comparison\xE2\x80\xA6"), QKeySequence(),
       tr("Fly the runs of a saved comparison again and keep them"),
       [this] { compareController_->openComparisonDialog(); });
  make("monteCarlo", tr("Monte &Carlo\xE2\x80\xA6"), QKeySequence(), tr("Fly N realisations of the uncertain world: "
       "collision odds and clearances"), [this] { compareController_->openMonteCarlo(); });
  make("quit", tr("&Quit"), QKeySequence::Quit, tr("Close the planner"), [this] { close(); });

  startPause_ =
      make("startPause", tr("Start"), QKeySequence(Qt::Key_Space), tr("Start or pause the simulation"), [this] {
        replay_->goLive();
        worker_->toggleRun();
      });
  startPause_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  auto* step = make("step", tr("Step"), QKeySequence(Qt::Key_S), tr("Advance one control period (the sample time Ts, 0.1 s by default) and pause"), [this] {
    replay_->goLive();
    worker_->stepOnce();
  });
  step->setIcon(style()->standardIcon(QStyle::SP_MediaSkipForward));
  auto* reset = make("reset", tr("Reset"), QKeySequence(Qt::Key_R), tr("Back to t = 0, keeping every setting"),
                     [this] { worker_->reset(); });
  reset->setIcon(style()->standardIcon(QStyle::SP_MediaSkipBackward));

  SceneView* v = view_;
  make("fit", tr("&Fit All"), Qt::Key_F, tr("Frame the whole scene"), [v] { v->fitAll(); })->setIcon(icons::fitView());
  make("viewTop", tr("&Top"), Qt::Key_T, tr("Look down as on a map: x (north) up, y (east) right"), [v] { v->viewTop(); })
      ->setIcon(icons::topView());
  make("viewSide", tr("&Side"), Qt::SHIFT | Qt::Key_S, tr("From the side: x right, altitude up"), [v] { v->viewSide(); })
      ->setIcon(icons::sideView());
  make("viewIso", tr("&Iso"), Qt::Key_I, tr("Oblique view from above"), [v] { v->viewIso(); })->setIcon(icons::isoView());
  QAction* ortho = make("ortho", tr("&Parallel Projection"), QKeySequence(Qt::Key_P),
                        tr("Parallel (orthographic) projection; Top and Side switch it on, Iso off"),
                        [this](bool on) { view_->setOrthographic(on); });
  ortho->setCheckable(true);
  ortho->setChecked(view_->orthographic());
  connect(view_, &SceneView::projectionChanged, ortho, [ortho](bool on) {
    const QSignalBlocker block(ortho);
    ortho->setChecked(on);
  });
  make("delete", tr("&Delete Selected"), QKeySequence(Qt::Key_Delete), tr("Remove the selected obstacle or waypoint"),
       [this] { view_->activeMode()->deleteSelection(); });

  addUndoActions(this, document_->undoStack());  // with the fields' Ctrl+Z handed over (UndoKeyFilter)

  tools_ = new QActionGroup(this);
  tools_->setExclusive(true);
  const struct {
    const char* name;
    QString text;
    QIcon icon;
    SceneView::Tool tool;
    Qt::Key key;
  } tools[] = {
      {"toolSelect", tr("Select / move"), icons::selectTool(), SceneView::Tool::SelectMove, Qt::Key_1},
      {"toolPath", tr("Edit path"), icons::pathTool(), SceneView::Tool::EditPath, Qt::Key_2},
      {"toolSphere", tr("Place sphere"), icons::sphereTool(), SceneView::Tool::PlaceSphere, Qt::Key_3},
      {"toolCylinder", tr("Place cylinder"), icons::cylinderTool(), SceneView::Tool::PlaceCylinder, Qt::Key_4}};
  for (const auto& t : tools) {
    auto* a = new QAction(t.icon, t.text, tools_);
    a->setObjectName(QLatin1String(t.name));
    a->setCheckable(true);
    a->setShortcut(QKeySequence(t.key));
    a->setToolTip(QStringLiteral("%1 (%2)").arg(t.text, QKeySequence(t.key).toString()));
    const SceneView::Tool tool = t.tool;
    connect(a, &QAction::triggered, this, [this, tool] { view_->setTool(tool); });
    addAction(a);
    if (tool == view_->tool()) a->setChecked(true);
  }
  connect(view_, &SceneView::toolChanged, this,
          [this](SceneView::Tool tool) { tools_->actions().at(static_cast<int>(tool))->setChecked(true); });
}

void MainWindow::buildMenus() {
  // A menu of the named actions; "-" is a separator.
  auto menu = [this](const QString& title, std::initializer_list<const char*> names) {
    QMenu* m = menuBar()->addMenu(title);
    for (const char* name : names) {
      if (QLatin1String(name) == QLatin1String("-"))
        m->addSeparator();
      else
        m->addAction(action(QLatin1String(name)));
    }
    return m;
  };
  QMenu* file = menu(tr("&File"), {"new", "open", "importMission", "save", "saveAs", "-", "exportCsv", "exportPng",
                                   "exportPlots", "exportMission", "-", "quit"});
  files_->setRecentMenu(new QMenu(tr("Open &Recent"), file));
  file->insertMenu(action("save"), files_->recentMenu());
  QMenu* edit = menu(tr("&Edit"), {"undo", "redo", "-"});
  edit->addActions(tools_->actions());
  edit->addSeparator();
  edit->addAction(action("delete"));
  edit->addSeparator();
  edit->addAction(action("geoOrigin"));
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(plotsDock_->toggleViewAction());
  view->addAction(compareDock_->toggleViewAction());
  view->addAction(tableDock_->toggleViewAction());
  tableDock_->toggleViewAction()->setObjectName(QStringLiteral("toggleMissionTable"));
  view->addSeparator();
  view->addActions({action("fit"), action("viewTop"), action("viewSide"), action("viewIso")});
  view->addSeparator();
  view->addAction(action("ortho"));
  menu(tr("&Simulation"), {"startPause", "step", "reset"});
  menu(tr("&Compare"), {"keepRun", "flyModes", "paperVsDefaults", "-", "figure2", "figure3", "-", "monteCarlo", "sweep", "-", "saveComparison", "openComparison", "exportComparison"});
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Controls"), this,
                  [this] { QMessageBox::information(this, tr("Controls"), StatusText::controlsHelp()); });
  help->addAction(tr("&About mpc-planner"), this, [this] { showAbout(this); })->setObjectName(QStringLiteral("about"));
}

void MainWindow::buildToolBars() {
  QToolBar* tools = addToolBar(tr("Tools"));
  tools->setObjectName(QStringLiteral("toolsBar"));
  tools->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  tools->addActions(tools_->actions());
  tools->addSeparator();
  addPlacementControls(tools, view_, document_, [this](const QString& m) { showMessage(m, 12000); });

  QToolBar* run = addToolBar(tr("Simulation"));
  run->setObjectName(QStringLiteral("runBar"));
  run->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  run->addActions({startPause_, action("step"), action("reset")});
  speed_ = new QComboBox(run);
  speed_->setObjectName(QStringLiteral("speed"));
  for (SimSpeed s : {SimSpeed::RealTime, SimSpeed::Double, SimSpeed::Five, SimSpeed::AsFastAsPossible})
    speed_->addItem(StatusText::speedName(s), static_cast<int>(s));
  speed_->setToolTip(tr("Simulated seconds per wall-clock second"));
  connect(speed_, &QComboBox::currentIndexChanged, this,
          [this](int) { worker_->setSpeed(static_cast<SimSpeed>(speed_->currentData().toInt())); });
  run->addWidget(speed_);

  QToolBar* camera = addToolBar(tr("View"));
  camera->setObjectName(QStringLiteral("viewBar"));
  camera->addActions({action("fit"), action("viewTop"), action("viewSide"), action("viewIso")});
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
  if (!s.error.empty()) statusBar()->showMessage(StatusText::stopped(s.error));
  view_->setHudText(StatusText::liveHud(s, static_cast<SimSpeed>(speed_->currentData().toInt())));
  // An edit while replaying republished the live state: the replayed sample stays in view.
  if (replay_->replaying()) replay_->scrubTo(timeline_->cursor());
}

void MainWindow::showComparison() {
  const bool first = !compareDock_->isVisible();
  compareDock_->show();
  plotsDock_->show();
  // A few rows are what a comparison holds: the 3D view keeps the height.
  if (first) resizeDocks({compareDock_}, {170}, Qt::Vertical);
}

void MainWindow::refreshTitle() {
  setWindowTitle(files_->windowTitle());
  setWindowModified(document_->isModified());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!files_->maybeDiscardChanges()) {
    event->ignore();
    return;
  }
  files_->finish();  // a clean exit: nothing left to restore
  event->accept();
}

}  // namespace mpcui

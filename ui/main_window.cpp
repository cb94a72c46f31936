#include "main_window.hpp"

#include <algorithm>
#include <cmath>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QKeySequence>
#include <QLabel>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSettings>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QStyle>
#include <QSurfaceFormat>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>

#include "core/run_csv.hpp"
#include "core/run_summary.hpp"
#include "core/scenario_io.hpp"
#include "ui/compare/batch_runner.hpp"
#include "ui/compare/compare_panel.hpp"
#include "ui/compare/run_library.hpp"
#include "ui/display_frame.hpp"
#include "ui/icons.hpp"
#include "ui/model/autosave.hpp"
#include "ui/model/obstacle_limits.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/range_spin_box.hpp"
#include "ui/panels/side_panel.hpp"
#include "ui/plots/plots_panel.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/view/edit_mode.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/timeline_bar.hpp"

namespace mpcui {

namespace {
constexpr int kMaxRecentFiles = 8;
const char* const kRecentKey = "recentFiles";
const char* const kScenarioFilter = "Scenarios (*.json);;All files (*)";

QString speedName(SimSpeed s) {
  switch (s) {
    case SimSpeed::RealTime: return QStringLiteral("real time");
    case SimSpeed::Double: return QString::fromUtf8("2\xC3\x97");
    case SimSpeed::Five: return QString::fromUtf8("5\xC3\x97");
    case SimSpeed::AsFastAsPossible: return QStringLiteral("as fast as it goes");
  }
  return {};
}

// The same obstacles where the same path goes: runs of one are comparable with runs of the other.
bool sameLayout(const mpc::Scenario& a, const mpc::Scenario& b) {
  if (a.obstacles.size() != b.obstacles.size() || a.reference.waypoints != b.reference.waypoints) return false;
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    const mpc::Obstacle &p = a.obstacles[i], &q = b.obstacles[i];
    if (p.shape != q.shape || p.center != q.center || p.radius != q.radius) return false;
  }
  return true;
}

osg::Vec4 toOsg(const QColor& c) {
  return osg::Vec4(static_cast<float>(c.redF()), static_cast<float>(c.greenF()), static_cast<float>(c.blueF()), 1.0f);
}

void setBadge(QLabel* label, const QString& text, const char* background) {
  label->setText(text);
  label->setStyleSheet(background ? QStringLiteral("QLabel { background: %1; color: white; padding: 0 4px; }")
                                        .arg(QLatin1String(background))
                                  : QStringLiteral("QLabel { padding: 0 4px; }"));
}
}  // namespace

MainWindow::MainWindow(const mpc::Scenario& scenario, const QString& filePath, const QString& displayName,
                       QWidget* parent)
    : QMainWindow(parent) {
  document_ = new ScenarioDocument(this);
  document_->replace(scenario, filePath, displayName);
  worker_ = std::make_unique<SimulationWorker>(scenario);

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
  connect(timeline_, &TimelineBar::scrubbed, this, &MainWindow::scrubTo);
  connect(timeline_, &TimelineBar::liveRequested, this, &MainWindow::goLive);

  panel_ = new SidePanel(document_, this);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(panel_);
  scroll->setWidgetResizable(true);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(panel_->sizeHint().width() + 24);
  auto* dock = new QDockWidget(tr("Settings"), this);
  dock->setObjectName(QStringLiteral("settingsDock"));
  dock->setWidget(scroll);
  dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  // The plots sit on the other side of the view, so that the settings and the curves they
  // change are both in sight.
  plots_ = new PlotsPanel(this);
  auto* plotScroll = new QScrollArea(this);
  plotScroll->setWidget(plots_);
  plotScroll->setWidgetResizable(true);
  plotScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  plotScroll->setMinimumWidth(340);
  plotsDock_ = new QDockWidget(tr("Plots"), this);
  plotsDock_->setObjectName(QStringLiteral("plotsDock"));
  plotsDock_->setWidget(plotScroll);
  addDockWidget(Qt::LeftDockWidgetArea, plotsDock_);
  // Redrawing eight charts costs the software renderer most of its frame budget (measured: 20-30 fps
  // of the 3D view fall to 5-19 while orbiting), so the curves are opt-in: View > Plots.
  plotsDock_->hide();
  plots_->setScenario(scenario);
  plots_->start(worker_.get());

  // Kept runs to compare, under the view: a table wants width more than height.
  library_ = new RunLibrary(this);
  runner_ = new BatchRunner(this);
  compare_ = new ComparePanel(library_, this);
  compareDock_ = new QDockWidget(tr("Compare runs"), this);
  compareDock_->setObjectName(QStringLiteral("compareDock"));
  compareDock_->setWidget(compare_);
  addDockWidget(Qt::BottomDockWidgetArea, compareDock_);
  compareDock_->hide();
  connect(compare_, &ComparePanel::keepCurrentRequested, this, &MainWindow::keepCurrentRun);
  connect(compare_, &ComparePanel::modesRequested, this, &MainWindow::flyEveryMode);
  connect(compare_, &ComparePanel::figureRequested, this, &MainWindow::flyPaperFigure);
  connect(compare_, &ComparePanel::exportRequested, this, &MainWindow::exportComparisonCsvDialog);
  connect(library_, &RunLibrary::changed, this, [this] {
    refreshPlotOverlays();
    refreshOverlays();
    refreshTimeline();
  });
  connect(runner_, &BatchRunner::batchStarted, this,
          [this](int runs) { compare_->setProgress(tr("Flying %n run(s) to the end", nullptr, runs) + QChar(0x2026)); });
  connect(runner_, &BatchRunner::batchFinished, this, &MainWindow::acceptBatch);

  buildActions();
  buildMenus();
  buildToolBars();
  buildStatusBar();
  connectDocumentToWorker();

  connect(view_, &SceneView::interactionChanged, plots_, &PlotsPanel::setHeld);
  connect(view_, &SceneView::statusMessage, this, [this](const QString& m) { statusBar()->showMessage(m, 8000); });
  connect(panel_, &SidePanel::message, this, [this](const QString& m) { statusBar()->showMessage(m, 8000); });
  connect(document_, &ScenarioDocument::editRefused, this, [this](const QString& m) { statusBar()->showMessage(m, 12000); });
  connect(document_, &ScenarioDocument::modifiedChanged, this, &MainWindow::refreshTitle);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, &MainWindow::refreshTitle);
  connect(document_, &ScenarioDocument::scenarioReplaced, this, [this] {
    ++scenarioGeneration_;
    library_->clear();
  });

  // The display tick: read the newest published state at the display rate.
  displayTimer_ = new QTimer(this);
  displayTimer_->setTimerType(Qt::PreciseTimer);
  displayTimer_->setInterval(16);
  connect(displayTimer_, &QTimer::timeout, this, &MainWindow::pollSimulation);
  displayTimer_->start();

  refreshTitle();
  refreshRecentMenu();
  resize(1400, 880);
  statusBar()->showMessage(view_->activeMode()->hint(), 10000);
}

void MainWindow::configureSurfaceFormat() {
  // OSG draws with fixed-function GL: a core profile renders nothing (ui-notes.md).
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setProfile(QSurfaceFormat::CompatibilityProfile);
  format.setVersion(2, 1);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  QSurfaceFormat::setDefaultFormat(format);
}

MainWindow::~MainWindow() {
  displayTimer_->stop();
  worker_.reset();  // joins the simulation thread before the widgets go
}

QAction* MainWindow::action(const QString& objectName) const { return findChild<QAction*>(objectName); }

void MainWindow::buildActions() {
  auto make = [this](const QString& name, const QString& text, const QKeySequence& key, const QString& tip,
                     auto slot) {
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
       [this] { newScenario(); });
  make("open", tr("&Open\xE2\x80\xA6"), QKeySequence::Open, tr("Open a scenario file (JSON)"),
       [this] { openScenarioDialog(); });
  make("save", tr("&Save"), QKeySequence::Save, tr("Save the scenario"), [this] { saveScenario(); });
  make("saveAs", tr("Save &As\xE2\x80\xA6"), QKeySequence::SaveAs, tr("Save the scenario under a new name"),
       [this] { saveScenarioAs(); });
  make("exportCsv", tr("Export Run as &CSV\xE2\x80\xA6"), QKeySequence(), tr("Write every sample of the current run"),
       [this] { exportRunCsvDialog(); });
  make("exportPlots", tr("Export P&lots\xE2\x80\xA6"), QKeySequence(),
       tr("Save every plot of the run as a PNG image or an SVG drawing"), [this] { exportPlotsDialog(); });
  make("exportPng", tr("Export View as &PNG\xE2\x80\xA6"), QKeySequence(), tr("Save an image of the 3D view"),
       [this] { exportViewPngDialog(); });
  make("keepRun", tr("&Keep Current Run"), QKeySequence(Qt::CTRL | Qt::Key_K),
       tr("Add the run in the view to the comparison"), [this] { keepCurrentRun(); });
  make("flyModes", tr("Fly Every &Mode"), QKeySequence(Qt::CTRL | Qt::Key_M),
       tr("Fly the scenario without avoidance, with penalty terms and with constraints, and compare"),
       [this] { flyEveryMode(); });
  make("figure2", tr("Paper Figure &2"), QKeySequence(),
       tr("The paper's figure 2: penalty terms, the sphere only, then both obstacles"), [this] { flyPaperFigure(2); });
  make("figure3", tr("Paper Figure &3"), QKeySequence(),
       tr("The paper's figure 3: state constraints, the sphere only, then both obstacles"), [this] { flyPaperFigure(3); });
  make("exportComparison", tr("&Export Comparison as CSV\xE2\x80\xA6"), QKeySequence(),
       tr("Write the comparison table, one row per kept run"), [this] { exportComparisonCsvDialog(); });
  make("quit", tr("&Quit"), QKeySequence::Quit, tr("Close the planner"), [this] { close(); });

  startPause_ = make("startPause", tr("Start"), QKeySequence(Qt::Key_Space), tr("Start or pause the simulation"),
                     [this] { toggleRun(); });
  startPause_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  auto* step = make("step", tr("Step"), QKeySequence(Qt::Key_S), tr("Advance one control period and pause"), [this] {
    goLive();
    worker_->stepOnce();
  });
  step->setIcon(style()->standardIcon(QStyle::SP_MediaSkipForward));
  auto* reset = make("reset", tr("Reset"), QKeySequence(Qt::Key_R), tr("Back to t = 0, keeping every setting"),
                     [this] { worker_->reset(); });
  reset->setIcon(style()->standardIcon(QStyle::SP_MediaSkipBackward));

  make("fit", tr("&Fit All"), QKeySequence(Qt::Key_F), tr("Frame the whole scene"), [this] { view_->fitAll(); })
      ->setIcon(icons::fitView());
  make("viewTop", tr("&Top"), QKeySequence(Qt::Key_T), tr("Look down: x right, y down the screen"),
       [this] { view_->viewTop(); })
      ->setIcon(icons::topView());
  make("viewSide", tr("&Side"), QKeySequence(Qt::SHIFT | Qt::Key_S), tr("From the side: x right, altitude up"),
       [this] { view_->viewSide(); })
      ->setIcon(icons::sideView());
  make("viewIso", tr("&Iso"), QKeySequence(Qt::Key_I), tr("Oblique view from above"), [this] { view_->viewIso(); })
      ->setIcon(icons::isoView());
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
       [this] {
         QKeyEvent del(QEvent::KeyPress, Qt::Key_Delete, Qt::NoModifier);
         view_->activeMode()->keyPress(&del);
       });

  // The stack's own actions keep their text ("Undo Move sphere #1") and enabled state current.
  QUndoStack* history = document_->undoStack();
  QAction* undo = history->createUndoAction(this, tr("&Undo"));
  undo->setObjectName(QStringLiteral("undo"));
  undo->setShortcuts(QKeySequence::Undo);
  undo->setStatusTip(tr("Undo the last edit of the scenario"));
  addAction(undo);
  QAction* redo = history->createRedoAction(this, tr("&Redo"));
  redo->setObjectName(QStringLiteral("redo"));
  // Both conventions: Ctrl+Shift+Z (and whatever the platform adds) and Ctrl+Y.
  QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
  for (const QKeySequence& k : {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)})
    if (!redoKeys.contains(k)) redoKeys.append(k);
  redo->setShortcuts(redoKeys);
  redo->setStatusTip(tr("Redo the last undone edit"));
  addAction(redo);

  tools_ = new QActionGroup(this);
  tools_->setExclusive(true);
  const struct {
    const char* name;
    QString text;
    QIcon icon;
    SceneView::Tool tool;
    Qt::Key key;
  } tools[] = {{"toolSelect", tr("Select / move"), icons::selectTool(), SceneView::Tool::SelectMove, Qt::Key_1},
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
  connect(view_, &SceneView::toolChanged, this, [this](SceneView::Tool tool) {
    tools_->actions().at(static_cast<int>(tool))->setChecked(true);
  });
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(action("new"));
  file->addAction(action("open"));
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  file->addAction(action("save"));
  file->addAction(action("saveAs"));
  file->addSeparator();
  file->addAction(action("exportCsv"));
  file->addAction(action("exportPng"));
  file->addAction(action("exportPlots"));
  file->addSeparator();
  file->addAction(action("quit"));

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(action("undo"));
  edit->addAction(action("redo"));
  edit->addSeparator();
  edit->addActions(tools_->actions());
  edit->addSeparator();
  edit->addAction(action("delete"));

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(plotsDock_->toggleViewAction());
  view->addAction(compareDock_->toggleViewAction());
  view->addSeparator();
  view->addAction(action("fit"));
  view->addAction(action("viewTop"));
  view->addAction(action("viewSide"));
  view->addAction(action("viewIso"));
  view->addSeparator();
  view->addAction(action("ortho"));

  QMenu* sim = menuBar()->addMenu(tr("&Simulation"));
  sim->addAction(startPause_);
  sim->addAction(action("step"));
  sim->addAction(action("reset"));

  QMenu* compare = menuBar()->addMenu(tr("&Compare"));
  compare->addAction(action("keepRun"));
  compare->addAction(action("flyModes"));
  compare->addSeparator();
  compare->addAction(action("figure2"));
  compare->addAction(action("figure3"));
  compare->addSeparator();
  compare->addAction(action("exportComparison"));

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Controls"), this, [this] {
    QMessageBox::information(
        this, tr("Controls"),
        tr("<b>Camera</b>: left-drag on empty space orbits (Alt+left-drag in any tool), middle-drag pans, "
           "right-drag or the wheel zooms. F fits, T/Shift+S/I are the top/side/iso views.<br>"
           "<b>Tools</b> (1-4): select/move, edit path, place sphere, place cylinder. Shift while dragging "
           "changes altitude. Delete removes the selection, Esc clears it.<br>"
           "<b>Simulation</b>: Space start/pause, S one step, R reset. Edits apply at the next control period.<br>"
           "<b>Frame</b>: the paper's x, y, z with z pointing down; altitude = \xE2\x88\x92z."));
  });
}

void MainWindow::buildToolBars() {
  QToolBar* tools = addToolBar(tr("Tools"));
  tools->setObjectName(QStringLiteral("toolsBar"));
  tools->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  tools->addActions(tools_->actions());
  tools->addSeparator();
  tools->addWidget(new QLabel(tr(" Edit plane altitude "), tools));
  auto* planeAltitude = new RangeSpinBox(tr("Edit plane altitude"), tools);
  planeAltitude_ = planeAltitude;
  planeAltitude_->setObjectName(QStringLiteral("planeAltitude"));
  planeAltitude_->setRange(-limits::kCoordinateMax, limits::kCoordinateMax);
  planeAltitude_->setDecimals(2);
  planeAltitude_->setSingleStep(0.25);
  planeAltitude_->setSuffix(QStringLiteral(" m"));
  planeAltitude_->setKeyboardTracking(false);
  planeAltitude_->setToolTip(tr("Altitude (= \xE2\x88\x92z) of the grid where clicks add waypoints and obstacles. "
                                "0 is the paper's origin plane; its scenario flies at \xE2\x88\x92" "2 m (z = 2)."));
  planeAltitude_->setValue(altitudeFromZ(view_->editPlaneZ()));
  connect(planeAltitude_, &QDoubleSpinBox::valueChanged, this,
          [this](double a) { view_->setEditPlaneZ(zFromAltitude(a)); });
  connect(document_, &ScenarioDocument::scenarioReplaced, this, [this] {
    const QSignalBlocker block(planeAltitude_);
    planeAltitude_->setValue(altitudeFromZ(view_->editPlaneZ()));
  });
  tools->addWidget(planeAltitude_);
  tools->addWidget(new QLabel(tr("  Radius "), tools));
  auto* placementRadius = new RangeSpinBox(tr("Placement radius"), tools);
  placementRadius_ = placementRadius;
  placementRadius_->setObjectName(QStringLiteral("placementRadius"));
  placementRadius_->setRange(limits::kObstacleRadiusMin, limits::kObstacleRadiusMax);
  placementRadius_->setDecimals(2);
  placementRadius_->setSingleStep(0.1);
  placementRadius_->setSuffix(QStringLiteral(" m"));
  placementRadius_->setValue(view_->placementRadius());
  placementRadius_->setToolTip(tr("Radius of a new obstacle placed by a click (a drag sets it instead)."));
  connect(placementRadius_, &QDoubleSpinBox::valueChanged, this, [this](double r) { view_->setPlacementRadius(r); });
  tools->addWidget(placementRadius_);
  for (RangeSpinBox* box : {planeAltitude, placementRadius})
    connect(box, &RangeSpinBox::refused, this, [this](const QString& m) { statusBar()->showMessage(m, 12000); });

  QToolBar* run = addToolBar(tr("Simulation"));
  run->setObjectName(QStringLiteral("runBar"));
  run->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  run->addAction(startPause_);
  run->addAction(action("step"));
  run->addAction(action("reset"));
  speed_ = new QComboBox(run);
  speed_->setObjectName(QStringLiteral("speed"));
  for (SimSpeed s : {SimSpeed::RealTime, SimSpeed::Double, SimSpeed::Five, SimSpeed::AsFastAsPossible})
    speed_->addItem(speedName(s), static_cast<int>(s));
  speed_->setToolTip(tr("Simulated seconds per wall-clock second"));
  connect(speed_, &QComboBox::currentIndexChanged, this,
          [this](int) { worker_->setSpeed(static_cast<SimSpeed>(speed_->currentData().toInt())); });
  run->addWidget(speed_);

  QToolBar* camera = addToolBar(tr("View"));
  camera->setObjectName(QStringLiteral("viewBar"));
  camera->addAction(action("fit"));
  camera->addAction(action("viewTop"));
  camera->addAction(action("viewSide"));
  camera->addAction(action("viewIso"));
}

void MainWindow::buildStatusBar() {
  auto label = [this](const QString& tip) {
    auto* l = new QLabel(this);
    l->setToolTip(tip);
    statusBar()->addPermanentWidget(l);
    return l;
  };
  timeLabel_ = label(tr("Simulated time"));
  timeLabel_->setObjectName(QStringLiteral("timeLabel"));
  positionLabel_ = label(tr("How the last position-MPC solve ended, and its time"));
  positionLabel_->setObjectName(QStringLiteral("positionLabel"));
  attitudeLabel_ = label(tr("How the last attitude-MPC solve ended, and its time"));
  attitudeLabel_->setObjectName(QStringLiteral("attitudeLabel"));
  contractionLabel_ = label(tr("Whether both contractive constraints held at the last sample"));
  contractionLabel_->setObjectName(QStringLiteral("contractionLabel"));
  clearanceLabel_ = label(tr("Distance from the vehicle to the nearest obstacle surface now; red after a collision"));
  clearanceLabel_->setObjectName(QStringLiteral("clearanceLabel"));
  rateLabel_ = label(tr("Simulated seconds per wall second while running, and frames drawn in the last second "
                        "(the view redraws only when something changes)"));
  setBadge(timeLabel_, tr("t = 0.00 s"), nullptr);
}

void MainWindow::connectDocumentToWorker() {
  ScenarioDocument* d = document_;
  SimulationWorker* w = worker_.get();
  connect(d, &ScenarioDocument::obstaclesChanged, this, [d, w] { w->setObstacles(d->scenario().obstacles); });
  connect(d, &ScenarioDocument::referenceChanged, this, [d, w] { w->setReference(d->scenario().reference); });
  connect(d, &ScenarioDocument::avoidanceChanged, this, [d, w] { w->setAvoidance(d->scenario().avoidance); });
  connect(d, &ScenarioDocument::positionParamsChanged, this, [d, w] { w->setPositionParams(d->scenario().positionMpc); });
  connect(d, &ScenarioDocument::attitudeParamsChanged, this, [d, w] { w->setAttitudeParams(d->scenario().attitudeMpc); });
  connect(d, &ScenarioDocument::detectionRangeChanged, this, [d, w] { w->setDetectionRange(d->scenario().detectionRange); });
  connect(d, &ScenarioDocument::durationChanged, this, [d, w] { w->setDuration(d->scenario().duration); });
  connect(d, &ScenarioDocument::structureChanged, this, [d, w] {
    const mpc::Scenario& s = d->scenario();
    w->restartWithStructure(s.sampleTime, s.positionMpc.horizon, s.attitudeMpc.horizon);
  });
  connect(d, &ScenarioDocument::scenarioReplaced, this, [d, w] { w->replaceScenario(d->scenario()); });
}

void MainWindow::toggleRun() {
  goLive();
  worker_->toggleRun();
}

void MainWindow::pollSimulation() {
  SimSnapshot s;
  if (!worker_->snapshotIfNewer(&snapshotVersion_, &s)) {
    rateLabel_->setText(tr("%1\xC3\x97 real time \xC2\xB7 %2 fps").arg(realTimeFactor_, 0, 'f', 1).arg(view_->framesPerSecond(), 0, 'f', 0));
    return;
  }
  realTimeFactor_ = s.running ? s.realTimeFactor : 0.0;
  if (s.finished && !finished_)
    statusBar()->showMessage(tr("Run finished at t = %1 s: Start runs it again from t = 0, File \xE2\x96\xB8 Export Run "
                                "as CSV saves it.").arg(s.time, 0, 'f', 2), 15000);
  finished_ = s.finished;
  if (s.runId != shownRunId_) {
    shownRunId_ = s.runId;
    shownRecords_ = 0;
    runRecords_.clear();
    goLive();
  }
  std::vector<mpc::SampleRecord> fresh = worker_->recordsSince(s.runId, shownRecords_);
  // Records published after this snapshot wait for the next tick, so that the trail never runs
  // ahead of the vehicle.
  const size_t wanted = static_cast<size_t>(s.recordCount) > shownRecords_ ? s.recordCount - shownRecords_ : 0;
  if (fresh.size() > wanted) fresh.resize(wanted);
  shownRecords_ += fresh.size();
  runRecords_.insert(runRecords_.end(), fresh.begin(), fresh.end());
  detectionRange_ = s.scenario.detectionRange;
  if (s.running) goLive();  // started again: the replay gives way to the flight
  view_->applySnapshot(s, fresh);
  refreshTimeline();

  if (s.running != running_) {
    running_ = s.running;
    startPause_->setText(running_ ? tr("Pause") : tr("Start"));
    startPause_->setIcon(style()->standardIcon(running_ ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  }

  setBadge(timeLabel_, tr("t = %1 / %2 s").arg(s.time, 0, 'f', 2).arg(s.scenario.duration, 0, 'f', 1), nullptr);
  if (s.haveRecord) {
    const mpc::SampleRecord& r = s.last;
    auto bad = [](mpc::SolveStatus st) { return st == mpc::SolveStatus::Infeasible || st == mpc::SolveStatus::Fallback; };
    setBadge(positionLabel_,
             tr("position: %1 %2 ms").arg(QLatin1String(mpc::toString(r.positionStatus))).arg(r.positionSolveMs, 0, 'f', 1),
             bad(r.positionStatus) ? "#b35a00" : nullptr);
    setBadge(attitudeLabel_,
             tr("attitude: %1 %2 ms").arg(QLatin1String(mpc::toString(r.attitudeStatus))).arg(r.attitudeSolveMs, 0, 'f', 1),
             bad(r.attitudeStatus) ? "#b35a00" : nullptr);
    setBadge(contractionLabel_,
             r.contractionOk() ? tr("contraction held")
                               : tr("contraction relaxed (%1%2)")
                                     .arg(r.positionContractionOk ? "" : "position")
                                     .arg(r.attitudeContractionOk ? "" : (r.positionContractionOk ? "attitude" : ", attitude")),
             r.contractionOk() ? nullptr : "#b35a00");
    const QString clearance = std::isfinite(r.minClearance) ? tr("%1 m").arg(r.minClearance, 0, 'f', 3) : tr("\xE2\x88\x9E");
    if (s.collision)
      setBadge(clearanceLabel_, tr("COLLISION (min %1 m) \xC2\xB7 clearance %2").arg(s.minClearance, 0, 'f', 3).arg(clearance),
               "#c0392b");
    else
      setBadge(clearanceLabel_, tr("clearance %1").arg(clearance), nullptr);
  } else {
    setBadge(positionLabel_, tr("position: \xE2\x80\x94"), nullptr);
    setBadge(attitudeLabel_, tr("attitude: \xE2\x80\x94"), nullptr);
    setBadge(contractionLabel_, tr("contraction: \xE2\x80\x94"), nullptr);
    setBadge(clearanceLabel_, tr("clearance: \xE2\x80\x94"), nullptr);
  }
  rateLabel_->setText(tr("%1\xC3\x97 real time \xC2\xB7 %2 fps").arg(realTimeFactor_, 0, 'f', 1).arg(view_->framesPerSecond(), 0, 'f', 0));
  if (!s.error.empty()) statusBar()->showMessage(tr("Simulation stopped: %1").arg(QString::fromStdString(s.error)));

  const QString state = !s.error.empty() ? tr("stopped on an error")
                        : s.finished     ? tr("finished")
                        : s.running      ? tr("running, %1").arg(speedName(static_cast<SimSpeed>(speed_->currentData().toInt())))
                                         : tr("paused");
  int detected = 0;
  for (bool b : s.detected) detected += b;
  const QString known = std::isfinite(s.scenario.detectionRange)
                            ? tr("obstacles detected: %1/%2 (range %3 m)").arg(detected).arg(s.detected.size()).arg(s.scenario.detectionRange)
                            : tr("%1 obstacle(s), all known").arg(s.scenario.obstacles.size());
  view_->setHudText(tr("t = %1 s  \xC2\xB7  %2  \xC2\xB7  avoidance: %3  \xC2\xB7  %4%5")
                        .arg(s.time, 0, 'f', 2)
                        .arg(state)
                        .arg(QLatin1String(mpc::toString(s.scenario.avoidance)))
                        .arg(known)
                        .arg(s.collision ? tr("  \xC2\xB7  COLLISION") : QString()));
  // An edit while replaying republished the live state: the replayed sample stays in view.
  if (timeline_->replaying()) scrubTo(timeline_->cursor());
}

// ---------------------------------------------------------------------------------------------
// Replay

const mpc::SampleRecord* MainWindow::timelineSample(int sample) const {
  if (sample < 0) return nullptr;
  const auto k = static_cast<size_t>(sample);
  if (k < runRecords_.size()) return &runRecords_[k];
  for (const KeptRun& kept : library_->runs())
    if (kept.visible && k < kept.run.records.size()) return &kept.run.records[k];
  return nullptr;
}

void MainWindow::refreshTimeline() {
  // The current run and the shown kept runs: right after a figure is flown there is no current
  // run yet, and its runs are what the operator wants to scrub through.
  size_t length = runRecords_.size();
  for (const KeptRun& kept : library_->runs())
    if (kept.visible) length = std::max(length, kept.run.records.size());
  const int n = static_cast<int>(length);
  const mpc::SampleRecord* last = timelineSample(n - 1);
  timeline_->setRunLength(n, last ? last->t : 0.0, document_->scenario().duration);
}

void MainWindow::scrubTo(int sample) {
  const mpc::SampleRecord* at = timelineSample(sample);
  if (!at) return;
  if (worker_->snapshot().running) {
    // The operator took the timeline: the flight stops where it is, and the pause is applied
    // before the next poll so that no newer sample pulls the view back to live.
    worker_->pause();
    worker_->waitUntilIdle(2000);
  }
  timeline_->showSample(sample, at->t);
  plots_->setCursor(at->t);
  refreshOverlays();
  if (static_cast<size_t>(sample) < runRecords_.size()) {
    view_->showReplay(*at, worker_->planAt(shownRunId_, static_cast<size_t>(sample)), detectionRange_);
    showReplayHud(*at);
  } else {
    // Past the current run's end only the kept runs' markers move; the vehicle stays where it is.
    view_->setHudText(tr("replay t = %1 s  \xC2\xB7  kept runs at their dots  \xC2\xB7  Live: back to the flight")
                          .arg(at->t, 0, 'f', 2));
  }
}

void MainWindow::goLive() {
  if (!timeline_->replaying()) return;
  timeline_->showLive();
  plots_->setCursor(std::nullopt);
  refreshOverlays();
  // The next poll redraws the live state, even when nothing new was published.
  snapshotVersion_ = 0;
}

void MainWindow::showReplayHud(const mpc::SampleRecord& r) {
  const QString clearance = std::isfinite(r.minClearance) ? tr("%1 m").arg(r.minClearance, 0, 'f', 3) : tr("\xE2\x88\x9E");
  view_->setHudText(tr("replay t = %1 s  \xC2\xB7  position error %2 m  \xC2\xB7  clearance %3  \xC2\xB7  %4  \xC2\xB7  Live: back to the flight")
                        .arg(r.t, 0, 'f', 2)
                        .arg((r.state.position - r.referencePosition).norm(), 0, 'f', 3)
                        .arg(clearance)
                        .arg(r.contractionOk() ? tr("contraction held") : tr("contraction relaxed")));
}

// ---------------------------------------------------------------------------------------------
// Comparison

void MainWindow::showComparison() {
  const bool first = !compareDock_->isVisible();
  compareDock_->show();
  plotsDock_->show();
  // A few rows are what a comparison holds: the 3D view keeps the height.
  if (first) resizeDocks({compareDock_}, {170}, Qt::Vertical);
}

void MainWindow::keepCurrentRun() {
  std::vector<mpc::SampleRecord> records = worker_->allRecords();
  if (records.empty()) {
    statusBar()->showMessage(tr("Nothing to keep yet: start or step the simulation first."), 8000);
    return;
  }
  const SimSnapshot s = worker_->snapshot();
  mpc::RunSummary summary = mpc::summarizeRun(s.scenario, records, 0.0);
  const double end = records.back().t;
  QString label = tr("run %1: %2").arg(++keptRuns_).arg(QLatin1String(mpc::toString(s.scenario.avoidance)));
  if (!s.finished) label += tr(" (to t = %1 s)").arg(end, 0, 'f', 1);
  library_->add(mpc::FinishedRun{label.toStdString(), s.scenario, std::move(records), std::move(summary)}, label);
  showComparison();
  statusBar()->showMessage(tr("Kept %1 for comparison").arg(label), 8000);
}

void MainWindow::flyEveryMode() {
  const mpc::Scenario& scenario = document_->scenario();
  const std::string invalid = mpc::validateScenario(scenario);
  if (!invalid.empty()) {
    showError(tr("Cannot fly the scenario"), tr("The scenario is not valid: %1").arg(QString::fromStdString(invalid)));
    return;
  }
  std::vector<mpc::RunRequest> requests;
  for (mpc::AvoidanceMode mode : {mpc::AvoidanceMode::None, mpc::AvoidanceMode::Penalty, mpc::AvoidanceMode::Constraints}) {
    mpc::RunRequest r{std::string("mode: ") + mpc::toString(mode), scenario};
    r.scenario.avoidance = mode;
    requests.push_back(std::move(r));
  }
  startBatch(std::move(requests));
}

void MainWindow::flyPaperFigure(int figure) {
  const mpc::Scenario paper = mpc::paperScenario();
  if (!sameLayout(document_->scenario(), paper)) {
    // The figure is the paper's: its runs are compared on its scenario, which opens first.
    if (!maybeDiscardChanges()) return;
    document_->replace(paper, QString(), tr("paper scenario"));
    statusBar()->showMessage(tr("Opened the paper's scenario for figure %1").arg(figure), 8000);
  }
  startBatch(mpc::paperFigureRuns(figure, paper));
}

void MainWindow::startBatch(std::vector<mpc::RunRequest> requests) {
  if (requests.empty()) return;
  batchGenerations_.push_back(scenarioGeneration_);
  showComparison();
  runner_->start(std::move(requests));
}

void MainWindow::acceptBatch(const std::vector<mpc::FinishedRun>& runs) {
  const std::uint64_t generation = batchGenerations_.empty() ? 0 : batchGenerations_.front();
  if (!batchGenerations_.empty()) batchGenerations_.pop_front();
  if (runner_->pendingRuns() == 0) compare_->setProgress(QString());
  if (generation != scenarioGeneration_) {
    statusBar()->showMessage(tr("%n run(s) of the previous scenario left out of the comparison", nullptr,
                                static_cast<int>(runs.size())), 8000);
    return;
  }
  for (const mpc::FinishedRun& r : runs) library_->add(r, QString::fromStdString(r.label));
}

void MainWindow::exportComparisonCsvDialog() {
  const QString path = askSavePath(tr("Export comparison"), QString(), tr("CSV (*.csv)"));
  if (!path.isEmpty()) exportComparisonCsv(path);
}

bool MainWindow::exportComparisonCsv(const QString& path) {
  if (library_->empty()) {
    showError(tr("Nothing to export"), tr("No run is kept for comparison yet."));
    return false;
  }
  std::vector<mpc::SummaryRow> rows;
  for (const KeptRun& k : library_->runs()) rows.push_back({{k.label.toStdString()}, k.run.summary});
  std::string error;
  if (!mpc::writeSummaryCsv({"run"}, rows, path.toStdString(), &error)) {
    showError(tr("Cannot export the comparison"), QString::fromStdString(error));
    return false;
  }
  statusBar()->showMessage(tr("Wrote %n run(s) to %1", nullptr, static_cast<int>(rows.size())).arg(QDir::toNativeSeparators(path)), 8000);
  return true;
}

void MainWindow::refreshPlotOverlays() {
  std::vector<PlotsPanel::Overlay> overlays;
  for (const KeptRun& k : library_->runs())
    if (k.visible) overlays.push_back({k.label, k.colour, k.run.records});
  plots_->setOverlays(overlays);
}

void MainWindow::refreshOverlays() {
  std::optional<double> cursor;
  if (const mpc::SampleRecord* at = timelineSample(timeline_->cursor()); at && timeline_->replaying()) cursor = at->t;
  std::vector<OverlayPath> paths;
  for (const KeptRun& k : library_->runs()) {
    if (!k.visible) continue;
    OverlayPath path{toOsg(k.colour), {}, std::nullopt};
    path.points.reserve(k.run.records.size());
    for (const mpc::SampleRecord& r : k.run.records) {
      path.points.push_back(r.state.position);
      if (cursor && r.t <= *cursor + 1e-9) path.marker = r.state.position;
    }
    paths.push_back(std::move(path));
  }
  view_->setOverlays(paths);
}

// ---------------------------------------------------------------------------------------------
// Files

void MainWindow::showError(const QString& title, const QString& text) { QMessageBox::critical(this, title, text); }

bool MainWindow::maybeDiscardChanges() {
  if (!document_->isModified()) return true;
  QMessageBox box(QMessageBox::Warning, tr("Unsaved changes"),
                  tr("%1 has unsaved changes.").arg(documentName()), QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel,
                  this);
  box.setInformativeText(tr("Save them before going on?"));
  box.setDefaultButton(QMessageBox::Save);
  box.setEscapeButton(QMessageBox::Cancel);
  switch (box.exec()) {
    case QMessageBox::Save: return saveScenario();  // a failed or cancelled save keeps everything
    case QMessageBox::Discard: return true;
    default: return false;
  }
}

void MainWindow::newScenario() {
  if (!maybeDiscardChanges()) return;
  mpc::Scenario blank;  // the reference's default straight segment, no obstacles
  document_->replace(blank, QString());
  statusBar()->showMessage(tr("New scenario: add obstacles with the place tools (3, 4)."), 8000);
}

void MainWindow::openScenarioDialog() {
  if (!maybeDiscardChanges()) return;
  const QString path = QFileDialog::getOpenFileName(this, tr("Open scenario"), QFileInfo(document_->filePath()).path(),
                                                    tr(kScenarioFilter));
  if (!path.isEmpty()) openScenarioFile(path);
}

bool MainWindow::openScenarioFile(const QString& path) {
  const mpc::ScenarioLoadResult result = mpc::loadScenarioFile(path.toStdString());
  if (!result.ok) {
    showError(tr("Cannot open scenario"), tr("%1\n\n%2\n\nThe current scenario is kept.")
                                              .arg(QDir::toNativeSeparators(path), QString::fromStdString(result.error)));
    return false;
  }
  document_->replace(result.scenario, path);
  addRecentFile(path);
  QString msg = tr("Opened %1").arg(QFileInfo(path).fileName());
  if (!result.warnings.empty())
    msg += tr(" (%1 warning(s): %2)").arg(result.warnings.size()).arg(QString::fromStdString(result.warnings.front()));
  statusBar()->showMessage(msg, 10000);
  return true;
}

bool MainWindow::saveScenario() {
  if (document_->filePath().isEmpty()) return saveScenarioAs();
  return saveScenarioFile(document_->filePath());
}

QString MainWindow::askSavePath(const QString& title, const QString& start, const QString& filters) {
  QString chosen;
  QString path = QFileDialog::getSaveFileName(this, title, start, filters, &chosen);
  if (path.isEmpty() || !QFileInfo(path).suffix().isEmpty()) return path;
  // No suffix typed: the chosen filter's ("All files (*)" has none: the first filter's).
  static const QRegularExpression extension(QStringLiteral("\\*\\.(\\w+)"));
  QRegularExpressionMatch m = extension.match(chosen);
  if (!m.hasMatch()) m = extension.match(filters);
  return m.hasMatch() ? path + QLatin1Char('.') + m.captured(1) : path;
}

bool MainWindow::saveScenarioAs() {
  const QString path = askSavePath(tr("Save scenario"), document_->filePath(), tr(kScenarioFilter));
  return !path.isEmpty() && saveScenarioFile(path);
}

bool MainWindow::saveScenarioFile(const QString& path) {
  const std::string invalid = mpc::validateScenario(document_->scenario());
  if (!invalid.empty()) {
    showError(tr("Cannot save scenario"), tr("The scenario is not valid: %1").arg(QString::fromStdString(invalid)));
    return false;
  }
  std::string error;
  if (!mpc::saveScenarioFile(document_->scenario(), path.toStdString(), &error)) {
    showError(tr("Cannot save scenario"), tr("%1\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(error)));
    return false;
  }
  document_->setFilePath(path);
  document_->setModified(false);
  addRecentFile(path);
  refreshTitle();
  statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 8000);
  return true;
}

void MainWindow::exportRunCsvDialog() {
  const QString path = askSavePath(tr("Export run"), QString(), tr("CSV (*.csv)"));
  if (!path.isEmpty()) exportRunCsv(path);
}

bool MainWindow::exportRunCsv(const QString& path) {
  const std::vector<mpc::SampleRecord> records = worker_->allRecords();
  if (records.empty()) {
    showError(tr("Nothing to export"), tr("The current run has no samples yet: start or step the simulation first."));
    return false;
  }
  std::string error;
  if (!mpc::writeRunCsv(records, path.toStdString(), &error)) {
    showError(tr("Cannot export run"), tr("%1\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(error)));
    return false;
  }
  statusBar()->showMessage(tr("Wrote %1 samples to %2").arg(records.size()).arg(QDir::toNativeSeparators(path)), 8000);
  return true;
}

void MainWindow::exportViewPngDialog() {
  const QString path = askSavePath(tr("Export view"), QString(), tr("PNG images (*.png)"));
  if (!path.isEmpty()) exportViewPng(path);
}

void MainWindow::exportPlotsDialog() {
  const QString path = askSavePath(tr("Export plots"), QString(), tr("PNG images (*.png);;SVG drawings (*.svg)"));
  if (!path.isEmpty()) exportPlots(path);
}

bool MainWindow::reportImageWrite(bool written, const QString& path, const QString& what) {
  if (!written) {
    showError(tr("Cannot export %1").arg(what), tr("Could not write %1").arg(QDir::toNativeSeparators(path)));
    return false;
  }
  statusBar()->showMessage(tr("Saved the %1 to %2").arg(what, QDir::toNativeSeparators(path)), 8000);
  return true;
}

bool MainWindow::exportPlots(const QString& path) {
  const bool svg = QFileInfo(path).suffix().compare(QLatin1String("svg"), Qt::CaseInsensitive) == 0;
  return reportImageWrite(svg ? plots_->exportSvg(path) : plots_->exportPng(path), path, tr("plots"));
}

bool MainWindow::exportPlotsPng(const QString& path) { return reportImageWrite(plots_->exportPng(path), path, tr("plots")); }

bool MainWindow::exportViewPng(const QString& path) {
  const QImage image = view_->renderImage();
  return reportImageWrite(!image.isNull() && image.save(path, "PNG"), path, tr("view"));
}

QStringList MainWindow::recentFiles() const { return QSettings().value(kRecentKey).toStringList(); }

void MainWindow::addRecentFile(const QString& path) {
  QStringList files = recentFiles();
  const QString absolute = QFileInfo(path).absoluteFilePath();
  files.removeAll(absolute);
  files.prepend(absolute);
  while (files.size() > kMaxRecentFiles) files.removeLast();
  QSettings().setValue(kRecentKey, files);
  refreshRecentMenu();
}

void MainWindow::refreshRecentMenu() {
  recentMenu_->clear();
  const QStringList files = recentFiles();
  for (const QString& f : files) {
    recentMenu_->addAction(QFileInfo(f).fileName(), this, [this, f] {
      if (maybeDiscardChanges()) openScenarioFile(f);
    })->setToolTip(f);
  }
  recentMenu_->setEnabled(!files.isEmpty());
}

QString MainWindow::documentName() const {
  return !document_->filePath().isEmpty()      ? QFileInfo(document_->filePath()).fileName()
         : !document_->displayName().isEmpty() ? document_->displayName()
                                                : tr("untitled");
}

void MainWindow::refreshTitle() {
  setWindowTitle(tr("%1[*] \xE2\x80\x94 mpc-planner").arg(documentName()));
  setWindowModified(document_->isModified());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybeDiscardChanges()) {
    event->ignore();
    return;
  }
  if (autosave_) autosave_->finish();  // a clean exit: nothing left to restore
  event->accept();
}

void MainWindow::startAutosave(const QString& directory, int delayMs) {
  if (autosave_) return;
  autosave_ = new Autosave(document_, directory, delayMs, this);
  connect(autosave_, &Autosave::failed, this, [this](const QString& m) { statusBar()->showMessage(m, 15000); });
  if (!autosave_->active()) {
    statusBar()->showMessage(tr("Unsaved edits are not autosaved: %1").arg(autosave_->error()), 15000);
    return;
  }
  const Autosave::Found found = autosave_->found();  // a copy: setting the copy aside clears it
  if (found.kind == Autosave::Found::Kind::Unreadable) {
    const QString aside = autosave_->setAsideUnreadable();
    showError(tr("Cannot restore the autosave"),
              tr("The planner did not exit cleanly last time, but its autosave cannot be read:\n%1\n\n%2\n\nThe "
                 "planner starts with the scenario it was given.")
                  .arg(found.error)
                  .arg(aside.isEmpty() ? tr("It could not be moved aside and was left at %1; this session does "
                                            "not autosave, so as not to overwrite it.")
                                             .arg(QDir::toNativeSeparators(autosave_->filePath()))
                                       : tr("It was moved to %1.").arg(QDir::toNativeSeparators(aside))));
    if (aside.isEmpty()) return;
  } else if (found.kind == Autosave::Found::Kind::Readable) {
    const QString name = !found.documentPath.isEmpty() ? QFileInfo(found.documentPath).fileName()
                         : !found.displayName.isEmpty() ? found.displayName
                                                        : tr("an untitled scenario");
    QMessageBox box(QMessageBox::Question, tr("Restore unsaved changes?"),
                    tr("The planner did not exit cleanly last time. Unsaved changes to %1 were autosaved at %2.")
                        .arg(name, QLocale().toString(found.savedAt, QLocale::ShortFormat)),
                    QMessageBox::NoButton, this);
    box.setInformativeText(tr("Restore them, or discard them and keep the scenario this session opened?"));
    QPushButton* restore = box.addButton(tr("Restore"), QMessageBox::AcceptRole);
    box.addButton(QMessageBox::Discard);
    box.setDefaultButton(restore);
    box.exec();
    if (box.clickedButton() == restore) {
      document_->replace(found.scenario, found.documentPath, found.displayName);
      document_->setModified(true);  // restored, not saved: Save still has work to do
      statusBar()->showMessage(tr("Restored the unsaved changes to %1.").arg(name), 10000);
    } else {
      autosave_->discardFound();
    }
  }
  autosave_->start();
}

}  // namespace mpcui

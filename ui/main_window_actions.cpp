// MainWindow's actions, menus and toolbars (the rest of the window in main_window.cpp).
#include "main_window.hpp"

#include <QAction>
#include <QActionGroup>
#include <QComboBox>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QStyle>
#include <QToolBar>
#include <QToolButton>

#include "ui/compare/compare_controller.hpp"
#include "ui/export/exports.hpp"
#include "ui/help/about.hpp"
#include "ui/icons.hpp"
#include "ui/model/document_files.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/model/undo_key_filter.hpp"
#include "ui/replay/replay_controller.hpp"
#include "ui/sim/simulation_worker.hpp"
#include "ui/status/status_text.hpp"
#include "ui/view/edit_mode.hpp"
#include "ui/view/placement_controls.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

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
  // Ctrl+Shift+S spelled out: QKeySequence::SaveAs is empty where the platform theme has none.
  make("saveAs", tr("Save &As\xE2\x80\xA6"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S), tr("Save the scenario under a new name"),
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
      {"toolCylinder", tr("Place cylinder"), icons::cylinderTool(), SceneView::Tool::PlaceCylinder, Qt::Key_4},
      {"toolBox", tr("Place box"), icons::boxTool(), SceneView::Tool::PlaceBox, Qt::Key_5},
      {"toolPrism", tr("Draw prism"), icons::prismTool(), SceneView::Tool::DrawPrism, Qt::Key_6},
      {"toolFence", tr("Draw fence"), icons::fenceTool(), SceneView::Tool::DrawFence, Qt::Key_7}};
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
  QMenu* file = menu(tr("&File"), {"new", "open", "importMission", "importObstacles", "save", "saveAs", "-", "exportCsv", "exportPng",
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
  // Fitting 1024 px by design: the tools and the camera are icons (named in their tooltips and the
  // Edit and View menus), Start / Pause keeps its word, the fields their short labels.
  QToolBar* tools = addToolBar(tr("Tools"));
  tools->setObjectName(QStringLiteral("toolsBar"));
  tools->setToolButtonStyle(Qt::ToolButtonIconOnly);
  tools->addActions(tools_->actions());
  tools->addSeparator();
  addPlacementControls(tools, view_, document_, [this](const QString& m) { showMessage(m, 12000); });

  QToolBar* run = addToolBar(tr("Simulation"));
  run->setObjectName(QStringLiteral("runBar"));
  run->setToolButtonStyle(Qt::ToolButtonIconOnly);
  run->addActions({startPause_, action("step"), action("reset")});
  if (auto* start = qobject_cast<QToolButton*>(run->widgetForAction(startPause_)))
    start->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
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

}  // namespace mpcui

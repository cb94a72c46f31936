// mpc-planner [SCENARIO.json | MISSION.plan | MISSION.waypoints]: the operator's window; a
// QGroundControl mission opens as an imported scenario through the same path as File > Open (see
// README, "Missions from QGroundControl"). Without an argument it opens the paper's
// scenario (the shipped JSON when the source tree has it, else the built-in mpc::paperScenario()).
#include <cstdio>

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QMessageBox>

#include "core/io/scenario.hpp"
#include "core/io/scenario_io.hpp"
#include "ui/main_window.hpp"
#include "ui/model/document_files.hpp"
#include "ui/model/autosave.hpp"

#ifndef MPC_SOURCE_DIR
#define MPC_SOURCE_DIR ""
#endif

int main(int argc, char** argv) {
  mpcui::MainWindow::configureSurfaceFormat();  // before the QApplication exists
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("mpc-planner"));
  QApplication::setOrganizationName(QStringLiteral("mpc-planner"));
  QApplication::setApplicationVersion(QStringLiteral("0.1.0"));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Mission planner: draw a path, drop obstacles, watch the contractive MPC of Bertrand et al. (2008) fly it."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("scenario"), QStringLiteral("Scenario file (JSON) or QGroundControl mission (.plan, .waypoints) to open; default: the paper's."));
  parser.process(app);

  mpc::Scenario scenario = mpc::paperScenario();
  QString path;
  // The default is titled, not bound to a file: Save must not overwrite the shipped scenario.
  QString displayName = QStringLiteral("paper scenario");
  const QStringList args = parser.positionalArguments();
  if (args.size() > 1) {
    std::fprintf(stderr, "mpc-planner: expected at most one scenario file, got %lld\n", static_cast<long long>(args.size()));
    return 2;
  }
  if (!args.isEmpty()) path = args.front();
  {
    const QString shipped = QStringLiteral(MPC_SOURCE_DIR "/resources/scenarios/paper-constraints.json");
    if (QStringLiteral(MPC_SOURCE_DIR).size() > 0 && QFileInfo::exists(shipped)) {
      const mpc::ScenarioLoadResult result = mpc::loadScenarioFile(shipped.toStdString());
      if (result.ok) {
        scenario = result.scenario;
        displayName = QStringLiteral("paper scenario (%1)").arg(QFileInfo(shipped).fileName());
      } else {
        std::fprintf(stderr, "mpc-planner: %s: %s; using the built-in paper scenario\n",
                     shipped.toLocal8Bit().constData(), result.error.c_str());
      }
    }
  }

  // The window opens on the default scenario and then the file given: one that cannot be opened
  // (missing, broken; started from a file manager, with no terminal to read) is reported in a
  // dialog with the loader's message, and the planner goes on with the default.
  mpcui::MainWindow window(scenario, QString(), displayName);
  window.show();
  if (!path.isEmpty() && !window.files()->openAtStart(path))
    std::fprintf(stderr, "mpc-planner: %s: cannot open; started with the default scenario\n", path.toLocal8Bit().constData());
  // After show(): a restore offer appears over the window it concerns.
  window.files()->startAutosave(mpcui::Autosave::defaultDirectory());
  return app.exec();
}

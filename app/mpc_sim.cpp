// mpc-sim: runs a scenario headless, writes the run as CSV and prints a summary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QStringList>

#include "core/io/avoidance_check.hpp"
#include "core/io/mission.hpp"
#include "core/io/obstacles_geojson.hpp"
#include "core/sim/monte_carlo.hpp"
#include "core/io/output_file.hpp"
#include "core/sim/run_batch.hpp"
#include "core/sim/run_csv.hpp"
#include "core/sim/run_summary.hpp"
#include "core/io/scenario_edit.hpp"
#include "core/io/scenario_io.hpp"
#include "core/sim/simulation.hpp"
#include "core/sim/sweep.hpp"
#include "mpc_sim_study.hpp"

namespace {

void printUsage(FILE* to) {
  std::fprintf(to,
               "usage: mpc-sim SCENARIO.json [--out RUN.csv] [--avoidance none|penalty|constraints]\n"
               "               [--duration SECONDS] [--paper-settings] [--quiet]\n"
               "       mpc-sim SCENARIO.json --compare none,penalty,constraints [--out SUMMARY.csv]\n"
               "       mpc-sim SCENARIO.json --figure 2|3 [--out SUMMARY.csv]\n"
               "       mpc-sim SCENARIO.json --sweep PATH=FROM:TO:COUNT [--sweep PATH=FROM:TO:COUNT] [--out SWEEP.csv]\n"
               "       mpc-sim SCENARIO.json --monte-carlo N [--seed S] [--sweep ...] [--shard K/N] [--out RUNS.csv]\n"
               "       mpc-sim --merge SHARD.csv... --out RUNS.csv\n"
               "       mpc-sim SCENARIO.json|MISSION.plan|MISSION.waypoints [--out RUN.csv] [--origin LAT,LON,ALT]\n"
               "               [--export-plan OUT.plan] [--export-waypoints OUT.waypoints] [--tolerance METRES]\n"
               "               [--speed M/S] [--obstacles MAP.geojson]\n"
               "--paper-settings flies the paper's literal reading (constant-speed reference, eq. 12, no lag model).\n"
               "Runs the closed loop of SCENARIO.json to its end, writes one CSV row per control\n"
               "sample to RUN.csv and prints a summary. --compare runs the scenario in each avoidance\n"
               "mode and prints one summary row each; --sweep runs a grid over one or two numeric\n"
               "settings named by their path in the scenario file (e.g. position_mpc.k1,\n"
               "obstacles[0].penalty.K), on all cores, one summary row per run (CSV with --out).\n"
               "--figure runs the paper's figure 2 (penalty) or 3 (constraints) on the scenario's first\n"
               "two obstacles: the first only, then both. With --out, --compare, --figure and --sweep\n"
               "write one summary row per run as CSV.\n"
               "--monte-carlo flies N realisations of the scenario's uncertain world (seeds S, S+1, ...;\n"
               "S from --seed or environment.seed) at each sweep point, on all cores, and prints the\n"
               "collision probability with its 95%% Wilson interval and percentiles; --out writes one row\n"
               "per realisation. --shard K/N flies the K-th of N slices of those runs; --merge joins the\n"
               "shards' files into the one a single machine writes. --seed S alone sets a run's seed.\n"
               "A QGroundControl mission (.plan, or .waypoints / .txt in QGC WPL 110) is imported as a\n"
               "scenario about its home position, above the ground at home's altitude; --speed is the cruise\n"
               "speed of a mission whose file gives none (default 5 m/s, ArduPilot's WPNAV_SPEED default).\n"
               "--obstacles adds a GeoJSON map's Polygons / MultiPolygons as prisms from the ground (top: the\n"
               "feature's height property, default 10 m) and its Points with a radius as cylinders, placed\n"
               "through the scenario's geo_origin (or --origin).\n"
               "--export-plan / --export-waypoints write the flown path,\n"
               "decimated to --tolerance (default 0.05 m), as a mission; a scenario without geo_origin\n"
               "needs --origin LAT,LON,ALT (degrees, degrees, metres AMSL).\n"
               "Exit 0 on finished runs, 2 on bad input, 1 when the output cannot be written, 3 when a run\n"
               "failed (its state became non-finite; the cause is named).\n");
}

int fail(const std::string& message) {
  std::fprintf(stderr, "mpc-sim: %s\n", message.c_str());
  return 2;
}

using Job = mpc::RunRequest;

bool parseOrigin(const std::string& text, mpc::GeoPoint* origin, std::string* error) {
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &origin->latitude, &origin->longitude, &origin->altitude, &tail) != 3) {
    *error = "--origin " + text + ": expected LAT,LON,ALT (degrees, degrees, metres AMSL), e.g. 47.3977,8.5456,488";
    return false;
  }
  if (const std::string problem = mpc::geoPointProblem(*origin); !problem.empty()) {
    *error = "--origin " + text + ": " + problem;
    return false;
  }
  return true;
}

// The scenario from a scenario file or an imported mission; warnings go to stderr.
bool loadInput(const std::string& path, const mpc::MissionImportOptions& options, mpc::Scenario* scenario,
               std::string* error) {
  std::vector<std::string> warnings;
  if (mpc::looksLikeMissionFile(path)) {
    mpc::MissionImport imported = mpc::importMissionFile(path, mpc::Scenario{}, options);
    if (!imported.ok) {
      *error = path + ": " + imported.error;
      return false;
    }
    *scenario = imported.scenario;
    warnings = imported.warnings;
    std::fprintf(stderr, "mpc-sim: %s: cruise speed %.3g m/s (%s)\n", path.c_str(), scenario->reference.speed,
                 imported.speedSource.c_str());
  } else {
    mpc::ScenarioLoadResult loaded = mpc::loadScenarioFile(path);
    if (!loaded.ok) {
      *error = path + ": " + loaded.error;
      return false;
    }
    *scenario = loaded.scenario;
    warnings = loaded.warnings;
  }
  for (const std::string& w : warnings) std::fprintf(stderr, "mpc-sim: warning: %s: %s\n", path.c_str(), w.c_str());
  return true;
}

struct MissionOutputs {
  std::string planPath, waypointsPath;
  double tolerance = 0.05;
};

// Writes the flown path as the requested missions; 1 when a file cannot be written.
int exportMissions(const mpc::Scenario& scenario, const std::vector<mpc::SampleRecord>& records,
                   const MissionOutputs& outputs, bool quiet) {
  std::vector<mpc::Vec3> path;
  for (const mpc::SampleRecord& r : records) path.push_back(r.state.position);
  for (const bool plan : {true, false}) {
    const std::string& out = plan ? outputs.planPath : outputs.waypointsPath;
    if (out.empty()) continue;
    const mpc::MissionExport e = plan ? mpc::exportPlan(scenario, path, *scenario.geoOrigin, outputs.tolerance)
                                      : mpc::exportWaypoints(scenario, path, *scenario.geoOrigin, outputs.tolerance);
    std::string error = e.error;
    if (!e.ok || !mpc::writeTextFile(e.text, out, &error)) {
      std::fprintf(stderr, "mpc-sim: %s: %s\n", out.c_str(), error.c_str());
      return 1;
    }
    for (const std::string& n : e.notes) std::fprintf(stderr, "mpc-sim: note: %s: %s\n", out.c_str(), n.c_str());
    if (!quiet) std::printf("mission of %zu waypoints written to %s\n", e.waypoints.size() - 1, out.c_str());
  }
  return 0;
}

void reportBoundaries(const mpc::Scenario& scenario, const std::vector<mpc::SampleRecord>& records) {
  if (scenario.boundaries.empty()) return;
  std::vector<double> times;
  std::vector<mpc::Vec3> path;
  for (const mpc::SampleRecord& r : records) {
    times.push_back(r.t);
    path.push_back(r.state.position);
  }
  const mpc::BoundaryExit exit = mpc::firstBoundaryExit(scenario.boundaries, times, path);
  // Constraint mode keeps the vehicle inside (docs/world-shapes.md); the other modes only check.
  const char* enforcement = scenario.avoidance == mpc::AvoidanceMode::Constraints
                                ? "enforced by the controller"
                                : "checked only: enforced in constraint mode";
  if (exit.boundary < 0) {
    std::printf("inclusion fences: the flown path stays inside (%s)\n", enforcement);
  } else {
    std::printf("inclusion fences: LEFT boundary %d at t = %.2f s (%s)\n", exit.boundary, exit.time, enforcement);
  }
}


void printTable(const std::string& firstColumn, const std::vector<mpc::FinishedRun>& jobs) {
  int width = std::max<int>(24, static_cast<int>(firstColumn.size()));
  for (const mpc::FinishedRun& j : jobs) width = std::max(width, static_cast<int>(j.label.size()));
  printSummaryHeader(width, firstColumn);
  for (const mpc::FinishedRun& j : jobs) printSummaryRow(width, j.label, j.summary);
}

// kExitRunFailed, each failure named on stderr, when a run's state turned non-finite; else 0.
int failedRuns(const std::vector<mpc::FinishedRun>& runs) {
  int failed = 0;
  for (const mpc::FinishedRun& r : runs) {
    if (r.summary.failure.empty()) continue;
    ++failed;
    std::fprintf(stderr, "mpc-sim: %s: FAILED: %s\n", r.label.c_str(), r.summary.failure.c_str());
  }
  return failed > 0 ? kExitRunFailed : 0;
}

// Prints the study's table (unless quiet) and, with --out, writes its summaries as CSV.
int reportStudy(const std::vector<std::string>& labelColumns, const std::vector<std::vector<std::string>>& labels,
                const std::vector<mpc::FinishedRun>& runs, const std::string& outPath, bool quiet) {
  std::string header;
  for (const std::string& c : labelColumns) header += (header.empty() ? "" : ",") + c;
  if (!quiet) printTable(header, runs);
  if (outPath.empty()) return failedRuns(runs);
  std::vector<mpc::SummaryRow> rows;
  for (size_t i = 0; i < runs.size(); ++i) rows.push_back({labels[i], runs[i].summary});
  std::string error;
  if (!mpc::writeSummaryCsv(labelColumns, rows, outPath, &error)) {
    std::fprintf(stderr, "mpc-sim: %s\n", error.c_str());
    return 1;
  }
  return failedRuns(runs);
}

// Each run's label as its one label cell.
std::vector<std::vector<std::string>> labelCells(const std::vector<mpc::RunRequest>& jobs) {
  std::vector<std::vector<std::string>> cells;
  for (const mpc::RunRequest& j : jobs) cells.push_back({j.label});
  return cells;
}

// Everything the command line asks for, checked.
struct Options {
  std::string scenarioPath, outPath, avoidance, compare, originText, obstaclesPath;
  int figure = 0;
  std::vector<mpc::SweepAxis> sweeps;
  double duration = -1.0;
  bool quiet = false, paperSettings = false, merge = false, shardGiven = false;
  MissionOutputs missionOutputs;
  mpc::MissionImportOptions importOptions;
  int monteCarlo = 0;
  StudyOptions study;
  std::vector<std::string> mergeInputs;
};

// An option and what mpc-sim says when its value is missing (options without a value have none).
struct OptionSpec {
  const char* name;
  const char* valueName;
  const char* missing;
};

constexpr OptionSpec kOptions[] = {
    {"out", "FILE", "--out needs a file name"},
    {"avoidance", "MODE", "--avoidance needs one of none, penalty, constraints"},
    {"duration", "SECONDS", "--duration needs a positive number of seconds"},
    {"compare", "MODES", "--compare needs a comma-separated list of modes, e.g. none,penalty,constraints"},
    {"figure", "N", "--figure needs 2 (penalty) or 3 (constraints)"},
    {"sweep", "PATH=FROM:TO:COUNT", "--sweep needs PATH=FROM:TO:COUNT"},
    {"export-plan", "FILE", "--export-plan needs a file name"},
    {"export-waypoints", "FILE", "--export-waypoints needs a file name"},
    {"tolerance", "METRES", "--tolerance needs a positive number of metres"},
    {"origin", "LAT,LON,ALT", "--origin needs LAT,LON,ALT"},
    {"speed", "M/S", "--speed needs a speed in (0, 100] m/s"},
    {"obstacles", "MAP.geojson", "--obstacles needs a GeoJSON file"},
    {"monte-carlo", "N", "--monte-carlo needs a number of runs in 1..1000000"},
    {"seed", "S", "--seed needs an integer in [0, 2^53]"},
    {"shard", "K/N", "--shard needs K/N, e.g. 2/4"},
    {"paper-settings", nullptr, nullptr},
    {"quiet", nullptr, nullptr},
    {"merge", nullptr, nullptr},
    {"help", nullptr, nullptr},
};

// The arguments' bytes one to one as Latin-1 code points, so that a file name that is not UTF-8
// comes back unchanged.
QString fromArgument(const char* argument) { return QString::fromLatin1(argument); }
std::string toArgument(const QString& text) { return text.toLatin1().toStdString(); }

// "--name", "-name" or "--name=value" -> "name"; empty for a positional argument.
QString optionName(const QString& argument) {
  if (!argument.startsWith('-') || argument == "-" || argument == "--") return {};
  QString name = argument.mid(argument.startsWith("--") ? 2 : 1);
  return name.left(name.indexOf('='));
}

void addOptions(QCommandLineParser* parser) {
  // "-out" is "--out": no option has a one-letter short form to compact, but for -h.
  parser->setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
  for (const OptionSpec& spec : kOptions) {
    const QStringList names = spec.name == std::string("help") ? QStringList{"h", "help"} : QStringList{spec.name};
    parser->addOption(spec.valueName ? QCommandLineOption(names, QString(), spec.valueName) : QCommandLineOption(names));
  }
}

// The parser's refusal in mpc-sim's words: an unknown option with the usage, or a value missing
// (which can only be after the last argument).
int parseFailure(const QCommandLineParser& parser, const QStringList& arguments) {
  if (!parser.unknownOptionNames().isEmpty()) {
    const QString unknown = parser.unknownOptionNames().first();
    QString spelled = "--" + unknown;
    for (const QString& a : arguments.mid(1))
      if (optionName(a) == unknown) {
        spelled = a;
        break;
      }
    printUsage(stderr);
    return fail("unknown option " + toArgument(spelled));
  }
  for (const OptionSpec& spec : kOptions)
    if (spec.missing && optionName(arguments.last()) == spec.name) return fail(spec.missing);
  return fail(toArgument(parser.errorText()));
}

bool positiveBelowMillion(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return *end == '\0' && *value > 0.0 && *value <= 1e6;
}

bool positiveFinite(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(*value) && *value > 0.0;
}

// The options' values checked, each refusal naming its option; kParsed when all are good.
constexpr int kParsed = -1;
int readValues(const QCommandLineParser& parser, Options* o) {
  const auto value = [&](const char* name) { return toArgument(parser.value(name)); };
  o->outPath = value("out");
  o->avoidance = value("avoidance");
  // Its upper limit is the run's 10^6 samples, checked with the scenario's sample time.
  if (parser.isSet("duration") && !positiveFinite(value("duration"), &o->duration))
    return fail("--duration needs a positive number of seconds (got \"" + value("duration") + "\")");
  o->compare = value("compare");
  if (parser.isSet("figure")) {
    const std::string figure = value("figure");
    if (figure != "2" && figure != "3") return fail("--figure needs 2 (penalty) or 3 (constraints)");
    o->figure = figure[0] - '0';
  }
  for (const QString& text : parser.values("sweep")) {
    mpc::SweepAxis axis;
    std::string error;
    if (!mpc::parseSweepAxis(toArgument(text), &axis, &error)) return fail("--sweep " + error);
    if (o->sweeps.size() == 2) return fail("--sweep: at most two settings");
    o->sweeps.push_back(axis);
  }
  o->missionOutputs.planPath = value("export-plan");
  o->missionOutputs.waypointsPath = value("export-waypoints");
  if (parser.isSet("tolerance") && !positiveBelowMillion(value("tolerance"), &o->missionOutputs.tolerance))
    return fail("--tolerance needs a positive number of metres");
  o->originText = value("origin");
  o->obstaclesPath = value("obstacles");
  if (parser.isSet("speed") &&
      (!positiveBelowMillion(value("speed"), &o->importOptions.speed) || o->importOptions.speed > mpc::kMaxReferenceSpeed))
    return fail("--speed needs a speed in (0, 100] m/s");
  if (parser.isSet("monte-carlo")) {
    const std::string text = value("monte-carlo");
    char* end = nullptr;
    const long n = std::strtol(text.c_str(), &end, 10);
    if (*end != '\0' || n < 1 || n > 1000000) return fail("--monte-carlo needs a number of runs in 1..1000000");
    o->monteCarlo = static_cast<int>(n);
  }
  if (parser.isSet("seed")) {
    const std::string text = value("seed");
    char* end = nullptr;
    const unsigned long long seed = text[0] != '-' ? std::strtoull(text.c_str(), &end, 10) : 0;
    if (text[0] == '-' || *end != '\0' || seed > (1ull << 53)) return fail("--seed needs an integer in [0, 2^53]");
    o->study.haveSeed = true;
    o->study.seed = seed;
  }
  if (parser.isSet("shard")) {
    std::string error;
    if (!mpc::parseShard(value("shard"), &o->study.shard, &o->study.shards, &error)) return fail(error);
    o->shardGiven = true;
  }
  o->paperSettings = parser.isSet("paper-settings");
  o->quiet = parser.isSet("quiet");
  o->merge = parser.isSet("merge");
  return kParsed;
}

// The scenario is the one positional argument before --merge; the ones after it are the shards.
int readPositionals(const QCommandLineParser& parser, const QStringList& arguments, Options* o) {
  const QStringList positional = parser.positionalArguments();
  QStringList scenarios = positional;
  if (o->merge) {
    qsizetype at = 1;
    while (at < arguments.size() && optionName(arguments[at]) != "merge") ++at;
    QCommandLineParser before;
    addOptions(&before);
    before.parse(arguments.mid(0, at));
    scenarios = before.positionalArguments();
  }
  if (scenarios.size() > 1)
    return fail("more than one scenario given (" + toArgument(scenarios[0]) + ", " + toArgument(scenarios[1]) + ")");
  if (!scenarios.isEmpty()) o->scenarioPath = toArgument(scenarios[0]);
  for (qsizetype i = scenarios.size(); i < positional.size(); ++i) o->mergeInputs.push_back(toArgument(positional[i]));
  return kParsed;
}

// kParsed, or the exit code: 0 after --help, 2 on bad options.
int parseOptions(int argc, char** argv, Options* o) {
  QStringList arguments;
  for (int i = 0; i < argc; ++i) arguments << fromArgument(argv[i]);
  QCommandLineParser parser;
  addOptions(&parser);
  if (!parser.parse(arguments)) return parseFailure(parser, arguments);
  if (parser.isSet("help")) {
    printUsage(stdout);
    return 0;
  }
  if (const int code = readValues(parser, o); code != kParsed) return code;
  return readPositionals(parser, arguments, o);
}

int runMerge(const Options& o) {
  if (!o.scenarioPath.empty()) return fail("--merge takes shard files, not a scenario (" + o.scenarioPath + ")");
  if (o.mergeInputs.empty() || o.outPath.empty()) return fail("--merge needs shard files and --out ALL.csv");
  std::string error;
  bool outputFailed = false;
  if (!mpc::mergeStudyCsv(o.mergeInputs, o.outPath, &error, &outputFailed)) {
    if (!outputFailed) return fail("--merge: " + error);
    std::fprintf(stderr, "mpc-sim: --merge: %s\n", error.c_str());
    return 1;
  }
  if (!o.quiet) std::printf("merged %zu files into %s\n", o.mergeInputs.size(), o.outPath.c_str());
  return 0;
}

bool exporting(const Options& o) { return !o.missionOutputs.planPath.empty() || !o.missionOutputs.waypointsPath.empty(); }

// The scenario to fly: the input with the options applied, and the options' combination checked.
int prepareScenario(const Options& o, mpc::Scenario* scenario) {
  if (std::string error; !loadInput(o.scenarioPath, o.importOptions, scenario, &error)) return fail(error);
  if (!o.originText.empty()) {
    mpc::GeoPoint origin;
    if (std::string error; !parseOrigin(o.originText, &origin, &error)) return fail(error);
    scenario->geoOrigin = origin;
  }
  if (!o.obstaclesPath.empty()) {
    const mpc::MapObstacles map = mpc::loadMapObstaclesFile(o.obstaclesPath, *scenario);
    if (!map.ok) return fail("--obstacles " + map.error);
    for (const std::string& warning : map.warnings)
      std::fprintf(stderr, "mpc-sim: warning: %s: %s\n", o.obstaclesPath.c_str(), warning.c_str());
    scenario->obstacles.insert(scenario->obstacles.end(), map.obstacles.begin(), map.obstacles.end());
    if (const std::string invalid = mpc::validateScenario(*scenario); !invalid.empty()) return fail("--obstacles: " + invalid);
    if (!o.quiet) std::printf("obstacles: %zu from %s\n", map.obstacles.size(), o.obstaclesPath.c_str());
  }
  if (exporting(o) && !scenario->geoOrigin) {
    return fail((o.missionOutputs.planPath.empty() ? "--export-waypoints" : "--export-plan") +
                std::string(": the scenario has no geo_origin, so its path has no place on the globe; give --origin "
                            "LAT,LON,ALT (degrees, degrees, metres AMSL)"));
  }
  if (!o.avoidance.empty() && !mpc::avoidanceModeFromString(o.avoidance.c_str(), &scenario->avoidance))
    return fail("--avoidance: unknown mode \"" + o.avoidance + "\" (expected none, penalty or constraints)");
  // The paper's literal reading (constant profile, eq. 12, no lag model) instead of the defaults.
  if (o.paperSettings) *scenario = mpc::withPaperSettings(*scenario);
  if (o.duration > 0.0) {
    scenario->duration = o.duration;
    if (const std::string invalid = mpc::validateScenario(*scenario); invalid.rfind("duration:", 0) == 0)
      return fail("--" + invalid);  // e.g. "--duration: must be at most 1e+06 samples (got 1e+09 s at sample_time 0.1)"
  }
  if (o.study.haveSeed) scenario->environment.seed = static_cast<double>(o.study.seed);
  if ((!o.compare.empty()) + (!o.sweeps.empty()) + (o.figure != 0) > 1)
    return fail("--compare, --sweep and --figure do not go together");
  if (o.monteCarlo > 0 && (!o.compare.empty() || o.figure != 0)) return fail("--monte-carlo goes with --sweep only");
  if (exporting(o) && o.monteCarlo > 0)
    return fail("--export-plan and --export-waypoints export one run: not with --monte-carlo");
  if (exporting(o) && (!o.compare.empty() || !o.sweeps.empty() || o.figure != 0))
    return fail("--export-plan and --export-waypoints export one run: not with --compare, --sweep or --figure");
  return kParsed;
}

// --figure, --compare, --monte-carlo or --sweep: many runs, one summary row each.
int runStudy(Options o, const mpc::Scenario& scenario) {
  if (o.figure != 0) {
    const std::vector<Job> jobs = mpc::paperFigureRuns(o.figure, scenario);
    if (jobs.empty()) return fail("--figure needs a scenario with at least two obstacles (the paper's sphere and cylinder)");
    return reportStudy({"run"}, labelCells(jobs), mpc::runBatch(jobs), o.outPath, o.quiet);
  }
  if (!o.compare.empty()) {
    std::vector<Job> jobs;
    std::stringstream list(o.compare);
    for (std::string mode; std::getline(list, mode, ',');) {
      Job job{mode, scenario};
      if (!mpc::avoidanceModeFromString(mode.c_str(), &job.scenario.avoidance))
        return fail("--compare: unknown mode \"" + mode + "\" (expected none, penalty or constraints)");
      jobs.push_back(job);
    }
    return reportStudy({"mode"}, labelCells(jobs), mpc::runBatch(jobs), o.outPath, o.quiet);
  }
  // Both stream: the grid is built point by point and each row written as its run finishes.
  if (o.monteCarlo > 0) {
    o.study.realisations = o.monteCarlo;
    o.study.outPath = o.outPath;
    o.study.quiet = o.quiet;
    for (const mpc::SweepAxis& axis : o.sweeps) o.study.sweepColumns.push_back(axis.path);
    return runMonteCarloStudy(scenario, o.sweeps, o.study);
  }
  return runSweepStudy(scenario, o.sweeps, o.outPath, o.quiet);
}

// One run: its CSV, its summary, the missions exported from its path.
int runSingle(const Options& o, const mpc::Scenario& scenario) {
  // Said before it flies (the summary repeats it): an obstacle the reference runs into too fast.
  for (const std::string& warning : mpc::avoidanceWarnings(scenario)) std::fprintf(stderr, "mpc-sim: warning: %s\n", warning.c_str());
  mpc::Simulation simulation(scenario);
  // A long flight says how far it is (stderr, every few seconds, never with --quiet).
  Progress progress(mpc::runDuration(scenario), o.quiet, "s simulated");
  for (int k = 0; !simulation.finished(); ++k) {
    simulation.step();
    if (k % 64 == 0) progress.done(simulation.records().back().t);
  }
  const mpc::RunSummary summary = mpc::summarizeRun(scenario, simulation.records(), simulation.wallSeconds());
  if (!summary.failure.empty()) std::fprintf(stderr, "mpc-sim: the run FAILED: %s\n", summary.failure.c_str());
  if (!o.outPath.empty()) {
    std::string error;
    // Running the same command again reproduces the run (the seed is in the scenario): the file
    // is not forced to the disk, which costs more than the flight itself on a busy disk.
    if (!mpc::writeRunCsv(simulation.records(), o.outPath, &error, mpc::FileSync::Reproducible)) {
      std::fprintf(stderr, "mpc-sim: %s\n", error.c_str());
      return 1;
    }
  }
  if (!o.quiet) {
    std::fputs(mpc::formatSummary(scenario, summary).c_str(), stdout);
    if (!o.outPath.empty()) std::printf("run written to %s\n", o.outPath.c_str());
    reportBoundaries(scenario, simulation.records());
  }
  if (!summary.failure.empty()) return kExitRunFailed;  // no mission out of a NaN path
  if (exporting(o)) return exportMissions(scenario, simulation.records(), o.missionOutputs, o.quiet);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  mpc::removeTemporariesOnSignals();  // Ctrl+C or a scheduler's SIGTERM leaves no OUT.tmp-* behind
  Options options;
  if (const int code = parseOptions(argc, argv, &options); code != kParsed) return code;
  if (options.merge) return runMerge(options);
  if (options.scenarioPath.empty()) {
    printUsage(stderr);
    return 2;
  }
  if (options.shardGiven && options.monteCarlo == 0)
    return fail("--shard slices a --monte-carlo study (a plain sweep is --monte-carlo 1)");
  // The outputs are checked before anything is computed: a long run must not be lost at its end.
  for (const std::string& out : {options.outPath, options.missionOutputs.planPath, options.missionOutputs.waypointsPath}) {
    std::string error;
    if (!out.empty() && !mpc::checkWritable(out, &error)) {
      std::fprintf(stderr, "mpc-sim: output: %s\n", error.c_str());
      return 1;
    }
  }
  mpc::Scenario scenario;
  if (const int code = prepareScenario(options, &scenario); code != kParsed) return code;
  const bool study = options.figure != 0 || !options.compare.empty() || options.monteCarlo > 0 || !options.sweeps.empty();
  return study ? runStudy(options, scenario) : runSingle(options, scenario);
}

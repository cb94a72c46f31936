// mpc-sim: runs a scenario headless, writes the run as CSV and prints a summary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/mission.hpp"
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
               "               [--speed M/S]\n"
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
               "--export-plan / --export-waypoints write the flown path,\n"
               "decimated to --tolerance (default 0.05 m), as a mission; a scenario without geo_origin\n"
               "needs --origin LAT,LON,ALT (degrees, degrees, metres AMSL).\n"
               "Exit 0 on finished runs, 2 on bad input, 1 when the output cannot be written.\n");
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
  if (exit.boundary < 0) {
    std::printf("inclusion fences: the flown path stays inside (not enforced by the controller)\n");
  } else {
    std::printf("inclusion fences: LEFT boundary %d at t = %.2f s (not enforced by the controller)\n", exit.boundary, exit.time);
  }
}


void printTable(const std::string& firstColumn, const std::vector<mpc::FinishedRun>& jobs) {
  int width = std::max<int>(24, static_cast<int>(firstColumn.size()));
  for (const mpc::FinishedRun& j : jobs) width = std::max(width, static_cast<int>(j.label.size()));
  std::printf("%-*s %9s %10s %9s %9s %7s %8s %17s %17s %7s\n", width, firstColumn.c_str(), "collision", "min clear",
              "max err", "final err", "no-contr", "failures", "pos med/p99 ms", "att med/p99 ms", "RTF");
  for (const mpc::FinishedRun& j : jobs) {
    const mpc::RunSummary& s = j.summary;
    char pos[32], att[32];
    std::snprintf(pos, sizeof pos, "%.3f/%.2f", s.positionSolveMedianMs, s.positionSolveP99Ms);
    std::snprintf(att, sizeof att, "%.3f/%.2f", s.attitudeSolveMedianMs, s.attitudeSolveP99Ms);
    std::printf("%-*s %9s %+10.4f %9.4f %9.4f %7d %8d %17s %17s %6.1fx\n", width, j.label.c_str(), s.collision ? "YES" : "no",
                s.minClearance(), s.maxTrackingError, s.finalTrackingError, s.contractionViolations,
                s.positionFailures + s.attitudeFailures, pos, att, s.realTimeFactor);
  }
}

// Prints the study's table (unless quiet) and, with --out, writes its summaries as CSV.
int reportStudy(const std::vector<std::string>& labelColumns, const std::vector<std::vector<std::string>>& labels,
                const std::vector<mpc::FinishedRun>& runs, const std::string& outPath, bool quiet) {
  std::string header;
  for (const std::string& c : labelColumns) header += (header.empty() ? "" : ",") + c;
  if (!quiet) printTable(header, runs);
  if (outPath.empty()) return 0;
  std::vector<mpc::SummaryRow> rows;
  for (size_t i = 0; i < runs.size(); ++i) rows.push_back({labels[i], runs[i].summary});
  std::string error;
  if (!mpc::writeSummaryCsv(labelColumns, rows, outPath, &error)) {
    std::fprintf(stderr, "mpc-sim: %s\n", error.c_str());
    return 1;
  }
  return 0;
}

// Each run's label as its one label cell.
std::vector<std::vector<std::string>> labelCells(const std::vector<mpc::RunRequest>& jobs) {
  std::vector<std::vector<std::string>> cells;
  for (const mpc::RunRequest& j : jobs) cells.push_back({j.label});
  return cells;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenarioPath, outPath, avoidance, compare;
  int figure = 0;
  std::vector<mpc::SweepAxis> sweeps;
  double duration = -1.0;
  bool quiet = false;
  bool paperSettings = false;
  MissionOutputs missionOutputs;
  mpc::MissionImportOptions importOptions;
  std::string originText;
  int monteCarlo = 0;
  StudyOptions study;
  bool shardGiven = false;
  bool merge = false;
  std::vector<std::string> mergeInputs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)name;
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      printUsage(stdout);
      return 0;
    } else if (arg == "--out") {
      const char* v = value("--out");
      if (!v) return fail("--out needs a file name");
      outPath = v;
    } else if (arg == "--avoidance") {
      const char* v = value("--avoidance");
      if (!v) return fail("--avoidance needs one of none, penalty, constraints");
      avoidance = v;
    } else if (arg == "--duration") {
      const char* v = value("--duration");
      char* end = nullptr;
      duration = v ? std::strtod(v, &end) : -1.0;
      if (!v || *end != '\0' || !(duration > 0.0) || duration > 1e6)
        return fail("--duration needs a positive number of seconds");
    } else if (arg == "--compare") {
      const char* v = value("--compare");
      if (!v) return fail("--compare needs a comma-separated list of modes, e.g. none,penalty,constraints");
      compare = v;
    } else if (arg == "--figure") {
      const char* v = value("--figure");
      if (!v || (std::strcmp(v, "2") != 0 && std::strcmp(v, "3") != 0))
        return fail("--figure needs 2 (penalty) or 3 (constraints)");
      figure = std::atoi(v);
    } else if (arg == "--sweep") {
      const char* v = value("--sweep");
      mpc::SweepAxis axis;
      std::string error;
      if (!v) return fail("--sweep needs PATH=FROM:TO:COUNT");
      if (!mpc::parseSweepAxis(v, &axis, &error)) return fail("--sweep " + error);
      if (sweeps.size() == 2) return fail("--sweep: at most two settings");
      sweeps.push_back(axis);
    } else if (arg == "--export-plan" || arg == "--export-waypoints") {
      const char* v = value(arg.c_str());
      if (!v) return fail(arg + " needs a file name");
      (arg == "--export-plan" ? missionOutputs.planPath : missionOutputs.waypointsPath) = v;
    } else if (arg == "--tolerance") {
      const char* v = value("--tolerance");
      char* end = nullptr;
      missionOutputs.tolerance = v ? std::strtod(v, &end) : -1.0;
      if (!v || *end != '\0' || !(missionOutputs.tolerance > 0.0) || missionOutputs.tolerance > 1e6)
        return fail("--tolerance needs a positive number of metres");
    } else if (arg == "--origin") {
      const char* v = value("--origin");
      if (!v) return fail("--origin needs LAT,LON,ALT");
      originText = v;
    } else if (arg == "--speed") {
      const char* v = value("--speed");
      char* end = nullptr;
      importOptions.speed = v ? std::strtod(v, &end) : 0.0;
      if (!v || *end != '\0' || !(importOptions.speed > 0) || importOptions.speed > 1000)
        return fail("--speed needs a speed in (0, 1000] m/s");
    } else if (arg == "--paper-settings") {
      paperSettings = true;
    } else if (arg == "--quiet") {
      quiet = true;
    } else if (arg == "--monte-carlo") {
      const char* v = value("--monte-carlo");
      char* end = nullptr;
      const long n = v ? std::strtol(v, &end, 10) : 0;
      if (!v || *end != '\0' || n < 1 || n > 1000000) return fail("--monte-carlo needs a number of runs in 1..1000000");
      monteCarlo = static_cast<int>(n);
    } else if (arg == "--seed") {
      const char* v = value("--seed");
      char* end = nullptr;
      const unsigned long long seed = v && v[0] != '-' ? std::strtoull(v, &end, 10) : 0;
      if (!v || v[0] == '-' || *end != '\0' || seed > (1ull << 53)) return fail("--seed needs an integer in [0, 2^53]");
      study.haveSeed = true;
      study.seed = seed;
    } else if (arg == "--shard") {
      const char* v = value("--shard");
      std::string error;
      if (!v) return fail("--shard needs K/N, e.g. 2/4");
      if (!mpc::parseShard(v, &study.shard, &study.shards, &error)) return fail(error);
      shardGiven = true;
    } else if (arg == "--merge") {
      merge = true;
    } else if (!arg.empty() && arg[0] == '-') {
      printUsage(stderr);
      return fail("unknown option " + arg);
    } else if (merge) {
      mergeInputs.push_back(arg);
    } else if (scenarioPath.empty()) {
      scenarioPath = arg;
    } else {
      return fail("more than one scenario given (" + scenarioPath + ", " + arg + ")");
    }
  }
  if (merge) {
    if (!scenarioPath.empty()) return fail("--merge takes shard files, not a scenario (" + scenarioPath + ")");
    if (mergeInputs.empty() || outPath.empty()) return fail("--merge needs shard files and --out ALL.csv");
    std::string error;
    if (!mpc::mergeStudyCsv(mergeInputs, outPath, &error)) return fail("--merge: " + error);
    if (!quiet) std::printf("merged %zu files into %s\n", mergeInputs.size(), outPath.c_str());
    return 0;
  }
  if (scenarioPath.empty()) {
    printUsage(stderr);
    return 2;
  }
  if (shardGiven && monteCarlo == 0) return fail("--shard slices a --monte-carlo study (a plain sweep is --monte-carlo 1)");

  // The outputs are checked before anything is computed: a long run must not be lost at its end.
  for (const std::string& out : {outPath, missionOutputs.planPath, missionOutputs.waypointsPath}) {
    std::string error;
    if (!out.empty() && !mpc::checkWritable(out, &error)) {
      std::fprintf(stderr, "mpc-sim: output: %s\n", error.c_str());
      return 1;
    }
  }

  mpc::Scenario scenario;
  if (std::string error; !loadInput(scenarioPath, importOptions, &scenario, &error)) return fail(error);
  if (!originText.empty()) {
    mpc::GeoPoint origin;
    if (std::string error; !parseOrigin(originText, &origin, &error)) return fail(error);
    scenario.geoOrigin = origin;
  }
  const bool exporting = !missionOutputs.planPath.empty() || !missionOutputs.waypointsPath.empty();
  if (exporting && !scenario.geoOrigin) {
    return fail((missionOutputs.planPath.empty() ? "--export-waypoints" : "--export-plan") +
                std::string(": the scenario has no geo_origin, so its path has no place on the globe; give --origin "
                            "LAT,LON,ALT (degrees, degrees, metres AMSL)"));
  }
  if (!avoidance.empty() && !mpc::avoidanceModeFromString(avoidance.c_str(), &scenario.avoidance))
    return fail("--avoidance: unknown mode \"" + avoidance + "\" (expected none, penalty or constraints)");
  // The paper's literal reading (constant profile, eq. 12, no lag model) instead of the defaults.
  if (paperSettings) scenario = mpc::withPaperSettings(scenario);
  if (duration > 0.0) scenario.duration = duration;
  if (study.haveSeed) scenario.environment.seed = static_cast<double>(study.seed);
  if ((!compare.empty()) + (!sweeps.empty()) + (figure != 0) > 1)
    return fail("--compare, --sweep and --figure do not go together");
  if (monteCarlo > 0 && (!compare.empty() || figure != 0)) return fail("--monte-carlo goes with --sweep only");
  if (exporting && monteCarlo > 0) return fail("--export-plan and --export-waypoints export one run: not with --monte-carlo");
  if (exporting && (!compare.empty() || !sweeps.empty() || figure != 0))
    return fail("--export-plan and --export-waypoints export one run: not with --compare, --sweep or --figure");

  if (figure != 0) {
    const std::vector<Job> jobs = mpc::paperFigureRuns(figure, scenario);
    if (jobs.empty()) return fail("--figure needs a scenario with at least two obstacles (the paper's sphere and cylinder)");
    return reportStudy({"run"}, labelCells(jobs), mpc::runBatch(jobs), outPath, quiet);
  }

  if (!compare.empty()) {
    std::vector<Job> jobs;
    std::stringstream list(compare);
    for (std::string mode; std::getline(list, mode, ',');) {
      Job job{mode, scenario};
      if (!mpc::avoidanceModeFromString(mode.c_str(), &job.scenario.avoidance))
        return fail("--compare: unknown mode \"" + mode + "\" (expected none, penalty or constraints)");
      jobs.push_back(job);
    }
    return reportStudy({"mode"}, labelCells(jobs), mpc::runBatch(jobs), outPath, quiet);
  }

  if (monteCarlo > 0) {
    std::vector<mpc::StudyPoint> points;
    std::string error;
    if (!mpc::sweepPoints(scenario, sweeps, &points, &error)) return fail("--sweep: " + error);
    study.realisations = monteCarlo;
    study.outPath = outPath;
    study.quiet = quiet;
    for (const mpc::SweepAxis& axis : sweeps) study.sweepColumns.push_back(axis.path);
    return runMonteCarloStudy(points, scenario.obstacles.size(), study);
  }

  if (!sweeps.empty()) {
    std::vector<mpc::StudyPoint> points;
    std::string error;
    if (!mpc::sweepPoints(scenario, sweeps, &points, &error)) return fail("--sweep: " + error);
    std::vector<Job> jobs;
    std::vector<std::vector<std::string>> values;  // the swept values of each job, one cell each
    for (const mpc::StudyPoint& point : points) {
      jobs.push_back(Job{point.values.size() > 1 ? point.values[0] + "," + point.values[1] : point.values[0], point.scenario});
      values.push_back(point.values);
    }
    std::vector<std::string> columns{sweeps[0].path};
    if (sweeps.size() > 1) columns.push_back(sweeps[1].path);
    return reportStudy(columns, values, mpc::runBatch(jobs), outPath, quiet);
  }

  mpc::Simulation simulation(scenario);
  simulation.runToEnd();

  if (!outPath.empty()) {
    std::string error;
    // Running the same command again reproduces the run (the seed is in the scenario): the file
    // is not forced to the disk, which costs more than the flight itself on a busy disk.
    if (!mpc::writeRunCsv(simulation.records(), outPath, &error, mpc::FileSync::Reproducible)) {
      std::fprintf(stderr, "mpc-sim: %s\n", error.c_str());
      return 1;
    }
  }
  if (!quiet) {
    const mpc::RunSummary summary = mpc::summarizeRun(scenario, simulation.records(), simulation.wallSeconds());
    std::fputs(mpc::formatSummary(scenario, summary).c_str(), stdout);
    if (!outPath.empty()) std::printf("run written to %s\n", outPath.c_str());
    reportBoundaries(scenario, simulation.records());
  }
  if (exporting) return exportMissions(scenario, simulation.records(), missionOutputs, quiet);
  return 0;
}

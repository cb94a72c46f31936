// mpc-sim as a user runs it: exit codes, messages, the CSV it writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/sim/run_csv.hpp"
#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"
#include "tests/core/app/cli_support.hpp"

using mpctest::Result;
using mpctest::run;
using mpctest::scenario;

TEST(MpcSim, RunsThePaperScenarioAndWritesTheCsv) {
  const std::string out = testing::TempDir() + "/paper-run.csv";
  const Result r = run(scenario("paper-constraints.json") + " --out " + out + " --duration 8");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("collision: no"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("real-time factor"), std::string::npos);
  EXPECT_NE(r.output.find("p99"), std::string::npos);
  std::vector<mpc::SampleRecord> records;
  std::string error;
  ASSERT_TRUE(mpc::readRunCsv(out, &records, &error)) << error;
  EXPECT_EQ(records.size(), 80u);
  EXPECT_NEAR(records.back().t, 7.9, 1e-9);
}

TEST(MpcSim, AvoidanceOverrideIsApplied) {
  const Result r = run(scenario("paper-constraints.json") + " --avoidance none --duration 8");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("avoidance none"), std::string::npos);
  EXPECT_NE(r.output.find("collision: YES"), std::string::npos) << r.output;  // flies through the sphere
}

TEST(MpcSim, BadInputGivesOneClearLineAndExit2) {
  const std::string bad = testing::TempDir() + "/bad-radius.json";
  std::ofstream(bad) << R"({"obstacles": [{"shape": "sphere", "center": [1, 1, 2], "radius": -0.5}]})";
  Result r = run(bad);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("obstacles[0].radius"), std::string::npos) << r.output;
  r = run("/nonexistent/scenario.json");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("/nonexistent/scenario.json"), std::string::npos) << r.output;
  r = run(scenario("paper-constraints.json") + " --avoidance sideways");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--avoidance"), std::string::npos) << r.output;
  r = run(scenario("paper-constraints.json") + " --duration -3");
  EXPECT_EQ(r.exitCode, 2);
}

// Each option's refusal, word for word, with exit 2 and nothing flown (the parser is Qt's; the
// messages and codes are mpc-sim's own and stay as they were).
TEST(MpcSim, EveryOptionsRefusalIsItsOwnLineAndExit2) {
  const std::string sc = scenario("paper-constraints.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {sc + " --out", "mpc-sim: --out needs a file name\n"},
      {sc + " --avoidance", "mpc-sim: --avoidance needs one of none, penalty, constraints\n"},
      {sc + " --duration", "mpc-sim: --duration needs a positive number of seconds\n"},
      {sc + " --duration 2s", "mpc-sim: --duration needs a positive number of seconds (got \"2s\")\n"},
      // Too long is not "not positive": the limit is the run's 10^6 samples, at the scenario's Ts.
      {sc + " --duration 1e7", "mpc-sim: --duration: must be at most 1e+06 samples (got 1e+07 s at sample_time 0.1)\n"},
      {sc + " --duration 1e9", "mpc-sim: --duration: must be at most 1e+06 samples (got 1e+09 s at sample_time 0.1)\n"},
      {sc + " --compare", "mpc-sim: --compare needs a comma-separated list of modes, e.g. none,penalty,constraints\n"},
      {sc + " --compare none,sideways", "mpc-sim: --compare: unknown mode \"sideways\" (expected none, penalty or constraints)\n"},
      {sc + " --figure 2x", "mpc-sim: --figure needs 2 (penalty) or 3 (constraints)\n"},
      {sc + " --sweep", "mpc-sim: --sweep needs PATH=FROM:TO:COUNT\n"},
      {sc + " --sweep position_mpc.k1=1:2:2 --sweep position_mpc.k2=1:2:2 --sweep position_mpc.alpha=0.1:0.2:2",
       "mpc-sim: --sweep: at most two settings\n"},
      {sc + " --export-plan", "mpc-sim: --export-plan needs a file name\n"},
      {sc + " --export-waypoints", "mpc-sim: --export-waypoints needs a file name\n"},
      {sc + " --tolerance 0", "mpc-sim: --tolerance needs a positive number of metres\n"},
      {sc + " --origin", "mpc-sim: --origin needs LAT,LON,ALT\n"},
      {sc + " --origin 1,2",
       "mpc-sim: --origin 1,2: expected LAT,LON,ALT (degrees, degrees, metres AMSL), e.g. 47.3977,8.5456,488\n"},
      {sc + " --monte-carlo 1000001", "mpc-sim: --monte-carlo needs a number of runs in 1..1000000\n"},
      {sc + " --monte-carlo 2x", "mpc-sim: --monte-carlo needs a number of runs in 1..1000000\n"},
      {sc + " --seed 1.5", "mpc-sim: --seed needs an integer in [0, 2^53]\n"},
      {sc + " --seed 9007199254740993", "mpc-sim: --seed needs an integer in [0, 2^53]\n"},
      {sc + " --shard", "mpc-sim: --shard needs K/N, e.g. 2/4\n"},
      {sc + " " + sc, "mpc-sim: more than one scenario given (" + sc + ", " + sc + ")\n"},
      {sc + " --merge a.csv", "mpc-sim: --merge takes shard files, not a scenario (" + sc + ")\n"},
      {"--merge a.csv", "mpc-sim: --merge needs shard files and --out ALL.csv\n"},
      {sc + " --compare none --figure 2", "mpc-sim: --compare, --sweep and --figure do not go together\n"},
      {sc + " --monte-carlo 2 --figure 2", "mpc-sim: --monte-carlo goes with --sweep only\n"},
  };
  for (const auto& [arguments, message] : cases) {
    const Result r = run(arguments);
    EXPECT_EQ(r.exitCode, 2) << arguments;
    EXPECT_EQ(r.output, message) << arguments;
  }
  // An unknown option: the usage on stderr, then the option as it was typed.
  for (const std::string option : {"--bogus", "-x"}) {
    const Result r = run(sc + " " + option);
    EXPECT_EQ(r.exitCode, 2) << option;
    EXPECT_EQ(r.output.rfind("usage: mpc-sim SCENARIO.json", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("\nmpc-sim: unknown option " + option + "\n"), std::string::npos) << r.output;
  }
  // No scenario: the usage and exit 2; --help and -h: the usage and exit 0.
  Result r = run("");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.output.rfind("usage: mpc-sim", 0), 0u) << r.output;
  for (const std::string help : {"--help", "-h"}) {
    r = run(help);
    EXPECT_EQ(r.exitCode, 0) << help;
    EXPECT_NE(r.output.find("Exit 0 on finished runs, 2 on bad input, 1 when the output cannot be written, 3 when a run"),
              std::string::npos)
        << help << ": " << r.output;
  }
}

TEST(MpcSim, UnwritableOutputFailsWithExit1) {
  const Result r = run(scenario("paper-constraints.json") + " --duration 1 --out /nonexistent-dir/run.csv");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent-dir/run.csv"), std::string::npos) << r.output;
}

TEST(MpcSim, MissingOutputFolderFailsBeforeSimulatingAndNamesTheFolder) {
  // A 10-hour flight: had it been simulated first, the run would print its summary (and take
  // minutes); it must stop at once, naming the folder that is missing.
  std::string folder = testing::TempDir();
  if (!folder.empty() && folder.back() == '/') folder.pop_back();
  folder += "/no-such-folder";
  for (const std::string mode : {"", " --compare none,penalty", " --sweep position_mpc.k1=2:4:3", " --figure 2"}) {
    const Result r = run(scenario("paper-constraints.json") + " --duration 36000" + mode + " --out " + folder + "/run.csv");
    EXPECT_EQ(r.exitCode, 1) << mode << ": " << r.output;
    EXPECT_NE(r.output.find("folder \"" + folder + "\" does not exist"), std::string::npos) << mode << ": " << r.output;
    EXPECT_EQ(r.output.find("collision"), std::string::npos) << mode << ": simulated anyway: " << r.output;
  }
}

TEST(MpcSim, UnwritableOutputNamesTheRealCause) {
  // /proc/version exists: the temporary file that cannot be made beside it is not the cause.
  Result r = run(scenario("paper-constraints.json") + " --duration 0.2 --quiet --out /proc/version");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("/proc/version"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("No such file or directory"), std::string::npos) << r.output;
  // A folder given as the output file.
  r = run(scenario("paper-constraints.json") + " --duration 0.2 --quiet --out " + testing::TempDir());
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("is a folder"), std::string::npos) << r.output;
}

TEST(MpcSim, CheckingTheOutputLeavesAnExistingFileAlone) {
  // The check opens without truncating; a run refused afterwards (bad option value) keeps it.
  const std::string out = testing::TempDir() + "/keep.csv";
  std::ofstream(out) << "keep\n";
  const Result r = run(scenario("paper-constraints.json") + " --out " + out + " --avoidance sideways");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "keep");
  // And a new file's check leaves nothing behind.
  const std::string fresh = testing::TempDir() + "/never-written.csv";
  std::remove(fresh.c_str());
  run(scenario("paper-constraints.json") + " --out " + fresh + " --avoidance sideways");
  EXPECT_FALSE(std::ifstream(fresh).good());
}

TEST(MpcSim, CompareRunsEachModeAndPrintsOneRowEach) {
  const Result r = run(scenario("sphere-only-constraints.json") + " --duration 10 --compare none,constraints");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("\nnone "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\nconstraints "), std::string::npos) << r.output;
  // Flying straight through the sphere collides; the constraints do not.
  const size_t none = r.output.find("\nnone "), constraints = r.output.find("\nconstraints ");
  EXPECT_NE(r.output.substr(none, constraints - none).find("YES"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.substr(constraints).find("YES"), std::string::npos) << r.output;
}

TEST(MpcSim, FigureFliesThePapersTwoCasesInItsMode) {
  Result r = run(scenario("paper-constraints.json") + " --duration 8 --figure 3");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const size_t one = r.output.find("fig. 3, constraints: obstacle 1 only"), both = r.output.find("fig. 3, constraints: both");
  ASSERT_NE(one, std::string::npos) << r.output;
  ASSERT_NE(both, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("YES"), std::string::npos) << r.output;  // figure 3: no collision
  // With --out, one summary row per run; the labels hold commas, so they are quoted.
  const std::string out = testing::TempDir() + "/figure3.csv";
  r = run(scenario("paper-constraints.json") + " --duration 8 --figure 3 --quiet --out " + out);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << r.output;
  std::ifstream csv(out);
  std::string header, first, second, extra;
  std::getline(csv, header);
  std::getline(csv, first);
  std::getline(csv, second);
  EXPECT_FALSE(std::getline(csv, extra));
  EXPECT_EQ(header.rfind("run,collision,min_clearance,max_error,", 0), 0u) << header;
  EXPECT_EQ(first.rfind("\"fig. 3, constraints: obstacle 1 only\",0,", 0), 0u) << first;
  EXPECT_EQ(second.rfind("\"fig. 3, constraints: both obstacles\",0,", 0), 0u) << second;
  r = run(scenario("paper-constraints.json") + " --figure 4");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--figure"), std::string::npos) << r.output;
  r = run(scenario("sphere-only-constraints.json") + " --figure 2");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("two obstacles"), std::string::npos) << r.output;
  r = run(scenario("paper-constraints.json") + " --figure 2 --compare none");
  EXPECT_EQ(r.exitCode, 2);
}

TEST(MpcSim, SweepWritesOneCsvRowPerGridPoint) {
  const std::string out = testing::TempDir() + "/sweep.csv";
  const Result r = run(scenario("sphere-only-constraints.json") +
                       " --duration 6 --sweep position_mpc.k1=2:4:3 --sweep attitude_mpc.alpha=0.1:0.3:2 --quiet --out " + out);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::ifstream file(out);
  std::string header, line;
  std::getline(file, header);
  EXPECT_EQ(header.rfind("position_mpc.k1,attitude_mpc.alpha,collision,min_clearance", 0), 0u) << header;
  std::vector<std::string> rows;
  while (std::getline(file, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows.front().rfind("2,0.1,", 0), 0u) << rows.front();
  EXPECT_EQ(rows.back().rfind("4,0.3,", 0), 0u) << rows.back();
}

TEST(MpcSim, SweepRefusesValuesTheFileWouldRefuse) {
  Result r = run(scenario("paper-constraints.json") + " --sweep position_mpc.alpha=0.5:1.2:2");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("position_mpc.alpha: must be in [0, 1)"), std::string::npos) << r.output;
  r = run(scenario("paper-constraints.json") + " --sweep position_mpc.nonsense=1:2:2");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("position_mpc.nonsense"), std::string::npos) << r.output;
  r = run(scenario("paper-constraints.json") + " --sweep position_mpc.k1=1:2");
  EXPECT_EQ(r.exitCode, 2);
}

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string windy() { return std::string(MPC_SOURCE_DIR) + "/tests/core/fixtures/windy-paper.json"; }

// The run CSV without the solve-time columns, which are the only ones a seed does not fix.
std::string withoutSolveTimes(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<size_t> skip;
  for (int row = 0; std::getline(in, line); ++row) {
    std::istringstream cells(line);
    std::string cell;
    for (size_t column = 0; std::getline(cells, cell, ','); ++column) {
      if (row == 0 && (cell == "pos_solve_ms" || cell == "att_solve_ms")) skip.push_back(column);
      if (std::find(skip.begin(), skip.end(), column) == skip.end()) out += cell + ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace

TEST(MpcSimUncertainWorld, SameSeedSameCsvAnotherSeedAnother) {
  const std::string dir = testing::TempDir();
  for (const char* name : {"/seed5a.csv", "/seed5b.csv"})
    ASSERT_EQ(run(windy() + " --duration 4 --seed 5 --quiet --out " + dir + name).exitCode, 0);
  ASSERT_EQ(run(windy() + " --duration 4 --seed 6 --quiet --out " + dir + "/seed6.csv").exitCode, 0);
  const std::string a = withoutSolveTimes(readText(dir + "/seed5a.csv"));
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, withoutSolveTimes(readText(dir + "/seed5b.csv")));
  EXPECT_NE(a, withoutSolveTimes(readText(dir + "/seed6.csv")));
}

TEST(MpcSimUncertainWorld, MonteCarloPrintsTheOddsAndWritesOneRowPerRealisation) {
  const std::string out = testing::TempDir() + "/mc.csv";
  const Result r = run(windy() + " --duration 3 --monte-carlo 4 --seed 10 --out " + out);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("collision probability: 0.0 % (0 of 4), 95 % Wilson interval [0.0 %, 49.0 %]"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("min clearance: p1"), std::string::npos);
  EXPECT_NE(r.output.find("final error: median"), std::string::npos);
  std::istringstream csv(readText(out));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("run,runs,seed,collision,min_clearance,obs1_clearance,obs2_clearance,max_error,", 0), 0u) << header;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    EXPECT_EQ(line.rfind(std::to_string(i) + ",4," + std::to_string(10 + i) + ",0,", 0), 0u) << line;
  }
  EXPECT_FALSE(std::getline(csv, line));
}

TEST(MpcSimUncertainWorld, ShardsMergedEqualTheSingleMachineStudyRowForRow) {
  const std::string dir = testing::TempDir();
  const std::string study = windy() + " --duration 3 --monte-carlo 3 --sweep position_mpc.safety_margin=0.03:0.1:2 --quiet";
  ASSERT_EQ(run(study + " --out " + dir + "/all.csv").exitCode, 0);
  for (int k = 1; k <= 4; ++k) {
    const Result r = run(study + " --shard " + std::to_string(k) + "/4 --out " + dir + "/part" + std::to_string(k) + ".csv");
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  // Any order of the files.
  Result r = run("--merge " + dir + "/part3.csv " + dir + "/part1.csv " + dir + "/part4.csv " + dir + "/part2.csv --out " +
                 dir + "/merged.csv");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string all = readText(dir + "/all.csv");
  EXPECT_EQ(readText(dir + "/merged.csv"), all);
  EXPECT_EQ(all.rfind("run,runs,position_mpc.safety_margin,seed,", 0), 0u) << all;
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 7);
  // A shard missing, or given twice, is an error naming the run.
  r = run("--merge " + dir + "/part1.csv " + dir + "/part2.csv " + dir + "/part4.csv --out " + dir + "/bad.csv");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("is missing"), std::string::npos) << r.output;
  r = run("--merge " + dir + "/part1.csv " + dir + "/part1.csv --out " + dir + "/bad.csv");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("appears twice"), std::string::npos) << r.output;
}

TEST(MpcSimUncertainWorld, BadStudyOptionsAreRefusedWithTheirName) {
  Result r = run(windy() + " --monte-carlo 4 --shard 3/2");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--shard 3/2: expected K/N with 1 <= K <= N"), std::string::npos) << r.output;
  r = run(windy() + " --shard 1/2");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--shard slices a --monte-carlo study"), std::string::npos) << r.output;
  r = run(windy() + " --monte-carlo 0");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--monte-carlo needs"), std::string::npos) << r.output;
  r = run(windy() + " --seed -3");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--seed needs"), std::string::npos) << r.output;
  r = run(windy() + " --monte-carlo 2 --compare none,penalty");
  EXPECT_EQ(r.exitCode, 2);
}

// Every numeric setting of the description (core/io/settings.hpp) is a --sweep axis: the paper's
// file swept over its own value of each, two settings per run.
TEST(MpcSim, SweepTakesEverySettingOfTheDescription) {
  const mpc::ScenarioLoadResult loaded = mpc::loadScenarioFile(scenario("paper-constraints.json"));
  ASSERT_TRUE(loaded.ok) << loaded.error;
  std::vector<std::string> axes;
  for (const mpc::SettingRef& ref : mpc::concreteSettings(loaded.scenario)) {
    if (ref.setting->kind != mpc::SettingKind::Number) continue;
    const std::string path = mpc::settingPath(ref);
    double value = path == "duration" ? 0.2 : mpc::settingValue(loaded.scenario, ref);
    if (std::isinf(value)) value = ref.setting->displayMax;  // detection_range: a sweep is of finite values
    const std::string v = mpc::formatShortest(value);
    axes.push_back("'" + path + "=" + v + ":" + v + ":1'");  // quoted: [0] is a shell pattern
  }
  ASSERT_GT(axes.size(), 60u);
  for (std::size_t i = 0; i < axes.size(); i += 2) {
    std::string arguments = scenario("paper-constraints.json") + " --duration 0.2 --quiet --sweep " + axes[i];
    if (i + 1 < axes.size()) arguments += " --sweep " + axes[i + 1];
    const Result r = run(arguments);
    EXPECT_EQ(r.exitCode, 0) << arguments << "\n" << r.output;
  }
}

namespace {
std::string mission(const char* name) { return std::string(MPC_TEST_FIXTURES) + "/missions/" + name; }
}  // namespace

TEST(MpcSim, FliesAQGroundControlPlanAndExportsTheFlownPath) {
  const std::string out = testing::TempDir() + "/mission-run.csv";
  const std::string plan = testing::TempDir() + "/mission-out.plan";
  const std::string wpl = testing::TempDir() + "/mission-out.waypoints";
  const Result r = run(mission("inclusion-polygon.plan") + " --out " + out + " --export-plan " + plan +
                       " --export-waypoints " + wpl + " --tolerance 0.1");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("avoidance constraints"), std::string::npos) << r.output;
  // Its third item lies outside its own fence: said before the flight (the fence is enforced).
  EXPECT_NE(r.output.find("warning: " + mission("inclusion-polygon.plan") +
                          ": mission.items[2]: outside the inclusion fence geoFence.polygons[0]"),
            std::string::npos) << r.output;
  // The reference is held inside the fence: the flight stays inside and names what it did not reach.
  EXPECT_NE(r.output.find("inclusion fences: the flown path stays inside"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not reached: reference.waypoints[3] (18.9 m outside boundaries[0])"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("written to " + plan), std::string::npos) << r.output;
  const Result back = run(plan + " --duration 1 --quiet");
  EXPECT_EQ(back.exitCode, 0) << back.output;
  const Result backWpl = run(wpl + " --duration 1 --quiet");
  EXPECT_EQ(backWpl.exitCode, 0) << backWpl.output;
}

TEST(MpcSim, ExportNeedsAGeoOrigin) {
  const std::string plan = testing::TempDir() + "/paper.plan";
  Result r = run(scenario("paper-constraints.json") + " --duration 2 --export-plan " + plan);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("no geo_origin"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--origin LAT,LON,ALT"), std::string::npos) << r.output;
  r = run(scenario("paper-constraints.json") + " --duration 2 --origin 91,8,400 --export-plan " + plan);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--origin 91,8,400: latitude: must be in [-90, 90] (got 91)"), std::string::npos) << r.output;
  r = run(scenario("paper-constraints.json") + " --duration 2 --origin 47.3977419,8.545594,487.989 --quiet --export-plan " + plan);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("obstacles[0]: a sphere"), std::string::npos) << r.output;
}

TEST(MpcSim, RefusedMissionNamesTheItem) {
  const Result r = run(mission("bad-terrain-frame.plan"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("mission.items[5]: altitude is terrain-relative (frame 10)"), std::string::npos) << r.output;
}

// --obstacles: a GeoJSON map's buildings and mast join the scenario (placed through its geo_origin),
// its skipped features are warned of, a bad map is refused by feature and field.
TEST(MpcSim, ObstaclesFromAMap) {
  const std::string maps = std::string(MPC_TEST_FIXTURES) + "/maps/";
  const Result r = run(maps + "street.json --obstacles " + maps + "street.geojson --duration 3");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("obstacles: 5 from"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("warning: " + maps + "street.geojson: features[4].geometry.type: LineString is not an obstacle"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("obstacle 5 (cylinder)"), std::string::npos) << r.output;
  const Result bad = run(maps + "street.json --obstacles " + maps + "bad-short-ring.geojson");
  EXPECT_EQ(bad.exitCode, 2) << bad.output;
  EXPECT_NE(bad.output.find("features[3].geometry.coordinates[0]: ring needs at least 4 positions (got 3)"), std::string::npos)
      << bad.output;
  const Result nowhere = run(scenario("paper-constraints.json") + " --obstacles " + maps + "street.geojson");
  EXPECT_EQ(nowhere.exitCode, 2) << nowhere.output;
  EXPECT_NE(nowhere.output.find("geo_origin: the scenario has none"), std::string::npos) << nowhere.output;
}

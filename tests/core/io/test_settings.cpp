// The settings description (core/io/settings.hpp) against the file format it describes: every
// setting is read and written by the loader at the place the description says, every legal value
// up to the edges of its range survives a save and a load unchanged, and the ranges are the
// loader's own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "core/io/scenario_edit.hpp"
#include "core/io/scenario_io.hpp"
#include "core/io/settings.hpp"

using namespace mpc;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Saves and loads back; the reloaded scenario's file must be the same text.
::testing::AssertionResult roundTrips(const Scenario& s, Scenario* reloaded = nullptr) {
  const std::string invalid = validateScenario(s);
  if (!invalid.empty()) return ::testing::AssertionFailure() << "refused: " << invalid;
  const std::string json = scenarioToJson(s);
  const ScenarioLoadResult r = parseScenarioJson(json);
  if (!r.ok) return ::testing::AssertionFailure() << "the saved file does not load: " << r.error << "\n" << json;
  if (!r.warnings.empty()) return ::testing::AssertionFailure() << "warning on reload: " << r.warnings.front();
  const std::string again = scenarioToJson(r.scenario);
  if (again != json) return ::testing::AssertionFailure() << "changed by a save and load:\n" << json << "\n---\n" << again;
  if (reloaded) *reloaded = r.scenario;
  return ::testing::AssertionSuccess();
}

// The loader ties the sample time, both horizons and the duration together (horizon >= Ts, at
// most 1000 horizon samples, at most 1e6 run samples): an edge of one is tried with the others at
// the same value, which every one of those rules allows.
void setTimingTogether(Scenario& s, double value) {
  s.sampleTime = value;
  s.positionMpc.horizon = value;
  s.attitudeMpc.horizon = value;
  s.duration = value;
}

bool isTiming(const std::string& path) {
  return path == "sample_time" || path == "position_mpc.horizon" || path == "attitude_mpc.horizon";
}

}  // namespace

TEST(Settings, PathsAreUniqueAndEveryEntryIsComplete) {
  std::set<std::string> paths;
  for (const Setting& s : settings()) {
    EXPECT_TRUE(paths.insert(s.path).second) << "duplicate " << s.path;
    EXPECT_FALSE(s.label.empty()) << s.path;
    EXPECT_FALSE(s.help.empty()) << s.path;
    EXPECT_TRUE(s.get && s.set) << s.path;
    EXPECT_EQ(s.list != SettingList::None, s.path.find("[i]") != std::string::npos) << s.path;
    EXPECT_LT(s.displayMin, s.displayMax) << s.path;
    // The panel's span never contradicts the file format: it lies inside the legal range.
    EXPECT_TRUE(s.legal.contains(s.displayMin)) << s.path << " display min " << s.displayMin;
    EXPECT_TRUE(s.legal.contains(s.displayMax)) << s.path << " display max " << s.displayMax;
    if (s.scale == SettingScale::Log) {
      EXPECT_GT(s.displayMin, 0.0) << s.path;
    }
    if (s.kind == SettingKind::Choice) {
      EXPECT_GE(s.choices.size(), 2u) << s.path;
    }
    EXPECT_EQ(findSetting(s.path), &s);
  }
  EXPECT_EQ(findSetting("position_mpc.k9"), nullptr);
}

TEST(Settings, RestartFlagsAreTheProblemStructure) {
  std::set<std::string> restart;
  for (const Setting& s : settings())
    if (s.apply == SettingApply::Restart) restart.insert(s.path);
  const std::set<std::string> expected{"vehicle.mass",         "vehicle.inertia[0]",  "vehicle.inertia[1]",
                                       "vehicle.inertia[2]",   "vehicle.gravity",     "sample_time",
                                       "position_mpc.horizon", "attitude_mpc.horizon"};
  // Beyond the problem structure, the realisation of the uncertain world is drawn when a run
  // starts: the seed, the wind and the controllers' model error restart it.
  std::set<std::string> structure;
  for (const std::string& path : restart)
    if (path.rfind("environment.", 0) != 0 && path.rfind("model_error.", 0) != 0 && path.rfind("estimator.", 0) != 0 &&
        path.rfind("sensors.", 0) != 0)
      structure.insert(path);
  EXPECT_EQ(structure, expected);
  EXPECT_TRUE(restart.count("environment.seed") && restart.count("environment.wind.mean[0]") &&
              restart.count("model_error.mass"));
  EXPECT_FALSE(restart.count("sensors.position_sigma") || restart.count("vehicle.drag[0]"));
}

TEST(Settings, ConcretePathsResolveAndUnknownOnesAreRefused) {
  const Scenario s = paperScenario();
  SettingRef ref;
  std::string error;
  ASSERT_TRUE(resolveSetting(s, "obstacles[1].penalty.Q[2]", &ref, &error)) << error;
  EXPECT_EQ(ref.setting->path, "obstacles[i].penalty.Q[2]");
  EXPECT_EQ(ref.item, 1u);
  EXPECT_EQ(settingPath(ref), "obstacles[1].penalty.Q[2]");
  EXPECT_EQ(settingValue(s, ref), s.obstacles[1].penaltyQ.z());
  ASSERT_TRUE(resolveSetting(s, "reference.waypoints[1][0]", &ref, &error)) << error;
  EXPECT_EQ(settingValue(s, ref), 8.0);
  for (const char* bad : {"obstacles[2].radius", "obstacles[i].radius", "obstacles[].radius", "obstacles[1]",
                          "position_mpc.Q[6]", "position_mpc.Q", "k1", "", "obstacles[18446744073709551616].radius",
                          "sample_time[0]"}) {
    EXPECT_FALSE(resolveSetting(s, bad, &ref, &error)) << bad;
    EXPECT_EQ(error.rfind(std::string(bad) + ": ", 0), 0u) << error;
  }
}

// Every setting of the description is read by the loader from the place its path names, and
// written back there: a value set through the description survives the file.
TEST(Settings, EverySettingIsReadAndWrittenByTheLoaderAtItsPath) {
  const Scenario paper = paperScenario();
  std::size_t checked = 0;
  for (const SettingRef& ref : concreteSettings(paper)) {
    const Setting& s = *ref.setting;
    const std::string path = settingPath(ref);
    Scenario edited = paper;
    double value;
    if (s.kind == SettingKind::Choice) {
      value = std::fmod(settingValue(paper, ref) + 1, static_cast<double>(s.choices.size()));
    } else if (path == "position_mpc.u_min[0]" || path == "attitude_mpc.gamma_min[0]") {
      value = settingValue(paper, ref) - 0.5;  // stays below its maximum
    } else {
      // Inside the display span (legal) and different from the paper's value.
      const double mid = 0.5 * (s.displayMin + s.displayMax);
      value = mid == settingValue(paper, ref) ? s.displayMin : mid;
      if (isTiming(path)) setTimingTogether(edited, value);
    }
    setSettingValue(edited, ref, value);
    Scenario reloaded;
    ASSERT_TRUE(roundTrips(edited, &reloaded)) << path << " = " << value;
    EXPECT_EQ(settingValue(reloaded, ref), value) << path;
    // Only this setting (and the timing partners) changed.
    const std::vector<std::string> changed = changedSettings(paper, reloaded);
    ASSERT_FALSE(changed.empty()) << path;
    if (!isTiming(path)) {
      EXPECT_EQ(changed, std::vector<std::string>{path}) << path;
    }
    ++checked;
  }
  EXPECT_GT(checked, 60u);
}

// A legal value outside the display span: what the old side panel clamped (Q = 0 shown as 0.01).
TEST(Settings, ScenarioWithZeroWeightsAndClosedEdgesLoadsAndSavesBackUnchanged) {
  Scenario s = paperScenario();
  s.positionMpc.Q.setZero();
  s.attitudeMpc.Q.setZero();
  for (const SettingRef& ref : concreteSettings(s)) {
    const Setting& setting = *ref.setting;
    if (setting.kind != SettingKind::Number || isTiming(setting.path)) continue;
    if (setting.list == SettingList::Waypoints) continue;  // equal waypoints make a zero-length segment
    if (setting.path == "environment.ceiling") continue;  // stays above the ground, at its minimum here
    // P needs an entry > 0 (a cylinder has P z = 0): only its x entry goes to 0.
    const bool metricP = setting.path.find("constraint.P") != std::string::npos;
    if (metricP && setting.path.find("constraint.P[0]") == std::string::npos) continue;
    if (setting.legal.minInclusive && std::isfinite(setting.legal.min)) setSettingValue(s, ref, setting.legal.min);
  }
  EXPECT_EQ(s.positionMpc.Q, Vec6::Zero());
  EXPECT_EQ(s.obstacles[0].radius, kMinObstacleRadius);
  EXPECT_EQ(s.positionMpc.alpha, 0.0);
  EXPECT_EQ(s.vehicle.gravity, 0.0);
  Scenario reloaded;
  ASSERT_TRUE(roundTrips(s, &reloaded));
  EXPECT_TRUE(changedSettings(s, reloaded).empty());
  EXPECT_EQ(reloaded.positionMpc.Q, Vec6::Zero());
}

// Each end of each legal range (the end itself when closed, the nearest double inside when open)
// is accepted by the loader and by the checked setter, and survives a save and a load; one step
// beyond it is refused with the setting's path.
TEST(Settings, EveryEdgeOfEveryLegalRangeLoadsAndSavesBackUnchanged) {
  // An explicit duration, as before "auto": a waypoint at the edge of the map would give an
  // "auto" run far beyond the sample limit.
  const Scenario paper = [] {
    Scenario s = paperScenario();
    s.duration = 28;
    return s;
  }();
  std::size_t edges = 0;
  for (const SettingRef& ref : concreteSettings(paper)) {
    const Setting& s = *ref.setting;
    if (s.kind != SettingKind::Number || ref.item > 0) continue;
    const std::string path = settingPath(ref);
    for (const double edge : {s.legal.lowestLegal(), s.legal.highestLegal()}) {
      if (std::isinf(edge) && !(edge > 0 && s.legal.infinityAllowed)) continue;
      Scenario edited = paper;
      if (isTiming(path)) setTimingTogether(edited, edge);
      setSettingValue(edited, ref, edge);
      Scenario reloaded;
      ASSERT_TRUE(roundTrips(edited, &reloaded)) << path << " = " << edge;
      EXPECT_EQ(settingValue(reloaded, ref), edge) << path;
      Scenario viaSetter = edited;
      setSettingValue(viaSetter, ref, settingValue(paper, ref));
      std::string error;
      if (!isTiming(path)) {
        EXPECT_TRUE(setScenarioNumber(&viaSetter, path, edge, &error)) << path << " = " << edge << ": " << error;
      }
      ++edges;
      // One step outside is refused, naming the setting.
      const double outside = edge == s.legal.lowestLegal() ? std::nextafter(edge, -kInf) : std::nextafter(edge, kInf);
      if (std::isinf(edge)) continue;
      Scenario beyond = edited;
      setSettingValue(beyond, ref, outside);
      if (path == "duration" && outside == kAutoDuration) {
        EXPECT_EQ(validateScenario(beyond), "");  // below the smallest duration is "auto"
        continue;
      }
      EXPECT_EQ(validateScenario(beyond).rfind(path + ": must be", 0), 0u)
          << path << " = " << outside << ": " << validateScenario(beyond);
    }
  }
  EXPECT_GT(edges, 50u);
}

TEST(Settings, ChoicesAreTheFileNamesAndNumbersOnlyAreSweptAsNumbers) {
  const Scenario paper = paperScenario();
  const Setting* avoidance = findSetting("avoidance");
  ASSERT_NE(avoidance, nullptr);
  EXPECT_EQ(avoidance->choices, (std::vector<std::string>{"none", "penalty", "constraints"}));
  EXPECT_EQ(findSetting("obstacles[i].shape")->choices, (std::vector<std::string>{"sphere", "cylinder", "box", "prism"}));
  Scenario s = paper;
  std::string error;
  ASSERT_TRUE(setSetting(&s, "avoidance", 1, &error)) << error;
  EXPECT_EQ(s.avoidance, AvoidanceMode::Penalty);
  EXPECT_FALSE(setSetting(&s, "avoidance", 3, &error));
  EXPECT_EQ(error.rfind("avoidance: ", 0), 0u) << error;
  EXPECT_FALSE(setSetting(&s, "avoidance", 0.5, &error));
  EXPECT_FALSE(setScenarioNumber(&s, "avoidance", 1, &error));
  EXPECT_NE(error.find("\"constraints\""), std::string::npos) << error;
  EXPECT_EQ(s.avoidance, AvoidanceMode::Penalty);
}

TEST(Settings, ObstacleRadiusLimitsAllowKilometreGeofences) {
  Scenario s = paperScenario();
  s.obstacles[0].radius = 47000.0;  // a 47 km sphere
  s.obstacles[1].radius = 5000.0;   // a 5 km cylinder
  EXPECT_EQ(validateScenario(s), "");
  s.obstacles[0].radius = 0.04;
  EXPECT_EQ(validateScenario(s), "obstacles[0].radius: must be in [0.05, 1e+05] (got 0.04)");
}

TEST(Settings, ChangedSettingsAndRestartFollowTheDescription) {
  const Scenario a = paperScenario();
  Scenario b = a;
  EXPECT_TRUE(changedSettings(a, b).empty());
  EXPECT_FALSE(needsRestart(a, b));
  b.positionMpc.k1 = 4.0;
  b.obstacles[1].radius = 0.7;
  EXPECT_EQ(changedSettings(a, b), (std::vector<std::string>{"obstacles[1].radius", "position_mpc.k1"}));
  EXPECT_FALSE(needsRestart(a, b));
  b.obstacles.pop_back();
  EXPECT_EQ(changedSettings(a, b), (std::vector<std::string>{"obstacles", "position_mpc.k1"}));
  b.attitudeMpc.horizon = 0.5;
  EXPECT_TRUE(needsRestart(a, b));
}

// The record's default is what a new scenario holds and what a file without the member loads to;
// the settings the paper's literal reading changes are the only ones withPaperSettings moves.
TEST(Settings, EveryRecordCarriesTheDefaultAFileWithoutItLoads) {
  const ScenarioLoadResult empty = parseScenarioJson("{}");
  ASSERT_TRUE(empty.ok) << empty.error;
  const Scenario fresh;
  std::size_t records = 0;
  for (const Setting& s : settings()) {
    if (s.list != SettingList::None) {
      EXPECT_TRUE(std::isnan(s.defaultValue)) << s.path;  // an item's defaults are the item's
      continue;
    }
    const SettingRef ref{&s, 0};
    EXPECT_EQ(settingValue(fresh, ref), s.defaultValue) << s.path;
    if (std::isnan(s.defaultValue)) ADD_FAILURE() << s.path << " has no default";
    EXPECT_EQ(settingValue(empty.scenario, ref), s.defaultValue) << s.path;
    ++records;
  }
  EXPECT_GT(records, 60u);
  EXPECT_EQ(findSetting("position_mpc.k1")->defaultValue, 3.2);            // Table 1
  EXPECT_EQ(findSetting("position_mpc.safety_margin")->defaultValue, 0.035);  // docs/controllers.md
  EXPECT_EQ(findSetting("avoidance")->defaultValue, 2.0);                   // "constraints"
  EXPECT_EQ(findSetting("duration")->defaultValue, kAutoDuration);
}

// A member the layout visits beside its record would be written twice (and the reader refuses to
// take a member twice): no object of a saved file names a member twice.
TEST(Settings, EachRecordIsOneMemberOfTheFile) {
  const ScenarioLoadResult every = loadScenarioFile(MPC_TEST_FIXTURES "/every-member.json");
  ASSERT_TRUE(every.ok) << every.error;
  const std::string text = scenarioToJson(every.scenario);
  std::vector<std::set<std::string>> keysAtDepth(16);
  std::size_t keys = 0, start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end == std::string::npos ? text.size() : end + 1;
    const std::size_t depth = std::min<std::size_t>(line.find_first_not_of(' ') / 2, 15);
    for (std::size_t d = depth + 1; d < keysAtDepth.size(); ++d) keysAtDepth[d].clear();
    const std::size_t colon = line.find("\": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon);
    EXPECT_TRUE(keysAtDepth[depth].insert(key).second) << key << " twice";
    ++keys;
  }
  EXPECT_GT(keys, 100u);
}

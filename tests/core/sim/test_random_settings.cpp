// Constraint mode's promise over the legal settings an operator can pick: random draws of the
// gains, weights, contraction factors and reference speed on the paper's scenario with both
// obstacles, each to be collision-free along the whole path or warned of by name before it flies,
// and none diverging.
//
// Flown with the defaults, position_mpc.lag_model "filtered" and command_slew "attitude"
// (docs/continuous-path.md, "Eighth pass": 0 of 1240 draws over seeds 20261224 and 1-30 collide, 1 of
// 1200 over 31-60, none diverges). With the former defaults, "decaying" and no slew, 2 of these 40
// collide (before main 59fb06f 4 collided and 1 diverged), so the test fails with them.
// MPC_RANDOM_SETTINGS_SEED, _COUNT, _LAG
// (none/held/decaying/filtered) and _SLEW (none/attitude) fly others, _DUMP=DIR saves each failing
// draw as a scenario file for mpc-sim.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>

#include "core/io/scenario.hpp"
#include "core/io/scenario_io.hpp"
#include "core/sim/run_batch.hpp"

using namespace mpc;

namespace {

// At most one draw in this many may break constraint mode's promise (named after it flew).
constexpr int kBreachShare = 10;

// One draw of the ranges: k1 1-10, Q1 0.5-40, S1 0.1-5, alpha1 0.1-0.9, lambda 0.5-3,
// alpha2 0.05-0.5, speed 0.3-2 m/s (or `speeds`); everything else `base` (by default the paper's
// scenario), constraint mode, with `lagModel` and `commandSlew` (the defaults unless given).
Scenario draw(std::mt19937_64& rng, const Scenario& base = paperScenario(), double slowest = 0.3, double fastest = 2,
              LagModel lagModel = PositionMpcParams{}.lagModel, CommandSlew commandSlew = PositionMpcParams{}.commandSlew) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Scenario s = base;
  s.avoidance = AvoidanceMode::Constraints;
  s.positionMpc.k1 = uniform(1, 10);
  for (int i = 0; i < 6; ++i) s.positionMpc.Q(i) = uniform(0.5, 40);
  for (int i = 0; i < 3; ++i) s.positionMpc.S(i) = uniform(0.1, 5);
  s.positionMpc.alpha = uniform(0.1, 0.9);
  s.attitudeMpc.lambda = uniform(0.5, 3);
  s.attitudeMpc.alpha = uniform(0.05, 0.5);
  s.reference.speed = uniform(slowest, fastest);
  if (const char* lag = std::getenv("MPC_RANDOM_SETTINGS_LAG")) {
    for (LagModel m : {LagModel::None, LagModel::Held, LagModel::Decaying, LagModel::Filtered})
      if (std::string(lag) == toString(m)) s.positionMpc.lagModel = m;
  } else {
    s.positionMpc.lagModel = lagModel;
  }
  s.positionMpc.commandSlew = commandSlew;
  if (const char* slew = std::getenv("MPC_RANDOM_SETTINGS_SLEW")) {
    for (CommandSlew m : {CommandSlew::None, CommandSlew::Attitude})
      if (std::string(slew) == toString(m)) s.positionMpc.commandSlew = m;
  }
  return s;
}

std::string describe(const Scenario& s) {
  char text[400];
  std::snprintf(text, sizeof text, "k1 %.2f Q1 (%.1f %.1f %.1f %.1f %.1f %.1f) S1 (%.2f %.2f %.2f) a1 %.2f lambda %.2f a2 %.2f v %.2f",
                s.positionMpc.k1, s.positionMpc.Q(0), s.positionMpc.Q(1), s.positionMpc.Q(2), s.positionMpc.Q(3),
                s.positionMpc.Q(4), s.positionMpc.Q(5), s.positionMpc.S(0), s.positionMpc.S(1), s.positionMpc.S(2),
                s.positionMpc.alpha, s.attitudeMpc.lambda, s.attitudeMpc.alpha, s.reference.speed);
  return text;
}

const char* environment(const char* name, const char* otherwise) {
  const char* value = std::getenv(name);
  return value ? value : otherwise;
}

}  // namespace

TEST(RandomSettings, EveryDrawKeepsClearOrIsWarnedOfByName) {
  const std::uint64_t seed = std::strtoull(environment("MPC_RANDOM_SETTINGS_SEED", "20261224"), nullptr, 10);
  const int count = std::atoi(environment("MPC_RANDOM_SETTINGS_COUNT", "40"));
  const std::string dump = environment("MPC_RANDOM_SETTINGS_DUMP", "");
  std::mt19937_64 rng(seed);
  std::vector<RunRequest> requests;
  for (int i = 0; i < count; ++i) requests.push_back({std::to_string(i), draw(rng)});
  const std::vector<FinishedRun> runs = runBatch(requests, 0, nullptr, false);
  int warned = 0;
  for (const FinishedRun& run : runs) {
    const RunSummary& s = run.summary;
    std::printf("%s: %s | clearance %+.4f final %.3f position failures %d warnings %zu\n", run.label.c_str(),
                describe(run.scenario).c_str(), s.minClearance(), s.finalTrackingError, s.positionFailures, s.warnings.size());
    if (!s.warnings.empty()) {
      ++warned;
      continue;
    }
    EXPECT_FALSE(s.collision) << run.label << ": " << describe(run.scenario) << ": " << s.minClearance();
    EXPECT_LE(s.finalTrackingError, 0.5) << run.label << ": " << describe(run.scenario);
    std::string error;
    if (!dump.empty() && (s.collision || s.finalTrackingError > 0.5)) {
      EXPECT_TRUE(saveScenarioFile(run.scenario, dump + "/draw-" + run.label + ".json", &error)) << error;
    }
  }
  EXPECT_LE(warned, count / 10);
}

// Three draws that entered an obstacle unwarned under "filtered" + "attitude" (seed 3 no. 37 the
// cylinder by 6.8 cm, seed 11 no. 15 the sphere by 1.0 cm, seed 30 no. 39 the cylinder by 0.7 cm):
// riding the margin, the plan stepped its command by the slew (or twice it), the attitude loop's
// rate feed-forward carried it past the step by a third for two periods, which the filter has not
// (it approaches a step from below), and the plan, seeing that only once measured and then as a
// residual lasting a second, chattered against the loop's momentum into the obstacle. With the
// loop's identified overshoot of the steps sent carried over the next periods (fitAttitudeLag's
// periodOvershoot) all three keep clear (docs/continuous-path.md, "Eighth pass").
TEST(RandomSettings, DrawsThatRodeTheMarginIntoAnOvershootKeepClear) {
  std::vector<RunRequest> requests;
  for (const auto& [seed, number] : {std::pair<std::uint64_t, int>{3, 37}, {11, 15}, {30, 39}}) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < number; ++i) draw(rng);
    requests.push_back({std::to_string(seed) + "/" + std::to_string(number), draw(rng)});
  }
  for (const FinishedRun& run : runBatch(requests, 0, nullptr, false)) {
    const RunSummary& s = run.summary;
    EXPECT_TRUE(s.warnings.empty()) << run.label;
    EXPECT_FALSE(s.collision) << run.label << ": " << describe(run.scenario) << ": " << s.minClearance();
    EXPECT_GT(s.minClearance(), 0.0) << run.label;
    EXPECT_LE(s.finalTrackingError, 0.5) << run.label;
  }
}

// The former default lag model ("decaying", an operator's choice) with command_slew "attitude"
// over three seeds: none of the 120 draws diverges. Without the slew the plans swung the commands bound to bound
// faster than the attitude loop can turn, and 3 of these 120 (19 of 520 over 13 seeds) ended tens
// to hundreds of metres from the goal, some with the vehicle upside down; with it none of 520.
// Their collisions: 0 of these 120 (3 in the fourth pass, 18 of 520 in the third), but 2 of 320 on
// seeds 13-20, so they are counted here, not asserted (docs/continuous-path.md, "Fifth pass").
TEST(RandomSettings, TheDecayingLagModelsDrawsUnderTheSlewDivergeNowhere) {
  std::vector<RunRequest> requests;
  for (const std::uint64_t seed : {20261224ull, 1ull, 2ull}) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < 40; ++i)
      requests.push_back({std::to_string(seed) + "/" + std::to_string(i), draw(rng, paperScenario(), 0.3, 2, LagModel::Decaying, CommandSlew::Attitude)});
  }
  int collisions = 0;
  for (const FinishedRun& run : runBatch(requests, 0, nullptr, false)) {
    collisions += run.summary.collision;
    EXPECT_LE(run.summary.finalTrackingError, 0.5) << run.label << ": " << describe(run.scenario);
  }
  std::printf("%zu draws with the decaying lag model: %d collide\n", requests.size(), collisions);
}

namespace {

// Whether `text` names obstacle i as the summaries and warnings do ("obstacles[i]").
bool names(const std::vector<std::string>& lines, size_t i) {
  const std::string name = "obstacles[" + std::to_string(i) + "]";
  for (const std::string& line : lines)
    if (line.find(name) != std::string::npos) return true;
  return false;
}

}  // namespace

// The same draws at a mission's speeds, 5-15 m/s, on the 80 m line past five small spheres and
// poles (fast-field-10ms.json, its lag model: the default), over several seeds: every obstacle the
// continuous path entered is named, before the flight (too fast to avoid) or in the summary after
// it (a breach of constraint mode's promise), never silent; and few draws need the after-the-fact
// warning (2 of these 120 with the default, 1 with "filtered"; MPC_RANDOM_SETTINGS_SEEDS, _COUNT,
// _LAG fly others).
TEST(RandomSettings, AtMissionSpeedsEveryEntryIsNamed) {
  const ScenarioLoadResult loaded = loadScenarioFile(std::string(MPC_SOURCE_DIR) + "/resources/scenarios/fast-field-10ms.json");
  ASSERT_TRUE(loaded.ok) << loaded.error;
  const int count = std::atoi(environment("MPC_RANDOM_SETTINGS_COUNT", "40"));
  const int seeds = std::atoi(environment("MPC_RANDOM_SETTINGS_SEEDS", "3"));
  std::vector<RunRequest> requests;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(20261225 + seed);
    for (int i = 0; i < count; ++i)
      requests.push_back({std::to_string(seed) + "/" + std::to_string(i), draw(rng, loaded.scenario, 5, 15, loaded.scenario.positionMpc.lagModel, loaded.scenario.positionMpc.commandSlew)});
  }
  const std::vector<FinishedRun> runs = runBatch(requests, 0, nullptr, false);
  int breached = 0, entered = 0, warned = 0;
  for (const FinishedRun& run : runs) {
    const RunSummary& s = run.summary;
    ASSERT_TRUE(s.failure.empty()) << run.label << ": " << s.failure;
    warned += !s.warnings.empty();
    breached += !s.breaches.empty();
    for (size_t i = 0; i < s.minClearancePerObstacle.size(); ++i) {
      if (s.minClearancePerObstacle[i] >= 0.0) continue;
      ++entered;
      EXPECT_TRUE(names(s.warnings, i) || names(s.breaches, i))
          << run.label << ": " << describe(run.scenario) << ": entered obstacles[" << i << "] unnamed";
      EXPECT_TRUE(names(s.breaches, i)) << run.label << ": the summary does not name obstacles[" << i << "]";
    }
    if (!s.breaches.empty() || !s.warnings.empty())
      std::printf("%s: %s | clearance %+.4f final %.3f warnings %zu breaches %zu%s%s\n", run.label.c_str(),
                  describe(run.scenario).c_str(), s.minClearance(), s.finalTrackingError, s.warnings.size(),
                  s.breaches.size(), s.breaches.empty() ? "" : ": ", s.breaches.empty() ? "" : s.breaches[0].c_str());
  }
  std::printf("%zu draws: %d warned before flying, %d breached (%d obstacles entered)\n", runs.size(), warned, breached, entered);
  EXPECT_LE(breached, static_cast<int>(runs.size()) / kBreachShare);
}

// Comparison files: the kept runs' labels, visibility and scenarios, written and read back; bad
// files refused naming the field.
#include <gtest/gtest.h>

#include <QTemporaryDir>

#include "core/io/comparison_io.hpp"
#include "core/io/scenario_io.hpp"

using namespace mpc;

namespace {

std::vector<ComparisonRun> twoRuns() {
  ComparisonRun paper{"paper settings", true, withPaperSettings(paperScenario())};
  ComparisonRun tuned{"k1 = 2.5, hidden", false, paperScenario()};
  tuned.scenario.positionMpc.k1 = 2.5;
  tuned.scenario.environment.seed = 42;
  return {paper, tuned};
}

}  // namespace

TEST(ComparisonFile, RoundTripKeepsEveryRunsLabelVisibilityAndSettings) {
  const std::vector<ComparisonRun> runs = twoRuns();
  const ComparisonLoadResult back = parseComparisonJson(comparisonToJson(runs));
  ASSERT_TRUE(back.ok) << back.error;
  ASSERT_EQ(back.runs.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(back.runs[i].label, runs[i].label);
    EXPECT_EQ(back.runs[i].visible, runs[i].visible);
    EXPECT_EQ(scenarioToJson(back.runs[i].scenario), scenarioToJson(runs[i].scenario)) << i;
  }
}

TEST(ComparisonFile, SavedAtomicallyAndLoadedFromDisk) {
  QTemporaryDir dir;
  const std::string path = dir.filePath("study.json").toStdString();
  std::string error;
  ASSERT_TRUE(saveComparisonFile(twoRuns(), path, &error)) << error;
  const ComparisonLoadResult back = loadComparisonFile(path);
  ASSERT_TRUE(back.ok) << back.error;
  EXPECT_EQ(back.runs.size(), 2u);
  EXPECT_FALSE(saveComparisonFile({}, path, &error));
  EXPECT_NE(error.find("no run to save"), std::string::npos) << error;
  EXPECT_TRUE(loadComparisonFile(path).ok) << "a refused save leaves the old file";
  const ComparisonLoadResult missing = loadComparisonFile(dir.filePath("none.json").toStdString());
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.error.find("none.json"), std::string::npos) << missing.error;
}

TEST(ComparisonFile, BadFilesAreRefusedNamingTheField) {
  const std::string good = comparisonToJson(twoRuns());
  const struct {
    std::string text;
    std::string expected;
  } cases[] = {
      {"{", "JSON syntax error"},
      {"[]", "expected a JSON object"},
      {R"({"format": "mpc-planner-scenario", "version": 1})", "format: expected \"mpc-planner-comparison\""},
      {R"({"format": "mpc-planner-comparison", "version": 2, "runs": []})", "version: expected 1"},
      {R"({"format": "mpc-planner-comparison", "version": 1, "runs": []})", "runs: empty"},
      {R"({"format": "mpc-planner-comparison", "version": 1, "runs": [3]})", "runs[0]: expected an object"},
      {R"({"format": "mpc-planner-comparison", "version": 1, "runs": [{"label": 1, "scenario": {}}]})",
       "runs[0].label: expected a string"},
      {R"({"format": "mpc-planner-comparison", "version": 1, "runs": [{"label": "a", "visible": "yes", "scenario": {}}]})",
       "runs[0].visible: expected true or false"},
      {R"({"format": "mpc-planner-comparison", "version": 1, "runs": [{"label": "a", "scenario": {"position_mpc": {"k1": 0}}}]})",
       "runs[0].scenario: position_mpc.k1: must be > 0"},
      {R"({"format": "mpc-planner-comparison", "version": 1, "runs": [{"label": "a", "scenario": {}, "records": []}]})",
       "runs[0]: unknown key \"records\""},
  };
  for (const auto& c : cases) {
    const ComparisonLoadResult r = parseComparisonJson(c.text);
    EXPECT_FALSE(r.ok) << c.text;
    EXPECT_NE(r.error.find(c.expected), std::string::npos) << c.text << " -> " << r.error;
    EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
  }
  std::string many = R"({"format": "mpc-planner-comparison", "version": 1, "runs": [)";
  for (std::size_t i = 0; i <= kMaxComparisonRuns; ++i) many += std::string(i ? "," : "") + R"({"label": "r", "scenario": {}})";
  EXPECT_NE(parseComparisonJson(many + "]}").error.find("at most 64"), std::string::npos);
  EXPECT_TRUE(parseComparisonJson(good).ok);
}

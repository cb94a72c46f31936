// Batches of closed loops (mpc-sim --compare/--sweep/--figure, the planner's comparison) and the
// paper's figures as one-click studies.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include "core/sim/run_batch.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

TEST(PaperFigureRuns, AreTheFirstObstacleOnlyThenBothInTheFiguresMode) {
  const Scenario paper = paperScenario();
  for (int figure : {2, 3}) {
    const std::vector<RunRequest> runs = paperFigureRuns(figure, paper);
    ASSERT_EQ(runs.size(), 2u) << "figure " << figure;
    const AvoidanceMode mode = figure == 2 ? AvoidanceMode::Penalty : AvoidanceMode::Constraints;
    for (size_t i = 0; i < runs.size(); ++i) {
      EXPECT_EQ(runs[i].scenario.avoidance, mode);
      ASSERT_EQ(runs[i].scenario.obstacles.size(), i + 1);
      EXPECT_EQ(runs[i].scenario.obstacles[0].center, paper.obstacles[0].center);
      EXPECT_EQ(runs[i].scenario.positionMpc.horizon, paper.positionMpc.horizon);
    }
    EXPECT_NE(runs[0].label, runs[1].label);
    EXPECT_NE(runs[0].label.find(std::to_string(figure)), std::string::npos) << runs[0].label;
  }
}

TEST(PaperFigureRuns, NeedTwoObstaclesAndAFigureOfThePaper) {
  Scenario oneObstacle = paperScenario();
  oneObstacle.obstacles.resize(1);
  EXPECT_TRUE(paperFigureRuns(3, oneObstacle).empty());
  EXPECT_TRUE(paperFigureRuns(1, paperScenario()).empty());
  EXPECT_TRUE(paperFigureRuns(4, paperScenario()).empty());
}

TEST(RunBatch, Figure3RunsInParallelAsTheyDoAloneAndIsCollisionFree) {
  const std::vector<RunRequest> requests = paperFigureRuns(3, paperScenario());
  const std::vector<FinishedRun> runs = runBatch(requests, 2);
  ASSERT_EQ(runs.size(), requests.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(runs[i].label);
    EXPECT_EQ(runs[i].label, requests[i].label);
    Simulation alone(requests[i].scenario);
    alone.runToEnd();
    ASSERT_EQ(runs[i].records.size(), alone.records().size());
    EXPECT_NEAR((runs[i].records.back().state.position - alone.records().back().state.position).norm(), 0.0, 1e-6);
    EXPECT_EQ(runs[i].summary.samples, static_cast<int>(runs[i].records.size()));
    ASSERT_EQ(runs[i].summary.minClearancePerObstacle.size(), i + 1);
    EXPECT_FALSE(runs[i].summary.collision) << "min clearance " << runs[i].summary.minClearance();
    EXPECT_GT(runs[i].summary.minClearance(), 0.0);
  }
}

TEST(RunBatch, ACancelledBatchStopsAtOnceAndReturnsNothing) {
  std::vector<RunRequest> requests(8, RunRequest{"long", paperScenario()});
  for (RunRequest& r : requests) r.scenario.duration = 1e4;  // hours of flight if not stopped
  std::atomic<bool> cancel{true};
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(runBatch(requests, 2, &cancel).empty());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(RunBatch, HandsEachRunsRecordsToTheCallbackOnceEvenWithoutKeepingThem) {
  std::vector<RunRequest> requests(4, RunRequest{"short", paperScenario()});
  for (size_t i = 0; i < requests.size(); ++i) requests[i].scenario.duration = 1.0 + 0.5 * static_cast<double>(i);
  // Distinct slots per run: the callback runs concurrently on the workers for distinct indices.
  std::vector<std::vector<Vec3>> paths(requests.size());
  std::vector<std::atomic<int>> calls(requests.size());
  const std::vector<FinishedRun> runs =
      runBatch(requests, 2, nullptr, /*keepRecords=*/false, {}, [&](size_t i, const std::vector<SampleRecord>& records) {
        ++calls[i];
        for (const SampleRecord& r : records) paths[i].push_back(r.state.position);
      });
  ASSERT_EQ(runs.size(), requests.size());
  for (size_t i = 0; i < requests.size(); ++i) {
    EXPECT_EQ(calls[i].load(), 1) << i;
    EXPECT_TRUE(runs[i].records.empty()) << i;
    Simulation alone(requests[i].scenario);
    alone.runToEnd();
    ASSERT_EQ(paths[i].size(), alone.records().size()) << i;
    EXPECT_EQ(static_cast<int>(paths[i].size()), runs[i].summary.samples) << i;
    EXPECT_NEAR((paths[i].back() - alone.records().back().state.position).norm(), 0.0, 1e-9) << i;
  }
}

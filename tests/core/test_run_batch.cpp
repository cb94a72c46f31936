// Batches of closed loops (mpc-sim --compare/--sweep/--figure, the planner's comparison) and the
// paper's figures as one-click studies.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include "core/run_batch.hpp"
#include "core/simulation.hpp"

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

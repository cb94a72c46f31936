// mpc-sim as a user runs it: exit codes, messages, the CSV it writes.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "core/run_csv.hpp"

namespace {

struct Result {
  int exitCode;
  std::string output;
};

Result run(const std::string& arguments) {
  const std::string command = std::string(MPC_SIM_EXE) + " " + arguments + " 2>&1";
  Result r{-1, {}};
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string scenario(const char* name) { return std::string(MPC_SOURCE_DIR) + "/resources/scenarios/" + name; }

}  // namespace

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

TEST(MpcSim, UnwritableOutputFailsWithExit1) {
  const Result r = run(scenario("paper-constraints.json") + " --duration 1 --out /nonexistent-dir/run.csv");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent-dir/run.csv"), std::string::npos) << r.output;
}

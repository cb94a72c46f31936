// Replays the inputs kept in tests/core/fixtures/fuzz/: what the fuzz targets (fuzz/) once found,
// and hand-written hostile inputs. `parse-*` files go through mpc::parseScenarioJson, `set-*` files
// ("<path> <value>\n[scenario JSON]") through mpc::setScenarioNumber. Each must be handled without a
// crash, quickly, and a refusal must come with a clear (non-empty, one-line) error; the checks are
// the fuzz targets' own (fuzz/scenario_checks.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/scenario_edit.hpp"
#include "fuzz/mission_checks.hpp"
#include "fuzz/scenario_checks.hpp"

namespace fs = std::filesystem;

namespace {

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> inputs(const std::string& prefix) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(MPC_TEST_FIXTURES "/fuzz"))
    if (e.is_regular_file() && e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(FuzzRegressions, ParseInputsAreRefusedCleanlyOrLoadValid) {
  const auto files = inputs("parse-");
  ASSERT_FALSE(files.empty());
  for (const fs::path& f : files) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(mpcfuzz::checkParse(readAll(f)), "") << f.filename();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << f.filename();
  }
}

TEST(FuzzRegressions, SetNumberInputsAreRefusedCleanlyOrGiveValidScenarios) {
  const auto files = inputs("set-");
  ASSERT_FALSE(files.empty());
  for (const fs::path& f : files) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(mpcfuzz::checkSetNumber(readAll(f)), "") << f.filename();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << f.filename();
  }
}

// `mission-*` files go through both mission readers, the import and the export (fuzz/mission_checks.hpp).
TEST(FuzzRegressions, MissionInputsAreRefusedCleanlyOrImportValid) {
  const auto files = inputs("mission-");
  ASSERT_FALSE(files.empty());
  for (const fs::path& f : files) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(mpcfuzz::checkMission(readAll(f)), "") << f.filename();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << f.filename();
  }
  // The fixtures of the mission tests, well-formed and refused alike.
  for (const auto& e : fs::directory_iterator(MPC_TEST_FIXTURES "/missions")) {
    EXPECT_EQ(mpcfuzz::checkMission(readAll(e.path())), "") << e.path().filename();
  }
}

// An index too large for an int names no element: it must be refused, not wrap to another one.
TEST(FuzzRegressions, SettingPathWithOverflowingIndexIsRefused) {
  for (const char* path : {"obstacles[4294967296].radius", "obstacles[99999999999].radius"}) {
    mpc::Scenario s = mpc::paperScenario();
    std::string error;
    EXPECT_FALSE(mpc::setScenarioNumber(&s, path, 0.7, &error)) << path;
    EXPECT_EQ(s.obstacles[0].radius, 0.5) << path << ": obstacles[0] was edited instead";
    EXPECT_NE(error.find(path), std::string::npos) << error;
  }
}

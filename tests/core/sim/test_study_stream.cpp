// Studies that stream (core/sim/study_stream.hpp) and --merge's checks of every row.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <string>
#include <vector>

#include "core/sim/monte_carlo.hpp"
#include "core/sim/study_stream.hpp"
#include "core/sim/sweep.hpp"
#include "tests/support/small_disk.hpp"

namespace mpc {
namespace {

Scenario shortScenario() {
  Scenario s = paperScenario();
  s.duration = 0.3;
  return s;
}

TEST(StreamRuns, HandsEveryRunOverInOrderWithFewInFlight) {
  const Scenario base = shortScenario();
  std::atomic<int> built{0};
  std::vector<std::size_t> order;
  std::atomic<std::size_t> taken{0};
  std::size_t mostAhead = 0;
  const MakeRun make = [&](std::size_t, RunRequest* r, std::string*) {
    // Built only a few ahead of the oldest not handed over: memory does not grow with the study.
    mostAhead = std::max(mostAhead, static_cast<std::size_t>(built++) - taken.load());
    r->scenario = base;
    return true;
  };
  const TakeRun take = [&](std::size_t index, const RunSummary& s, std::string*) {
    order.push_back(index);
    ++taken;
    return s.samples == 3;
  };
  std::string error;
  ASSERT_TRUE(streamRuns(5, 45, 2, make, take, &error)) << error;
  ASSERT_EQ(order.size(), 40u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], 5 + i);
  EXPECT_LE(mostAhead, 8u + 2u);  // the window (4 per thread) and the runs in flight
}

TEST(StreamRuns, AFailureStopsTheStudyWithItsCause) {
  const Scenario base = shortScenario();
  int took = 0;
  const MakeRun make = [&](std::size_t i, RunRequest* r, std::string* e) {
    r->scenario = base;
    if (i == 30) *e = "point 30 refused";
    return i != 30;
  };
  const TakeRun take = [&](std::size_t, const RunSummary&, std::string*) { return ++took > 0; };
  std::string error;
  EXPECT_FALSE(streamRuns(0, 1000, 2, make, take, &error));
  EXPECT_EQ(error, "point 30 refused");
  EXPECT_LT(took, 100);  // stopped, not flown to the end
}

TEST(SweepGrid, PointByIndexIsThePointOfTheHeldGrid) {
  std::vector<SweepAxis> axes(2);
  std::string error;
  ASSERT_TRUE(makeSweepAxis("position_mpc.k1", 2, 4, 3, &axes[0], &error)) << error;
  ASSERT_TRUE(makeSweepAxis("obstacles[0].radius", 0.5, 1.0, 2, &axes[1], &error)) << error;
  std::vector<StudyPoint> held;
  ASSERT_TRUE(sweepPoints(shortScenario(), axes, &held, &error)) << error;
  ASSERT_EQ(sweepPointCount(axes), held.size());
  for (std::size_t i = 0; i < held.size(); ++i) {
    StudyPoint p;
    ASSERT_TRUE(sweepPoint(shortScenario(), axes, i, &p, &error)) << error;
    EXPECT_EQ(p.values, held[i].values);
    EXPECT_EQ(p.scenario.positionMpc.k1, held[i].scenario.positionMpc.k1);
    EXPECT_EQ(p.scenario.obstacles[0].radius, held[i].scenario.obstacles[0].radius);
  }
  ASSERT_TRUE(makeSweepAxis("obstacles[0].radius", -1, 1, 2, &axes[1], &error)) << error;
  EXPECT_FALSE(checkSweepValues(shortScenario(), axes, &error));
  EXPECT_NE(error.find("obstacles[0].radius"), std::string::npos) << error;
}

class Merge : public testing::Test {
 protected:
  std::string file(const std::string& name, const std::string& text) {
    const std::string path = testing::TempDir() + "/merge-" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string merge(const std::vector<std::string>& inputs) {
    std::string error;
    bool outputFailed = true;
    EXPECT_FALSE(mergeStudyCsv(inputs, testing::TempDir() + "/merged.csv", &error, &outputFailed));
    EXPECT_FALSE(outputFailed) << error;
    return error;
  }
  const std::string header = "run,runs,seed,collision,min_clearance,max_error\n";
};

TEST_F(Merge, EveryRowIsCheckedAndABadOneNamedByFileAndLine) {
  const std::string good = file("a.csv", header + "0,3,1,0,0.5,0.1\n1,3,2,0,0.4,0.2\n");
  struct Case {
    const char* name;
    std::string rows, expected;
  };
  const std::vector<Case> cases = {
      {"cut short", "2,3,3,0,0.3", "line 2: the last row has no line end (the file was cut short?)"},
      {"garbage", "2,3,3,garbage,0.3,0.1\n", "line 2: collision: \"garbage\" is not a number"},
      {"short row", "2,3,3,0\n", "line 2: 4 fields, but the header has 6"},
      {"long row", "2,3,3,0,0.3,0.1,9\n", "line 2: 7 fields, but the header has 6"},
      {"run index", "2.5,3,3,0,0.3,0.1\n", "line 2: run \"2.5\" is not a run index"},
      {"beyond", "7,3,3,0,0.3,0.1\n", "line 2: run 7 is beyond the study's 3"},
      {"other study", "2,4,3,0,0.3,0.1\n", "line 2: belongs to a study of 4 runs, not 3"},
      {"empty cell", "2,3,3,,0.3,0.1\n", "line 2: collision: \"\" is not a number"},
  };
  for (const Case& c : cases) {
    const std::string bad = file("b.csv", header + c.rows);
    const std::string error = merge({good, bad});
    EXPECT_NE(error.find(bad + ", " + c.expected), std::string::npos) << c.name << ": " << error;
  }
  // Sound rows still merge, in run order, whatever the files' order.
  const std::string last = file("c.csv", header + "2,3,3,1,-0.1,0.3\n");
  std::string error;
  ASSERT_TRUE(mergeStudyCsv({last, good}, testing::TempDir() + "/merged.csv", &error)) << error;
  EXPECT_EQ(mpctest::readText(testing::TempDir() + "/merged.csv"),
            header + "0,3,1,0,0.5,0.1\n1,3,2,0,0.4,0.2\n2,3,3,1,-0.1,0.3\n");
  // Interleaved files merge too; a run twice or one missing is named.
  const std::string even = file("even.csv", header + "0,3,1,0,0.5,0.1\n2,3,3,1,-0.1,0.3\n");
  const std::string odd = file("odd.csv", header + "1,3,2,0,0.4,0.2\n");
  ASSERT_TRUE(mergeStudyCsv({even, odd}, testing::TempDir() + "/merged.csv", &error)) << error;
  EXPECT_EQ(mpctest::readText(testing::TempDir() + "/merged.csv"),
            header + "0,3,1,0,0.5,0.1\n1,3,2,0,0.4,0.2\n2,3,3,1,-0.1,0.3\n");
  EXPECT_NE(merge({good, good, last}).find("run 0 appears twice"), std::string::npos);
  EXPECT_NE(merge({good}).find("(run 2 is missing)"), std::string::npos);
  EXPECT_NE(merge({last}).find("(run 0 is missing)"), std::string::npos);
}

}  // namespace
}  // namespace mpc

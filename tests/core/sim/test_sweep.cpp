// The sweep grid (core/sim/sweep.hpp): what `mpc-sim --sweep PATH=FROM:TO:COUNT` and the planner's
// Compare > Sweep fly. A user reads the values as typed: the grid starts at FROM, ends at TO, and
// every point carries its values into the scenario through the same checks as the file.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/io/scenario.hpp"
#include "core/io/settings.hpp"
#include "core/sim/sweep.hpp"

using namespace mpc;

TEST(Sweep, AxisIsEvenlySpacedFromFromToTo) {
  SweepAxis axis;
  std::string error;
  ASSERT_TRUE(makeSweepAxis("position_mpc.k1", 2.0, 4.0, 5, &axis, &error)) << error;
  EXPECT_EQ(axis.path, "position_mpc.k1");
  EXPECT_EQ(axis.values, (std::vector<double>{2.0, 2.5, 3.0, 3.5, 4.0}));
  ASSERT_TRUE(makeSweepAxis("position_mpc.k1", 3.0, 9.0, 1, &axis, &error)) << error;
  EXPECT_EQ(axis.values, std::vector<double>{3.0});  // one value: FROM
}

// The last value is TO as typed, not TO off by a rounding: 0.2 + (0.9 - 0.2) is 0.8999999999999999,
// which would fly a setting the label calls 0.9, and a descending sweep ending on a range's lower
// bound (0.7 -> 0.1 gives 0.09999999999999998) would be refused as out of range.
TEST(Sweep, EndsExactlyOnTo) {
  for (const auto& [from, to] : std::vector<std::pair<double, double>>{{0.2, 0.9}, {0.7, 0.1}, {0.03, 0.1}, {0.1, 0.3}}) {
    for (const int count : {2, 3, 7, 1000}) {
      SweepAxis axis;
      std::string error;
      ASSERT_TRUE(makeSweepAxis("p", from, to, count, &axis, &error)) << error;
      ASSERT_EQ(axis.values.size(), static_cast<size_t>(count));
      EXPECT_EQ(axis.values.front(), from) << from << ":" << to << ":" << count;
      EXPECT_EQ(axis.values.back(), to) << from << ":" << to << ":" << count;
    }
  }
}

// A legal sweep down to a range's closed end: 0.35 + (0.05 - 0.35) is 0.04999999999999999, which
// the radius's range [0.05, 1e5] refused.
TEST(Sweep, ASweepEndingOnALegalBoundIsFlown) {
  SweepAxis axis;
  std::string error;
  ASSERT_TRUE(parseSweepAxis("obstacles[0].radius=0.35:0.05:2", &axis, &error)) << error;
  std::vector<StudyPoint> points;
  ASSERT_TRUE(sweepPoints(paperScenario(), {axis}, &points, &error)) << error;
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].scenario.obstacles[0].radius, kMinObstacleRadius);
  EXPECT_EQ(points[1].values, std::vector<std::string>{"0.05"});
}

TEST(Sweep, AxisRefusesCountsOutsideTheRangeAndNonFiniteEnds) {
  SweepAxis axis;
  std::string error;
  EXPECT_FALSE(makeSweepAxis("position_mpc.k1", 1.0, 2.0, 0, &axis, &error));
  EXPECT_EQ(error, "position_mpc.k1: expected finite FROM and TO and 1 <= COUNT <= 1000");
  EXPECT_FALSE(makeSweepAxis("position_mpc.k1", 1.0, 2.0, kMaxSweepCount + 1, &axis, &error));
  EXPECT_FALSE(makeSweepAxis("position_mpc.k1", 1.0, std::numeric_limits<double>::infinity(), 2, &axis, &error));
  EXPECT_FALSE(makeSweepAxis("position_mpc.k1", std::numeric_limits<double>::quiet_NaN(), 2.0, 2, &axis, &error));
}

TEST(Sweep, ParsesPathFromToCountAndQuotesWhatItRefuses) {
  SweepAxis axis;
  std::string error;
  ASSERT_TRUE(parseSweepAxis("obstacles[0].penalty.K=10:30:3", &axis, &error)) << error;
  EXPECT_EQ(axis.path, "obstacles[0].penalty.K");
  EXPECT_EQ(axis.values, (std::vector<double>{10.0, 20.0, 30.0}));
  for (const std::string bad : {"position_mpc.k1", "position_mpc.k1=1:2", "position_mpc.k1=1:2:3x", "position_mpc.k1=1:2:0",
                                "position_mpc.k1=a:2:3", "position_mpc.k1=1:2:2000"}) {
    EXPECT_FALSE(parseSweepAxis(bad, &axis, &error)) << bad;
    EXPECT_EQ(error, bad + ": expected PATH=FROM:TO:COUNT with 1 <= COUNT <= 1000");
  }
}

TEST(Sweep, PointsCombineTheAxesFirstOutermostAndCarryTheirValues) {
  const Scenario base = paperScenario();
  SweepAxis k1, alpha;
  std::string error;
  ASSERT_TRUE(parseSweepAxis("position_mpc.k1=2:4:3", &k1, &error)) << error;
  ASSERT_TRUE(parseSweepAxis("attitude_mpc.alpha=0.1:0.3:2", &alpha, &error)) << error;
  std::vector<StudyPoint> points;
  ASSERT_TRUE(sweepPoints(base, {k1, alpha}, &points, &error)) << error;
  ASSERT_EQ(points.size(), 6u);
  const std::vector<std::vector<std::string>> labels = {{"2", "0.1"}, {"2", "0.3"}, {"3", "0.1"},
                                                        {"3", "0.3"}, {"4", "0.1"}, {"4", "0.3"}};
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].values, labels[i]) << i;
    EXPECT_EQ(points[i].scenario.positionMpc.k1, k1.values[i / 2]) << i;
    EXPECT_EQ(points[i].scenario.attitudeMpc.alpha, alpha.values[i % 2]) << i;
    // Nothing else moves.
    EXPECT_EQ(points[i].scenario.positionMpc.alpha, base.positionMpc.alpha);
    EXPECT_EQ(points[i].scenario.obstacles.size(), base.obstacles.size());
  }
  // No axis: the scenario itself, once, without values.
  points.clear();
  ASSERT_TRUE(sweepPoints(base, {}, &points, &error)) << error;
  ASSERT_EQ(points.size(), 1u);
  EXPECT_TRUE(points[0].values.empty());
  EXPECT_EQ(points[0].scenario.positionMpc.k1, base.positionMpc.k1);
}

TEST(Sweep, PointsRefuseWhatTheFileWouldRefuseNamingTheSetting) {
  SweepAxis axis;
  std::string error;
  std::vector<StudyPoint> points;
  ASSERT_TRUE(parseSweepAxis("position_mpc.alpha=0.5:1.2:2", &axis, &error)) << error;
  EXPECT_FALSE(sweepPoints(paperScenario(), {axis}, &points, &error));
  EXPECT_NE(error.find("position_mpc.alpha: must be in [0, 1)"), std::string::npos) << error;
  ASSERT_TRUE(parseSweepAxis("position_mpc.nonsense=1:2:2", &axis, &error)) << error;
  EXPECT_FALSE(sweepPoints(paperScenario(), {axis}, &points, &error));
  EXPECT_EQ(error, "position_mpc.nonsense: no such setting in this scenario");
  ASSERT_TRUE(parseSweepAxis("obstacles[5].radius=1:2:2", &axis, &error)) << error;
  EXPECT_FALSE(sweepPoints(paperScenario(), {axis}, &points, &error));
  EXPECT_NE(error.find("obstacles[5]"), std::string::npos) << error;
}

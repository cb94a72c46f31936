#include <gtest/gtest.h>

#include <limits>

#include "core/io/scenario_edit.hpp"

using namespace mpc;

TEST(ScenarioEdit, SetsNestedAndIndexedNumbers) {
  Scenario s = paperScenario();
  std::string error;
  ASSERT_TRUE(setScenarioNumber(&s, "position_mpc.k1", 2.5, &error)) << error;
  ASSERT_TRUE(setScenarioNumber(&s, "attitude_mpc.Q[2]", 3.0, &error)) << error;
  ASSERT_TRUE(setScenarioNumber(&s, "obstacles[1].penalty.K", 7.0, &error)) << error;
  ASSERT_TRUE(setScenarioNumber(&s, "reference.waypoints[1][0]", 9.0, &error)) << error;
  ASSERT_TRUE(setScenarioNumber(&s, "detection_range", 2.0, &error)) << error;
  EXPECT_EQ(s.positionMpc.k1, 2.5);
  EXPECT_EQ(s.attitudeMpc.Q.z(), 3.0);
  EXPECT_EQ(s.obstacles[1].penaltyK, 7.0);
  EXPECT_EQ(s.reference.waypoints[1].x(), 9.0);
  EXPECT_EQ(s.detectionRange, 2.0);
  EXPECT_EQ(s.obstacles[1].constraintP, Vec3(1, 1, 0));  // the rest untouched
}

TEST(ScenarioEdit, RefusesUnknownPathsAndInvalidValuesLeavingTheScenario) {
  Scenario s = paperScenario();
  std::string error;
  EXPECT_FALSE(setScenarioNumber(&s, "position_mpc.k9", 1.0, &error));
  EXPECT_NE(error.find("position_mpc.k9"), std::string::npos);
  EXPECT_FALSE(setScenarioNumber(&s, "obstacles[5].radius", 1.0, &error));
  EXPECT_FALSE(setScenarioNumber(&s, "obstacles[0].radius", -1.0, &error));
  EXPECT_NE(error.find("obstacles[0].radius"), std::string::npos) << error;
  EXPECT_FALSE(setScenarioNumber(&s, "position_mpc.k1", std::numeric_limits<double>::quiet_NaN(), &error));
  EXPECT_FALSE(setScenarioNumber(&s, "avoidance", 1.0, &error));  // not a number
  EXPECT_FALSE(setScenarioNumber(&s, "a..b", 1.0, &error));
  EXPECT_EQ(s.obstacles[0].radius, 0.5);
  EXPECT_EQ(s.positionMpc.k1, 3.2);
}

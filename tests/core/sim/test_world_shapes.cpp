// Flights among the mission world's shapes (docs/world-shapes.md): boxes, a non-convex prism, a
// cylinder with a top, the ground; constraint mode keeps the margin, penalty mode avoids them.
#include <cmath>

#include <gtest/gtest.h>

#include "core/io/avoidance_check.hpp"
#include "core/plant/shapes.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

struct Flight {
  std::vector<SampleRecord> records;
  RunSummary summary;
};

Flight fly(const Scenario& s) {
  Simulation sim(s);
  sim.runToEnd();
  Flight f{sim.records(), summarizeRun(s, sim.records(), sim.wallSeconds())};
  for (const SampleRecord& r : f.records) EXPECT_TRUE(r.state.position.allFinite());
  return f;
}

Scenario straightLine(const Vec3& from, const Vec3& to, double speed) {
  Scenario s = paperScenario();
  s.obstacles.clear();
  s.reference.waypoints = {from, to};
  s.reference.speed = speed;
  return s;
}

// The margin held at every sample, up to how far the vehicle moves between the check points.
constexpr double kMarginSlack = 2e-3;

// A box, a mast whose top is 0.4 m above the path, and an L-shaped building the path crosses.
Scenario threeShapes() {
  Scenario s = straightLine(Vec3(0, 0, -2), Vec3(30, 0, -2), 1.0);
  s.obstacles.push_back(Obstacle::box(Vec3(6, 0.3, -2), Vec3(2, 2, 6), 0.3));
  Obstacle mast = Obstacle::cylinder(Vec3(14, 0, 0), 1.0);
  mast.top = 2.4;
  s.obstacles.push_back(mast);
  s.obstacles.push_back(Obstacle::prism({{20, -4}, {26, -4}, {26, -2}, {22, -2}, {22, 4}, {20, 4}}, 0.0, 10.0));
  s.environment.ground = 0.0;
  return s;
}

// Collision-free, every obstacle's margin kept on the continuous flown path, arrived.
void expectMarginKeptAndArrived(const Scenario& s, const Flight& f) {
  EXPECT_FALSE(f.summary.collision);
  for (size_t i = 0; i < s.obstacles.size(); ++i)
    EXPECT_GT(f.summary.minClearancePerObstacle[i], s.positionMpc.safetyMargin - kMarginSlack) << "obstacle " << i;
  EXPECT_TRUE(f.summary.arrived) << f.summary.finalDistanceToGoal;
}

TEST(WorldShapes, ConstraintModeKeepsTheMarginAroundBoxMastAndLShape) {
  const Scenario s = threeShapes();
  const Flight f = fly(s);
  const double margin = s.positionMpc.safetyMargin;
  expectMarginKeptAndArrived(s, f);
  // Over the mast (0.4 m up) rather than around it (1 m aside): the shorter way.
  double highest = 0.0;
  for (const SampleRecord& r : f.records)
    if (std::abs(r.state.position.x() - 14.0) < 0.5) highest = std::max(highest, -r.state.position.z());
  EXPECT_GT(highest, 2.4 + margin - kMarginSlack);
}

// The penalty of eq. (22) in the signed distance: with a gain for obstacles of this size (the
// paper's K = 15 is for its 1 m sphere at 0.5 m/s), the flight goes round them all.
TEST(WorldShapes, PenaltyModeAvoidsTheShapes) {
  Scenario s = threeShapes();
  s.avoidance = AvoidanceMode::Penalty;
  for (Obstacle& o : s.obstacles) o.penaltyK = 300;
  const Flight f = fly(s);
  EXPECT_FALSE(f.summary.collision);
  // Past the box and the mast; before the L's 8 m wall, square across the path, the penalty's
  // gradient points straight back and the vehicle stalls (a local minimum; constraint mode's
  // escape face goes round it: docs/world-shapes.md).
  EXPECT_GT(f.records.back().state.position.x(), 16.0);
}

// A sphere the reference passes through below its centre, reaching below the ground: without the
// ground the evasion goes under it, through the ground; with it, the vehicle stops descending at
// the ground's margin and goes round.
Scenario underASphere() {
  Scenario s = straightLine(Vec3(0, 0, -0.5), Vec3(8, 0, -0.5), 0.5);
  s.obstacles = {Obstacle::sphere(Vec3(4, 0, -1.0), 1.2)};
  return s;
}

TEST(WorldShapes, EvasionUnderASphereStopsAtTheGroundsMargin) {
  const Flight free = fly(underASphere());
  double lowest = 1e9;
  for (const SampleRecord& r : free.records) lowest = std::min(lowest, -r.state.position.z());
  EXPECT_LT(lowest, -0.2);  // the evasion without a ground: under the sphere, below altitude 0

  Scenario s = underASphere();
  s.environment.ground = 0.0;
  const Flight f = fly(s);
  const double margin = s.positionMpc.safetyMargin;
  EXPECT_GT(f.summary.minGroundClearance, margin - kMarginSlack);
  EXPECT_LT(f.summary.minGroundClearance, margin + 0.05);  // it did go down to the margin
  EXPECT_GT(f.summary.minClearancePerObstacle[0], margin - kMarginSlack);
  EXPECT_FALSE(f.summary.collision);
  EXPECT_TRUE(f.summary.arrived);
}

// An inclusion fence 0.4 m beside the path, a box on the path whose near side is beyond the fence:
// the evasion goes round the far side.
TEST(WorldShapes, InclusionFenceIsEnforced) {
  Scenario s = straightLine(Vec3(0, 0, -2), Vec3(12, 0, -2), 1.0);
  s.obstacles = {Obstacle::box(Vec3(6, -0.5, -2), Vec3(2, 2, 8), 0.0)};
  Boundary fence;
  fence.vertices = {{-2, -8}, {14, -8}, {14, 0.4}, {-2, 0.4}};
  s.boundaries = {fence};
  const Flight f = fly(s);
  const double margin = s.positionMpc.safetyMargin;
  double mostNorth = -1e9;
  for (const SampleRecord& r : f.records) mostNorth = std::max(mostNorth, r.state.position.y());
  EXPECT_LT(mostNorth, 0.4 - margin + kMarginSlack);
  EXPECT_GT(f.summary.minClearancePerObstacle[0], margin - kMarginSlack);
  EXPECT_TRUE(f.summary.arrived);
}

// Ten L-shaped buildings along a 100 m leg at 2 m/s (bench/scenarios/ten-prisms.json), alternately
// across the path and beside it: the planes change from node to node past each corner, and the
// chords between the nodes must keep the margin too (both ends of each on the safe side of one
// plane), as the continuous flown path does.
Scenario tenPrisms() {
  Scenario s = straightLine(Vec3(0, 0, -2), Vec3(100, 0, -2), 2.0);
  for (int i = 0; i < 10; ++i) {
    const double x = 5 + 9 * i, y = i % 2 == 0 ? -2.5 : 1.0;
    s.obstacles.push_back(Obstacle::prism({{x, y}, {x + 4, y}, {x + 4, y + 1.5}, {x + 1.5, y + 1.5}, {x + 1.5, y + 5}, {x, y + 5}}, 0.0, 8.0));
  }
  s.environment.ground = 0.0;
  return s;
}

TEST(WorldShapes, TenLShapedPrismsKeepTheMarginOnTheContinuousPath) {
  const Scenario s = tenPrisms();
  expectMarginKeptAndArrived(s, fly(s));
}

// A waypoint beyond its own inclusion fence is named before the flight with how far out it is;
// so is a leg between kept waypoints that runs out (docs/world-shapes.md, "A waypoint beyond its
// fence").
std::vector<std::string> fenceWarnings(const Scenario& s) {
  std::vector<std::string> out;
  for (const std::string& w : avoidanceWarnings(s))
    if (w.find("boundaries[") != std::string::npos) out.push_back(w);
  return out;
}

TEST(WorldShapes, ReferenceBeyondAFenceIsWarnedOfByName) {
  Scenario s = straightLine(Vec3(0, 0, -2), Vec3(12, 0, -2), 1.0);
  Boundary fence;
  fence.vertices = {{-2, -8}, {14, -8}, {14, 0.4}, {-2, 0.4}};
  s.boundaries = {fence};
  EXPECT_TRUE(fenceWarnings(s).empty());  // 0.4 m inside all along
  s.reference.waypoints.back() = Vec3(12, 3, -2);
  std::vector<std::string> w = fenceWarnings(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "reference.waypoints[1]: 2.6 m outside boundaries[0]: the reference is held 0.135 m inside the fence "
                  "and the vehicle will not reach the waypoint");
  // Within the margin, not outside: named as such.
  s.reference.waypoints.back() = Vec3(12, 0.38, -2);
  w = fenceWarnings(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("reference.waypoints[1]: 0.02 m inside boundaries[0], within its 0.035 m margin:", 0), 0u) << w[0];
  // Both waypoints inside a U-shaped fence, the leg between them across its notch (1 m out).
  s.reference.waypoints = {Vec3(0, 0, -2), Vec3(10, 0, -2)};
  fence.vertices = {{-2, -4}, {12, -4}, {12, 4}, {8, 4}, {8, -1}, {3, -1}, {3, 4}, {-2, 4}};
  s.boundaries = {fence};
  w = fenceWarnings(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("reference.waypoints[0] to [1]: runs 1 m outside boundaries[0]", 0), 0u) << w[0];
  s.avoidance = AvoidanceMode::Penalty;  // fences are enforced in constraint mode only
  EXPECT_TRUE(fenceWarnings(s).empty());
}

// In constraint mode a waypoint beyond its fence is flown to the fence and held there: the flown
// path (every plant sub-step) stays inside by the margin, the vehicle goes on to the next waypoint,
// and the run names the one it did not reach. Before, the reference pressed the vehicle against
// the fence and "no closer than now" let it creep out (0.9 m in 20 s in inclusion-polygon.plan).
TEST(WorldShapes, WaypointBeyondItsFenceIsHeldAtTheFenceAndNamedNotReached) {
  Scenario s = straightLine(Vec3(0, 0, -2), Vec3(12, 0, -2), 1.0);
  s.reference.waypoints = {Vec3(0, 0, -2), Vec3(6, 4, -2), Vec3(12, 0, -2)};
  s.reference.holdTimes = {0, 15, 0};  // 15 s at the unreachable waypoint: the press that crept out
  s.boundaries = {Boundary{{{-2, -8}, {14, -8}, {14, 1}, {-2, 1}}}};
  const Flight f = fly(s);
  const double margin = s.positionMpc.safetyMargin;
  double most = -INFINITY;
  for (const SampleRecord& r : f.records)
    for (const Vec3& p : r.path.empty() ? std::vector<Vec3>{r.state.position} : r.path)
      most = std::max(most, polygonSignedDistance(s.boundaries[0].vertices, p.head<2>()));
  EXPECT_LT(most, -margin + kMarginSlack) << "the flown path reached " << most << " m from the fence";
  EXPECT_TRUE(f.summary.arrived) << f.summary.finalDistanceToGoal;  // and on to the last waypoint
  ASSERT_EQ(f.summary.unreached.size(), 1u);
  EXPECT_EQ(f.summary.unreached[0].rfind("reference.waypoints[1] (3 m outside boundaries[0]): the vehicle came no closer than 3.1", 0), 0u)
      << f.summary.unreached[0];
  EXPECT_NE(formatSummary(s, f.summary).find("not reached: reference.waypoints[1]"), std::string::npos);
  // Not pressed against the fence: no solver failure, the contraction held but for a few samples.
  EXPECT_EQ(f.summary.positionFailures, 0);
}

}  // namespace

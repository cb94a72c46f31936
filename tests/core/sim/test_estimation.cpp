// The closed loop on the state estimator (docs/estimation.md): the ideal world flies exactly as
// on the truth, the filter's covariance is consistent in flight, the chance margins follow the
// estimate's uncertainty, and the disturbance estimate removes the standing offsets of a wrong
// mass and a steady wind.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/io/scenario.hpp"
#include "core/plant/estimator.hpp"
#include "core/sim/run_summary.hpp"
#include "core/sim/simulation.hpp"

namespace mpc {
namespace {

std::vector<SampleRecord> fly(const Scenario& s) {
  Simulation sim(s);
  sim.runToEnd();
  return sim.records();
}

TEST(EstimatedFlight, IdealWorldFliesExactlyAsOnTheTruth) {
  Scenario kalman = paperScenario();
  Scenario none = kalman;
  none.estimator.kind = EstimatorKind::None;
  const std::vector<SampleRecord> a = fly(kalman), b = fly(none);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].state.position, b[k].state.position) << "sample " << k;
    ASSERT_EQ(a[k].state.attitude, b[k].state.attitude) << "sample " << k;
    ASSERT_EQ(a[k].estimated.position, a[k].state.position) << "sample " << k;
    ASSERT_EQ(a[k].margin, 0.0) << "sample " << k;
    ASSERT_EQ(a[k].disturbanceEstimate, Vec3::Zero()) << "sample " << k;
  }
  const RunSummary summary = summarizeRun(kalman, a, 0.0);
  EXPECT_FALSE(summary.collision);
  EXPECT_GE(summary.minClearance(), 0.03);
  EXPECT_LE(summary.finalTrackingError, 0.003);  // 2.1 mm under the filtered lag, 1.2 mm under decaying
  EXPECT_LE(summary.maxTrackingError, 0.6);
}

// NEES of [position; velocity] averaged over 40 seeds in the closed loop with RTK-grade sensors:
// never overconfident (the obstacle margins come from this covariance) beyond the upper 99.5 %
// chi-square bound at more than 5 % of the samples, and not wildly conservative either.
TEST(EstimatedFlight, FilterIsConsistentInFlight) {
  constexpr int kSeeds = 40;
  Scenario s = paperScenario();
  applySensorPreset(s.sensors, SensorPreset::Rtk);
  std::vector<double> nees;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    s.environment.seed = seed;
    const std::vector<SampleRecord> records = fly(s);
    nees.resize(records.size(), 0.0);
    for (std::size_t k = 0; k < records.size(); ++k) {
      const SampleRecord& r = records[k];
      Eigen::Matrix<double, 6, 1> e;
      e << r.estimated.position - r.state.position, r.estimated.velocity - r.state.velocity;
      nees[k] += e.dot(r.estimateCovariance.ldlt().solve(e)) / kSeeds;
    }
  }
  // chi-square(6 N) / N at 99.5 %, Wilson-Hilferty.
  const double z = normalQuantile(0.995), a = 2.0 / (9.0 * 6 * kSeeds);
  const double high = 6.0 * std::pow(1.0 - a + z * std::sqrt(a), 3);
  int above = 0;
  double mean = 0.0;
  for (std::size_t k = 1; k < nees.size(); ++k) {
    above += nees[k] > high;
    mean += nees[k] / static_cast<double>(nees.size() - 1);
  }
  EXPECT_LE(above, static_cast<int>(nees.size()) / 20) << "mean NEES " << mean << ", bound " << high;
  EXPECT_GT(mean, 3.0);
  EXPECT_LT(mean, 6.0 * 1.2);
}

double largestMargin(const Scenario& s) {
  double margin = 0.0;
  for (const SampleRecord& r : fly(s)) margin = std::max(margin, r.margin);
  return margin;
}

TEST(EstimatedFlight, ChanceMarginGrowsWithTheEstimatesSigmaAndVanishesWhenExact) {
  Scenario s = paperScenario();
  s.duration = 8.0;  // up to the sphere's passage
  EXPECT_EQ(largestMargin(s), 0.0);
  applySensorPreset(s.sensors, SensorPreset::Rtk);
  const double rtk = largestMargin(s);
  s.sensors.positionSigma *= 4;
  s.sensors.velocitySigma *= 4;
  const double noisier = largestMargin(s);
  EXPECT_GT(rtk, 0.01);
  EXPECT_GT(noisier, 1.5 * rtk);
  // A smaller risk asks for more margin; off, none at all.
  s.positionMpc.collisionRisk = 1e-5;
  EXPECT_GT(largestMargin(s), noisier);
  s.positionMpc.collisionRisk = std::numeric_limits<double>::infinity();
  EXPECT_EQ(largestMargin(s), 0.0);
}

double finalError(const Scenario& s) {
  const std::vector<SampleRecord> records = fly(s);
  return summarizeRun(s, records, 0.0).finalTrackingError;
}

TEST(EstimatedFlight, WrongMassLeavesNoStandingOffset) {
  for (double error : {0.1, -0.1}) {
    SCOPED_TRACE(error);
    Scenario s = paperScenario();
    s.modelError.mass = error;
    s.modelError.sign = ModelErrorSign::Fixed;
    EXPECT_LE(finalError(s), 0.02);
    s.estimator.disturbance = DisturbanceEstimate::Off;  // the offset the estimate removes
    EXPECT_GT(finalError(s), 0.3);
  }
}

TEST(EstimatedFlight, SteadyWindWithDragLeavesNoStandingOffset) {
  Scenario s = paperScenario();
  s.vehicle.drag = Vec3(0.3, 0.3, 0.5);
  s.environment.wind.mean = Vec3(2.2, 0, 0);
  EXPECT_LE(finalError(s), 0.01);
  s.estimator.disturbance = DisturbanceEstimate::Off;
  EXPECT_GT(finalError(s), 0.03);
}

// Fixes 0.2 s late at RTK grade on the paper's scenario: fused at their time of validity the
// flight stays clear of both obstacles and the estimate within centimetres; fused as if they were
// current the estimate trails the vehicle by the 0.1 m it flies in 0.2 s (5 times the error).
TEST(EstimatedFlight, LateFixesFusedAtTheirTimeKeepTheFlightClear) {
  Scenario s = paperScenario();
  applySensorPreset(s.sensors, SensorPreset::Rtk);
  s.sensors.fixDelay = 0.2;
  double aware = 0.0, naive = 0.0;
  constexpr int kSeeds = 12;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    s.environment.seed = static_cast<std::uint64_t>(seed);
    s.estimator.delayCompensation = DelayCompensation::On;
    const RunSummary r = summarizeRun(s, fly(s), 0.0);
    EXPECT_FALSE(r.collision) << "clearance " << r.minClearance();
    EXPECT_LE(r.estimationErrorP99, 0.08);
    EXPECT_LE(r.finalTrackingError, 0.15);  // p95 7.7 cm over 400 seeds (docs/estimation.md)
    aware += r.estimationErrorP50 / kSeeds;
    s.estimator.delayCompensation = DelayCompensation::Off;
    naive += summarizeRun(s, fly(s), 0.0).estimationErrorP50 / kSeeds;
  }
  EXPECT_GT(naive, 3.0 * aware) << "delay-aware " << aware << " m";
}

}  // namespace
}  // namespace mpc

// The uncertain world: Dryden turbulence, 1 - cosine gusts, drag, actuator limits, sensor noise,
// model error, moving obstacles, seeded reproducibility, and the Monte Carlo statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "core/plant/dryden.hpp"
#include "core/plant/environment.hpp"
#include "core/sim/monte_carlo.hpp"
#include "core/sim/run_summary.hpp"
#include "core/io/scenario.hpp"
#include "core/sim/simulation.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {
namespace {

// Sample autocorrelation at `lag` samples, normalised by the model's variance.
double sampleCovariance(const std::vector<double>& x, std::size_t lag) {
  double sum = 0.0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) sum += x[i] * x[i + lag];
  return sum / static_cast<double>(x.size() - lag);
}

// Over 400 000 samples of 0.5 s (20 000 correlation times of 10 s) the variance and the
// autocorrelation at 0.5, 1 and 2 correlation times are within 5 % of sigma^2 of the model's
// (the estimates' standard deviation is about 1 %), and the correlation length within 10 %.
void expectMatchesModel(DrydenForm form) {
  const double sigma = 1.5, length = 20.0, airspeed = 2.0, Ts = 0.5;
  DrydenFilter filter(form, sigma, length, airspeed, Ts);
  ASSERT_DOUBLE_EQ(filter.timeConstant(), 10.0);
  Rng rng(7, RandomStream::Turbulence);
  filter.start(rng);
  std::vector<double> x(400000);
  for (double& v : x) v = filter.step(rng);
  const double variance = sampleCovariance(x, 0);
  EXPECT_NEAR(variance, sigma * sigma, 0.05 * sigma * sigma);
  for (double lagTime : {5.0, 10.0, 20.0}) {
    SCOPED_TRACE("lag " + std::to_string(lagTime) + " s");
    const auto lag = static_cast<std::size_t>(std::lround(lagTime / Ts));
    EXPECT_NEAR(sampleCovariance(x, lag), filter.autocorrelation(lagTime), 0.05 * sigma * sigma);
  }
  // The correlation length: the integral of the normalised autocorrelation (to 3 T, where the
  // sample estimate is still well above its noise), times V. In full it is L for u and L / 2
  // for v and w; up to 3 T it is L (1 - e^-3) and L (1/2 + e^-3), by parts.
  const double T = filter.timeConstant();
  double integral = 0.0;
  for (std::size_t lag = 0; lag * Ts <= 3 * T + 1e-9; ++lag)
    integral += (lag == 0 || lag * Ts > 3 * T - 1e-9 ? 0.5 : 1.0) * sampleCovariance(x, lag) * Ts;
  const double expected = length * (form == DrydenForm::Longitudinal ? 1 - std::exp(-3.0) : 0.5 + std::exp(-3.0));
  EXPECT_NEAR(airspeed * integral / variance, expected, 0.1 * expected);
}

TEST(Dryden, LongitudinalVarianceAndCorrelationMatchTheModel) { expectMatchesModel(DrydenForm::Longitudinal); }
TEST(Dryden, TransverseVarianceAndCorrelationMatchTheModel) { expectMatchesModel(DrydenForm::Transverse); }

TEST(Dryden, ExactDiscretisationHoldsTheVarianceAtACoarseSampleTime) {
  // Ts = 2 T: an Euler discretisation would be unstable; the exact one keeps sigma.
  DrydenFilter filter(DrydenForm::Transverse, 1.0, 2.0, 1.0, 4.0);
  Rng rng(3, RandomStream::Turbulence);
  filter.start(rng);
  std::vector<double> x(200000);
  for (double& v : x) v = filter.step(rng);
  EXPECT_NEAR(sampleCovariance(x, 0), 1.0, 0.03);
  EXPECT_NEAR(sampleCovariance(x, 1), filter.autocorrelation(4.0), 0.03);
}

TEST(Dryden, LevelsFollowMilHdbk1797AtLowAltitude) {
  WindParams w;
  w.turbulence = TurbulenceLevel::Moderate;
  w.altitude = 0.0;  // clamped to 10 ft
  const TurbulenceAxes a = turbulenceAxes(w);
  const double sigmaW = 0.1 * 30 * 0.514444;  // 0.1 W20, W20 = 30 kt
  EXPECT_NEAR(a.sigma.z(), sigmaW, 1e-12);
  EXPECT_NEAR(a.sigma.x(), sigmaW / std::pow(0.177 + 0.00823, 0.4), 1e-12);
  EXPECT_NEAR(a.length.z(), 3.048, 1e-12);
  EXPECT_NEAR(a.length.x(), 10.0 / std::pow(0.177 + 0.00823, 1.2) * 0.3048, 1e-9);
  w.turbulence = TurbulenceLevel::Light;
  EXPECT_NEAR(turbulenceAxes(w).sigma.z(), sigmaW / 2, 1e-12);
}

TEST(Gust, OneMinusCosineShape) {
  const Gust g{6.0, 2.0, Vec3(0, 3, 0)};
  EXPECT_EQ(g.at(5.99), Vec3::Zero());
  EXPECT_EQ(g.at(8.01), Vec3::Zero());
  EXPECT_NEAR(g.at(6.0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(g.at(7.0).y(), 3.0, 1e-12);  // peak half-way
  EXPECT_NEAR(g.at(6.5).y(), 1.5, 1e-12);  // (1 - cos(pi/2)) / 2
  EXPECT_NEAR(g.at(6.25).y(), 1.5 * (1 - std::cos(M_PI / 4)), 1e-12);
  EXPECT_NEAR(g.at(6.25).y(), g.at(7.75).y(), 1e-12);  // symmetric
  EXPECT_NEAR(g.at(8.0).y(), 0.0, 1e-12);
}

TEST(Drag, ForceOnTheAirRelativeVelocityMatchesHandComputedValues) {
  VehicleParams p;
  p.drag = Vec3(0.3, 0.3, 0.5);
  VehicleState s;
  s.velocity = Vec3(0.5, 0, 0);
  const Vec3 wind(2, -1, 0);
  const double hover = p.mass * p.gravity;
  // Over 1 ms the acceleration is -drag (v - w) / m to first order: x: -0.3 (0.5 - 2) / 8.
  const double h = 1e-3;
  const VehicleState after = integratePlant(p, s, hover, Vec3::Zero(), h, 1, wind);
  const Vec3 acceleration = (after.velocity - s.velocity) / h;
  EXPECT_NEAR(acceleration.x(), 0.05625, 1e-5);
  EXPECT_NEAR(acceleration.y(), -0.0375, 1e-5);  // -0.3 (0 - (-1)) / 8
  EXPECT_NEAR(acceleration.z(), 0.0, 1e-9);
  // Over 10 s the closed form of v' = -(d/m)(v - w): v = w + (v0 - w) e^{-d t / m}.
  const VehicleState later = integratePlant(p, s, hover, Vec3::Zero(), 10.0, 1000, wind);
  EXPECT_NEAR(later.velocity.x(), 2 + (0.5 - 2) * std::exp(-0.3 * 10 / 8), 1e-9);
  EXPECT_NEAR(later.velocity.y(), -1 + (0 + 1) * std::exp(-0.3 * 10 / 8), 1e-9);
  // Without drag the wind does nothing.
  p.drag.setZero();
  EXPECT_EQ(integratePlant(p, s, hover, Vec3::Zero(), 1.0, 10, wind).velocity, s.velocity);
}

Scenario shortPaper(double duration = 8.0) {
  Scenario s = paperScenario();
  s.duration = duration;
  return s;
}

TEST(Saturation, LimitsAreAppliedAndRecorded) {
  Scenario s = shortPaper(4.0);
  // A reference that leaves at full speed while the vehicle is at rest asks for more than hover.
  s.reference.profile = ReferenceProfile::Constant;
  s.reference.start = StartState::Rest;
  s.vehicle.thrustMax = 80.0;           // hover is 78.48 N
  s.vehicle.torqueMax = Vec3(0.05, 0.05, 0.05);
  Simulation sim(s);
  sim.runToEnd();
  int thrustSaturated = 0, torqueSaturated = 0;
  for (const SampleRecord& r : sim.records()) {
    EXPECT_LE(r.thrust, 80.0);
    EXPECT_LE(r.torque.cwiseAbs().maxCoeff(), 0.05 + 1e-15);
    thrustSaturated += r.thrustSaturated;
    torqueSaturated += r.torqueSaturated;
  }
  EXPECT_GT(thrustSaturated, 0);
  EXPECT_GT(torqueSaturated, 0);
  EXPECT_GT(summarizeRun(s, sim.records(), 1.0).saturatedSamples, 0);
  // Unlimited (the default): never saturated.
  Simulation ideal(shortPaper(4.0));
  ideal.runToEnd();
  for (const SampleRecord& r : ideal.records()) EXPECT_FALSE(r.thrustSaturated || r.torqueSaturated);
}

Scenario uncertain(std::uint64_t seed) {
  Scenario s = shortPaper(6.0);
  s.vehicle.drag = Vec3(0.3, 0.3, 0.5);
  s.environment.seed = seed;
  s.environment.wind.mean = Vec3(2, 0, 0);
  s.environment.wind.turbulence = TurbulenceLevel::Moderate;
  s.environment.wind.gusts = {Gust{2.0, 1.0, Vec3(0, 3, 0)}};
  s.sensors.positionSigma = 0.02;
  s.sensors.velocitySigma = 0.05;
  s.sensors.attitudeSigma = 0.005;
  s.sensors.rateSigma = 0.01;
  s.modelError.mass = 0.1;
  s.modelError.inertia = Vec3(0.2, 0.2, 0.2);
  return s;
}

bool sameExceptSolveTimes(const SampleRecord& a, const SampleRecord& b) {
  return a.t == b.t && a.state.position == b.state.position && a.state.velocity == b.state.velocity &&
         a.state.attitude == b.state.attitude && a.measured.position == b.measured.position &&
         a.measured.attitude == b.measured.attitude && a.wind == b.wind && a.thrust == b.thrust &&
         a.torque == b.torque && a.u == b.u && a.positionEvaluations == b.positionEvaluations &&
         a.attitudeEvaluations == b.attitudeEvaluations;
}

TEST(Randomness, SameSeedSameRunAnotherSeedAnotherRun) {
  Simulation a(uncertain(11)), b(uncertain(11)), c(uncertain(12));
  a.runToEnd();
  b.runToEnd();
  c.runToEnd();
  ASSERT_EQ(a.records().size(), b.records().size());
  for (std::size_t i = 0; i < a.records().size(); ++i)
    ASSERT_TRUE(sameExceptSolveTimes(a.records()[i], b.records()[i])) << "sample " << i;
  EXPECT_NE(a.records().back().state.position, c.records().back().state.position);
  EXPECT_NE(a.records()[5].wind, c.records()[5].wind);
  // reset() replays the same realisation.
  a.reset();
  a.runToEnd();
  for (std::size_t i = 0; i < a.records().size(); ++i)
    ASSERT_TRUE(sameExceptSolveTimes(a.records()[i], b.records()[i])) << "after reset, sample " << i;
}

TEST(Randomness, TheWindIsTheMeanPlusTurbulencePlusTheGust) {
  Scenario s = uncertain(5);
  s.environment.wind.turbulence = TurbulenceLevel::None;
  Simulation sim(s);
  sim.runToEnd();
  for (const SampleRecord& r : sim.records()) {
    const double gust = r.t >= 2.0 && r.t <= 3.0 ? 1.5 * (1 - std::cos(2 * M_PI * (r.t - 2.0))) : 0.0;
    EXPECT_NEAR((r.wind - Vec3(2, gust, 0)).norm(), 0.0, 1e-12) << "t = " << r.t;
  }
}

TEST(Sensors, MeasuredStateHasTheGivenNoiseStatistics) {
  Scenario s = shortPaper(28.0);
  s.sensors.positionSigma = 0.02;
  s.sensors.velocitySigma = 0.05;
  s.sensors.attitudeSigma = 0.005;
  s.sensors.rateSigma = 0.01;
  Simulation sim(s);
  sim.runToEnd();
  double n = 0;
  Vec3 sums[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Vec3 squares[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (const SampleRecord& r : sim.records()) {
    const Vec3 e[4] = {r.measured.position - r.state.position, r.measured.velocity - r.state.velocity,
                       logSO3(r.state.attitude.transpose() * r.measured.attitude),
                       r.measured.angularVelocity - r.state.angularVelocity};
    for (int k = 0; k < 4; ++k) {
      sums[k] += e[k];
      squares[k] += e[k].cwiseProduct(e[k]);
    }
    ++n;
  }
  const double sigmas[4] = {0.02, 0.05, 0.005, 0.01};
  for (int k = 0; k < 4; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      SCOPED_TRACE("quantity " + std::to_string(k) + ", axis " + std::to_string(axis));
      // 280 samples: the mean's standard deviation is sigma / 16.7, the sigma estimate's 4.2 %.
      EXPECT_NEAR(sums[k][axis] / n, 0.0, 0.25 * sigmas[k]);
      EXPECT_NEAR(std::sqrt(squares[k][axis] / n), sigmas[k], 0.15 * sigmas[k]);
    }
  }
}

TEST(ModelError, AppliesToTheControllersOnly) {
  Scenario s = shortPaper(3.0);
  s.modelError.mass = 0.1;
  s.modelError.inertia = Vec3(0.2, -0.1, 0.0);
  s.modelError.sign = ModelErrorSign::Fixed;
  Simulation sim(s);
  EXPECT_DOUBLE_EQ(sim.controllerVehicle().mass, 8.8);
  EXPECT_TRUE(sim.controllerVehicle().inertia.isApprox(Vec3(0.384, 0.288, 0.52), 1e-12));
  EXPECT_EQ(sim.scenario().vehicle.mass, 8.0);
  sim.runToEnd();
  // The plant keeps the scenario's mass: replaying the applied inputs on an 8 kg plant gives the
  // recorded states.
  const auto& rec = sim.records();
  VehicleState state = rec.front().state;
  for (std::size_t i = 0; i + 1 < rec.size(); ++i) {
    state = integratePlant(s.vehicle, state, rec[i].thrust, rec[i].torque, s.sampleTime, 10, rec[i].wind);
    ASSERT_LE((state.position - rec[i + 1].state.position).norm(), 1e-9) << "sample " << i;
  }
  // A random sign: both signs over seeds, always of the given magnitude.
  s.modelError.sign = ModelErrorSign::Random;
  std::set<double> masses;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    s.environment.seed = seed;
    masses.insert(Simulation(s).controllerVehicle().mass);
  }
  EXPECT_EQ(masses, (std::set<double>{8.0 * 0.9, 8.0 * 1.1}));
}

TEST(MovingObstacles, CentresMoveAndTheCollisionCheckUsesThem) {
  Scenario s = shortPaper(4.0);
  s.obstacles = {Obstacle::sphere(Vec3(4, 0, 2), 0.5)};
  s.obstacles[0].velocity = Vec3(0, 0.3, 0);
  Simulation sim(s);
  sim.runToEnd();
  for (const SampleRecord& r : sim.records()) {
    ASSERT_EQ(r.obstacleCenters.size(), 1u);
    EXPECT_NEAR((r.obstacleCenters[0] - Vec3(4, 0.3 * r.t, 2)).norm(), 0.0, 1e-12);
    // The period's clearance: the least over the flown sub-step positions against the centre
    // where it is at each, within what the straight chords between them can add (< 0.1 mm here).
    ASSERT_EQ(r.path.size(), 11u);
    double sampled = 1e300;
    for (std::size_t j = 0; j < r.path.size(); ++j)
      sampled = std::min(sampled, (r.path[j] - Vec3(4, 0.3 * (r.t + 0.01 * static_cast<double>(j)), 2)).norm() - 0.5);
    EXPECT_LE(r.minClearance, sampled + 1e-12);
    EXPECT_GE(r.minClearance, sampled - 1e-4);
    EXPECT_LE(r.minClearance, (r.state.position - r.obstacleCenters[0]).norm() - 0.5 + 1e-12);
  }
  EXPECT_NEAR((sim.obstacles()[0].center - Vec3(4, 1.2, 2)).norm(), 0.0, 1e-9);
  // Static obstacles record no centres.
  Simulation still(shortPaper(1.0));
  still.runToEnd();
  EXPECT_TRUE(still.records().back().obstacleCenters.empty());
}

TEST(MovingObstacles, DetectionRangeAppliesToTheMovingSurface) {
  Scenario s = shortPaper(3.0);
  // Starts 3.5 m from the vehicle's start (surface at 3 m), coming at 1 m/s: within 1 m of the
  // vehicle (which moves towards it too) well before t = 2 s, never if it stood still.
  s.obstacles = {Obstacle::sphere(Vec3(-3.5, 0, 2), 0.5)};
  s.obstacles[0].velocity = Vec3(1.0, 0, 0);
  s.detectionRange = 1.0;
  Simulation sim(s);
  sim.runToEnd();
  int detectedAt = -1;
  for (std::size_t i = 0; i < sim.records().size() && detectedAt < 0; ++i)
    if (sim.records()[i].detected > 0) detectedAt = static_cast<int>(i);
  ASSERT_GT(detectedAt, 0);
  const SampleRecord& r = sim.records()[static_cast<std::size_t>(detectedAt)];
  // Detected at the sample instant (minClearance is the least over the period that follows).
  const auto rangeAt = [&](const SampleRecord& k) { return s.obstacles[0].at(k.t).signedDistance(k.state.position); };
  EXPECT_LE(rangeAt(r), 1.0);
  EXPECT_GT(rangeAt(sim.records()[static_cast<std::size_t>(detectedAt - 1)]), 1.0);
  s.obstacles[0].velocity.setZero();
  Simulation still(s);
  still.runToEnd();
  EXPECT_EQ(still.records().back().detected, 0);
}

TEST(MonteCarlo, WilsonIntervalMatchesPublishedValues) {
  // Newcombe (1998), table I: 0/10 -> [0, 0.2775]; 1/29 -> [0.0061, 0.1718]; 81/263 -> [0.2553, 0.3662].
  Proportion p = wilsonInterval(0, 10);
  EXPECT_NEAR(p.low, 0.0, 1e-12);
  EXPECT_NEAR(p.high, 0.2775, 5e-5);
  p = wilsonInterval(1, 29);
  EXPECT_NEAR(p.low, 0.0061, 5e-5);
  EXPECT_NEAR(p.high, 0.1718, 5e-5);
  p = wilsonInterval(81, 263);
  EXPECT_NEAR(p.estimate, 81.0 / 263, 1e-12);
  EXPECT_NEAR(p.low, 0.2553, 5e-5);
  EXPECT_NEAR(p.high, 0.3662, 5e-5);
}

TEST(MonteCarlo, ShardsCoverEveryRunOnce) {
  for (std::size_t count : {0u, 1u, 7u, 200u}) {
    for (int n : {1, 2, 3, 7, 16}) {
      std::size_t next = 0;
      for (int k = 1; k <= n; ++k) {
        const Slice s = shardSlice(count, k, n);
        EXPECT_EQ(s.begin, next);
        next = s.end;
      }
      EXPECT_EQ(next, count);
    }
  }
  int k = 0, n = 0;
  std::string error;
  EXPECT_FALSE(parseShard("3/2", &k, &n, &error));
  EXPECT_NE(error.find("1 <= K <= N"), std::string::npos) << error;
  EXPECT_FALSE(parseShard("0/2", &k, &n, &error));
  EXPECT_FALSE(parseShard("1/2x", &k, &n, &error));
  EXPECT_TRUE(parseShard("2/2", &k, &n, &error));
  EXPECT_EQ(k, 2);
}

TEST(MonteCarlo, StatisticsOfKnownSummaries) {
  std::vector<RunSummary> runs(100);
  for (int i = 0; i < 100; ++i) {
    runs[static_cast<std::size_t>(i)].minClearancePerObstacle = {0.01 * (i + 1) - 0.03};  // -0.02 .. 0.97
    runs[static_cast<std::size_t>(i)].collision = i < 2;
    runs[static_cast<std::size_t>(i)].finalTrackingError = 0.001 * (100 - i);
    runs[static_cast<std::size_t>(i)].saturatedSamples = i % 10 == 0 ? 3 : 0;
  }
  const MonteCarloStats s = monteCarloStats(runs);
  EXPECT_EQ(s.collision.successes, 2);
  EXPECT_NEAR(s.clearanceP1, -0.02, 1e-12);
  EXPECT_NEAR(s.clearanceP5, 0.02, 1e-12);
  EXPECT_NEAR(s.clearanceP50, 0.47, 1e-12);
  EXPECT_NEAR(s.finalErrorP50, 0.050, 1e-12);
  EXPECT_NEAR(s.finalErrorP95, 0.095, 1e-12);
  EXPECT_EQ(s.runsSaturated, 10);
  EXPECT_EQ(s.saturatedSamples, 30);
}

TEST(MonteCarlo, RealisationsGetConsecutiveSeedsAtEveryPoint) {
  Scenario a = shortPaper(), b = shortPaper();
  b.positionMpc.safetyMargin = 0.1;
  const std::vector<StudyRun> runs = monteCarloRuns({{{"0.03"}, a}, {{"0.1"}, b}}, 3, 40);
  ASSERT_EQ(runs.size(), 6u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].index, i);
    EXPECT_EQ(runs[i].point, i / 3);
    EXPECT_EQ(runs[i].seed, 40 + i % 3);
    EXPECT_EQ(runs[i].request.scenario.environment.seed, runs[i].seed);
  }
  EXPECT_EQ(runs[4].request.scenario.positionMpc.safetyMargin, 0.1);
}

// A sphere crossing the path at right angles, timed to reach the path when the vehicle does:
// straight reference (0,0,2) -> (8,0,2), sphere of 0.5 m from (4, -y0, 2) at 0.4 m/s along +y,
// on the path at the reference's half-way time.
Scenario crossingSphere(ObstacleMotion motion, AvoidanceMode mode = AvoidanceMode::Constraints) {
  Scenario s;
  s.avoidance = mode;
  s.reference.waypoints = {Vec3(0, 0, 2), Vec3(8, 0, 2)};
  const double meet = arrivalTime(s) / 2.0;
  s.obstacles = {Obstacle::sphere(Vec3(4, -0.4 * meet, 2), 0.5)};
  s.obstacles[0].velocity = Vec3(0, 0.4, 0);
  s.positionMpc.obstacleMotion = motion;
  return s;
}

double minimumClearance(const Scenario& s) {
  Simulation sim(s);
  sim.runToEnd();
  double least = INFINITY;
  for (const SampleRecord& r : sim.records()) least = std::min(least, r.minClearance);
  return least;
}

TEST(MovingObstacles, PredictionAvoidsACrossingSphere) {
  // Measured (2026-12-15): predicted 0.035 m, the safety margin exactly (the constraint is active
  // while the sphere passes); static -0.120 m, a collision: the plan dodges where the sphere is
  // now, and the sphere moves into the dodge.
  const Scenario s = crossingSphere(ObstacleMotion::Predicted);
  const double predicted = minimumClearance(s);
  const double still = minimumClearance(crossingSphere(ObstacleMotion::Static));
  EXPECT_GT(predicted, s.positionMpc.safetyMargin - 0.005);
  EXPECT_LT(still, 0.0);
}

TEST(MovingObstacles, PredictionWidensThePenaltyModesClearance) {
  // Measured (2026-12-15): predicted 0.190 m, static 0.099 m. Penalty terms keep no margin of
  // their own: without the prediction the plan sees the sphere late and passes closer.
  const double predicted = minimumClearance(crossingSphere(ObstacleMotion::Predicted, AvoidanceMode::Penalty));
  const double still = minimumClearance(crossingSphere(ObstacleMotion::Static, AvoidanceMode::Penalty));
  EXPECT_GT(predicted, 0.0);
  EXPECT_GT(predicted, still + 0.05);
}

}  // namespace
}  // namespace mpc

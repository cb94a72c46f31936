// The state estimator on its own (no controllers): consistency of its covariance (NEES within the
// chi-square bounds over many seeds), convergence of the disturbance estimate to a known constant
// force, and the exact pass-through of ideal sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/plant/environment.hpp"
#include "core/plant/estimator.hpp"
#include "core/plant/imu.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {
namespace {

constexpr double kTs = 0.1;

// The chi-square quantile of `dof` degrees of freedom (Wilson-Hilferty, within 0.1 % at the
// hundreds of degrees of freedom used here).
double chiSquareQuantile(double p, double dof) {
  const double z = normalQuantile(p), a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

struct OpenLoop {
  VehicleParams plant;
  double believedMass = 8.0;
  SensorParams sensors;
  EstimatorParams params;
  double torque = 0.02;  // N m, the amplitude of a slow roll/pitch excitation
  Vec3 velocity = Vec3::Zero();  // m/s at the start: a late fix is then a fix from elsewhere
  int fixLate = 0;       // samples between a fix's validity and its arrival (the world's delay)
};

// Flies the plant open loop (hover thrust for the believed mass, a slow torque) for `steps`
// samples and calls `check(k, truth, estimator)` after each update; each fix arrives `fixLate`
// samples after it was taken, whatever the filter assumes.
template <class Check>
void flyOpenLoop(const OpenLoop& w, std::uint64_t seed, int steps, Check check) {
  Rng sensorRng(seed, RandomStream::Sensors);
  ImuModel imu(w.sensors, kTs, seed);
  StateEstimator estimator(w.params, w.sensors, w.believedMass, w.plant.gravity, kTs);
  VehicleState truth;
  truth.position = Vec3(0, 0, -2);
  truth.velocity = w.velocity;
  const double thrust = w.believedMass * w.plant.gravity;
  ImuSample last;
  std::vector<PositionFix> fixes;
  for (int k = 0; k < steps; ++k) {
    VehicleState measured = measureState(truth, w.sensors, sensorRng);
    measured.angularVelocity += imu.gyroBias();
    fixes.push_back(PositionFix{measured.position, measured.velocity});
    const int taken = k - w.fixLate;
    if (k == 0) estimator.start(measured);
    else estimator.update(measured, taken >= 1 ? &fixes[static_cast<std::size_t>(taken)] : nullptr, last, thrust);
    check(k, truth, estimator);
    const double t = k * kTs;
    const Vec3 torque(w.torque * std::sin(0.7 * t), w.torque * std::cos(0.5 * t), 0.0);
    const VehicleState next = integratePlant(w.plant, truth, thrust, torque, kTs, 10);
    last = imu.sample(w.plant, truth, next, thrust, Vec3::Zero());
    estimator.predict(thrust, last);
    truth = next;
  }
}

TEST(NormalQuantile, MatchesTheTable) {
  EXPECT_NEAR(normalQuantile(0.5), 0.0, 1e-14);
  EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normalQuantile(0.99), 2.326347874040841, 1e-12);
  EXPECT_NEAR(normalQuantile(0.9995), 3.290526731491926, 1e-11);
  EXPECT_NEAR(normalQuantile(1e-6), -4.753424308822899, 1e-10);
}

// The averaged NEES of [position; velocity] over N seeds is chi-square of 6 N degrees of freedom
// over N when the filter's covariance is right, the attitude's of 3 N: per sample, the averages,
// how many samples fall outside the two-sided 99 % bounds, and the position error's RMS.
struct Consistency {
  double meanT = 0.0, meanR = 0.0, lowT = 0.0, highT = 0.0, lowR = 0.0, highR = 0.0;
  int outsideT = 0, outsideR = 0, aboveT = 0;
  double positionRms = 0.0;  // m, over seeds and samples
};
constexpr int kNeesSeeds = 100, kNeesSteps = 150;

Consistency measureConsistency(const OpenLoop& w) {
  std::vector<double> translational(kNeesSteps, 0.0), rotational(kNeesSteps, 0.0);
  double squared = 0.0;
  for (int seed = 1; seed <= kNeesSeeds; ++seed) {
    flyOpenLoop(w, static_cast<std::uint64_t>(seed), kNeesSteps, [&](int k, const VehicleState& truth, const StateEstimator& e) {
      Eigen::Matrix<double, 6, 1> error;
      error << e.estimate().position - truth.position, e.estimate().velocity - truth.velocity;
      translational[k] += error.dot(e.positionVelocityCovariance().ldlt().solve(error)) / kNeesSeeds;
      const Vec3 rotation = logSO3(e.estimate().attitude.transpose() * truth.attitude);
      rotational[k] += rotation.dot(e.attitudeCovariance().ldlt().solve(rotation)) / kNeesSeeds;
      if (k > 0) squared += error.head<3>().squaredNorm() / (kNeesSeeds * (kNeesSteps - 1));
    });
  }
  Consistency c;
  c.lowT = chiSquareQuantile(0.005, 6 * kNeesSeeds) / kNeesSeeds;
  c.highT = chiSquareQuantile(0.995, 6 * kNeesSeeds) / kNeesSeeds;
  c.lowR = chiSquareQuantile(0.005, 3 * kNeesSeeds) / kNeesSeeds;
  c.highR = chiSquareQuantile(0.995, 3 * kNeesSeeds) / kNeesSeeds;
  for (int k = 1; k < kNeesSteps; ++k) {
    c.outsideT += translational[k] < c.lowT || translational[k] > c.highT;
    c.aboveT += translational[k] > c.highT;
    c.outsideR += rotational[k] < c.lowR || rotational[k] > c.highR;
    c.meanT += translational[k] / (kNeesSteps - 1);
    c.meanR += rotational[k] / (kNeesSteps - 1);
  }
  c.positionRms = std::sqrt(squared);
  return c;
}

// Within the bounds at (nearly) every sample: 1 % of the samples are outside by chance;
// consecutive samples are correlated, so allow 5 %. Without `twoSided` only never overconfident
// (the obstacle margins come from this covariance).
void expectConsistent(const Consistency& c, bool twoSided) {
  EXPECT_LE(c.outsideR, kNeesSteps / 20) << "mean NEES " << c.meanR << " (expected 3, bounds " << c.lowR << ".." << c.highR << ")";
  EXPECT_NEAR(c.meanR, 3.0, 0.3);
  if (twoSided) {
    EXPECT_LE(c.outsideT, kNeesSteps / 20) << "mean NEES " << c.meanT << " (expected 6, bounds " << c.lowT << ".." << c.highT << ")";
    EXPECT_NEAR(c.meanT, 6.0, 0.6);
  } else {
    EXPECT_LE(c.aboveT, kNeesSteps / 20) << "mean NEES " << c.meanT << ", upper bound " << c.highT;
    EXPECT_LE(c.meanT, c.highT);
  }
}

void expectConsistent(const SensorParams& sensors, double walk, bool twoSided) {
  OpenLoop w;
  w.sensors = sensors;
  // The disturbance state's walk also absorbs the thrust direction's error from the attitude
  // estimate's, which is correlated over samples where the filter's model takes it as white: at
  // this loop's excitation 0.5 m/s^2/sqrt(s) covers it (the default 0.03 is conservative
  // here, mean NEES 5.2 of 6; with no walk at all the filter is overconfident, 8.6).
  w.params.disturbanceWalk = walk;
  expectConsistent(measureConsistency(w), twoSided);
}

TEST(Estimator, RtkFilterIsConsistent) {
  SensorParams s;
  applySensorPreset(s, SensorPreset::Rtk);
  expectConsistent(s, 0.5, true);
  expectConsistent(s, EstimatorParams{}.disturbanceWalk, false);
}

TEST(Estimator, GnssFilterIsConsistent) {
  SensorParams s;
  applySensorPreset(s, SensorPreset::Gnss);
  s.fixRate = 0.0;  // a fix every sample: this loop has no fix schedule
  expectConsistent(s, 0.5, true);
  expectConsistent(s, EstimatorParams{}.disturbanceWalk, false);
}

// What the filter assumes against what the sensors do (estimator.noise_scale): a filter that
// believes its sensors twice as good as they are is overconfident (NEES above the upper bound at
// most samples), one that believes them twice as bad conservative (below the lower bound), and
// the one that knows them inside the bounds.
TEST(Estimator, AFilterAssumingTooLittleNoiseIsInconsistent) {
  OpenLoop w;
  applySensorPreset(w.sensors, SensorPreset::Rtk);
  w.params.disturbanceWalk = 0.5;  // as RtkFilterIsConsistent: the two-sided bounds hold
  expectConsistent(measureConsistency(w), true);
  w.params.noiseScale = 0.5;
  const Consistency optimistic = measureConsistency(w);
  EXPECT_GT(optimistic.meanT, optimistic.highT);
  EXPECT_GT(optimistic.aboveT, kNeesSteps / 2);
  EXPECT_GT(optimistic.meanR, optimistic.highR);
  w.params.noiseScale = 2.0;
  const Consistency pessimistic = measureConsistency(w);
  EXPECT_LT(pessimistic.meanT, pessimistic.lowT);
  EXPECT_LT(pessimistic.meanR, pessimistic.lowR);
}

// Fixes 0.2 s late (PX4's EKF2_GPS_DELAY is of this order) on a vehicle flying level at 2.2 m/s:
// the filter fusing each at its time of validity stays consistent, and its position error is
// clearly smaller than that of the naive filter, which fuses the late fix as if it were taken now
// and is overconfident by the 0.45 m the vehicle flew since (RMS: RTK 2.4 cm against 44 cm,
// GNSS 0.26 m against 0.51 m).
TEST(Estimator, DelayedFixesAreFusedAtTheirTimeOfValidity) {
  for (SensorPreset preset : {SensorPreset::Rtk, SensorPreset::Gnss}) {
    SCOPED_TRACE(toString(preset));
    OpenLoop w;
    applySensorPreset(w.sensors, preset);
    w.sensors.fixRate = 0.0;  // a fix every sample, each arriving two samples late
    w.sensors.fixDelay = 0.2;
    w.fixLate = 2;
    w.velocity = Vec3(2.0, 1.0, 0.0);
    w.torque = 0.0;
    w.params.disturbanceWalk = 0.5;
    const Consistency aware = measureConsistency(w);
    // RTK's centimetre fixes leave the conservative model noise (its floor, the walk) a larger share:
    // there the filter is never overconfident and within 10 % of its 6 on average.
    expectConsistent(aware, preset == SensorPreset::Gnss);
    EXPECT_GT(aware.meanT, 0.9 * 6.0);
    w.params.delayCompensation = DelayCompensation::Off;
    const Consistency naive = measureConsistency(w);
    EXPECT_GT(naive.meanT, naive.highT);
    EXPECT_GT(naive.aboveT, kNeesSteps / 2);
    EXPECT_GT(naive.positionRms, 1.5 * aware.positionRms) << "delay-aware " << aware.positionRms << " m";
  }
}

// The controllers' mass 10 % light: the thrust they command for hover leaves a constant
// acceleration T (1/m_believed - 1/m) along e3, which the disturbance state must find: over 20
// seeds its mean within 5 % of it after 10 s, and each seed's error within 4 of the filter's sigmas.
TEST(Estimator, DisturbanceConvergesToAKnownConstantForce) {
  for (SensorPreset preset : {SensorPreset::Rtk, SensorPreset::Gnss}) {
    SCOPED_TRACE(toString(preset));
    OpenLoop w;
    applySensorPreset(w.sensors, preset);
    w.sensors.fixRate = 0.0;
    w.plant.mass = 8.8;
    w.torque = 0.0;
    const Vec3 expected(0, 0, w.believedMass * w.plant.gravity * (1.0 / w.believedMass - 1.0 / w.plant.mass));
    constexpr int kSeeds = 20;
    Vec3 mean = Vec3::Zero();
    for (int seed = 1; seed <= kSeeds; ++seed) {
      Vec3 last = Vec3::Zero(), sigma = Vec3::Zero();
      flyOpenLoop(w, static_cast<std::uint64_t>(seed), 100, [&](int, const VehicleState&, const StateEstimator& e) {
        last = e.disturbance();
        sigma = e.disturbanceCovariance().diagonal().cwiseSqrt();
      });
      mean += last / kSeeds;
      EXPECT_LE(((last - expected).cwiseQuotient(sigma)).cwiseAbs().maxCoeff(), 4.0) << "seed " << seed;
    }
    EXPECT_LE((mean - expected).norm(), 0.05 * expected.norm()) << mean.transpose();
  }
}

// The gyro's delta angle is its 1 kHz samples integrated over the period: its noise is
// rate_sigma sqrt(Ts * 1 ms), not one sample held over the period (rate_sigma Ts, ten times it
// at Ts = 0.1 s, a gyro read at 10 Hz), and the bias enters as Ts times the bias.
TEST(Imu, DeltaAngleNoiseIsTheGyrosSamplesIntegrated) {
  SensorParams sensors;
  applySensorPreset(sensors, SensorPreset::Rtk);
  const VehicleParams plant;
  VehicleState rest;
  rest.attitude = expSO3(Vec3(0.02, -0.01, 0.3));
  constexpr int kSamples = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), squares = Eigen::Vector3d::Zero();
  ImuModel imu(sensors, kTs, 7);
  for (int k = 0; k < kSamples; ++k) {
    const Vec3 noise = imu.sample(plant, rest, rest, 78.0, Vec3::Zero()).deltaAngle - kTs * imu.gyroBias();
    sum += noise;
    squares += noise.cwiseAbs2();
  }
  const double expected = sensors.rateSigma * std::sqrt(kTs * kGyroSamplePeriod);
  EXPECT_DOUBLE_EQ(deltaAngleSigma(sensors.rateSigma, kTs), expected);
  for (int i = 0; i < 3; ++i) {
    const double mean = sum(i) / kSamples, sigma = std::sqrt(squares(i) / kSamples - mean * mean);
    EXPECT_NEAR(sigma, expected, 0.03 * expected) << "axis " << i;
    EXPECT_NEAR(mean, 0.0, 4.0 * expected / std::sqrt(kSamples)) << "axis " << i;
  }
  // A period shorter than a gyro sample is one sample held over it.
  EXPECT_DOUBLE_EQ(deltaAngleSigma(0.01, 5e-4), 0.01 * 5e-4);
}

TEST(Estimator, IdealSensorsPassTheTruthThrough) {
  OpenLoop w;  // every sigma zero
  flyOpenLoop(w, 1, 100, [&](int, const VehicleState& truth, const StateEstimator& e) {
    ASSERT_EQ(e.estimate().position, truth.position);
    ASSERT_EQ(e.estimate().velocity, truth.velocity);
    ASSERT_EQ(e.estimate().attitude, truth.attitude);
    ASSERT_EQ(e.estimate().angularVelocity, truth.angularVelocity);
    ASSERT_EQ(e.disturbance(), Vec3::Zero());
    ASSERT_EQ(e.positionCovariance().norm(), 0.0);
  });
}

}  // namespace
}  // namespace mpc

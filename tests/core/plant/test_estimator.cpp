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
};

// Flies the plant open loop (hover thrust for the believed mass, a slow torque) for `steps`
// samples and calls `check(k, truth, estimator)` after each update.
template <class Check>
void flyOpenLoop(const OpenLoop& w, std::uint64_t seed, int steps, Check check) {
  Rng sensorRng(seed, RandomStream::Sensors);
  ImuModel imu(w.sensors, kTs, seed);
  StateEstimator estimator(w.params, w.sensors, w.believedMass, w.plant.gravity, kTs);
  VehicleState truth;
  truth.position = Vec3(0, 0, -2);
  const double thrust = w.believedMass * w.plant.gravity;
  ImuSample last;
  for (int k = 0; k < steps; ++k) {
    VehicleState measured = measureState(truth, w.sensors, sensorRng);
    measured.angularVelocity += imu.gyroBias();
    if (k == 0) estimator.start(measured);
    else estimator.update(measured, true, last, thrust);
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
// over N when the filter's covariance is right; it must stay within the two-sided 99 % bounds
// at (nearly) every sample, and so must the attitude's (3 N degrees of freedom).
void expectConsistent(const SensorParams& sensors, double walk, bool twoSided) {
  OpenLoop w;
  w.sensors = sensors;
  // The disturbance state's walk also absorbs the thrust direction's error from the attitude
  // estimate's, which is correlated over samples where the filter's model takes it as white: at
  // this loop's excitation 0.5 m/s^2/sqrt(s) covers it (the default 0.03 is conservative
  // here, mean NEES 5.2 of 6; with no walk at all the filter is overconfident, 8.6).
  w.params.disturbanceWalk = walk;
  constexpr int kSeeds = 100, kSteps = 150;
  std::vector<double> translational(kSteps, 0.0), rotational(kSteps, 0.0);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    flyOpenLoop(w, static_cast<std::uint64_t>(seed), kSteps, [&](int k, const VehicleState& truth, const StateEstimator& e) {
      Eigen::Matrix<double, 6, 1> error;
      error << e.estimate().position - truth.position, e.estimate().velocity - truth.velocity;
      translational[k] += error.dot(e.positionVelocityCovariance().ldlt().solve(error)) / kSeeds;
      const Vec3 rotation = logSO3(e.estimate().attitude.transpose() * truth.attitude);
      rotational[k] += rotation.dot(e.attitudeCovariance().ldlt().solve(rotation)) / kSeeds;
    });
  }
  int outsideT = 0, outsideR = 0;
  const double lowT = chiSquareQuantile(0.005, 6 * kSeeds) / kSeeds, highT = chiSquareQuantile(0.995, 6 * kSeeds) / kSeeds;
  const double lowR = chiSquareQuantile(0.005, 3 * kSeeds) / kSeeds, highR = chiSquareQuantile(0.995, 3 * kSeeds) / kSeeds;
  double meanT = 0.0, meanR = 0.0;
  for (int k = 1; k < kSteps; ++k) {
    outsideT += translational[k] < lowT || translational[k] > highT;
    outsideR += rotational[k] < lowR || rotational[k] > highR;
    meanT += translational[k] / (kSteps - 1);
    meanR += rotational[k] / (kSteps - 1);
  }
  // 1 % of the samples are outside by chance; consecutive samples are correlated, so allow 5 %.
  EXPECT_LE(outsideR, kSteps / 20) << "mean NEES " << meanR << " (expected 3, bounds " << lowR << ".." << highR << ")";
  EXPECT_NEAR(meanR, 3.0, 0.3);
  if (twoSided) {
    EXPECT_LE(outsideT, kSteps / 20) << "mean NEES " << meanT << " (expected 6, bounds " << lowT << ".." << highT << ")";
    EXPECT_NEAR(meanT, 6.0, 0.6);
  } else {  // never overconfident: the obstacle margins come from this covariance
    EXPECT_LE(meanT, highT);
  }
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

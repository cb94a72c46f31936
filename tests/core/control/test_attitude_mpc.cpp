#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/control/attitude_lag.hpp"
#include "core/control/attitude_mpc.hpp"

using namespace mpc;

TEST(AttitudeMpc, ConvergesFromA30DegreeTilt) {
  const VehicleParams vehicle;
  const AttitudeMpcParams params;
  AttitudeMpc mpc(vehicle, params, 0.1);
  VehicleState s;
  s.attitude = rotationFromEuler(30.0 * M_PI / 180.0, 0.0, 0.0);
  double periodStartL2 = 0.0;
  for (int k = 0; k < 50; ++k) {
    const AttitudeMpcResult r = mpc.solve(s.attitude, s.angularVelocity, Mat3::Identity(), Vec3::Zero(), Vec3::Zero());
    ASSERT_TRUE(r.gamma.allFinite());
    EXPECT_TRUE((r.gamma.array() <= params.gammaMax.array() + 1e-9).all() && (r.gamma.array() >= params.gammaMin.array() - 1e-9).all());
    if (k % 10 == 0) {
      // Each contraction period of Pr samples divides L2 by at least 1 / alpha2 (or reaches the floor).
      if (k > 0) {
        EXPECT_LE(r.L2, std::max(params.alpha * periodStartL2, 1e-6) + 1e-6) << "t = " << k * 0.1;
      }
      periodStartL2 = r.L2;
    }
    EXPECT_TRUE(r.contractionOk) << k;
    s = integratePlant(vehicle, s, vehicle.mass * vehicle.gravity, r.gamma, 0.1, 10);
  }
  const double tilt = std::acos(std::clamp(s.attitude(2, 2), -1.0, 1.0));
  EXPECT_LT(tilt, 1.0 * M_PI / 180.0);
  EXPECT_LT(s.angularVelocity.norm(), 0.02);
}

namespace {

// A model with unequal weights on W~, set to the error (R, omega) and desired rates Wd, dWd.
AttitudeMpcModel modelWithProblem(const Mat3& R, const Vec3& omega, const Vec3& omegaD, const Vec3& omegaDotD) {
  AttitudeMpcParams params;
  params.Q = Vec3(1.0, 2.0, 0.5);
  AttitudeMpcModel model(VehicleParams{}, params, 0.1);
  AttitudeError e;
  e.R = R;
  e.omega = omega;
  model.setProblem(e, omegaD, omegaDotD);
  return model;
}

std::vector<double> randomControls(const AttitudeMpcModel& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<double> x(model.size());
  for (double& v : x) v = u(rng);
  return x;
}

}  // namespace

TEST(AttitudeModel, GradientsMatchFiniteDifferences) {
  AttitudeMpcModel model = modelWithProblem(rotationFromEuler(0.3, -0.2, 0.5), Vec3(0.2, -0.1, 0.3),
                                            Vec3(0.1, 0.05, -0.2), Vec3(0.3, -0.2, 0.1));
  const std::vector<double> x = randomControls(model, 7);
  std::vector<double> g(model.size()), gc(model.size());
  model.cost(x.data(), g.data());
  const int remaining = 6;
  model.lyapunovAtStep(x.data(), remaining, gc.data());
  for (int i = 0; i < model.size(); ++i) {
    std::vector<double> a = x, b = x;
    const double h = 1e-6;
    a[i] += h;
    b[i] -= h;
    const double fd = (model.cost(a.data(), nullptr) - model.cost(b.data(), nullptr)) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "cost, variable " << i;
    const double fdc = (model.lyapunovAtStep(a.data(), remaining, nullptr) - model.lyapunovAtStep(b.data(), remaining, nullptr)) / (2 * h);
    EXPECT_NEAR(gc[i], fdc, 1e-6 * std::max(1.0, std::abs(fdc))) << "L2, variable " << i;
    if (i >= 3 * remaining) {
      EXPECT_EQ(gc[i], 0.0);  // controls after the period's end cannot matter
    }
  }
}

// The fast path evaluates the cost and L2 with both gradients in one sweep (two adjoints side by
// side): it must be the same arithmetic as the separate evaluations the finite differences check,
// to the last bit, at every contraction boundary including the horizon's end.
TEST(AttitudeModel, FusedSweepEqualsTheSeparateOnes) {
  AttitudeMpcModel model = modelWithProblem(rotationFromEuler(-0.4, 0.6, 1.1), Vec3(-0.3, 0.2, 0.1),
                                            Vec3(0.2, -0.1, 0.3), Vec3(-0.1, 0.4, 0.2));
  const std::vector<double> x = randomControls(model, 3);
  for (int remaining = 1; remaining <= model.steps(); ++remaining) {
    std::vector<double> g(model.size()), gc(model.size()), fusedG(model.size()), fusedGc(model.size(), 1.0);
    const double cost = model.cost(x.data(), g.data());
    const double l2 = model.lyapunovAtStep(x.data(), remaining, gc.data());
    double fusedL2 = 0.0;
    const double fusedCost = model.costAndLyapunov(x.data(), fusedG.data(), remaining, fusedGc.data(), &fusedL2);
    EXPECT_EQ(fusedCost, cost);
    EXPECT_EQ(fusedL2, l2);
    for (int i = 0; i < model.size(); ++i) {
      EXPECT_EQ(fusedG[i], g[i]) << "cost, remaining " << remaining << ", variable " << i;
      EXPECT_EQ(fusedGc[i], gc[i]) << "L2, remaining " << remaining << ", variable " << i;
    }
  }
}

TEST(AttitudeModel, EquilibriumHoldsForZeroGammaWhateverTheDesiredRate) {
  const VehicleParams vehicle;
  AttitudeMpcModel model(vehicle, AttitudeMpcParams{}, 0.1);
  model.setProblem(AttitudeError{}, Vec3(0.4, -0.3, 0.2), Vec3(0.5, 0.1, -0.2));
  const std::vector<double> x(model.size(), 0.0);
  const AttitudeError end = model.predicted(x.data(), model.steps());
  EXPECT_LT((end.R - Mat3::Identity()).norm(), 1e-9);
  EXPECT_LT(end.omega.norm(), 1e-9);
}

namespace {

struct RandomAttitudeProblem {
  Mat3 R, Rd;
  Vec3 omega, omegaD, omegaDotD;
};

RandomAttitudeProblem randomProblem(std::mt19937& rng, double maxAngle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomAttitudeProblem p;
  p.Rd = rotationFromEuler(0.3 * u(rng), 0.3 * u(rng), M_PI * u(rng));
  p.R = p.Rd * expSO3(maxAngle * Vec3(u(rng), u(rng), u(rng)) / std::sqrt(3.0));
  p.omega = 0.5 * Vec3(u(rng), u(rng), u(rng));
  p.omegaD = 0.3 * Vec3(u(rng), u(rng), u(rng));
  p.omegaDotD = 0.3 * Vec3(u(rng), u(rng), u(rng));
  return p;
}

AttitudeMpcParams withGammaBound(double bound) {
  AttitudeMpcParams params;
  params.gammaMin = Vec3::Constant(-bound);
  params.gammaMax = Vec3::Constant(bound);
  return params;
}

SolverOptions withGaussNewton(bool on) {
  SolverOptions options;
  options.gaussNewton = on;
  return options;
}

double planCost(AttitudeMpc& mpc) {
  Eigen::VectorXd plan = mpc.plan();
  return mpc.model().cost(plan.data(), nullptr);
}

}  // namespace

// The fast path must find the problem's optimum, not merely a feasible plan: on random first
// samples of a period (contraction by alpha2 over the whole horizon, often active, and bounds
// active for the larger errors) its plan costs no more than SLSQP's and keeps the contraction
// wherever SLSQP does; and it takes most of them, or it would not be a fast path.
TEST(AttitudeGaussNewton, FindsSlsqpsOptimumOnRandomProblems) {
  const VehicleParams vehicle;
  const AttitudeMpcParams params = withGammaBound(0.8);
  const SolverOptions slsqpOnly = withGaussNewton(false), fastPath = withGaussNewton(true);
  std::mt19937 rng(11);
  int fast = 0, active = 0, atBound = 0;
  const int problems = 60;
  for (int k = 0; k < problems; ++k) {
    const RandomAttitudeProblem p = randomProblem(rng, k < 30 ? 0.3 : 1.0);
    AttitudeMpc withFastPath(vehicle, params, 0.1), reference(vehicle, params, 0.1);
    reference.setSolverOptions(slsqpOnly);
    withFastPath.setSolverOptions(fastPath);
    const AttitudeMpcResult a = withFastPath.solve(p.R, p.omega, p.Rd, p.omegaD, p.omegaDotD);
    const AttitudeMpcResult b = reference.solve(p.R, p.omega, p.Rd, p.omegaD, p.omegaDotD);
    ASSERT_FALSE(b.fastPath);
    fast += a.fastPath;
    EXPECT_TRUE(a.contractionOk || !b.contractionOk) << "problem " << k;
    const double ca = planCost(withFastPath), cb = planCost(reference);
    if (a.contractionOk == b.contractionOk) {
      EXPECT_LE(ca, cb + 1e-6 * (1.0 + cb)) << "problem " << k;
    }
    EXPECT_TRUE((withFastPath.plan().array() <= params.gammaMax(0) + 1e-12).all() &&
                (withFastPath.plan().array() >= params.gammaMin(0) - 1e-12).all());
    Eigen::VectorXd plan = withFastPath.plan();
    const double end = withFastPath.model().lyapunovAtStep(plan.data(), withFastPath.model().steps(), nullptr);
    active += a.contractionOk && end > a.L2Bound - 1e-6;
    atBound += (plan.array().abs() >= params.gammaMax(0) - 1e-9).any();
  }
  EXPECT_GE(fast, problems * 8 / 10);
  EXPECT_GE(active, 10);  // the test exercises the constrained case ...
  EXPECT_GE(atBound, 5);  // ... and active bounds
}

// A contraction that cannot be met is never claimed: the fast path gives up, SLSQP cannot meet it
// either and releases it for the rest of the period, and the released problem (bounds only) is the
// fast path's again, in this sample and the following ones.
TEST(AttitudeGaussNewton, LeavesAnUnreachableContractionToTheFallback) {
  const VehicleParams vehicle;
  AttitudeMpcParams params;
  params.alpha = 1e-4;
  params.gammaMin = Vec3::Constant(-0.05);
  params.gammaMax = Vec3::Constant(0.05);
  AttitudeMpc mpc(vehicle, params, 0.1);
  SolverOptions fastPath;
  fastPath.gaussNewton = true;
  mpc.setSolverOptions(fastPath);
  const Mat3 R = rotationFromEuler(0.5, 0.0, 0.0);
  const AttitudeMpcResult first = mpc.solve(R, Vec3::Zero(), Mat3::Identity(), Vec3::Zero(), Vec3::Zero());
  EXPECT_FALSE(first.contractionOk);
  EXPECT_TRUE(first.fastPath);
  EXPECT_LE(first.gamma.cwiseAbs().maxCoeff(), 0.05 + 1e-12);
  const AttitudeMpcResult second = mpc.solve(R, Vec3::Zero(), Mat3::Identity(), Vec3::Zero(), Vec3::Zero());
  EXPECT_TRUE(second.fastPath);  // the released problem has bounds only
  EXPECT_FALSE(second.contractionOk);
}

// Late in a period the contraction's bound (alpha2 times L2 at the period's start) can be out of
// any control's reach after a jolt. The fast path then releases it by minimising L2 alone, without
// SLSQP; it must release exactly what SLSQP cannot meet (never a contraction SLSQP holds), and do
// so for a fraction of SLSQP's evaluations.
TEST(AttitudeGaussNewton, ReleasesOnlyWhatSlsqpCannotMeet) {
  const VehicleParams vehicle;
  const AttitudeMpcParams params = withGammaBound(0.5);
  const SolverOptions slsqpOnly = withGaussNewton(false), fastPath = withGaussNewton(true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int bothReleased = 0, fastEvaluations = 0, slsqpEvaluations = 0;
  for (int period = 0; period < 12; ++period) {
    AttitudeMpc fast(vehicle, params, 0.1), reference(vehicle, params, 0.1);
    fast.setSolverOptions(fastPath);
    reference.setSolverOptions(slsqpOnly);
    const RandomAttitudeProblem start = randomProblem(rng, 0.4);
    bool fastReleased = false, referenceReleased = false;
    for (int k = 0; k < fast.model().steps(); ++k) {
      // The period starts calm; from its middle on, the vehicle is knocked further off each sample.
      RandomAttitudeProblem p = start;
      if (k >= 4) p.R = start.R * expSO3(0.15 * (k - 3) * Vec3(u(rng), u(rng), u(rng)));
      const AttitudeMpcResult a = fast.solve(p.R, p.omega, p.Rd, p.omegaD, p.omegaDotD);
      const AttitudeMpcResult b = reference.solve(p.R, p.omega, p.Rd, p.omegaD, p.omegaDotD);
      const bool newlyReleased = !a.contractionOk && !fastReleased;
      EXPECT_TRUE(a.contractionOk || !b.contractionOk) << "period " << period << ", sample " << k;
      if (newlyReleased && !referenceReleased && !b.contractionOk) {
        ++bothReleased;
        fastEvaluations += a.evaluations;
        slsqpEvaluations += b.evaluations;
        EXPECT_TRUE(a.fastPath) << "period " << period << ", sample " << k;
      }
      fastReleased = fastReleased || !a.contractionOk;
      referenceReleased = referenceReleased || !b.contractionOk;
    }
  }
  EXPECT_GE(bothReleased, 4);  // the test exercises releases ...
  EXPECT_LT(fastEvaluations * 3, slsqpEvaluations) << fastEvaluations << " against " << slsqpEvaluations;
}

TEST(AttitudeLag, TheIdentifiedLagIsTheFractionOfAStepLeftAfterOneSample) {
  // The defaults' attitude loop does about 70 % of a step of Rd within the sample it is made in
  // (its feed-forward of Rd's rate): a first-order lag of about 0.08 s leaves as much.
  const VehicleParams vehicle;
  const AttitudeMpcParams params;
  const double tau = attitudeLagTime(vehicle, params, 0.1, 0.08);
  EXPECT_GT(tau, 0.05);
  EXPECT_LT(tau, 0.12);
  // Ten times the inertia against the same torque bounds: a slower loop, a longer lag.
  VehicleParams heavy = vehicle;
  heavy.inertia *= 10.0;
  EXPECT_GT(attitudeLagTime(heavy, params, 0.1, 0.08), 1.5 * tau);
}

TEST(AttitudeLag, ANewCommandsMeanShareOverItsPeriodIsTheLoopsNotTheExponentials) {
  // The loop builds its rate up before it turns the thrust (the share grows about as t^2): over the
  // step's own period it realises about a quarter of the step on average, where the first-order
  // lag that is as far along at the next sample has 1 - (1 - rho) tau / Ts, about 0.42.
  const VehicleParams vehicle;
  const AttitudeMpcParams params;
  const AttitudeLagFit fit = fitAttitudeLag(vehicle, params, 0.1, 0.08);
  EXPECT_EQ(fit.time, attitudeLagTime(vehicle, params, 0.1, 0.08));
  const double rho = std::exp(-0.1 / fit.time), exponential = 1.0 - (1.0 - rho) * fit.time / 0.1;
  EXPECT_GT(exponential, 0.38);
  EXPECT_GT(fit.periodShare, 0.15);
  EXPECT_LT(fit.periodShare, 0.3);
  // Below the end of the period's share, as a mean of a share growing from zero must be.
  EXPECT_LT(fit.periodShare, 1.0 - rho);
}

TEST(AttitudeLag, TheLoopOvershootsAStepForTwoPeriodsWhereTheFilterHasNot) {
  // The loop's rate feed-forward takes it past the step after the step's own period (the filter,
  // identified on that period's end, approaches it from below): by about a third of the step over
  // the next period, a quarter over the one after, and at the next sample by a third; the filter's
  // 1 - rho^2 there is 0.92 of it.
  const VehicleParams vehicle;
  const AttitudeMpcParams params;
  const AttitudeLagFit fit = fitAttitudeLag(vehicle, params, 0.1, 0.08);
  EXPECT_GT(fit.periodOvershoot[0], 0.25);
  EXPECT_LT(fit.periodOvershoot[0], 0.45);
  EXPECT_GT(fit.periodOvershoot[1], 0.15);
  EXPECT_LT(fit.periodOvershoot[1], fit.periodOvershoot[0]);
  EXPECT_GT(fit.sampleOvershoot[0], 0.25);
  // Without a share (a loop that gives no step within the period) nothing is identified.
  EXPECT_EQ(AttitudeLagFit{}.periodOvershoot[0], 0.0);
}

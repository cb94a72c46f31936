#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "core/control/attitude_lag.hpp"
#include "core/control/position_mpc.hpp"
#include "core/io/scenario.hpp"
#include "core/io/scenario_io.hpp"
#include "core/sim/simulation.hpp"

using namespace mpc;

namespace {

Eigen::VectorXd randomPlan(int n, unsigned seed, double scale = 2.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd U(n);
  for (int i = 0; i < n; ++i) U(i) = u(rng);
  return U;
}

Vec6 someError() { return (Vec6() << 0.3, -0.2, 0.1, -0.5, 0.4, 0.2).finished(); }

// Fine RK4 of eq. (6) without disturbance, X' = A X + B u, u piecewise constant.
Vec6 rk4(const PositionMpcModel& model, Vec6 X, const Eigen::VectorXd& U, double tau) {
  const int substeps = 200;
  const double Ts = model.sampleTime();
  double t = 0.0;
  for (int i = 0; i < model.steps() && t < tau - 1e-12; ++i) {
    const double end = std::min(tau, (i + 1) * Ts);
    const double h = (end - t) / substeps;
    Vec6 Bu = Vec6::Zero();
    Bu.tail<3>() = U.segment<3>(3 * i);
    auto f = [&](const Vec6& x) -> Vec6 { return model.A() * x + Bu; };
    for (int s = 0; s < substeps; ++s) {
      const Vec6 k1 = f(X), k2 = f(X + 0.5 * h * k1), k3 = f(X + 0.5 * h * k2), k4 = f(X + h * k3);
      X += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    t = end;
  }
  return X;
}

}  // namespace

TEST(PositionModel, ExactDiscretisationMatchesFineRk4) {
  const PositionMpcModel model(8.0, PositionMpcParams{}, 0.1);
  const Eigen::VectorXd U = randomPlan(model.size(), 1);
  for (double tau : {0.05, 0.1, 0.73, 1.5, 2.99, 3.0})
    EXPECT_LT((model.predictState(someError(), U, tau) - rk4(model, someError(), U, tau)).norm(), 1e-10) << tau;
}

TEST(PositionModel, QuadraticCostEqualsTheIntegralOfEquation9) {
  const PositionMpcParams params;
  const PositionMpcModel model(8.0, params, 0.1);
  const Eigen::VectorXd U = randomPlan(model.size(), 2);
  const Vec6 X0 = someError();
  // Composite Simpson with many points on the exact trajectory.
  const int N = 6000;
  const double horizon = model.steps() * 0.1, h = horizon / N;
  double integral = 0.0;
  for (int k = 0; k <= N; ++k) {
    const double tau = k * h;
    const Vec6 X = model.predictState(X0, U, tau);
    const double w = (k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    integral += w * X.dot(params.Q.cwiseProduct(X));
  }
  integral *= h / 3.0;
  for (int i = 0; i < model.steps(); ++i) integral += 0.1 * U.segment<3>(3 * i).dot(params.S.cwiseProduct(U.segment<3>(3 * i)));
  EXPECT_NEAR(model.trackingCost(U, X0, nullptr), integral, 1e-6 * integral);
}

TEST(PositionModel, CostGradientMatchesFiniteDifferences) {
  const PositionMpcModel model(8.0, PositionMpcParams{}, 0.1);
  const Eigen::VectorXd U = randomPlan(model.size(), 3);
  Eigen::VectorXd g(model.size());
  model.trackingCost(U, someError(), g.data());
  for (int i = 0; i < model.size(); i += 7) {
    Eigen::VectorXd a = U, b = U;
    a(i) += 1e-6;
    b(i) -= 1e-6;
    const double fd = (model.trackingCost(a, someError(), nullptr) - model.trackingCost(b, someError(), nullptr)) / 2e-6;
    EXPECT_NEAR(g(i), fd, 1e-5 * std::max(1.0, std::abs(fd)));
  }
}

TEST(PositionModel, EndPositionMapsAgreeWithPrediction) {
  const PositionMpcModel model(8.0, PositionMpcParams{}, 0.1);
  const Eigen::VectorXd U = randomPlan(model.size(), 4);
  const Eigen::VectorXd ends = model.endPositionMap() * U + model.endPositionFree() * someError();
  for (int i = 0; i < model.steps(); ++i)
    EXPECT_LT((ends.segment<3>(3 * i) - model.predictState(someError(), U, (i + 1) * 0.1).head<3>()).norm(), 1e-12);
  const Eigen::VectorXd w = model.choleskyFactorTransposed() * U;
  EXPECT_LT((model.whitening() * w - U).norm(), 1e-9);
}

// Each axis is built on its own (docs/controllers.md): with a different weight on every state and
// input every map must still be the whole model's, checked here against the exact prediction.
TEST(PositionModel, EveryMapHoldsWithADifferentWeightOnEachAxis) {
  PositionMpcParams params;
  params.Q << 1, 2, 3, 4, 5, 6;
  params.S << 0.5, 0.7, 0.9;
  PositionMpcModel model(8.0, params, 0.1);
  model.prepareQuadratureNodes();
  const int n = model.size();
  const Vec6 X0 = someError();
  const Eigen::VectorXd U = randomPlan(n, 5);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);

  // The cost is the integral of eq. (9), by composite Simpson on the exact trajectory.
  const int N = 6000;
  const double h = model.steps() * 0.1 / N;
  double integral = 0.0;
  for (int k = 0; k <= N; ++k) {
    const Vec6 X = model.predictState(X0, U, k * h);
    integral += ((k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0)) * X.dot(params.Q.cwiseProduct(X));
  }
  integral *= h / 3.0;
  for (int i = 0; i < model.steps(); ++i) integral += 0.1 * U.segment<3>(3 * i).dot(params.S.cwiseProduct(U.segment<3>(3 * i)));
  EXPECT_NEAR(model.trackingCost(U, X0, nullptr), integral, 1e-6 * integral);

  // Positions at the ends of the periods and at the quadrature nodes, and the contraction state.
  const Eigen::VectorXd ends = model.endPositionMap() * U + model.endPositionFree() * X0;
  const Eigen::VectorXd nodes = model.nodePositionMap() * U + model.nodePositionFree() * X0;
  for (int i = 0; i < model.steps(); ++i) {
    EXPECT_LT((ends.segment<3>(3 * i) - model.predictState(X0, U, (i + 1) * 0.1).head<3>()).norm(), 1e-12) << i;
    const Vec6 contraction = model.contractionFree(i + 1) * X0 + model.contractionMap(i + 1) * U;
    EXPECT_LT((contraction - model.predictState(X0, U, (i + 1) * 0.1)).norm(), 1e-12) << i;
  }
  for (int node = 0; node < 3 * model.steps(); ++node) {
    const double tau = model.nodeTimes()[static_cast<size_t>(node)];
    EXPECT_LT((nodes.segment<3>(3 * node) - model.predictState(X0, U, tau).head<3>()).norm(), 1e-12) << node;
  }

  // The whitened maps: T = Lt^-1, and each *White map is its map times T.
  const Eigen::MatrixXd& T = model.whitening();
  EXPECT_LT((T * model.choleskyFactorTransposed() - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-9);
  EXPECT_LT((model.endPositionMapWhite() - model.endPositionMap() * T).norm(), 1e-9);
  EXPECT_LT((model.nodePositionMapWhite() - model.nodePositionMap() * T).norm(), 1e-9);
  EXPECT_LT((model.contractionMapWhite(7) - model.contractionMap(7) * T).norm(), 1e-9);

  // The cost's Hessian is 2 H = 2 Lt' Lt, T T' inverts H, T w is the whitening, and the
  // unconstrained gain zeroes the gradient.
  Eigen::VectorXd g(n), g0(n);
  model.trackingCost(U, X0, g.data());
  model.trackingCost(zero, X0, g0.data());
  const Eigen::VectorXd HU = 0.5 * (g - g0);
  EXPECT_LT((model.choleskyFactorTransposed().transpose() * (model.choleskyFactorTransposed() * U) - HU).norm(), 1e-9);
  EXPECT_LT((model.unwhiten(model.whiteningTransposedTimes(HU)) - U).norm(), 1e-9);
  EXPECT_LT((model.unwhiten(U) - T * U).norm(), 1e-12);
  EXPECT_LT((model.whiten(U) - model.choleskyFactorTransposed() * U).norm(), 1e-12);
  EXPECT_LT((model.whiteningTransposedTimes(U) - T.transpose() * U).norm(), 1e-12);
  model.trackingCost(model.unconstrainedGain() * X0, X0, g.data());
  EXPECT_LT(g.norm(), 1e-9);
  // The gradient at U = 0 is 2 F X0, and whiteLinear is T' F.
  EXPECT_LT((model.whiteLinear() * X0 - T.transpose() * (0.5 * g0)).norm(), 1e-9);

  // A sequence whose period i is f_i d, composed: each map times that sequence.
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(model.steps(), 1.0, 0.1);
  const Vec3 lag(0.3, -0.7, 0.2);
  Eigen::VectorXd sequence(n);
  for (int i = 0; i < model.steps(); ++i) sequence.segment<3>(3 * i) = f(i) * lag;
  const PositionMpcModel::PeriodComposition composed = model.composeOverPeriods(f);
  EXPECT_LT((composed.end * lag - model.endPositionMap() * sequence).norm(), 1e-12);
  EXPECT_LT((composed.node * lag - model.nodePositionMap() * sequence).norm(), 1e-12);
  EXPECT_LT((composed.contraction[9] * lag - model.contractionMap(9) * sequence).norm(), 1e-12);
  EXPECT_LT((model.contractionResponse(9, sequence) - model.contractionMap(9) * sequence).norm(), 1e-12);
  // The tracking part of the cost's Hessian: the gradient's change without the S-term.
  model.trackingCost(sequence, Vec6::Zero(), g.data());
  for (int i = 0; i < model.steps(); ++i) g.segment<3>(3 * i) -= 2.0 * 0.1 * params.S.cwiseProduct(sequence.segment<3>(3 * i));
  EXPECT_LT((2.0 * composed.cost * lag - g).norm(), 1e-9);

  // Period i's offset D moves its nodes by (I + A s) D; the cost's gradient then grows by
  // 2 periodLinear(i) D, whose entry j is 2 sum over the period's nodes of w (G e_j)' Q (I + A s) D.
  const Vec6 D = (Vec6() << 0.2, -0.1, 0.3, 0.05, -0.4, 0.1).finished();
  for (int i : {0, 11, model.steps() - 1}) {
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(n);
    for (int q = 0; q < 3; ++q) {
      const size_t node = static_cast<size_t>(3 * i + q);
      const double tau = model.nodeTimes()[node], s = tau - i * 0.1;
      const Vec6 offset = (Mat6::Identity() + model.A() * s) * D;
      for (int j = 0; j < n; ++j) {
        const Vec6 response = model.predictState(Vec6::Zero(), Eigen::VectorXd::Unit(n, j), tau);
        expected(j) += 2.0 * model.nodeWeights()[node] * response.dot(params.Q.cwiseProduct(offset));
      }
    }
    EXPECT_LT((2.0 * model.periodLinear(i) * D - expected).norm(), 1e-9 * (1.0 + expected.norm())) << i;
    Eigen::VectorXd added = Eigen::VectorXd::Zero(n);
    model.addPeriodOffsetTerm(i, D, added);
    EXPECT_LT((added - model.periodLinear(i) * D).norm(), 1e-12) << i;
  }
}

namespace {

// Checks every analytic gradient of the last solve's NLopt problem against central differences.
void expectProblemGradientsMatch(PositionMpc& mpc, unsigned seed) {
  const int n = mpc.model().size();
  const Eigen::VectorXd w = mpc.model().choleskyFactorTransposed() * (mpc.plan() + 0.3 * randomPlan(n, seed));
  Eigen::VectorXd g;
  mpc.lastObjective(w, &g);
  Eigen::MatrixXd J;
  mpc.lastConstraints(w, &J);
  ASSERT_GT(J.rows(), 0);
  for (int i = 0; i < n; i += 5) {
    Eigen::VectorXd a = w, b = w;
    const double h = 1e-6;
    a(i) += h;
    b(i) -= h;
    const double fd = (mpc.lastObjective(a, nullptr) - mpc.lastObjective(b, nullptr)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "objective, variable " << i;
    const Eigen::VectorXd cd = (mpc.lastConstraints(a, nullptr) - mpc.lastConstraints(b, nullptr)) / (2 * h);
    for (int k = 0; k < J.rows(); ++k)
      EXPECT_NEAR(J(k, i), cd(k), 1e-5 * std::max(1.0, std::abs(cd(k)))) << "constraint " << k << ", variable " << i;
  }
}

}  // namespace

TEST(PositionMpc, ConstraintModeGradientsMatchFiniteDifferences) {
  const Scenario s = paperScenario();
  PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
  const PolylineReference ref(s.reference);
  // Near the sphere with an error, so that contraction, check points and bounds are all present.
  Vec6 X = someError();
  mpc.solve(X, 4.0, ref, s.obstacles, AvoidanceMode::Constraints);
  mpc.solve(X, 4.1, ref, s.obstacles, AvoidanceMode::Constraints);
  expectProblemGradientsMatch(mpc, 5);
}

TEST(PositionMpc, PenaltyModeGradientsMatchFiniteDifferences) {
  const Scenario s = paperScenario();
  PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
  const PolylineReference ref(s.reference);
  mpc.solve(someError(), 4.0, ref, s.obstacles, AvoidanceMode::Penalty);
  expectProblemGradientsMatch(mpc, 6);
}

TEST(PositionMpc, ContractionHoldsOnTheNominalState) {
  // Without disturbance the nominal state of eq. (12) is the true one, so whenever the solver
  // reports the contraction held for a whole period, L1 at the period's end must be within
  // alpha1 * L1 at its start (or the floor).
  const Scenario s = paperScenario();
  PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
  const PolylineReference ref(s.reference);
  const PositionMpcModel& model = mpc.model();
  Vec6 X = (Vec6() << 0.8, -0.6, 0.4, 1.5, -1.0, 0.6).finished();
  const int Pp = model.steps();
  int checkedPeriods = 0;
  for (int period = 0; period < 4; ++period) {
    const double startL1 = 0.5 * X.squaredNorm();
    bool held = true;
    double bound = 0.0;
    for (int j = 0; j < Pp; ++j) {
      const double t = (period * Pp + j) * 0.1;  // on the straight segment, before its end
      const PositionMpcResult r = mpc.solve(X, t, ref, {}, AvoidanceMode::None);
      held = held && r.contractionOk;
      bound = r.L1Bound;
      X = model.Ad() * X + model.Bd() * r.u;
    }
    if (!held) continue;
    ++checkedPeriods;
    EXPECT_LE(0.5 * X.squaredNorm(), bound + 1e-6) << "period " << period;
    EXPECT_LE(0.5 * X.squaredNorm(), std::max(s.positionMpc.alpha * startL1, 1e-6) + 1e-6);
  }
  EXPECT_GE(checkedPeriods, 3);
}

TEST(PositionMpc, ClosedFormIsUsedWhenItIsFeasible) {
  const Scenario s = paperScenario();
  PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
  const PolylineReference ref(s.reference);
  const PositionMpcResult r = mpc.solve(Vec6::Constant(0.01), 10.0, ref, {}, AvoidanceMode::None);
  EXPECT_EQ(r.status, SolveStatus::ClosedForm);
  EXPECT_TRUE(r.contractionOk);
  EXPECT_LT((mpc.plan() - mpc.model().unconstrainedGain() * Vec6::Constant(0.01)).norm(), 1e-12);
}

TEST(PositionMpc, FiniteDifferenceOptionComputesTheSameSolutionTheSlowWay) {
  const Scenario s = paperScenario();
  const PolylineReference ref(s.reference);
  PositionMpc analytic(s.vehicle, s.positionMpc, s.sampleTime), numeric(s.vehicle, s.positionMpc, s.sampleTime);
  SolverOptions fd;
  fd.finiteDifferenceGradients = true;
  numeric.setSolverOptions(fd);
  const Vec6 X = someError();
  const PositionMpcResult a = analytic.solve(X, 4.0, ref, s.obstacles, AvoidanceMode::Penalty);
  const PositionMpcResult b = numeric.solve(X, 4.0, ref, s.obstacles, AvoidanceMode::Penalty);
  EXPECT_LT((a.u - b.u).norm(), 1e-3);
  EXPECT_GT(b.evaluations, 20 * a.evaluations);  // 2 n evaluations per gradient
}

TEST(PositionMpc, SolvesWithoutAnyConstraintLeftInTheProblem) {
  // A crash found by the benchmark: with the contraction released, no check point and no bound
  // near, the subspace of constraint gradients is empty. (This closed loop reached that case.)
  Scenario s = paperScenario();
  s.positionMpc.contractionState = ContractionState::Measured;
  Simulation sim(s);
  SolverOptions attitudeFd;
  attitudeFd.finiteDifferenceGradients = true;
  sim.setSolverOptions(SolverOptions{}, attitudeFd);
  sim.runToEnd();
  EXPECT_TRUE(sim.records().back().state.position.allFinite());
}

TEST(PositionMpc, ContractionThatCanOnlyEndInsideAnObstacleIsReleasedBeforeAnySolve) {
  // On the reference with a tiny error, the contraction allows the period to end only within about
  // 2 mm of the reference point at t = 3 s; a sphere around that point excludes all of them.
  const Scenario s = paperScenario();
  const PolylineReference ref(s.reference);
  for (const double above : {0.0, 0.3}) {
    PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
    const std::vector<Obstacle> obstacles{Obstacle::sphere(ref.at(3.0).position - Vec3(0, 0, above), 0.5)};
    const PositionMpcResult r = mpc.solve(Vec6::Constant(0.001), 0.0, ref, obstacles, AvoidanceMode::Constraints);
    EXPECT_FALSE(r.contractionOk) << above;
    EXPECT_EQ(r.maxObstacleViolation, 0.0) << above;  // the plan without it clears the sphere
    if (above > 0.0) {
      EXPECT_EQ(r.status, SolveStatus::Converged);
      EXPECT_LT(r.evaluations, 50);  // one solve without the contraction, not a failed one with it first
    }
  }
}

namespace {

// The paper's scenario under the filtered lag, its sphere alone, one penalty-mode solve at t = 3 s
// from error X: the period ends at 6 s, where the reference is 0.33 m from the sphere's centre
// (radius 0.5). Returns the release; `clearance` gets the plan's least clearance at its end points.
ContractionRelease penaltySolveBeforeTheSphere(const Vec6& X, double* clearance) {
  Scenario s = paperScenario();
  s.positionMpc.lagModel = LagModel::Filtered;
  const PolylineReference ref(s.reference);
  PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
  mpc.setAttitudeLagTime(attitudeLagTime(s.vehicle, s.attitudeMpc, s.sampleTime, 0.08));
  const Obstacle& sphere = s.obstacles[0];
  const PositionMpcResult r = mpc.solve(X, 3.0, ref, {sphere}, AvoidanceMode::Penalty);
  *clearance = std::numeric_limits<double>::infinity();
  for (const Vec3& p : mpc.predictedPositions()) *clearance = std::min(*clearance, (p - sphere.center).norm() - sphere.radius);
  return r.release;
}

}  // namespace

TEST(PositionMpc, PenaltyModeUnderTheFilteredLagReleasesAContractionThatEndsInsideTheSphere) {
  // On the reference every plan meeting the contraction ends inside the sphere: the hard
  // contraction outweighs the finite penalty (21 cm deep in the flight). Released at once, the plan
  // passes over it, as under `decaying` where SLSQP's run cap releases it.
  double clearance = 0.0;
  EXPECT_EQ(penaltySolveBeforeTheSphere(Vec6::Zero(), &clearance), ContractionRelease::Obstacle);
  EXPECT_GT(clearance, 0.1);
}

TEST(PositionMpc, PenaltyModeUnderTheFilteredLagReleasesAContractionThatDrawsThePlanIntoTheSphere) {
  // 0.2 m off on both horizontal axes the contraction also allows ends outside the sphere, but its
  // plan, held, still passes 2 cm inside it (a position estimate's error does this to a flight:
  // paper-penalty under RTK noise).
  double clearance = 0.0;
  const Vec6 X = (Vec6() << 0.2, 0.2, 0, 0, 0, 0).finished();
  EXPECT_EQ(penaltySolveBeforeTheSphere(X, &clearance), ContractionRelease::Obstacle);
  EXPECT_GT(clearance, 0.1);
}

TEST(PositionMpc, PenaltyModeGradientsUnderTheFilteredLagMatchFiniteDifferences) {
  // The penalty's node positions go through the filtered maps and the filter's known start (a
  // measured lag d here, and a plan already sent): value and gradient agree.
  Scenario s = paperScenario();
  s.positionMpc.lagModel = LagModel::Filtered;
  PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
  mpc.setAttitudeLagTime(attitudeLagTime(s.vehicle, s.attitudeMpc, s.sampleTime, 0.08));
  const PolylineReference ref(s.reference);
  const Vec3 lag(0.2, -0.1, 0.05);
  mpc.solve(someError(), 4.0, ref, s.obstacles, AvoidanceMode::Penalty, lag);
  mpc.solve(someError(), 4.1, ref, s.obstacles, AvoidanceMode::Penalty, lag);
  expectProblemGradientsMatch(mpc, 8);
}

TEST(PositionMpc, SqpFastPathReachesSlsqpsSolutionOnTheConstrainedSamples) {
  // The fast path (core/control/position_sqp.hpp) must solve the samples that need an iterative solver,
  // and where it does, end where SLSQP alone ends (both stop within about 1e-6 of the optimum in
  // whitened units), with the constraints met. The error is propagated with the fast path's
  // controls past the sphere, and both controllers see the same states.
  const Scenario s = paperScenario();
  const PolylineReference ref(s.reference);
  PositionMpc fast(s.vehicle, s.positionMpc, s.sampleTime), alone(s.vehicle, s.positionMpc, s.sampleTime);
  SolverOptions slsqpAlone;
  slsqpAlone.positionSqp = false;
  alone.setSolverOptions(slsqpAlone);
  const PositionMpcModel& model = fast.model();
  Vec6 X = someError();
  int iterative = 0, solvedFast = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = 2.0 + 0.1 * k;
    const PositionMpcResult a = fast.solve(X, t, ref, s.obstacles, AvoidanceMode::Constraints);
    const PositionMpcResult b = alone.solve(X, t, ref, s.obstacles, AvoidanceMode::Constraints);
    EXPECT_FALSE(b.fastPath);
    EXPECT_NE(a.status, SolveStatus::Infeasible) << "t = " << t;
    EXPECT_EQ(a.maxObstacleViolation, 0.0) << "t = " << t;
    if (a.status != SolveStatus::ClosedForm) ++iterative;
    if (a.fastPath) {
      ++solvedFast;
      EXPECT_EQ(a.status, SolveStatus::Converged);
      EXPECT_EQ(a.contractionOk, b.contractionOk) << "t = " << t;
      EXPECT_LT((a.u - b.u).norm(), 2e-3) << "t = " << t;
    }
    X = model.Ad() * X + model.Bd() * a.u;
  }
  EXPECT_GE(iterative, 10);
  EXPECT_GE(solvedFast, 0.8 * iterative);
}

// At 12 m/s the predicted positions are 1.2 m apart: the paper's constraint at the nodes lets the
// plan's chord run through a 0.1 m pole between two of them; the chord guarantee keeps every chord
// (the first from the vehicle's position) outside the inflated radius.
TEST(PositionMpc, ChordGuaranteeKeepsThePredictionOutsideBetweenItsNodes) {
  const ScenarioLoadResult loaded = loadScenarioFile(std::string(MPC_SOURCE_DIR) + "/resources/scenarios/fast-pole-12ms.json");
  ASSERT_TRUE(loaded.ok) << loaded.error;
  const Scenario& s = loaded.scenario;
  const PolylineReference ref(s.reference);
  // On the reference, 6 m before the pole and still accelerating to 12 m/s.
  double t = 0.0;
  while (ref.at(t).position.x() < 24.0) t += 0.01;
  ASSERT_GT(ref.at(t).velocity.norm(), 10.0);
  const Obstacle inflated = Obstacle::cylinder(s.obstacles[0].center, s.obstacles[0].radius + s.positionMpc.safetyMargin);
  // The least clearance of the prediction's chords from the inflated pole, and of its nodes.
  auto clearances = [&](BetweenNodes between) {
    PositionMpcParams params = s.positionMpc;
    params.betweenNodes = between;
    PositionMpc mpc(s.vehicle, params, s.sampleTime);
    mpc.solve(Vec6::Zero(), t, ref, s.obstacles, AvoidanceMode::Constraints);
    Vec3 from = ref.at(t).position;
    double chords = 1e300, nodes = 1e300;
    for (const Vec3& p : mpc.predictedPositions()) {
      chords = std::min(chords, inflated.signedDistanceAlong(from, 0.0, p, 0.0));
      nodes = std::min(nodes, inflated.signedDistance(p));
      from = p;
    }
    return std::make_pair(chords, nodes);
  };
  const auto [paperChords, paperNodes] = clearances(BetweenNodes::None);
  EXPECT_GE(paperNodes, -1e-6);   // the nodes keep the margin...
  EXPECT_LT(paperChords, -0.05);  // ...and a chord cuts through the pole
  const auto [chordChords, chordNodes] = clearances(BetweenNodes::Chord);
  EXPECT_GE(chordChords, -1e-6);
  EXPECT_GE(chordNodes, 0.3);  // sqrt(r^2 + (l/2)^2) - r for l about 1.2 m
}

TEST(PositionMpcModel, AnInputLagComposesEveryMapWithTheFirstOrderFilter) {
  // The Filtered lag model: commands reach the model through z' = (u - z) / tau on x and y. The
  // lagged model's maps of the commands must be the plain model's maps of the realised input, and
  // that realised input the exact period means of the filter, integrated finely here.
  const Scenario s = paperScenario();
  const double tau = 0.2, Ts = s.sampleTime;
  const PositionMpcModel plain(s.vehicle.mass, s.positionMpc, Ts);
  const PositionMpcModel lagged(s.vehicle.mass, s.positionMpc, Ts, Vec3(tau, tau, 0.0));
  const int n = plain.size();
  const Eigen::VectorXd U = randomPlan(n, 7);
  const Eigen::VectorXd realised = lagged.realisedInputs(U);
  for (int axis = 0; axis < 3; ++axis) {
    double z = 0.0;
    const int fine = 1000;
    for (int i = 0; i < plain.steps(); ++i) {
      const double u = U(3 * i + axis);
      double mean = 0.0;
      for (int k = 0; k < fine; ++k) {
        const double h = Ts / fine, before = z;
        z = axis == 2 ? u : u + (z - u) * std::exp(-h / tau);
        mean += 0.5 * (before + z) / fine;
      }
      if (axis == 2) mean = u;  // the vertical: at once
      EXPECT_NEAR(realised(3 * i + axis), mean, 1e-6) << axis << " " << i;
    }
  }
  const Vec6 X0 = someError();
  EXPECT_LT((lagged.endPositionMap() * U - plain.endPositionMap() * realised).norm(), 1e-10);
  EXPECT_LT((lagged.nodePositionMap() * U - plain.nodePositionMap() * realised).norm(), 1e-10);
  EXPECT_LT((lagged.contractionMap(9) * U - plain.contractionMap(9) * realised).norm(), 1e-10);
  EXPECT_LT((lagged.contractionResponse(9, U) - plain.contractionResponse(9, realised)).norm(), 1e-10);
  // The cost of the commands is the tracking cost of the realised input plus S on the commands.
  Eigen::VectorXd g(n);
  const double withS = lagged.trackingCost(U, X0, g.data());
  const double tracking = plain.trackingCost(realised, X0, g.data()) - Ts * realised.dot(
      Eigen::VectorXd(s.positionMpc.S.replicate(plain.steps(), 1)).cwiseProduct(realised));
  const double inputCost = Ts * U.dot(Eigen::VectorXd(s.positionMpc.S.replicate(plain.steps(), 1)).cwiseProduct(U));
  EXPECT_NEAR(withS, tracking + inputCost, 1e-9 * std::abs(withS));
  // A known sequence of realised input enters through the plain model's maps.
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(plain.steps(), 1.0, 0.1);
  EXPECT_LT((lagged.composeOverPeriods(f).end - plain.composeOverPeriods(f).end).norm(), 1e-12);
}

TEST(PositionMpc, CommandSlewKeepsEveryPlanWithinWhatTheAttitudeLoopCanTurn) {
  // On the reference, then a 1 m error at the next sample (a gust) at k1 = 9: the free plan jumps
  // its command at once and swings it within the plan faster than the attitude loop can turn. Under command_slew "attitude" each horizontal command of the plan
  // moves by at most gamma_max Ts^2 / I of the hover thrust over k1 per period (0.55 here), the
  // first from the one applied last; "none" (the paper's) is free.
  Scenario s = paperScenario();
  s.positionMpc.k1 = 9.0;
  const PolylineReference ref(s.reference);
  const Vec3 turn = attitudeTurnPerPeriod(s.vehicle, s.attitudeMpc, s.sampleTime);
  const double slew = turn.x() * s.vehicle.mass * s.vehicle.gravity / s.positionMpc.k1;
  EXPECT_NEAR(slew, 2.0 / 0.32 * 0.01 * 8.0 * 9.81 / 9.0, 1e-12);
  const Vec6 X = (Vec6() << 1.0, -0.8, 0.0, 1.0, -0.8, 0.0).finished();
  auto largestStep = [&](CommandSlew mode, Vec3* first, Vec3* second) {
    s.positionMpc.commandSlew = mode;
    PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
    mpc.setAttitudeTurn(turn);
    *first = mpc.solve(Vec6::Zero(), 5.0, ref, s.obstacles, AvoidanceMode::Constraints).u;
    *second = mpc.solve(X, 5.1, ref, s.obstacles, AvoidanceMode::Constraints).u;
    const Eigen::VectorXd& U = mpc.plan();
    double step = 0.0;
    for (int i = 3; i < U.size(); ++i)
      if (i % 3 != 2) step = std::max(step, std::abs(U(i) - U(i - 3)));
    return step;
  };
  Vec3 first, second;
  EXPECT_GT(largestStep(CommandSlew::None, &first, &second), slew);
  EXPECT_GT((second - first).head<2>().cwiseAbs().maxCoeff(), 2.0 * slew);
  EXPECT_LE(largestStep(CommandSlew::Attitude, &first, &second), slew + 1e-6);
  EXPECT_LE((second - first).head<2>().cwiseAbs().maxCoeff(), slew + 1e-6);
}

TEST(PositionMpc, UnderTheCommandSlewAVehicleClosingOnAWallWithinItsMarginGetsAFeasiblePlan) {
  // A wall (a box's face at y = 0) beside the path, the vehicle 3.2 cm from it (inside the 3.5 cm
  // margin) closing in at 0.3 m/s, its last command pushing it there. No closer than now asks a
  // stop within one period, which no command can give and a slew-limited one even less: the
  // problem was infeasible and the solver's last iterate ran into the wall. Under the slew each
  // end point now asks what turning away at the slew reaches (docs/continuous-path.md).
  Scenario s = paperScenario();
  s.reference.waypoints = {Vec3(0, 0, 2), Vec3(20, 0, 2)};
  s.reference.speed = 1.0;
  s.obstacles = {Obstacle::box(Vec3(10, 1.0, 2), Vec3(10, 2, 8), 0.0)};
  s.positionMpc.commandSlew = CommandSlew::Attitude;
  const PolylineReference ref(s.reference);
  PositionMpc mpc(s.vehicle, s.positionMpc, s.sampleTime);
  mpc.setAttitudeTurn(attitudeTurnPerPeriod(s.vehicle, s.attitudeMpc, s.sampleTime));
  const Vec6 approaching = (Vec6() << 0.0, -0.3, 0.0, 0.0, 0.0, 0.0).finished();
  const double pushed = mpc.solve(approaching, 9.9, ref, s.obstacles, AvoidanceMode::Constraints).u.y();
  EXPECT_GT(pushed, 0.0);  // towards the reference, and the wall
  const Vec6 within = (Vec6() << 0.0, -0.032, 0.0, 0.0, 0.3, 0.0).finished();
  const PositionMpcResult r = mpc.solve(within, 10.0, ref, s.obstacles, AvoidanceMode::Constraints);
  EXPECT_NE(r.status, SolveStatus::Infeasible);
  EXPECT_EQ(r.maxObstacleViolation, 0.0);
  EXPECT_LT(r.u.y(), pushed);  // turning away, within the slew
  // The plan turns back and leaves the wall: its last end point is outside the margin again.
  EXPECT_LT(mpc.predictedPositions().back().y(), -s.positionMpc.safetyMargin + 1e-3);
}

// A vehicle inside the wall's margin closing in at 3 m/s: no command within the bounds stops it in
// time, so no plan keeps the wall. The SQP's elastic form shows that and gives the best effort
// itself (SLSQP's runs on such problems took up to 90 ms at the full 90 variables); that plan
// misses the wall by no more than SLSQP's own best effort does.
TEST(PositionMpc, AnInfeasibleSampleIsSettledByTheSqpWithoutSlsqp) {
  Scenario s = paperScenario();
  s.reference.waypoints = {Vec3(0, 0, 2), Vec3(20, 0, 2)};
  s.reference.speed = 1.0;
  s.obstacles = {Obstacle::box(Vec3(10, 1.0, 2), Vec3(10, 2, 8), 0.0)};
  const PolylineReference ref(s.reference);
  PositionMpc fast(s.vehicle, s.positionMpc, s.sampleTime), alone(s.vehicle, s.positionMpc, s.sampleTime);
  SolverOptions slsqpAlone;
  slsqpAlone.positionSqp = false;
  alone.setSolverOptions(slsqpAlone);
  const Vec6 closing = (Vec6() << 0.0, -0.032, 0.0, 0.0, 3.0, 0.0).finished();
  const PositionMpcResult a = fast.solve(closing, 10.0, ref, s.obstacles, AvoidanceMode::Constraints);
  const PositionMpcResult b = alone.solve(closing, 10.0, ref, s.obstacles, AvoidanceMode::Constraints);
  ASSERT_EQ(b.status, SolveStatus::Infeasible);
  EXPECT_EQ(a.status, SolveStatus::Infeasible);
  EXPECT_TRUE(a.fastPath);
  EXPECT_LE(a.maxObstacleViolation, b.maxObstacleViolation + 1e-3);
  EXPECT_LT(a.u.y(), 0.0);  // braking away from the wall
}

#include <gtest/gtest.h>

#include <random>

#include "core/attitude_mpc.hpp"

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

TEST(AttitudeModel, GradientsMatchFiniteDifferences) {
  const VehicleParams vehicle;
  AttitudeMpcParams params;
  params.Q = Vec3(1.0, 2.0, 0.5);
  AttitudeMpcModel model(vehicle, params, 0.1);
  AttitudeError e;
  e.R = rotationFromEuler(0.3, -0.2, 0.5);
  e.omega = Vec3(0.2, -0.1, 0.3);
  model.setProblem(e, Vec3(0.1, 0.05, -0.2), Vec3(0.3, -0.2, 0.1));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<double> x(model.size());
  for (double& v : x) v = u(rng);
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

TEST(AttitudeModel, EquilibriumHoldsForZeroGammaWhateverTheDesiredRate) {
  const VehicleParams vehicle;
  AttitudeMpcModel model(vehicle, AttitudeMpcParams{}, 0.1);
  model.setProblem(AttitudeError{}, Vec3(0.4, -0.3, 0.2), Vec3(0.5, 0.1, -0.2));
  const std::vector<double> x(model.size(), 0.0);
  const AttitudeError end = model.predicted(x.data(), model.steps());
  EXPECT_LT((end.R - Mat3::Identity()).norm(), 1e-9);
  EXPECT_LT(end.omega.norm(), 1e-9);
}

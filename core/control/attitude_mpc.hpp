#pragma once
// The attitude contractive MPC of the paper's eq. (15)-(21).
//
// State z = (R~, W~) with R~ = Rd^T R and W~ = Omega - R~^T Omega_d, error dynamics (18). Over the
// horizon Omega_d and its derivative are held at their current values (the simulation estimates
// them by backward differences of the applied Rd). The prediction is RK4 on R^3x3 x R^3 with
// `substeps` steps per sample; the cost integral of (19) is the trapezoidal rule on those steps.
// Gradients are exact for that discretisation: a reverse (adjoint) sweep through the RK4 stages,
// with the right-hand side's adjoint written out by hand (checked against finite differences).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/control/attitude_gauss_newton.hpp"
#include "core/control/controller_params.hpp"
#include "core/control/solver_options.hpp"
#include "core/control/solver_status.hpp"
#include "core/plant/vehicle.hpp"

namespace mpc {

using Vec12 = Eigen::Matrix<double, 12, 1>;

struct AttitudeError {
  Mat3 R = Mat3::Identity();  // R~
  Vec3 omega = Vec3::Zero();  // W~
};

class AttitudeMpcModel {
 public:
  static constexpr int kSubsteps = 2;

  AttitudeMpcModel(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime);

  int steps() const { return steps_; }
  int size() const { return 3 * steps_; }
  double sampleTime() const { return sampleTime_; }
  const AttitudeMpcParams& params() const { return params_; }

  // Lyapunov function of eq. (20).
  double lyapunov(const AttitudeError& e) const;

  // Sets the exogenous signals and the initial error for the following evaluations.
  void setProblem(const AttitudeError& initial, const Vec3& omegaD, const Vec3& omegaDotD);
  // Cost of eq. (19) for gamma sequence x (3 * steps values); fills grad when non-null.
  double cost(const double* x, double* grad);
  // Both at once, with both gradients (one forward pass and one backward sweep carrying the two
  // adjoints): returns the cost, sets *lyapunovValue to L2 at the end of sample `remaining`.
  double costAndLyapunov(const double* x, double* grad, int remaining, double* lyapunovGrad, double* lyapunovValue);
  // L2 at the end of sample `remaining` (1..steps) of the prediction; fills grad when non-null.
  double lyapunovAtStep(const double* x, int remaining, double* grad);
  // Predicted error after `sample` samples (0..steps).
  AttitudeError predicted(const double* x, int sample);
  // The prediction of the last evaluation at substep boundary n (0..steps * kSubsteps), and the
  // signals it was made with: what the Gauss-Newton step linearises around.
  const Vec12& boundary(int n) const { return boundaries_[static_cast<size_t>(n)]; }
  const Vec3& omegaD() const { return omegaD_; }
  const Vec3& omegaDotD() const { return omegaDotD_; }
  const Vec3& inertia() const { return vehicle_.inertia; }

 private:
  void forward(const double* x);
  // The cost after a forward pass; with grad, also its input part in grad and the states' seeds.
  double costAndSeeds(const double* x, double* grad);
  // Adjoint sweep: seeds[n] is dJ/dz_n for every substep boundary n; writes dJ/dgamma.
  void backward(const std::vector<Vec12>& seeds, int lastBoundary, double* grad) const;

  VehicleParams vehicle_;
  AttitudeMpcParams params_;
  double sampleTime_;
  int steps_;
  AttitudeError initial_;
  Vec3 omegaD_ = Vec3::Zero(), omegaDotD_ = Vec3::Zero();
  Vec3 constantTorque_ = Vec3::Zero();  // Wd x I Wd + I dWd
  // Forward-pass storage, sized once per model.
  std::vector<double> lastX_;
  bool forwardValid_ = false;
  std::vector<Vec12> boundaries_;                       // z at each substep boundary
  std::vector<Vec12> stageInputs_;                      // z at each RK4 stage, for the adjoint
  std::vector<Vec12> seeds_;
};

struct AttitudeMpcResult {
  Vec3 gamma = Vec3::Zero();
  SolveStatus status = SolveStatus::Converged;
  bool contractionOk = true;
  double L2 = 0.0;
  double L2Bound = 0.0;
  int evaluations = 0;
  bool fastPath = false;  // solved and verified by the Gauss-Newton step, NLopt not called
};

class AttitudeMpc {
 public:
  AttitudeMpc(const VehicleParams& vehicle, const AttitudeMpcParams& params, double sampleTime);

  void setParams(const AttitudeMpcParams& params);
  const AttitudeMpcParams& params() const { return params_; }
  void reset();
  // Algorithm and gradients for NLopt (the benchmark's alternatives); apply from the next solve.
  void setSolverOptions(const SolverOptions& options) { options_ = options; }
  const SolverOptions& solverOptions() const { return options_; }

  // R: measured attitude, omega: measured body rate; Rd, omegaD, omegaDotD: desired attitude and
  // its body rate and acceleration. Returns gamma; the torque is eq. (21).
  AttitudeMpcResult solve(const Mat3& R, const Vec3& omega, const Mat3& Rd, const Vec3& omegaD, const Vec3& omegaDotD);

  AttitudeMpcModel& model() { return model_; }
  // The full gamma sequence of the last solve.
  const Eigen::VectorXd& plan() const { return plan_; }

 private:
  // The general solver (and the fast path's fallback), with or without the contraction: x in:
  // start, out: solution. With it, releases the contraction (contractionReleased_) when the
  // solution does not meet it; x is then the start for the released problem.
  SolveStatus solveWithNlopt(Eigen::VectorXd& x, const Eigen::VectorXd& warm, const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, int remaining, double bound, bool contraction,
                             int* evaluations);

  VehicleParams vehicle_;
  AttitudeMpcParams params_;
  SolverOptions options_;
  double sampleTime_;
  AttitudeMpcModel model_;
  AttitudeGaussNewton gaussNewton_;
  Eigen::VectorXd plan_;
  bool havePlan_ = false;
  int periodStep_ = 0;
  Mat3 periodStartR_ = Mat3::Identity();
  Vec3 periodStartOmega_ = Vec3::Zero();
  bool contractionReleased_ = false;
};

}  // namespace mpc

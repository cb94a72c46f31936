#pragma once
// The closed loop of the paper: plant (eq. 2), position MPC (eq. 9-14, 22, 23), attitude MPC
// (eq. 15-21). Steps one control period at a time so that a GUI worker or the CLI can drive it,
// pause it, and change parameters and obstacles between steps. Knows nothing of any UI.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/control/attitude_lag.hpp"
#include "core/plant/environment.hpp"
#include "core/plant/imu.hpp"
#include "core/control/reference.hpp"
#include "core/sim/sample_record.hpp"
#include "core/io/scenario.hpp"
#include "core/control/solver_options.hpp"

namespace mpc {

class PositionMpc;
class AttitudeMpc;
class StateEstimator;
class ImuModel;

// What Simulation::applyScenario did with a scenario.
struct ApplyResult {
  enum class Outcome {
    Unchanged,  // no setting differs: nothing happened
    Live,       // the run goes on; the changes apply from the next control period
    Restarted,  // a setting flagged SettingApply::Restart changed: back to t = 0 with the new scenario
    Refused,    // validateScenario refused it: nothing happened, `error` says why
  };
  Outcome outcome = Outcome::Unchanged;
  // The changed settings' paths (settings.hpp: changedSettings), e.g. {"position_mpc.k1"}.
  std::vector<std::string> changed;
  std::string error;
};
const char* toString(ApplyResult::Outcome outcome);

// What the controllers are asked at one sample: the position MPC's arguments and the attitude
// MPC's, for a caller that replays exactly the same problems (the benchmark).
struct ControllerInputs {
  double t = 0.0;
  Eigen::Matrix<double, 6, 1> X = Eigen::Matrix<double, 6, 1>::Zero();  // measured [eps1; delta1]
  std::vector<Obstacle> known;                                           // the detected obstacles
  Vec3 lag = Vec3::Zero();                                               // the attitude lag d
  Mat3 R = Mat3::Identity(), Rd = Mat3::Identity();
  Vec3 omega = Vec3::Zero(), omegaD = Vec3::Zero(), omegaDotD = Vec3::Zero();
  Vec3 disturbance = Vec3::Zero();  // the disturbance estimate over k1, the position MPC's held d
};

class Simulation {
 public:
  explicit Simulation(const Scenario& scenario);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Back to t = 0 at the start of the reference, keeping the current settings: hovering at rest,
  // or moving at the reference's velocity when the reference says so (ReferenceSpec::start).
  void reset();
  // Runs one control period and returns its record (also appended to records()).
  const SampleRecord& step();
  bool finished() const;
  // Steps until finished().
  void runToEnd();

  double time() const { return time_; }
  // The run's length in seconds: the scenario's duration, or for "auto" the reference's arrival
  // time plus kSettlingTime (following setReference).
  double duration() const;
  const VehicleState& state() const { return state_; }
  const Scenario& scenario() const { return scenario_; }
  const std::vector<SampleRecord>& records() const { return records_; }
  // Called at every step with what the controllers were asked (after both solved).
  void setInputObserver(std::function<void(const ControllerInputs&)> observer) { inputObserver_ = std::move(observer); }
  // Predicted positions of the position MPC at the last step, one per horizon sample (inertial).
  const std::vector<Vec3>& predictedPath() const { return predictedPath_; }
  // The obstacles where they are at time() (moving ones have moved since t = 0).
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  // The vehicle the controllers believe in (the scenario's with the run's model error).
  const VehicleParams& controllerVehicle() const { return controllerVehicle_; }
  // Per obstacle: whether the controller knows it.
  const std::vector<bool>& detected() const { return detected_; }
  // The state estimator (nullptr under estimator "none").
  const StateEstimator* estimator() const { return estimator_.get(); }
  // Wall-clock seconds spent in step() since the last reset.
  double wallSeconds() const { return wallSeconds_; }

  // The one way to change a running simulation: diffs `next` against scenario() and decides from
  // the settings description (settings.hpp) what applies live and what restarts the run. A live
  // change keeps the time, the records, the warm starts and the detections of the obstacles that
  // did not move; the new values apply from the next control period.
  ApplyResult applyScenario(const Scenario& next);

  // NLopt algorithm and gradients of each controller (for benchmarks); apply from the next step.
  void setSolverOptions(const SolverOptions& position, const SolverOptions& attitude);

 private:
  // The one way in for a fault that no legal scenario can cause: a non-finite state, to check
  // that a run ends as a failure (tests/core/sim/test_apply_scenario.cpp).
  friend struct SimulationFaultInjection;
  void rebuildControllers();
  AttitudeLagFit identifiedAttitudeLag() const;  // the Filtered lag model's time and share (0: not Filtered)
  void setAttitudeOvershoot(const AttitudeLagFit& lag);  // the loop's overshoot of a step, for Filtered
  void replaceObstacles(const std::vector<Obstacle>& obstacles);
  void updateDetections();
  void moveObstacles();
  // What the controllers fly on at this sample (the estimate, or the measurement), into `rec`.
  VehicleState controllerView(SampleRecord& rec, const VehicleState& measured);
  // The chance constraint's margin on each known obstacle's radius (docs/estimation.md).
  void addChanceMargins(SampleRecord& rec, std::vector<Obstacle>& known) const;

  Scenario scenario_;
  PolylineReference reference_;
  std::unique_ptr<PositionMpc> positionMpc_;
  std::unique_ptr<AttitudeMpc> attitudeMpc_;
  double time_ = 0.0;
  int stepIndex_ = 0;
  VehicleState state_;
  std::vector<SampleRecord> records_;
  std::function<void(const ControllerInputs&)> inputObserver_;
  std::vector<Vec3> predictedPath_;
  std::vector<bool> detected_;
  Mat3 previousRd_ = Mat3::Identity();
  Vec3 previousOmegaD_ = Vec3::Zero();
  double previousThrust_ = 0.0;
  bool haveRdHistory_ = false;
  double wallSeconds_ = 0.0;
  SolverOptions positionOptions_, attitudeOptions_;
  // The run's realisation of the uncertain world, all drawn from scenario_.environment.seed.
  VehicleParams controllerVehicle_;
  std::unique_ptr<WindField> wind_;
  std::unique_ptr<Rng> sensorRng_;
  std::unique_ptr<ImuModel> imu_;
  std::unique_ptr<StateEstimator> estimator_;
  ImuSample lastImu_;  // over the period just flown
  int fixEvery_ = 1;   // samples between position/velocity fixes
  // The fixes taken over the last sensors.fix_delay (a ring, by sample): the one arriving now
  // was taken fixes_.size() - 1 samples ago.
  std::vector<PositionFix> fixes_;
  std::vector<Obstacle> obstacles_;
};

}  // namespace mpc
